# SPDX-License-Identifier: BSD-3-Clause
"""Helpers of the plugin tests (pvpython, or pvbatch under mpiexec): load VDLS.so, read the
homo-region field data, and build the "VDLS Volume" test scene.

The plugin path is the first command-line argument (ctest passes it); the build tree's
`vdls` package must be on PYTHONPATH, and vdls_testing (Testing/Python) for images.
"""

import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import vdls  # noqa: F401  (makes the plugin's VTK classes known to Python)
import vdls.VDLSFiltersParallel  # noqa: F401
from paraview import servermanager
from paraview import simple

OUTPUT_DIR = os.environ.get("VDLS_TEST_OUTPUT_DIR", os.getcwd())
WAVELET_EXTENT = [-31, 32, -31, 32, -31, 32]


def load_plugin(ns):
    """Loads the plugin given as argv[1] (into `ns`, like `LoadPlugin(..., ns=globals())`)
    and returns the number of data ranks."""
    path = sys.argv[1]
    if not os.path.exists(path):
        fail("no plugin at %s" % path)
    simple.LoadPlugin(path, remote=False, ns=ns)
    return servermanager.ActiveConnection.GetNumberOfDataPartitions()


def fail(message):
    print("FAILED:", message, file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    # os._exit: under pvbatch a normal exit would wait for the satellites.
    os._exit(1)


def region_table(polydata):
    """The regions of a homo-region output as a list of tuples
    (bucket, i0, i1, j0, j1, k0, k1, voxel count, value min, value max), in output order."""
    fd = polydata.GetFieldData()
    names = ("RegionBucket", "RegionExtent", "RegionVoxelCount", "RegionValueRange")
    if any(fd.GetArray(n) is None for n in names):
        fail("field data lacks one of %s" % (names,))
    bucket = vtk_to_numpy(fd.GetArray("RegionBucket")).astype(np.int64)
    n = len(bucket)
    extent = vtk_to_numpy(fd.GetArray("RegionExtent")).reshape(n, 6).astype(np.int64)
    count = vtk_to_numpy(fd.GetArray("RegionVoxelCount")).astype(np.int64)
    vrange = vtk_to_numpy(fd.GetArray("RegionValueRange")).reshape(n, 2)
    return [(int(b), *map(int, e), int(c), float(v[0]), float(v[1]))
            for b, e, c, v in zip(bucket, extent, count, vrange)]


def key(table):
    """The comparison of the issue: sorted (bucket, extent, voxel count)."""
    return sorted(r[:8] for r in table)


# --- the "VDLS Volume" scene ---------------------------------------------------------------

def volume_scene(representation="VDLS Volume", size=(400, 400), cells=False):
    """A Wavelet (64^3, float) shown as `representation` with a banded opacity map and the
    Jet colour map, oblique camera; with `cells`, its RTData as cell data (Point Data to Cell
    Data) coloured by the cell array. Returns (source, view, display); the source is the
    Wavelet (delete the display and view first)."""
    wavelet = simple.Wavelet(WholeExtent=WAVELET_EXTENT)
    shown = simple.PointDatatoCellData(Input=wavelet) if cells else wavelet
    view = simple.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.32, 0.34, 0.43]
    display = simple.Show(shown, view)
    simple.ColorBy(display, ("CELLS" if cells else "POINTS", "RTData"))
    display.SetRepresentationType(representation)
    lut = simple.GetColorTransferFunction("RTData")
    lut.ApplyPreset("Jet", True)
    lut.RescaleTransferFunction(37.35, 276.83)
    opacity = simple.GetOpacityTransferFunction("RTData")
    opacity.Points = [37.35, 0.0, 0.5, 0.0, 110.0, 0.0, 0.5, 0.0, 130.0, 0.35, 0.5, 0.0,
                      150.0, 0.0, 0.5, 0.0, 195.0, 0.0, 0.5, 0.0, 235.0, 0.8, 0.5, 0.0,
                      276.83, 1.0, 0.5, 0.0]
    # paraview.simple resets the camera on the first render of a session: render once
    # first, so that every scene gets this camera.
    simple.Render(view)
    view.CameraPosition = [125, 94, 144]
    view.CameraFocalPoint = [0.5, 0.5, 0.5]
    view.CameraViewUp = [0, 1, 0]
    view.CameraViewAngle = 30
    return wavelet, view, display


def screenshot(view, path, size=(400, 400)):
    simple.Render(view)
    simple.SaveScreenshot(path, view, ImageResolution=list(size))
    return path
