# SPDX-License-Identifier: BSD-3-Clause
"""The plugin's "HomoRegions" filter (Homo-Region Boxes) against vdls.vtkHomoRegionFilter.

Run by pvpython (one rank) or by `mpiexec -n N pvbatch --mpi` (N ranks: ParaView splits
the sources into N pieces and the proxy's vtkPHomoRegionFilter merges them). Either way the
regions on rank 0 must be exactly those of the serial vtkHomoRegionFilter run here on the
whole volume: bucket, extent, voxel count (compared as sorted lists) and value range, for
float data with range buckets (the range must be reduced over the ranks), 8-bit data with
value buckets and with a BucketRange, double data with NaN and Inf voxels, and Buckets mode.

usage: TestPluginHomoRegions.py <VDLS.so> <scratch dir>
"""

import os
import sys

import numpy as np
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLImageDataWriter

import vdls
from vdls.phantoms import to_image
import vdls_plugin_testing as pt
from paraview import simple

ranks = pt.load_plugin(globals())
scratch = sys.argv[2]
os.makedirs(scratch, exist_ok=True)
print("data ranks:", ranks)


def write_vti(name, arr, extent_start=(0, 0, 0)):
    path = os.path.join(scratch, name + ".vti")
    writer = vtkXMLImageDataWriter()
    writer.SetFileName(path)
    # Inline binary: this VTK's reader fails on some appended (base64 or raw) files.
    writer.SetDataModeToBinary()
    writer.SetInputData(to_image(arr, extent_start=extent_start))
    writer.Write()
    return path


# 8-bit volume: smooth noise quantised to 12 values -> many regions, plenty crossing pieces.
rng = np.random.default_rng(11)
noise = rng.normal(size=(48, 40, 36))
for _ in range(3):  # cheap smoothing without scipy
    noise = (noise + np.roll(noise, 1, 0) + np.roll(noise, 1, 1) + np.roll(noise, 1, 2)) / 4
uchar = np.floor((noise - noise.min()) / np.ptp(noise) * 11.999).astype(np.uint8) * 20
uchar_path = write_vti("uchar", uchar, extent_start=(-5, 3, 0))
# Double volume with NaN and Inf: they join nothing, also across pieces.
dbl = noise.astype(np.float64) * 1000.0
dbl[::7, :, :] = np.nan
dbl[:, ::9, 5] = np.inf
dbl_path = write_vti("double", dbl)


def serial_regions(source, settings):
    f = vdls.vtkHomoRegionFilter()
    f.SetInputConnection(source.GetOutputPort())
    for name, value in settings.items():
        if name == "OutputMode":
            value = {"Regions": 0, "Buckets": 1}[value]
        args = value if isinstance(value, tuple) else (value,)
        getattr(f, "Set" + name)(*args)
    f.Update()
    return pt.region_table(f.GetOutput())


def vtk_wavelet():
    s = vtkRTAnalyticSource()
    s.SetWholeExtent(*pt.WAVELET_EXTENT)
    return s


def vtk_reader(path):
    r = vtkXMLImageDataReader()
    r.SetFileName(path)
    return r


cases = [
    ("wavelet float, 32 buckets", lambda: simple.Wavelet(WholeExtent=pt.WAVELET_EXTENT),
     vtk_wavelet, dict(NumberOfBuckets=32)),
    ("wavelet float, Buckets mode", lambda: simple.Wavelet(WholeExtent=pt.WAVELET_EXTENT),
     vtk_wavelet, dict(NumberOfBuckets=32, OutputMode="Buckets")),
    ("uchar value buckets", lambda: simple.XMLImageDataReader(FileName=[uchar_path]),
     lambda: vtk_reader(uchar_path), dict()),
    ("uchar BucketRange", lambda: simple.XMLImageDataReader(FileName=[uchar_path]),
     lambda: vtk_reader(uchar_path), dict(UseBucketRange=1, BucketRange=(0.0, 255.0),
                                          NumberOfBuckets=5)),
    ("double with NaN/Inf", lambda: simple.XMLImageDataReader(FileName=[dbl_path]),
     lambda: vtk_reader(dbl_path), dict(NumberOfBuckets=24)),
]

failures = []
for name, make_proxy_source, make_vtk_source, settings in cases:
    source = make_proxy_source()
    proxy = HomoRegionBoxes(Input=source)  # noqa: F821 (defined by LoadPlugin)
    for prop, value in settings.items():
        setattr(proxy, prop, list(value) if isinstance(value, tuple) else value)
    proxy.UpdatePipeline()
    algorithm = proxy.GetClientSideObject()
    if algorithm.GetClassName() != "vtkPHomoRegionFilter":
        pt.fail("the proxy's class is %s, not vtkPHomoRegionFilter" % algorithm.GetClassName())
    got = pt.region_table(algorithm.GetOutputDataObject(0))
    want = serial_regions(make_vtk_source(), settings)
    piece = algorithm.GetInputDataObject(0, 0).GetExtent()
    whole = source.GetDataInformation().GetExtent()
    # Boxes on all ranks together: 8 points per region means rank 0 alone emits them.
    points = proxy.GetDataInformation().GetNumberOfPoints()
    same = pt.key(got) == pt.key(want)
    same_ranges = sorted(got) == sorted(want)
    print("%-28s serial %5d regions, %d rank(s) %5d; rank 0 piece %s of %s; sorted lists %s,"
          " value ranges %s, same order %s, points %d" % (
              name, len(want), ranks, len(got), tuple(piece), tuple(whole),
              "equal" if same else "DIFFER", "equal" if same_ranges else "DIFFER",
              got == want, points))
    if not same or not same_ranges:
        failures.append(name)
        print("  only serial:", [r for r in want if r not in got][:3])
        print("  only plugin:", [r for r in got if r not in want][:3])
    if points != 8 * len(want):
        failures.append(name + ": %d box points on all ranks for %d regions" % (points, len(want)))
    if ranks > 1 and tuple(piece) == tuple(whole):
        failures.append(name + ": rank 0 read the whole extent, not its piece")
    if len(want) < 10:
        failures.append(name + ": too few regions (%d) to test anything" % len(want))
    simple.Delete(proxy)
    simple.Delete(source)

if failures:
    pt.fail("; ".join(failures))
print("OK")
