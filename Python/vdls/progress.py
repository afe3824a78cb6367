# SPDX-License-Identifier: BSD-3-Clause
"""Progress lines on a stream: rewritten in place on a terminal, one line per step elsewhere.

    progress = Progress(sys.stderr)
    reader.AddObserver("ProgressEvent", observer("reading head.vti", progress))
    ...
    progress.done("reading head.vti: 100%")
"""

import re
import sys


class Progress:
    """Progress on stderr. On a terminal one line rewritten in place ("\\r"), ended by
    `done`; elsewhere (a pipe, a log file) one line with a newline each time the step
    changes (the text without its percentage or count) and the line given to `done`."""

    def __init__(self, stream=None, quiet=False, tty=None):
        self.stream = stream or sys.stderr
        self.quiet = quiet
        if tty is None:
            isatty = getattr(self.stream, "isatty", None)
            try:
                tty = bool(isatty and isatty())
            except (ValueError, OSError):
                tty = False
        self.tty = tty
        self.width = 0
        self.last = None
        self.step = None

    @staticmethod
    def step_of(text):
        """`reading head.vti:` for `reading head.vti:  37%`: the text without numbers."""
        return re.sub(r"\s*[\d./%]+", " #", text)

    def show(self, text):
        if self.quiet or text == self.last:
            return
        self.last = text
        if not self.tty:
            step = self.step_of(text)
            if step != self.step:
                self.step = step
                self.stream.write(text + "\n")
                self.stream.flush()
            return
        pad = max(0, self.width - len(text))
        self.stream.write("\r" + text + " " * pad)
        self.stream.flush()
        self.width = len(text)

    def clear(self):
        """Erases an unfinished progress line."""
        if self.width and not self.quiet and self.tty:
            self.stream.write("\r" + " " * self.width + "\r")
            self.stream.flush()
        self.width = 0
        self.last = None
        self.step = None

    def done(self, text):
        if self.quiet:
            return
        if self.tty:
            self.show(text)
            self.stream.write("\n")
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
        self.width = 0
        self.last = None
        self.step = None


def observer(label, progress):
    """A VTK ProgressEvent observer that shows `label: NN%` on `progress` (a Progress)."""
    def report(obj, _event):
        progress.show("%s: %3d%%" % (label, int(100 * obj.GetProgress())))
    return report
