# SPDX-License-Identifier: BSD-3-Clause
"""The main job runs end to end on a small phantom and writes a picture that is not blank."""
import os
import sys

import numpy as np

import vdls_testing as t
from vdls import demo

out = os.path.join(t.OUTPUT_DIR, "TestDemo-output.png")
if os.path.exists(out):
    os.remove(out)
rc = demo.main(["--output", out, "--size", "160", "--shape", "48", "--frames", "1"])
if rc != 0 or not os.path.exists(out):
    t.fail("demo did not write %s" % out)
arr = t.to_numpy(t.read_png(out))
background = arr[0, 0]
changed = np.mean(np.any(np.abs(arr - background) > 10, axis=2))
print("demo image: %.1f%% of pixels differ from the background" % (100 * changed))
if changed < 0.05:
    t.fail("demo image is nearly blank")
sys.exit(0)
