# SPDX-License-Identifier: BSD-3-Clause
"""vdls-bench-gpu's generated volumes are BenchMappers.py's: each scene's volume, written by
``vdls-bench-gpu --dump-volumes``, against the numpy array the Python benchmark renders
(vdls.phantoms, BenchMappers.harmonic_array; the --quick sizes and the full ones). The
integer volumes must be equal voxel for voxel (the noise and blob positions come from the
C++ port of numpy's default_rng), allowing a few voxels in a million one level apart where a
value lands within rounding of an integer; the float volumes within one float32 rounding.

usage: TestVDLSBenchGPUScenes.py <vdls-bench-gpu> <output dir> <Testing/Benchmarks>
"""

import os
import subprocess
import sys

import numpy as np

exe, out_dir, bench_dir = sys.argv[1:4]
sys.path.insert(0, bench_dir)
import BenchMappers  # noqa: E402  (harmonic_array; imports vdls)
from vdls import phantoms  # noqa: E402


def expected(name, dims):
    nx, ny, nz = dims
    if name == "ml41":
        return np.swapaxes(phantoms.marschner_lobb_array(41), 0, 1)
    if name.startswith("harmonic"):
        return BenchMappers.harmonic_array(nx)
    if name.startswith("blobs"):
        return phantoms.blobs_array(nx)
    if name.startswith("ct"):
        return phantoms.ct_head_array((nz, ny, nx))
    raise ValueError(name)


def dump(args):
    os.makedirs(out_dir, exist_ok=True)
    lines = subprocess.run([exe, "--dump-volumes", out_dir] + args, check=True,
                           stdout=subprocess.PIPE, text=True).stdout.splitlines()
    for line in lines:
        name, nx, ny, nz, vtk_type, path = line.split("\t")
        yield name, (int(nx), int(ny), int(nz)), vtk_type, path


failures = []
checked = 0
runs = (["--quick"], ["--scenes", "ml41,harmonic64,ct128,blobs128"])
for args in runs:
    for name, dims, vtk_type, path in dump(args):
        want = expected(name, dims)
        dtype = {"unsigned char": np.uint8, "float": np.float32}[vtk_type]
        got = np.fromfile(path, dtype=dtype).reshape(dims[2], dims[1], dims[0])
        os.remove(path)
        if got.shape != want.shape or got.dtype != want.dtype:
            failures.append(f"{name}: {got.shape} {got.dtype}, expected {want.shape} {want.dtype}")
            continue
        diff = np.abs(got.astype(np.float64) - want.astype(np.float64))
        differing = int(np.count_nonzero(diff))
        if dtype == np.uint8:
            ok = diff.max() <= 1 and differing <= max(2, got.size // 200000)
        else:
            ok = bool(np.all(diff <= np.spacing(np.abs(want)).astype(np.float64)))
        print(f"{name}: {dims[0]}x{dims[1]}x{dims[2]} {vtk_type}: {differing} of {got.size} "
              f"voxels differ (largest difference {diff.max():g}){'' if ok else ': FAILED'}")
        checked += 1
        if not ok:
            failures.append(name)

if checked < 8:
    failures.append(f"only {checked} volumes checked")
if failures:
    print("TestVDLSBenchGPUScenes: FAILED:", "; ".join(failures))
    sys.exit(1)
print(f"TestVDLSBenchGPUScenes: {checked} volumes equal to the Python benchmark's")
