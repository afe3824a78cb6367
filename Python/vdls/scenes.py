# SPDX-License-Identifier: BSD-3-Clause
"""Ready-made scenes: a volume, transfer functions for each of the paper's six filters,
and a window, so that examples, tests and benchmarks render the same things.

    win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), image, "composite")
"""

import vtk

# The blend-mode setters by name, shared with the command line.
from vdls.render import BLEND_SETTERS  # noqa: E402,F401


def ct_transfer_functions(lo=0.0, hi=255.0):
    """Colour and opacity for the CT-like phantom (skin, soft tissue, lesions, bone)."""
    def at(f):
        return lo + f * (hi - lo)
    color = vtk.vtkColorTransferFunction()
    for f, r, g, b in ((0.0, 0, 0, 0), (0.22, 0.55, 0.25, 0.15), (0.37, 0.9, 0.55, 0.45),
                       (0.65, 1.0, 0.85, 0.3), (0.82, 1.0, 1.0, 0.95), (1.0, 1.0, 1.0, 1.0)):
        color.AddRGBPoint(at(f), r, g, b)
    opacity = vtk.vtkPiecewiseFunction()
    for f, a in ((0.0, 0.0), (0.16, 0.0), (0.22, 0.05), (0.35, 0.0), (0.59, 0.0), (0.65, 0.5),
                 (0.78, 0.15), (0.82, 0.3), (1.0, 0.3)):
        opacity.AddPoint(at(f), a)
    return color, opacity


def grey_ramp(lo, hi):
    """The paper's semi-transparent filter: R = G = B = alpha = D (normalised)."""
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0, 0, 0)
    color.AddRGBPoint(hi, 1, 1, 1)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 1.0)
    return color, opacity


def make_property(image, blend="composite", shade=True, interpolation="linear", iso=None):
    lo, hi = image.GetPointData().GetScalars().GetRange()
    if blend in ("composite", "isosurface"):
        color, opacity = ct_transfer_functions(lo, hi)
    else:
        color, opacity = grey_ramp(lo, hi)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    if interpolation == "linear":
        prop.SetInterpolationTypeToLinear()
    if shade:
        prop.ShadeOn()
    if blend == "isosurface":
        prop.GetIsoSurfaceValues().SetValue(0, iso if iso is not None else lo + 0.6 * (hi - lo))
    return prop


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
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(make_property(image, blend, shade, interpolation))
    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(*background)
    if opaque:
        b = image.GetBounds()
        sphere = vtk.vtkSphereSource()
        sphere.SetCenter(b[1], 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]))
        sphere.SetRadius(0.35 * (b[1] - b[0]))
        sphere.SetThetaResolution(48)
        sphere.SetPhiResolution(48)
        m = vtk.vtkPolyDataMapper()
        m.SetInputConnection(sphere.GetOutputPort())
        actor = vtk.vtkActor()
        actor.SetMapper(m)
        actor.GetProperty().SetColor(0.3, 0.6, 1.0)
        renderer.AddActor(actor)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1 if offscreen else 0)
    window.SetSize(size, size)
    window.SetMultiSamples(multisamples)
    window.AddRenderer(renderer)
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
