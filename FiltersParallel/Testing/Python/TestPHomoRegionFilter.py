# SPDX-License-Identifier: BSD-3-Clause
"""vtkPHomoRegionFilter on every rank of the global controller (pvbatch --mpi --symmetric)
against vtkHomoRegionFilter on the whole volume, on rank 0: the same regions in the same
order (bucket, extent, voxel count, value range), the same ComputeVisibleBoxes() answer, and
empty outputs on the other ranks. Layouts: ParaView's block split of the whole extent
(pieces share their boundary point layer), pieces with ghost arrays, more ranks than cells
(empty pieces), every rank asking for the whole extent (piece 0 of 1), and types and modes
that exercise the global bucket range: float and double (NaN/Inf) range buckets, 8-bit value
buckets, BucketRange, Buckets mode."""

import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIntArray
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkCommonExecutionModel import vtkExtentTranslator, vtkTrivialProducer
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkParallelCore import vtkMultiProcessController

from vdls.VDLSFilters import vtkHomoRegionFilter
from vdls.VDLSFiltersParallel import vtkPHomoRegionFilter
from vdls.phantoms import to_image

controller = vtkMultiProcessController.GetGlobalController()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
failures = []


def table(polydata):
    fd = polydata.GetFieldData()
    b = vtk_to_numpy(fd.GetArray("RegionBucket"))
    n = len(b)
    e = vtk_to_numpy(fd.GetArray("RegionExtent")).reshape(n, 6)
    c = vtk_to_numpy(fd.GetArray("RegionVoxelCount"))
    v = vtk_to_numpy(fd.GetArray("RegionValueRange")).reshape(n, 2)
    return [(int(bb), *map(int, ee), int(cc), float(vv[0]), float(vv[1]))
            for bb, ee, cc, vv in zip(b, e, c, v)]


def boxes(f, lo, hi):
    """ComputeVisibleBoxes() for an opacity that is positive on the upper half of [lo, hi]."""
    opacity = vtkPiecewiseFunction()
    mid = 0.5 * (lo + hi)
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(mid, 0.0)
    opacity.AddPoint(mid + 1e-6 * (hi - lo), 1.0)
    opacity.AddPoint(hi, 1.0)
    out = vtkIntArray()
    n = f.ComputeVisibleBoxes(opacity, 16, out)
    return n, vtk_to_numpy(out).reshape(-1, 6).tolist() if n > 0 else []


def configure(f, settings):
    for name, value in settings.items():
        args = value if isinstance(value, tuple) else (value,)
        getattr(f, "Set" + name)(*args)
    f.SetMaximumNumberOfGeometryBoxes(0)


def check(name, make_source, settings, update, whole_image):
    """`update(filter)` updates the parallel filter on every rank; `whole_image` is the
    whole volume for the serial reference."""
    source = make_source()  # kept: the pipeline does not own its producer's Python object
    par = vtkPHomoRegionFilter()
    par.SetInputConnection(source.GetOutputPort())
    configure(par, settings)
    update(par)
    got = table(par.GetOutput())
    polys = par.GetOutput().GetNumberOfPolys()
    piece = par.GetInputDataObject(0, 0).GetExtent()
    values = vtk_to_numpy(whole_image.GetPointData().GetScalars()).astype(np.float64)
    values = values[np.isfinite(values)]
    lo, hi = float(values.min()), float(values.max())
    par_boxes = boxes(par, lo, hi)
    if rank != 0:
        if got or polys:
            failures.append("%s: rank %d output %d regions, %d polys" % (name, rank, len(got), polys))
        return
    ser = vtkHomoRegionFilter()
    ser.SetInputData(whole_image)
    configure(ser, settings)
    ser.Update()
    want = table(ser.GetOutput())
    same = got == want
    same_boxes = par_boxes == boxes(ser, lo, hi)
    print("%-34s %d rank(s), rank 0 piece %-28s serial %5d regions, parallel %5d: %s; "
          "visible boxes %s" % (name, size, piece, len(want), len(got),
                                "identical" if same else "DIFFER",
                                "identical" if same_boxes else "DIFFER"))
    if not same:
        failures.append(name)
        print("  only serial:", [r for r in want if r not in got][:3])
        print("  only parallel:", [r for r in got if r not in want][:3])
    if not same_boxes:
        failures.append(name + " (visible boxes)")
    if polys != ser.GetOutput().GetNumberOfPolys():
        failures.append(name + " (geometry)")
    if len(want) < 2:
        failures.append(name + ": too few regions to test anything")


def by_piece(f):
    f.UpdatePiece(rank, size, 0)


def whole_everywhere(f):
    f.UpdatePiece(0, 1, 0)


def rt_source(extent):
    def make():
        s = vtkRTAnalyticSource()
        s.SetWholeExtent(*extent)
        return s
    return make


def rt_image(extent):
    s = rt_source(extent)()
    s.Update()
    return s.GetOutput()


# An image source that serves any extent of a numpy volume (like a reader), so that each
# rank gets its piece. With `ghosts`, pieces come with one ghost layer and vtkGhostType.
class ArraySource:
    def __init__(self, arr, extent_start=(0, 0, 0), ghosts=False):
        self.image = to_image(arr, extent_start=extent_start)
        self.ghosts = ghosts

    def __call__(self):
        whole = self.image.GetExtent()
        piece = [0] * 6
        t = vtkExtentTranslator()
        if not t.PieceToExtentThreadSafe(rank, size, 0, list(whole), piece, t.GetSplitMode(), 0):
            piece = [whole[0], whole[0] - 1, whole[2], whole[2] - 1, whole[4], whole[4] - 1]
        grown = list(piece)
        if self.ghosts and piece[1] >= piece[0]:
            for a in range(3):
                grown[2 * a] = max(whole[2 * a], piece[2 * a] - 1)
                grown[2 * a + 1] = min(whole[2 * a + 1], piece[2 * a + 1] + 1)
        local = vtkImageData()
        local.DeepCopy(self.image)
        if grown[1] >= grown[0]:
            local.Crop(grown)
        else:
            local = vtkImageData()
            local.SetExtent(*grown)
            local.AllocateScalars(self.image.GetScalarType(), 1)
        if self.ghosts and piece[1] >= piece[0]:
            local.GenerateGhostArray(piece)
        producer = vtkTrivialProducer()
        producer.SetOutput(local)
        producer.SetWholeExtent(*whole)
        self.producer = producer
        return producer


rng = np.random.default_rng(5)
noise = rng.normal(size=(30, 26, 34))
for _ in range(3):
    noise = (noise + np.roll(noise, 1, 0) + np.roll(noise, 1, 1) + np.roll(noise, 1, 2)) / 4
uchar = (np.floor((noise - noise.min()) / np.ptp(noise) * 9.999) * 25).astype(np.uint8)
dbl = noise * 100.0
dbl[::5, 3, :] = np.nan
dbl[7, :, ::4] = np.inf
tiny = np.array([[[1.0, 2.0, 1.0]]])  # three voxels along x: two cells, so empty pieces

wavelet = (-10, 10, -12, 9, -6, 11)
check("wavelet float, 24 buckets", rt_source(wavelet), dict(NumberOfBuckets=24), by_piece,
      rt_image(wavelet))
check("wavelet float, Buckets mode", rt_source(wavelet), dict(NumberOfBuckets=24, OutputMode=1),
      by_piece, rt_image(wavelet))
check("wavelet, whole extent everywhere", rt_source(wavelet), dict(NumberOfBuckets=24),
      whole_everywhere, rt_image(wavelet))
check("uchar value buckets", ArraySource(uchar, (3, -4, 0)), dict(), by_piece,
      to_image(uchar, extent_start=(3, -4, 0)))
check("uchar BucketRange", ArraySource(uchar, (3, -4, 0)),
      dict(UseBucketRange=True, BucketRange=(0.0, 250.0), NumberOfBuckets=4), by_piece,
      to_image(uchar, extent_start=(3, -4, 0)))
check("double NaN/Inf", ArraySource(dbl), dict(NumberOfBuckets=20), by_piece, to_image(dbl))
check("double NaN/Inf, ghost arrays", ArraySource(dbl, ghosts=True), dict(NumberOfBuckets=20),
      by_piece, to_image(dbl))
check("3 voxels (empty pieces)", ArraySource(tiny), dict(NumberOfBuckets=2), by_piece,
      to_image(tiny))

if failures:
    print("FAILED on rank %d:" % rank, "; ".join(failures), file=sys.stderr)
    sys.stdout.flush()
    os._exit(1)
if rank == 0:
    print("OK")
