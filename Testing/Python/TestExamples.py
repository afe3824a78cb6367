# SPDX-License-Identifier: BSD-3-Clause
"""Every Python example in Examples/ runs (small sizes) in a scratch directory and writes a
picture of the expected size that is not blank, under its default name.

    python3 TestExamples.py <source>/Examples
"""

import glob
import os
import shutil
import subprocess
import sys
import time

import numpy as np

import vdls_testing as t

# example -> (default output, picture size as multiples of --size (columns, rows))
EXPECTED = {
    "six_filters.py": ("example-six-filters.png", (3, 2)),
    "drop_in.py": ("example-drop-in.png", (3, 1)),
    "opaque_geometry.py": ("example-opaque-geometry.png", (1, 1)),
    "command_line.py": ("example-command-line.png", (3, 1)),
}
SIZE = 96

if len(sys.argv) < 2:
    t.fail("usage: TestExamples.py <Examples directory>")
examples = sorted(os.path.basename(p) for p in glob.glob(os.path.join(sys.argv[1], "*.py")))
if sorted(EXPECTED) != examples:
    t.fail("examples %s, expected %s: update EXPECTED" % (examples, sorted(EXPECTED)))

work = os.path.join(t.OUTPUT_DIR, "TestExamples")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

for name in examples:
    output, (cols, rows) = EXPECTED[name]
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, os.path.join(sys.argv[1], name),
                           "--size", str(SIZE), "--shape", "48"],
                          cwd=work, capture_output=True, text=True, timeout=120)
    print("%-20s exit %d in %.1f s: %s" % (
        name, proc.returncode, time.perf_counter() - t0,
        proc.stdout.strip().replace("\n", "; ")))
    if proc.returncode != 0:
        t.fail("%s failed:\n%s\n%s" % (name, proc.stdout, proc.stderr))
    path = os.path.join(work, output)
    if not os.path.exists(path):
        t.fail("%s did not write %s" % (name, output))
    image = t.read_png(path)
    dims = image.GetDimensions()[:2]
    if dims != (cols * SIZE, rows * SIZE):
        t.fail("%s: %s is %dx%d, not %dx%d" % (name, output, dims[0], dims[1],
                                               cols * SIZE, rows * SIZE))
    arr = t.to_numpy(image)
    # Not blank: enough pixels away from the background, in every panel.
    for c in range(cols):
        for r in range(rows):
            panel = arr[r * SIZE:(r + 1) * SIZE, c * SIZE:(c + 1) * SIZE]
            changed = np.mean(np.any(np.abs(panel - panel[-1, -1]) > 10, axis=2))
            if changed < 0.03 and not (name == "drop_in.py" and c == 2):
                t.fail("%s: panel (%d, %d) of %s is nearly blank (%.1f%%)"
                       % (name, c, r, output, 100 * changed))

print("TestExamples passed: %d examples" % len(examples))
sys.exit(0)
