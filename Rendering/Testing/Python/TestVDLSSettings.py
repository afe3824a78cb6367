"""No setting is ignored in silence: each setting of vtkGPUVolumeRayCastMapper, vtkVolumeMapper,
vtkVolumeProperty and the renderer that vtkVDLSVolumeMapper does not honour gives one warning
that names it (and says what is drawn instead), once per mapper and setting; the settings
where drawing anyway would mislead are errors that draw nothing. A scene without such
settings gives no message at all."""

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

failures = []
IMAGE = phantoms.ct_head((24, 24, 24))


def check(ok, message):
    print(("  ok      " if ok else "  FAILED  ") + message)
    if not ok:
        failures.append(message)


def messages(setup, renders=2):
    """Warnings and errors of a fresh mapper over `renders` renders of a small scene, after
    setup(mapper, volume, renderer, window)."""
    mapper = vdls.vtkVDLSVolumeMapper()
    got = {"WarningEvent": [], "ErrorEvent": []}

    def observer(kind):
        @vtk.calldata_type(vtk.VTK_STRING)
        def on(obj, event, message):
            got[kind].append(message)
        return on

    for kind in got:
        mapper.AddObserver(kind, observer(kind))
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


def label_mask(m, v, r, w):
    mask = vtk.vtkImageData()
    mask.DeepCopy(IMAGE)
    m.SetMaskInput(mask)


def positional(m, v, r, w):
    light = vtk.vtkLight()
    light.SetPositional(1)
    light.SetConeAngle(60)
    light.SetPosition(50, 50, 50)
    r.AddLight(light)


def ambient_light(m, v, r, w):
    light = vtk.vtkLight()
    light.SetAmbientColor(0.3, 0.3, 0.3)
    r.AddLight(light)


def many_lights(m, v, r, w):
    for i in range(40):
        light = vtk.vtkLight()
        light.SetPosition(i, 10, 30)
        light.SetIntensity(0.02)
        r.AddLight(light)


def gray(m, v, r, w):
    g = vtk.vtkPiecewiseFunction()
    g.AddPoint(0, 0)
    g.AddPoint(255, 1)
    v.GetProperty().SetColor(g)


def peeling(m, v, r, w):
    r.SetUseDepthPeeling(1)
    r.SetUseDepthPeelingForVolumes(1)


# (setting named in the message, how to set it)
warned = (
    ("RenderToImage", lambda m, v, r, w: m.RenderToImageOn()),
    ("UseDepthPass", lambda m, v, r, w: m.UseDepthPassOn()),
    ("MaskInput", label_mask),
    ("Transfer2DYAxisArray", lambda m, v, r, w: m.SetTransfer2DYAxisArray("Gradient")),
    ("TransferFunctionMode", lambda m, v, r, w: v.GetProperty().SetTransferFunctionModeTo2D()),
    ("ColorRangeType", lambda m, v, r, w: m.SetColorRangeType(m.NATIVE)),
    ("ScalarOpacityRangeType", lambda m, v, r, w: m.SetScalarOpacityRangeType(m.NATIVE)),
    ("GradientOpacityRangeType", lambda m, v, r, w: m.SetGradientOpacityRangeType(m.NATIVE)),
    ("MinimumImageSampleDistance", lambda m, v, r, w: m.SetMinimumImageSampleDistance(2)),
    ("MaximumImageSampleDistance", lambda m, v, r, w: m.SetMaximumImageSampleDistance(4)),
    ("GlobalIlluminationReach", lambda m, v, r, w: m.SetGlobalIlluminationReach(0.5)),
    ("VolumetricScatteringBlending",
     lambda m, v, r, w: m.SetVolumetricScatteringBlending(1.0)),
    ("ScatteringAnisotropy", lambda m, v, r, w: v.GetProperty().SetScatteringAnisotropy(0.5)),
    ("ComputeNormalFromOpacity", lambda m, v, r, w: m.ComputeNormalFromOpacityOn()),
    ("UseClippedVoxelIntensity", lambda m, v, r, w: (
        v.GetProperty().UseClippedVoxelIntensityOn(), m.AddClippingPlane(plane()))),
    ("gray transfer function", gray),
    ("UseDepthPeelingForVolumes", peeling),
    ("Positional", positional),
    ("AmbientColor", ambient_light),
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

print("RenderToImage's images")
warnings, errors, mapper = messages(lambda m, v, r, w: None)
check(len(warnings) == 0, "no warning before they are asked for")
image = vtk.vtkImageData()
mapper.GetColorImage(image)
mapper.GetDepthImage(image)
mapper.GetColorImage(image)
check(len(warnings) == 2 and "GetColorImage" in warnings[0] and "GetDepthImage" in warnings[1],
      "GetColorImage / GetDepthImage warn once each: %s" % " | ".join(map(body, warnings))[:200])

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

print("a plain scene")
warnings, errors, mapper = messages(lambda m, v, r, w: None)
check(not warnings and not errors, "no message (%d warnings, %d errors)"
      % (len(warnings), len(errors)))

if failures:
    t.fail("%d check(s) failed:\n  " % len(failures) + "\n  ".join(failures))
print("all settings checks passed")
