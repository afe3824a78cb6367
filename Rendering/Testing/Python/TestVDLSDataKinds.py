# SPDX-License-Identifier: BSD-3-Clause
"""Every kind of data vtkGPUVolumeRayCastMapper draws besides one scalar component:
several components (independent 2, 3 and 4 with their own functions, weights and shading
coefficients, composite and maximum, minimum, additive, average; dependent LA and RGBA),
masks (binary; a label map with three labels and a
blend factor of 0.5) and 2D transfer functions (over gradient magnitude, over a second
array). Each scene: VDLS against VTK's mapper (>= 40 dB) and against the float64 reference
at the mapper's samples (>= 45 dB), with every acceleration on against all off (>= 50 dB);
the camera inside the volume once; a masked-out region evaluates no samples; what cannot
be drawn is an error (or, as VTK, a label map outside composite blending is dropped with a
warning)."""

import numpy as np
import vtk
from vtk.util import numpy_support as ns

import vdls
import vdls_reference as R
import vdls_testing as t

check = t.Checks()
N = 40
SIZE = 96
COLORS = [(1.0, 0.25, 0.1), (0.1, 1.0, 0.3), (0.25, 0.35, 1.0), (1.0, 0.9, 0.2)]


def blobs(seed):
    """A smooth field in [0, 1]: a few Gaussian blobs."""
    z, y, x = np.mgrid[0:N, 0:N, 0:N].astype(float) / (N - 1)
    rng = np.random.default_rng(seed)
    out = np.zeros((N, N, N))
    for _ in range(6):
        c = rng.uniform(0.2, 0.8, 3)
        r = rng.uniform(0.08, 0.22)
        out += np.exp(-(((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / r ** 2))
    return out / out.max()


def image(components, dtype=np.uint8, scale=255.0, name="s"):
    arr = np.stack([blobs(10 + c) for c in range(components)], axis=-1)
    img = vtk.vtkImageData()
    img.SetDimensions(N, N, N)
    img.SetSpacing(1.0, 1.0, 1.0)
    a = ns.numpy_to_vtk((arr * scale).astype(dtype).reshape(-1, components), deep=1)
    a.SetName(name)
    img.GetPointData().SetScalars(a)
    return img


def ramp(lo, hi, rgb, peak, start=0.3):
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.1, 0.1, 0.1)
    color.AddRGBPoint(hi, *rgb)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(lo + start * (hi - lo), 0.0)
    opacity.AddPoint(hi, peak)
    return color, opacity


def make_property(img, independent=True, shade=True, weights=(1.0, 0.6, 0.8, 0.5)):
    prop = vtk.vtkVolumeProperty()
    prop.SetInterpolationTypeToLinear()
    prop.SetIndependentComponents(independent)
    if shade:
        prop.ShadeOn()
    scalars = img.GetPointData().GetScalars()
    n = scalars.GetNumberOfComponents()
    for c in range(n if independent else 1):
        lo, hi = scalars.GetRange(c)
        color, opacity = ramp(lo, hi, COLORS[c], 0.5 - 0.08 * c, 0.25 + 0.05 * c)
        prop.SetColor(c, color)
        prop.SetScalarOpacity(c, opacity)
        if independent:
            prop.SetComponentWeight(c, weights[c])
        prop.SetAmbient(c, 0.1 + 0.05 * c)
        prop.SetDiffuse(c, 0.9 - 0.1 * c)
        prop.SetSpecular(c, 0.2 * (c % 2))
        prop.SetSpecularPower(c, 10.0 + 10 * c)
    if not independent:
        lo, hi = scalars.GetRange(n - 1)
        prop.SetScalarOpacity(0, ramp(lo, hi, (1, 1, 1), 0.5)[1])
    return prop


def label_mask(labels=True):
    """Three labels (left half 1, a right block 2, another right block 3), or a binary
    mask keeping the left half."""
    m = np.zeros((N, N, N), np.uint8)
    m[:, :, : N // 2] = 1
    if labels:
        m[:, N // 3:, N // 2:] = 2
        m[: N // 2, : N // 3, N // 2:] = 3
    mask = vtk.vtkImageData()
    mask.SetDimensions(N, N, N)
    a = ns.numpy_to_vtk(m.ravel(), deep=1)
    a.SetName("mask")
    mask.GetPointData().SetScalars(a)
    return mask


def label_functions(prop):
    for label, rgb in ((1, (1.0, 0.2, 0.2)), (2, (0.2, 1.0, 0.2)), (3, (0.3, 0.3, 1.0))):
        color = vtk.vtkColorTransferFunction()
        color.AddRGBPoint(0, *rgb)
        color.AddRGBPoint(255, 1, 1, 1)
        prop.SetLabelColor(label, color)
        if label != 2:  # label 2 keeps the property's opacity
            opacity = vtk.vtkPiecewiseFunction()
            opacity.AddPoint(0, 0.0)
            opacity.AddPoint(50, 0.0)
            opacity.AddPoint(255, 0.9 if label == 1 else 0.25)
            prop.SetLabelScalarOpacity(label, opacity)


def transfer_2d(w=64, h=32):
    tf = vtk.vtkImageData()
    tf.SetDimensions(w, h, 1)
    x, y = np.meshgrid(np.linspace(0, 1, w), np.linspace(0, 1, h))
    rgba = np.zeros((h, w, 4), np.float32)
    rgba[..., 0] = x
    rgba[..., 1] = 1.0 - y
    rgba[..., 2] = 0.4 + 0.4 * y
    rgba[..., 3] = np.clip((x - 0.25) * 1.6, 0, 1) * np.clip(0.2 + 2.5 * y, 0, 1) * 0.5
    tf.GetPointData().SetScalars(ns.numpy_to_vtk(rgba.reshape(-1, 4), deep=1))
    return tf


def scene(kind):
    """(image, property, mask or None, mapper set-up) of scene `kind`."""
    mask, setup = None, lambda m: None
    if kind == "independent 2 (uint8)":
        img = image(2)
        prop = make_property(img, shade=False)
    elif kind == "independent 3 (float, shaded)":
        img = image(3, np.float32, 1.0)
        prop = make_property(img)
    elif kind == "independent 4 (uint16, shaded)":
        img = image(4, np.uint16, 4000.0)
        prop = make_property(img)
    elif kind == "independent 3, maximum intensity":
        img = image(3)
        prop = make_property(img, shade=False)
        setup = lambda m: m.SetBlendModeToMaximumIntensity()  # noqa: E731
    elif kind == "independent 3, minimum intensity":
        img = image(3)
        prop = make_property(img, shade=False)
        for c in range(3):  # the low values show, in the component's colour
            lo, hi = img.GetPointData().GetScalars().GetRange(c)
            prop.GetScalarOpacity(c).RemoveAllPoints()
            prop.GetScalarOpacity(c).AddPoint(lo, 0.9 - 0.2 * c)
            prop.GetScalarOpacity(c).AddPoint(hi, 0.1)
            prop.GetRGBTransferFunction(c).RemoveAllPoints()
            prop.GetRGBTransferFunction(c).AddRGBPoint(lo, *COLORS[c])
            prop.GetRGBTransferFunction(c).AddRGBPoint(hi, 0.1, 0.1, 0.1)
        setup = lambda m: m.SetBlendModeToMinimumIntensity()  # noqa: E731
    elif kind == "independent 2, additive":
        img = image(2, np.float32, 1.0)
        prop = make_property(img, shade=False)
        setup = lambda m: m.SetBlendModeToAdditive()  # noqa: E731
    elif kind == "independent 4, average":
        img = image(4, np.uint16, 4000.0)
        prop = make_property(img, shade=False)
        setup = lambda m: m.SetBlendModeToAverageIntensity()  # noqa: E731
    elif kind == "LA (uint8, shaded)":
        img = image(2)
        prop = make_property(img, independent=False)
    elif kind == "RGBA (uint8, shaded)":
        img = image(4)
        prop = make_property(img, independent=False)
    elif kind == "binary mask (int16)":
        img = image(1, np.int16, 3000.0)
        prop = make_property(img)
        mask = label_mask(labels=False)
        setup = lambda m: m.SetMaskTypeToBinary()  # noqa: E731
    elif kind == "label map, 3 labels, blend 0.5":
        img = image(1)
        prop = make_property(img)
        label_functions(prop)
        mask = label_mask()

        def setup(m):
            m.SetMaskTypeToLabelMap()
            m.SetMaskBlendFactor(0.5)
    elif kind == "2D over gradient magnitude":
        img = image(1)
        prop = make_property(img)
        prop.SetTransferFunctionMode(vtk.vtkVolumeProperty.TF_2D)
        prop.SetTransferFunction2D(transfer_2d())
    elif kind == "2D over a second array":
        img = image(1)
        second = ns.numpy_to_vtk((blobs(99) * 200).astype(np.uint8).ravel(), deep=1)
        second.SetName("second")
        img.GetPointData().AddArray(second)
        prop = make_property(img, shade=False)
        prop.SetTransferFunctionMode(vtk.vtkVolumeProperty.TF_2D)
        prop.SetTransferFunction2D(transfer_2d())
        setup = lambda m: m.SetTransfer2DYAxisArray("second")  # noqa: E731
    else:
        raise ValueError(kind)
    return img, prop, mask, setup


def render(mapper, kind, accelerations=True, inside=False, use_mask=True):
    img, prop, mask, setup = scene(kind)
    messages = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    mapper.SetInputData(img)
    if mask is not None and use_mask:
        mapper.SetMaskInput(mask)
    setup(mapper)
    if not accelerations:
        for name in ("SpaceLeaping", "BrickSkipping", "PrecomputedGradients", "ScreenQuadtree",
                     "EarlyRayTermination"):
            getattr(mapper, "Set" + name)(False)
    vol = vtk.vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.AddVolume(vol)
    ren.SetBackground(0.1, 0.1, 0.15)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(SIZE, SIZE)
    win.SetMultiSamples(0)
    win.AddRenderer(ren)
    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    if inside:
        cam.SetFocalPoint(N, N / 2.0, N / 2.0)
        cam.SetPosition(N * 0.3, N * 0.45, N * 0.5)
        cam.SetViewUp(0, 0, 1)
        cam.SetViewAngle(70)
    else:
        cam.Azimuth(30)
        cam.Elevation(20)
    ren.ResetCameraClippingRange()
    win.Render()
    picture = t.to_numpy(t.capture(win)).astype(float)
    return picture, (win, ren, vol), messages


KINDS = ("independent 2 (uint8)", "independent 3 (float, shaded)",
         "independent 4 (uint16, shaded)", "independent 3, maximum intensity",
         "independent 3, minimum intensity", "independent 2, additive", "independent 4, average",
         "LA (uint8, shaded)", "RGBA (uint8, shaded)",
         "binary mask (int16)", "label map, 3 labels, blend 0.5",
         "2D over gradient magnitude", "2D over a second array")

# Where VTK 9.2 is wrong (the reference decides): its minimum intensity of independent
# components keeps each component's maximum and adds the opacity squared to blue.
VTK_WRONG = {"independent 3, minimum intensity"}

for kind in KINDS:
    ours, (win, ren, vol), messages = render(vdls.vtkVDLSVolumeMapper(), kind)
    exact = np.round(R.render(ren, vol, placement="mapper", vtk_integer_scaling=True))
    plain = render(vdls.vtkVDLSVolumeMapper(), kind, accelerations=False)[0]
    theirs = render(vtk.vtkGPUVolumeRayCastMapper(), kind)[0]
    p_vtk, p_ref, p_acc = t.psnr(ours, theirs), t.psnr(ours, exact), t.psnr(ours, plain)
    shows = float(np.abs(ours - ours[0, 0]).max())
    if kind in VTK_WRONG:
        vtk_ref = t.psnr(theirs, exact)
        agree = p_ref >= vtk_ref + 10.0
        said = "VTK is wrong: %.1f dB from the reference" % vtk_ref
    else:
        agree, said = p_vtk >= 40.0, ">= 40"
    check(agree and p_ref >= 45.0 and p_acc >= 50.0 and shows > 30 and
          not messages["WarningEvent"] and not messages["ErrorEvent"],
          "%s: %.1f dB from VTK (%s), %.1f from the reference (>= 45), %.1f accelerations "
          "on/off (>= 50), the volume shows (%d levels > 30), no message" % (
              kind, p_vtk, said, p_ref, p_acc, shows))

print("the camera inside the volume")
for kind in ("independent 3 (float, shaded)", "label map, 3 labels, blend 0.5"):
    ours, (win, ren, vol), _ = render(vdls.vtkVDLSVolumeMapper(), kind, inside=True)
    exact = np.round(R.render(ren, vol, placement="mapper", vtk_integer_scaling=True))
    theirs = render(vtk.vtkGPUVolumeRayCastMapper(), kind, inside=True)[0]
    check(t.psnr(ours, exact) >= 40.0 and float(np.abs(ours - ours[0, 0]).max()) > 40,
          "%s, inside: %.1f dB from the reference (>= 40), %.1f from VTK" % (
              kind, t.psnr(ours, exact), t.psnr(ours, theirs)))

print("a binary mask's masked-out half is empty space")
with_mask, without = vdls.vtkVDLSVolumeMapper(), vdls.vtkVDLSVolumeMapper()
render(with_mask, "binary mask (int16)")
render(without, "binary mask (int16)", use_mask=False)
masked, unmasked = with_mask.GetNumberOfSamplesLastRender(), without.GetNumberOfSamplesLastRender()
check(0 < masked < 0.75 * unmasked,
      "samples evaluated with the mask %d < 0.75 x without it %d" % (masked, unmasked))

print("what cannot be drawn")


def messages_of(kind, change):
    mapper = vdls.vtkVDLSVolumeMapper()
    got = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    img, prop, mask, setup = scene(kind)
    mapper.SetInputData(img)
    if mask is not None:
        mapper.SetMaskInput(mask)
    setup(mapper)
    change(mapper, img, prop)
    vol = vtk.vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.AddVolume(vol)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(48, 48)
    win.AddRenderer(ren)
    ren.ResetCamera()
    win.Render()
    return got, mapper.GetNumberOfSamplesLastRender()


def three_dependent(m, img, prop):
    a = ns.numpy_to_vtk(np.zeros((N * N * N, 3), np.uint8), deep=1)
    img.GetPointData().SetScalars(a)
    prop.SetIndependentComponents(False)


for label, kind, change, event, words in (
        ("3 dependent components", "RGBA (uint8, shaded)", three_dependent, "ErrorEvent",
         "2 (luminance"),
        ("LA, maximum intensity", "LA (uint8, shaded)",
         lambda m, i, p: m.SetBlendModeToMaximumIntensity(), "ErrorEvent", "composite"),
        ("independent components, iso-surface", "independent 2 (uint8)",
         lambda m, i, p: m.SetBlendModeToIsoSurface(), "ErrorEvent", "composite"),
        ("a label map with maximum intensity", "label map, 3 labels, blend 0.5",
         lambda m, i, p: m.SetBlendModeToMaximumIntensity(), "WarningEvent", "MaskTypeToLabelMap"),
        ("a mask of other dimensions", "binary mask (int16)",
         lambda m, i, p: m.GetMaskInput().SetDimensions(N, N, N - 1), "ErrorEvent", "MaskInput"),
        ("a missing second array", "2D over a second array",
         lambda m, i, p: m.SetTransfer2DYAxisArray("nothing"), "ErrorEvent", "nothing"),
        ("a 2D function that is not RGBA", "2D over gradient magnitude",
         lambda m, i, p: p.GetTransferFunction2D().GetPointData().SetScalars(
             ns.numpy_to_vtk(np.zeros(64 * 32, np.float32), deep=1)), "ErrorEvent", "RGBA")):
    got, samples = messages_of(kind, change)
    said = got[event]
    drawn = samples > 0
    check(said and words in said[0] and (drawn if event == "WarningEvent" else not drawn),
          "%s: %s naming it (%s), %s: %s" % (
              label, event, words, "drawn" if drawn else "nothing drawn",
              said[0].split("): ")[-1][:140] if said else "none"))

check.finish("all data-kind checks passed")
