# SPDX-License-Identifier: BSD-3-Clause
"""vtkHomoRegionFilter against an independent brute force (scipy per-bucket labelling),
region by region: bucket, extent, voxel count and value range, on generated volumes of
every scalar type, non-zero extent starts, anisotropic spacing, constant, one-voxel and
NaN/Inf data, and a BucketRange override."""

import numpy as np
import vtk

import vdls
import vdls_bruteforce as bf
from vdls.phantoms import to_image

rng = np.random.default_rng(7)
failures = []


def check(name, arr, extent_start=(0, 0, 0), spacing=(1, 1, 1), nbuckets=256, brange=None):
    image = to_image(arr, spacing=spacing, extent_start=extent_start)
    f = vdls.vtkHomoRegionFilter()
    f.SetInputData(image)
    f.SetNumberOfBuckets(nbuckets)
    if brange is not None:
        f.UseBucketRangeOn()
        f.SetBucketRange(*brange)
    f.SetMaximumNumberOfGeometryBoxes(0)
    f.Update()
    got = bf.filter_regions(f.GetOutput())
    want = bf.regions(arr, extent_start, nbuckets, brange)
    ok = got == want
    print("%-32s %-8s %-12s regions %6d %s" % (name, arr.dtype, arr.shape, len(want),
                                                "ok" if ok else "MISMATCH"))
    if not ok:
        failures.append(name)
        print("  first differences:", [g for g in got if g not in want][:3],
              [w for w in want if w not in got][:3])
    # Geometry: 6 quads per region, cell data RegionId, world bounds inside the image's.
    out = f.GetOutput()
    if out.GetNumberOfPolys() != 6 * len(want):
        failures.append(name + " geometry")
    b = out.GetBounds() if len(want) else None
    ib = image.GetBounds()
    if b and any(b[2 * a] < ib[2 * a] - 1e-9 or b[2 * a + 1] > ib[2 * a + 1] + 1e-9 for a in range(3)):
        failures.append(name + " bounds")
    return f


def blobby(shape, levels, dtype, scale=1.0, offset=0.0):
    base = rng.normal(size=shape)
    from scipy import ndimage
    smooth = ndimage.gaussian_filter(base, 1.5)
    q = np.floor((smooth - smooth.min()) / (np.ptp(smooth) + 1e-12) * levels)
    return (q * scale + offset).astype(dtype)


types = [np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32, np.int64, np.float32,
         np.float64]
for dt in types:
    info = np.iinfo(dt) if np.issubdtype(dt, np.integer) else None
    offset = (info.min // 2) if info is not None and info.min < 0 else 0
    check("blobby", blobby((9, 11, 13), 6, dt, 1, offset), extent_start=(-3, 2, 5),
          spacing=(0.5, 1.0, 2.5))
    noisy = rng.integers(0, 4, size=(6, 7, 8)).astype(dt)
    check("noisy 4 levels", noisy, extent_start=(4, -6, 0))
    wide = rng.normal(size=(7, 6, 5)) * 1000
    if info is not None:
        wide = np.clip(wide, info.min, info.max)
    check("wide range", wide.astype(dt), nbuckets=17)

# Edge cases
check("one voxel", np.array([[[42]]], dtype=np.uint8))
check("one voxel float", np.array([[[3.5]]], dtype=np.float32))
check("constant", np.full((5, 4, 3), 9.25, dtype=np.float64))
check("1xNx1 line", rng.integers(0, 2, size=(1, 17, 1)).astype(np.int16))
check("thin slab", rng.integers(0, 3, size=(1, 20, 30)).astype(np.uint8))
nan = blobby((8, 9, 10), 5, np.float32)
nan[rng.random(nan.shape) < 0.2] = np.nan
nan[0, 0, 0] = np.inf
nan[1, 1, 1] = -np.inf
check("NaN and Inf", nan)
allnan = np.full((3, 3, 3), np.nan)
check("all NaN", allnan)
check("bucket range override", blobby((10, 10, 10), 40, np.float64), nbuckets=8, brange=(5, 30))
check("8-bit with range", blobby((10, 10, 10), 200, np.uint8), nbuckets=4, brange=(0, 255))

# Buckets mode equals the per-bucket union of the regions.
arr = blobby((12, 12, 12), 5, np.uint8)
f = vdls.vtkHomoRegionFilter()
f.SetInputData(to_image(arr))
f.SetOutputModeToBuckets()
f.Update()
got = bf.filter_regions(f.GetOutput())
want = {}
for b, e, n, lo, hi in bf.regions(arr):
    if b in want:
        w = want[b]
        want[b] = (b, (min(w[1][0], e[0]), max(w[1][1], e[1]), min(w[1][2], e[2]),
                       max(w[1][3], e[3]), min(w[1][4], e[4]), max(w[1][5], e[5])),
                   w[2] + n, min(w[3], lo), max(w[4], hi))
    else:
        want[b] = (b, e, n, lo, hi)
if got != sorted(want.values()):
    failures.append("Buckets mode")

# Wrong input: multi-component scalars give an error, not a crash.
bad = vtk.vtkImageData()
bad.SetDimensions(3, 3, 3)
bad.AllocateScalars(vtk.VTK_FLOAT, 3)
f = vdls.vtkHomoRegionFilter()
f.SetInputData(bad)
errors = []
f.AddObserver("ErrorEvent", lambda o, e: errors.append(e))
f.GetExecutive().AddObserver("ErrorEvent", lambda o, e: errors.append(e))
f.Update()
if not errors or f.GetNumberOfRegions() != 0:
    failures.append("multi-component input accepted")

if failures:
    raise SystemExit("FAILED: " + ", ".join(failures))
print("TestHomoRegionBruteForce passed")
