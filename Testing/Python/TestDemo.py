# SPDX-License-Identifier: BSD-3-Clause
"""The main job's fallback: without the real scan (no cached nilearn wheel and downloads
off, as on a machine without network) the demo renders the generated phantom, says so and
why, and writes a picture that is not blank."""
import contextlib
import io
import os
import sys
import tempfile

import numpy as np

import vdls_testing as t
from vdls import demo

out = os.path.join(t.OUTPUT_DIR, "TestDemo-output.png")
if os.path.exists(out):
    os.remove(out)
with tempfile.TemporaryDirectory() as empty:
    os.environ["VDLS_CACHE_DIR"] = empty
    os.environ["VDLS_NO_DOWNLOAD"] = "1"
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        rc = demo.main(["--output", out, "--size", "160", "--shape", "48", "--frames", "1"])
text = text.getvalue()
print(text)
if rc != 0 or not os.path.exists(out):
    t.fail("demo did not write %s" % out)
for expected in ("real scan not available", "VDLS_NO_DOWNLOAD", "rendering the generated "
                 "CT-like phantom instead", "PSNR of VDLS against VTK GPU", "(CT-like phantom)"):
    if expected not in text:
        t.fail("the demo's output has no %r" % expected)
if "scan: " in text or "MNI152 T1 template" in text:
    t.fail("the demo claims the real scan without it")
arr = t.to_numpy(t.read_png(out))
background = arr[0, 0]
changed = np.mean(np.any(np.abs(arr - background) > 10, axis=2))
print("demo image: %.1f%% of pixels differ from the background" % (100 * changed))
if changed < 0.05:
    t.fail("demo image is nearly blank")
sys.exit(0)
