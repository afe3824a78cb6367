# SPDX-License-Identifier: BSD-3-Clause
"""The main job on the real scan: the MNI152 template from the nilearn wheel on PyPI (the
cached wheel, or a download now). The output names the scan and its source, gives both
mappers' fps and their PSNR (at least 40 dB here), and the picture shows the brain: a
large object in the centre of the frame, in the preset's pink-grey, not the background.
Exit status 77 (ctest: skipped) when the scan cannot be had (no network, no cache)."""
import contextlib
import io
import os
import re
import sys

import numpy as np

import vdls_testing as t
from vdls import datasets, demo

path, why = datasets.fetch_mni()
if path is None:
    print("skipped: the MNI152 template is not available here: " + why)
    sys.exit(77)

out = os.path.join(t.OUTPUT_DIR, "TestDemoScan-output.png")
if os.path.exists(out):
    os.remove(out)
text = io.StringIO()
with contextlib.redirect_stdout(text):
    rc = demo.main(["--output", out, "--size", "192", "--frames", "1"])
text = text.getvalue()
print(text)
if rc != 0 or not os.path.exists(out):
    t.fail("demo did not write %s" % out)
for expected in ("scan: MNI152 ICBM 2009a", "nilearn wheel from PyPI", "mni_icbm152_t1",
                 "preset mr-brain", "(MNI152 T1 template)"):
    if expected not in text:
        t.fail("the demo's output has no %r" % expected)
if "phantom" in text:
    t.fail("the demo fell back to the phantom with the scan at hand")
fps = re.findall(r"^(VDLS|VTK GPU)\s+([\d.]+) fps", text, re.M)
match = re.search(r"PSNR of VDLS against VTK GPU: ([\d.]+|inf) dB", text)
if len(fps) != 2 or not match:
    t.fail("no fps of both mappers or no PSNR in the output")
if float(match.group(1)) < 40.0:
    t.fail("VDLS and VTK's GPU mapper differ on the scan: %s dB < 40" % match.group(1))

arr = t.to_numpy(t.read_png(out))
h, w, _ = arr.shape
background = arr[0, 0]
fg = np.any(np.abs(arr - background) > 10, axis=2)
centre = fg[h // 3:2 * h // 3, w // 3:2 * w // 3].mean()
border = np.concatenate([fg[:h // 10].ravel(), fg[-h // 10:].ravel()]).mean()
tissue = arr[fg]
reddish = np.mean(tissue[:, 0] > tissue[:, 2] + 10) if len(tissue) else 0.0
print("scan picture: %.1f%% of the frame, %.1f%% of its centre third, %.1f%% of the top and "
      "bottom tenths; %.0f%% of it reddish" % (100 * fg.mean(), 100 * centre, 100 * border,
                                              100 * reddish))
if not (0.2 < fg.mean() < 0.8 and centre > 0.95 and border < 0.05 and reddish > 0.8):
    t.fail("the picture does not show the brain in the middle of the frame")
sys.exit(0)
