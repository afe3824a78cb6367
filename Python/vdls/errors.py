# SPDX-License-Identifier: BSD-3-Clause
"""The package's one error type for bad input.

`InputError` is a usage or input problem (a missing or damaged file, an option value out of
range, an unknown preset): the message names the thing and the fault in one line, and the
command lines (`vdls-render`, `vdls-view`) print it as "PROG: error: ..." with exit status 2.
"""


class InputError(Exception):
    """A usage or input problem: reported as one line, exit status 2 on the command line."""
