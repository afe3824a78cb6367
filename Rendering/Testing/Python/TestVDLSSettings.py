# SPDX-License-Identifier: BSD-3-Clause
"""No setting is ignored in silence: each setting of vtkGPUVolumeRayCastMapper, vtkVolumeMapper,
vtkVolumeProperty and the renderer that vtkVDLSVolumeMapper does not honour gives one warning
that names it (and says what is drawn instead), once per mapper and setting; the settings
where drawing anyway would mislead are errors that draw nothing. A scene without such
settings gives no message at all."""

import numpy as np
import vtk

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()
IMAGE = phantoms.ct_head((24, 24, 24))


def messages(setup, renders=2):
    """Warnings and errors of a fresh mapper over `renders` renders of a small scene, after
    setup(mapper, volume, renderer, window)."""
    mapper = vdls.vtkVDLSVolumeMapper()
    got = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=48)
    setup(mapper, vol, ren, win)
    for _ in range(renders):
        win.Render()
    return got["WarningEvent"], got["ErrorEvent"], mapper


def body(message):
    """A VTK message without its "Warning: In file, line N" heading."""
    return message.split("): ", 1)[-1].strip()


def plane():
    p = vtk.vtkPlane()
    p.SetOrigin(12, 12, 12)
    p.SetNormal(1, 0, 0)
    return p


def many_lights(m, v, r, w):
    """More lights than any context's fragment uniforms hold (32 components each)."""
    v.GetProperty().SetAmbient(0.0)
    for i in range(2100):
        light = vtk.vtkLight()
        light.SetPosition(i, 10, 30)
        light.SetIntensity(0.02)
        r.AddLight(light)


def blanked():
    """IMAGE with a block of cells hidden (vtkGhostType HIDDENCELL)."""
    image = vtk.vtkImageData()
    image.DeepCopy(IMAGE)
    ghosts = vtk.vtkUnsignedCharArray()
    ghosts.SetName(vtk.vtkDataSetAttributes.GhostArrayName())
    ghosts.SetNumberOfTuples(image.GetNumberOfCells())
    ghosts.Fill(0)
    for i in range(0, image.GetNumberOfCells(), 7):
        ghosts.SetValue(i, vtk.vtkDataSetAttributes.HIDDENCELL)
    image.GetCellData().AddArray(ghosts)
    return image


def add_sphere(renderer, center, radius, opacity=1.0):
    sphere = vtk.vtkSphereSource()
    sphere.SetCenter(*center)
    sphere.SetRadius(radius)
    sm = vtk.vtkPolyDataMapper()
    sm.SetInputConnection(sphere.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(sm)
    actor.GetProperty().SetOpacity(opacity)
    renderer.AddActor(actor)


def translucent_sphere(m, v, r, w):
    add_sphere(r, (12, 12, 12), 14, opacity=0.3)


# (setting named in the message, how to set it)
warned = (
    ("UseDepthPass", lambda m, v, r, w: m.UseDepthPassOn()),
    ("GlobalIlluminationReach", lambda m, v, r, w: m.SetGlobalIlluminationReach(0.5)),
    ("VolumetricScatteringBlending",
     lambda m, v, r, w: m.SetVolumetricScatteringBlending(1.0)),
    ("ScatteringAnisotropy", lambda m, v, r, w: v.GetProperty().SetScatteringAnisotropy(0.5)),
    ("ComputeNormalFromOpacity", lambda m, v, r, w: m.ComputeNormalFromOpacityOn()),
    ("UseClippedVoxelIntensity", lambda m, v, r, w: (
        v.GetProperty().UseClippedVoxelIntensityOn(), m.AddClippingPlane(plane()))),
    ("Blanking", lambda m, v, r, w: m.SetInputData(blanked())),
    ("ShaderProperty", lambda m, v, r, w: v.GetShaderProperty().AddFragmentShaderReplacement(
        "//VTK::Base::Dec", True, "//VTK::Base::Dec\n// replaced", False)),
    ("ShaderProperty", lambda m, v, r, w: v.GetShaderProperty().SetFragmentShaderCode(
        "void main() {}")),
    ("lights", many_lights),
)
print("settings that are not honoured: one warning each, naming the setting")
for name, setup in warned:
    warnings, errors, mapper = messages(setup)
    text = " | ".join(map(body, warnings))
    check(len(warnings) == 1 and name.lower() in text.lower() and not errors,
          "%s: %d warning(s) over two renders, %s: %s" % (
              name, len(warnings), "naming it" if name.lower() in text.lower() else "NOT naming it",
              text[:170]))
    check(mapper.GetNumberOfSamplesLastRender() > 0, "%s: the volume is still drawn" % name)

print("depth peeling for volumes")


def peeled(volumes, translucent=True):
    def setup(m, v, r, w):
        r.SetUseDepthPeeling(1)
        r.SetUseDepthPeelingForVolumes(volumes)
        if translucent:
            translucent_sphere(m, v, r, w)
    return setup


warnings, errors, mapper = messages(peeled(True), renders=3)
check(not warnings and not errors,
      "with translucent geometry: drawn inside VTK's peeling, no message (the pictures: "
      "TestVDLSTranslucent)")


def peeled_maximum(m, v, r, w):
    peeled(True)(m, v, r, w)
    m.SetBlendModeToMaximumIntensity()


warnings, errors, mapper = messages(peeled_maximum, renders=3)
check(len(warnings) == 1 and "UseDepthPeelingForVolumes" in warnings[0] and not errors and
      mapper.GetNumberOfSamplesLastRender() > 0,
      "maximum intensity with translucent geometry: one warning over three renders, naming it, "
      "the volume drawn (after the translucent geometry): %s"
      % " | ".join(map(body, warnings))[:170])
warnings, errors, mapper = messages(peeled(False))
check(not errors and not warnings and mapper.GetNumberOfSamplesLastRender() > 0,
      "with UseDepthPeelingForVolumes off: drawn after the translucent geometry, no message")
warnings, errors, mapper = messages(peeled(True, translucent=False))
check(not errors and not warnings and mapper.GetNumberOfSamplesLastRender() > 0,
      "without translucent geometry (VTK peels nothing): drawn, no message")

print("errors are given once until something changes")
warnings, errors, mapper = messages(lambda m, v, r, w: m.SetBlendModeToSlice(), renders=3)
check(len(errors) == 1, "three renders of a slice blend: %d error(s)" % len(errors))

print("settings where drawing anyway would mislead: an error, nothing drawn")


def too_many_planes(m, v, r, w):
    for i in range(129):
        p = vtk.vtkPlane()
        p.SetOrigin(-1 - i, 0, 0)
        p.SetNormal(1, 0, 0)
        m.AddClippingPlane(p)


def multi_volume(m, v, r, w):
    m.SetInputDataObject(1, IMAGE)


for name, setup in (("ClippingPlanes", too_many_planes),
                    ("Blend mode", lambda m, v, r, w: m.SetBlendModeToSlice()),
                    ("Several inputs", multi_volume)):
    warnings, errors, mapper = messages(setup)
    text = " | ".join(map(body, errors))
    check(errors and name.lower() in text.lower() and mapper.GetNumberOfSamplesLastRender() == 0,
          "%s: error, nothing drawn: %s" % (name, text[:170]))

print("zero-normal clipping plane: warned, left out")


def zero_normal(m, v, r, w):
    p = vtk.vtkPlane()
    p.SetNormal(0, 0, 0)
    m.AddClippingPlane(p)


warnings, errors, mapper = messages(zero_normal)
check(len(warnings) == 1 and "ClippingPlanes" in warnings[0] and not errors,
      "one warning naming ClippingPlanes: %s" % " | ".join(map(body, warnings))[:170])

print("no silent caps: VTK's limits are lifted")


def iso_scene(mapper_class, values):
    mapper = mapper_class()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, blend="isosurface", size=64)
    iso = vol.GetProperty().GetIsoSurfaceValues()
    iso.SetNumberOfContours(len(values))
    for i, v in enumerate(values):
        iso.SetValue(i, v)
    return t.to_numpy(t.capture(win))


# Ten iso values: the first eight lie above the data (they draw nothing), the 9th and 10th
# (bone and soft tissue) draw the surfaces.
values = [300, 310, 320, 330, 340, 350, 360, 370, 200, 95]
ours, theirs = iso_scene(vdls.vtkVDLSVolumeMapper, values), iso_scene(
    vtk.vtkGPUVolumeRayCastMapper, values)
eight = iso_scene(vdls.vtkVDLSVolumeMapper, values[:8])
reordered = iso_scene(vdls.vtkVDLSVolumeMapper, values[::-1])
p, q = t.psnr(ours, theirs), t.psnr(ours, eight)
check(p >= 40.0 and q < 30.0, "10 iso values: %.2f dB against VTK's (>= 40), %.2f dB from the "
      "first 8 alone (< 30: the 9th and 10th are drawn)" % (p, q))
# A segment that crosses several values meets the nearest first, whatever their order (as
# VTK, which sorts them); measured 37.9 dB between the two orders before.
check(t.psnr(ours, reordered) == float("inf"), "the order of the iso values does not matter")


def lit_scene(lights):
    """The scene lit by scene lights [(position, intensity)] aimed at the volume's centre."""
    mapper = vdls.vtkVDLSVolumeMapper()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=64)
    vol.GetProperty().SetAmbient(0.0)  # the diffuse terms alone (VTK's ambient differs here)
    ren.RemoveAllLights()
    for position, intensity in lights:
        light = vtk.vtkLight()
        light.SetLightTypeToSceneLight()
        light.SetPosition(*position)
        light.SetFocalPoint(12, 12, 12)
        light.SetIntensity(intensity)
        light.SetColor(1.0, 0.8, 0.6)
        ren.AddLight(light)
    return t.to_numpy(t.capture(win))


# VTK's shader takes 6 lights. Exact: a 7th light equal to the 1st adds what doubling the
# 1st adds, and 8 lights are not the first 6.
P = [(60 * (i % 3 - 1), 40 * (i % 2) - 20, 50 if i < 6 else -50) for i in range(8)]
six = lit_scene([(P[0], 0.24)] + [(P[i], 0.12) for i in range(1, 6)])
seven = lit_scene([(P[i], 0.12) for i in range(6)] + [(P[0], 0.12)])
check(t.psnr(six, seven) == float("inf"),
      "a 7th light equal to the 1st is the 1st at double intensity (%.2f dB)" % t.psnr(six, seven))
p = t.psnr(lit_scene([(P[i], 0.12) for i in range(8)]), lit_scene([(P[i], 0.12) for i in range(6)]))
check(p < 40.0, "8 lights against their first 6: %.2f dB (< 40: the 7th and 8th shine)" % p)

print("positional and spot lights, VTK's model")


def spot_scene(mapper_class=vdls.vtkVDLSVolumeMapper, size=96, **light_settings):
    """The volume (centre 11.5) lit by one scene light from (41, 31, 46) aimed a little off
    its centre: Ambient 0 (VTK's ambient term with such a light differs), specular 0.4.
    Returns (image, renderer, volume, window)."""
    mapper = mapper_class()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=size)
    vol.GetProperty().SetAmbient(0.0)
    vol.GetProperty().SetSpecular(0.4)
    ren.RemoveAllLights()
    light = vtk.vtkLight()
    light.SetLightTypeToSceneLight()
    light.SetPosition(41, 31, 46)
    light.SetFocalPoint(14, 13, 11)
    for key, value in light_settings.items():
        getattr(light, "Set" + key)(*value if isinstance(value, tuple) else (value,))
    ren.AddLight(light)
    return t.to_numpy(t.capture(win)), ren, vol, win


spot = dict(Positional=1, ConeAngle=8, Exponent=2)
ours, ren, vol, win = spot_scene(**spot)
theirs = spot_scene(vtk.vtkGPUVolumeRayCastMapper, **spot)[0]
exact = np.round(R.render(ren, vol, placement="mapper"))  # the same samples: the lights alone
p, q = R.psnr(ours, exact), R.psnr(theirs, exact)
unlit = spot_scene(Positional=1, ConeAngle=12, Intensity=0.0)[0]  # a light that adds nothing
wide = spot_scene(Positional=1, ConeAngle=80, Exponent=2)[0]
check(p >= 45.0 and p > q and t.psnr(ours, unlit) < 30.0 and t.psnr(ours, wide) < 30.0,
      "a spot light (cone 8, exponent 2): %.2f dB against the float64 reference (>= 45; "
      "vtkGPUVolumeRayCastMapper %.2f, must be below); %.2f dB from the unlit volume and %.2f "
      "from a cone of 80 (< 30: the cone shows)" % (p, q, t.psnr(ours, unlit),
                                                   t.psnr(ours, wide)))
away = spot_scene(Positional=1, ConeAngle=12, FocalPoint=(100, 100, 100))[0]
check(t.psnr(away, unlit) == float("inf"), "a spot pointing away from the volume lights nothing")
halved = spot_scene(Positional=1, ConeAngle=120, AttenuationValues=(2.0, 0.0, 0.0))[0]
half = spot_scene(Positional=1, ConeAngle=120, Intensity=0.5)[0]
check(t.psnr(halved, half) == float("inf"),
      "attenuation (2, 0, 0) is half the intensity, to the pixel")
far = spot_scene(Positional=1, ConeAngle=120, Position=(20 + 3.2e4, 16 + 2.1e4, 12 + 4.5e4))[0]
directional = spot_scene(Position=(20 + 3.2e4, 16 + 2.1e4, 12 + 4.5e4))[0]
p = t.psnr(far, directional)
check(p >= 45.0, "a far positional light without a cone is the directional light from there "
      "(%.2f dB)" % p)

print("hardware selection of points: the volume is left out, with a warning")


def selection_scene(m, v, r, w):
    add_sphere(r, (30, 12, 12), 4)
    r.ResetCamera()


sel_mapper = vdls.vtkVDLSVolumeMapper()
sel_warnings = t.collect_messages(sel_mapper, "WarningEvent")["WarningEvent"]
win, ren, vol = scenes.make_scene(sel_mapper, IMAGE, size=48)
selection_scene(sel_mapper, vol, ren, win)
win.Render()
selector = vtk.vtkHardwareSelector()
selector.SetRenderer(ren)
selector.SetArea(0, 0, 47, 47)
selector.SetFieldAssociation(vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS)
selection = selector.Select()
nodes = selection.GetNumberOfNodes()
check(nodes == 1 and len(sel_warnings) == 1 and "selection of points" in sel_warnings[0],
      "a point selection over the volume and a sphere gives %d node(s) (the sphere's), "
      "warning: %s" % (nodes, " | ".join(map(body, sel_warnings))[:150]))
win.Render()
check(sel_mapper.GetNumberOfSamplesLastRender() > 0, "the volume is drawn again after it")

print("a gray transfer function is drawn grey")


def grey_picture(mapper_class, use_gray):
    mapper = mapper_class()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=64)
    points = ((0, 0.0, 0.5, 0.0), (90, 0.3, 0.4, 0.2), (200, 0.9, 0.5, 0.0), (255, 1.0, 0.5, 0.0))
    if use_gray:
        g = vtk.vtkPiecewiseFunction()
        for x, y, mid, sharp in points:
            g.AddPoint(x, y, mid, sharp)
        vol.GetProperty().SetColor(g)
    else:
        c = vtk.vtkColorTransferFunction()
        for x, y, mid, sharp in points:
            c.AddRGBPoint(x, y, y, y, mid, sharp)
        vol.GetProperty().SetColor(c)
    return t.to_numpy(t.capture(win))


ours = grey_picture(vdls.vtkVDLSVolumeMapper, True)
rgb = grey_picture(vdls.vtkVDLSVolumeMapper, False)
theirs = grey_picture(vtk.vtkGPUVolumeRayCastMapper, True)
check(t.psnr(ours, rgb) == float("inf"), "the gray function's picture is that of the same "
      "nodes as an RGB function")
print("  (vtkGPUVolumeRayCastMapper draws its default RGB ramp instead: %.2f dB from it)"
      % t.psnr(theirs, rgb))

print("a plain scene")
warnings, errors, mapper = messages(lambda m, v, r, w: None)
check(not warnings and not errors, "no message (%d warnings, %d errors)"
      % (len(warnings), len(errors)))

check.finish("all settings checks passed")
