# SPDX-License-Identifier: BSD-3-Clause
"""An independent brute force for homo-regions: per-bucket connected-component labelling
with scipy.ndimage (6-connectivity), for tests and the benchmark."""

import numpy as np
from scipy import ndimage

SIX = ndimage.generate_binary_structure(3, 1)


def buckets(values, number_of_buckets=256, bucket_range=None):
    """Bucket of every voxel (-1 for NaN/Inf), following the documented formula."""
    v = np.asarray(values)
    if v.dtype in (np.uint8, np.int8) and bucket_range is None:
        b = v.astype(np.int64) + (128 if v.dtype == np.int8 else 0)
        return b
    d = v.astype(np.float64)
    finite = np.isfinite(d)
    if bucket_range is None:
        if not finite.any():
            return np.full(v.shape, -1, dtype=np.int64)
        lo, hi = float(d[finite].min()), float(d[finite].max())
    else:
        lo, hi = map(float, bucket_range)
    n = number_of_buckets
    if hi == lo:
        b = np.zeros(v.shape, dtype=np.int64)
    else:
        with np.errstate(invalid="ignore"):
            t = (d - lo) * n / (hi - lo)
        b = np.clip(np.floor(np.where(finite, t, 0.0)), 0, n - 1).astype(np.int64)
    b[~finite] = -1
    return b


def regions(values, extent_start=(0, 0, 0), number_of_buckets=256, bucket_range=None):
    """Sorted list of (bucket, (i0,i1,j0,j1,k0,k1), voxel count, vmin, vmax) for an array
    indexed [k, j, i]."""
    b = buckets(values, number_of_buckets, bucket_range)
    d = np.asarray(values).astype(np.float64)
    i0, j0, k0 = extent_start
    out = []
    for bucket in np.unique(b[b >= 0]):
        labels, count = ndimage.label(b == bucket, structure=SIX)
        if count == 0:
            continue
        slices = ndimage.find_objects(labels)
        sizes = np.bincount(labels.ravel(), minlength=count + 1)
        idx = np.arange(1, count + 1)
        vmin = ndimage.minimum(d, labels, idx)
        vmax = ndimage.maximum(d, labels, idx)
        for r, sl in enumerate(slices):
            ks, js, is_ = sl
            ext = (is_.start + i0, is_.stop - 1 + i0, js.start + j0, js.stop - 1 + j0,
                   ks.start + k0, ks.stop - 1 + k0)
            out.append((int(bucket), ext, int(sizes[r + 1]), float(vmin[r]), float(vmax[r])))
    out.sort()
    return out


def filter_regions(polydata):
    """The same sorted list, read from vtkHomoRegionFilter's field data."""
    from vtkmodules.util import numpy_support as ns
    fd = polydata.GetFieldData()
    ext = ns.vtk_to_numpy(fd.GetArray("RegionExtent")).reshape(-1, 6)
    bucket = ns.vtk_to_numpy(fd.GetArray("RegionBucket"))
    count = ns.vtk_to_numpy(fd.GetArray("RegionVoxelCount"))
    vr = ns.vtk_to_numpy(fd.GetArray("RegionValueRange")).reshape(-1, 2)
    out = [(int(bucket[r]), tuple(int(x) for x in ext[r]), int(count[r]), float(vr[r, 0]),
            float(vr[r, 1])) for r in range(len(bucket))]
    out.sort()
    return out
