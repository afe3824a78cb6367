# SPDX-License-Identifier: BSD-3-Clause
"""Ready-made scenes: a volume, transfer functions for each of the paper's six filters,
and a window, so that examples, tests and benchmarks render the same things.

    win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), image, "composite")
"""

import os

from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty)
from vtkmodules.vtkRenderingVolume import (vtkFixedPointVolumeRayCastMapper,
                                           vtkGPUVolumeRayCastMapper)
# The OpenGL implementations behind the abstract render window and GPU mapper. Not `import
# vtk`: that loads every module, vtkIOMPIImage too, whose factory then makes vtkNrrdReader a
# vtkPNrrdReader that reads nothing without MPI.
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

from vdls.errors import InputError
from vdls.presets import ct_transfer_functions, grey_ramp

# The blend modes by name, as the command lines spell them, and their mapper setters.
BLEND_SETTERS = {
    "composite": "SetBlendModeToComposite",
    "maximum": "SetBlendModeToMaximumIntensity",
    "minimum": "SetBlendModeToMinimumIntensity",
    "average": "SetBlendModeToAverageIntensity",
    "additive": "SetBlendModeToAdditive",
    "isosurface": "SetBlendModeToIsoSurface",
}

# The mappers by the command lines' names.
MAPPERS = ("vdls", "gpu", "fixed")


def make_mapper(kind, blend="composite", sample_distance=None):
    """The mapper `kind` (vdls: vtkVDLSVolumeMapper, gpu: vtkGPUVolumeRayCastMapper, fixed:
    vtkFixedPointVolumeRayCastMapper) set to `blend`; a given `sample_distance` (world
    units) turns AutoAdjustSampleDistances off."""
    if kind == "vdls":
        import vdls
        mapper = vdls.vtkVDLSVolumeMapper()
    elif kind == "gpu":
        mapper = vtkGPUVolumeRayCastMapper()
    else:
        mapper = vtkFixedPointVolumeRayCastMapper()
    getattr(mapper, BLEND_SETTERS[blend])()
    if sample_distance is not None:
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetSampleDistance(sample_distance)
        if kind == "fixed":
            mapper.SetInteractiveSampleDistance(sample_distance)
    return mapper


def check_display(window):
    """InputError where `window` is an X window and no X display can be opened: VTK 9.2's
    vtkXOpenGLRenderWindow aborts the process then (an EGL or OSMesa build needs none)."""
    if window.GetClassName() != "vtkXOpenGLRenderWindow":
        return
    display = os.environ.get("DISPLAY")
    if not display:
        raise InputError("no X display to render with (DISPLAY is not set; run under "
                         "xvfb-run, or set DISPLAY)")
    try:
        import ctypes
        xlib = ctypes.CDLL("libX11.so.6")
    except OSError:
        return                    # VTK opens it its own way
    xlib.XOpenDisplay.restype = ctypes.c_void_p
    xlib.XOpenDisplay.argtypes = [ctypes.c_char_p]
    xlib.XCloseDisplay.argtypes = [ctypes.c_void_p]
    connection = xlib.XOpenDisplay(display.encode())
    if not connection:
        raise InputError("cannot open the X display %s to render with" % display)
    xlib.XCloseDisplay(connection)


def make_property(image, blend="composite", shade=True, interpolation="linear", iso=None):
    lo, hi = image.GetPointData().GetScalars().GetRange()
    if blend in ("composite", "isosurface"):
        color, opacity = ct_transfer_functions(lo, hi)
    else:
        color, opacity = grey_ramp(lo, hi)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    if interpolation == "linear":
        prop.SetInterpolationTypeToLinear()
    if shade:
        prop.ShadeOn()
    if blend == "isosurface":
        prop.GetIsoSurfaceValues().SetValue(0, iso if iso is not None else lo + 0.6 * (hi - lo))
    return prop


def render_window(size, background=(0.1, 0.1, 0.15), offscreen=True, multisamples=0):
    """A renderer of `background` in a `size` x `size` window of its own, offscreen and
    single-sampled unless told otherwise. Returns (window, renderer)."""
    renderer = vtkRenderer()
    renderer.SetBackground(*background)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1 if offscreen else 0)
    window.SetSize(size, size)
    window.SetMultiSamples(multisamples)
    window.AddRenderer(renderer)
    return window, renderer


def make_scene(mapper, image, blend="composite", size=256, shade=True, azimuth=35,
               elevation=25, parallel=False, inside=False, opaque=False,
               interpolation="linear", background=(0.1, 0.1, 0.15), offscreen=True,
               multisamples=0):
    """A renderer and window around `mapper` (any vtkVolumeMapper). Returns (window,
    renderer, volume). Windows are single-sampled unless `multisamples` says otherwise, as
    in VTK's own tests (multisampled windows do not give opaque depth to volume mappers
    here)."""
    mapper.SetInputData(image)
    getattr(mapper, BLEND_SETTERS[blend])()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(make_property(image, blend, shade, interpolation))
    window, renderer = render_window(size, background, offscreen, multisamples)
    renderer.AddVolume(volume)
    if opaque:
        b = image.GetBounds()
        sphere = vtkSphereSource()
        sphere.SetCenter(b[1], 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]))
        sphere.SetRadius(0.35 * (b[1] - b[0]))
        sphere.SetThetaResolution(48)
        sphere.SetPhiResolution(48)
        m = vtkPolyDataMapper()
        m.SetInputConnection(sphere.GetOutputPort())
        actor = vtkActor()
        actor.SetMapper(m)
        actor.GetProperty().SetColor(0.3, 0.6, 1.0)
        renderer.AddActor(actor)
    renderer.ResetCamera()
    camera = renderer.GetActiveCamera()
    camera.Azimuth(azimuth)
    camera.Elevation(elevation)
    if parallel:
        camera.ParallelProjectionOn()
    if inside:
        b = image.GetBounds()
        c = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
        camera.SetFocalPoint(c[0] + (b[1] - b[0]), c[1], c[2])
        camera.SetPosition(c[0] - 0.1 * (b[1] - b[0]), c[1], c[2])
        camera.SetViewUp(0, 0, 1)
        camera.SetViewAngle(70)
    renderer.ResetCameraClippingRange()
    return window, renderer, volume


def look_at(renderer, bounds, view_up_axis=2, azimuth=0.0, elevation=0.0, zoom=1.0):
    """Points the renderer's camera at the centre of `bounds` from the +y side (the front
    of a head in RAS coordinates) with +z (view_up_axis 2) or +y (1: then from +z) up, turned
    by `azimuth` and `elevation` degrees, the whole box in view, zoomed by `zoom`."""
    c = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(*c)
    if view_up_axis == 2:
        camera.SetPosition(c[0], c[1] + 1.0, c[2])
        camera.SetViewUp(0, 0, 1)
    else:
        camera.SetPosition(c[0], c[1], c[2] + 1.0)
        camera.SetViewUp(0, 1, 0)
    renderer.ResetCamera(bounds)
    camera.Azimuth(azimuth)
    camera.Elevation(elevation)
    camera.OrthogonalizeViewUp()
    camera.Zoom(zoom)
    renderer.ResetCameraClippingRange()
