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
import vdls_datakinds as D
import vdls_reference as R
import vdls_testing as t

check = t.Checks()
SIZE = 96
N = D.N
scene = D.scene
KINDS = D.KINDS


def render(mapper, kind, accelerations=True, inside=False, use_mask=True):
    messages = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    win, ren, vol = D.window_for(mapper, kind, size=SIZE, use_mask=use_mask)
    if not accelerations:
        for name in ("SpaceLeaping", "BrickSkipping", "PrecomputedGradients", "ScreenQuadtree",
                     "EarlyRayTermination"):
            getattr(mapper, "Set" + name)(False)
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


# Where VDLS and VTK disagree the float64 reference decides: VDLS then has to be at least
# 10 dB closer to it than VTK is (VTK 9.2's minimum intensity of independent components is
# wrong, keeping each component's maximum; VTK 9.3 draws RGBA differently from 9.2).
for kind in KINDS:
    ours, (win, ren, vol), messages = render(vdls.vtkVDLSVolumeMapper(), kind)
    exact = np.round(R.render(ren, vol, placement="mapper", vtk_integer_scaling=True))
    plain = render(vdls.vtkVDLSVolumeMapper(), kind, accelerations=False)[0]
    theirs = render(vtk.vtkGPUVolumeRayCastMapper(), kind)[0]
    p_vtk, p_ref, p_acc = t.psnr(ours, theirs), t.psnr(ours, exact), t.psnr(ours, plain)
    shows = float(np.abs(ours - ours[0, 0]).max())
    agree, said = p_vtk >= 40.0, ">= 40"
    if not agree:
        vtk_ref = t.psnr(theirs, exact)
        agree = p_ref >= vtk_ref + 10.0
        said = "below 40: VTK %.1f dB from the reference, VDLS must be 10 closer" % vtk_ref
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
    win = D.window_for(mapper, kind, size=48, change=change)[0]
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
