"""The CPU float64 reference renderer (vdls_reference.py): it converges as its sample
distance halves, and it agrees with vtkGPUVolumeRayCastMapper (and vtkVDLSVolumeMapper) at a
small sample distance, for every blend mode it covers, while deliberately wrong references
(negative controls) do not.

Scene: the 64^3 CT-like head as float32, so that no integer scaling convention is involved
(minimum: the 41^3 Marschner-Lobb signal, whose minimum along a ray is not simply the empty
border), 128x128, scenes.make_scene's camera (azimuth 35, elevation 25) and transfer functions; the
mappers with AutoAdjustSampleDistances off and SampleDistance 0.25 voxel.

Two references per scene: "fine" (midpoint rule at 1/16 voxel, converged to ~58 dB) and
"same-d" (the mapper's own sample placement at 0.25 voxel: first sample one step past the
entry, n = max(floor(L/d), 1)). The mapper against "same-d" measures everything except the
quadrature error (classification, shading, camera, geometry, compositing); against "fine" it
adds the mapper's quadrature error at 0.25 voxel, which is what a user sees.

Thresholds: the PSNRs measured on this machine (Mesa llvmpipe, Debian bookworm, VTK 9.2)
minus a margin of ~4 dB, rounded down:

  scene                vtk/fine  vtk/same-d  vdls/fine  vdls/same-d
  composite, shaded      48.6      57.2        48.8       61.4
  composite              47.8      60.6        47.8       61.6
  maximum                53.0      60.5        53.0       60.4
  minimum (41^3 M-L)     46.7      55.5        46.7       55.5
  average                59.6      60.5        59.6       60.5
  additive               60.3      60.3        60.3       60.3

What is left at these levels: 8-bit rounding of the window (~59 dB for independent rounding
errors), float32 GPU arithmetic and llvmpipe's texture filtering, the mappers' 1024-entry
linear tables (half an entry of offset in VTK's table layout), early ray termination at
alpha 0.999, and silhouette pixels where rasterization and the analytic slab test disagree.
The negative controls show what the margin still catches: an opacity unit distance off by
25% (measured 41.3 dB), the volume shifted by a quarter voxel (40.6 dB), shading off
(15.3 dB), each must fall below the composite same-d threshold.

Convergence (composite, shaded; h = 1, 1/2, ... 1/16 voxel): successive PSNRs measured
35.5, 40.9, 48.4, 57.8 dB, 5 to 8 s for the 1/16-voxel image; maximum (h = 1 ... 1/8):
42.7, 49.1, 55.0 dB.
"""

import sys
import time

import numpy as np
import vtk

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

failures = []


def check(ok, message):
    print(("ok      " if ok else "FAILED  ") + message)
    if not ok:
        failures.append(message)


head = phantoms.ct_head_array((64, 64, 64)).astype(np.float32)
head_image = phantoms.to_image(head)
ml_image = phantoms.to_image(phantoms.marschner_lobb_array(41))
SIZE = 128
D = 0.25  # voxel = world unit here

# --- 1. Convergence --------------------------------------------------------------------
win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), head_image, size=SIZE)
win.Render()
distances = [1.0, 0.5, 0.25, 0.125, 0.0625]
_, steps, seconds = R.convergence(ren, vol, distances)
print("convergence, composite shaded, h = %s voxel" % distances)
print("  successive-refinement PSNR: %s dB" % " ".join("%.2f" % s for s in steps))
print("  seconds per image:          %s" % " ".join("%.1f" % s for s in seconds))
check(all(b > a for a, b in zip(steps, steps[1:])),
      "successive-refinement PSNRs increase (%s)" % ", ".join("%.2f" % s for s in steps))
# Measured 57.8 dB for the last step (1/8 -> 1/16 voxel).
check(steps[-1] > 50.0, "last refinement step %.2f dB > 50 dB" % steps[-1])
# Measured 5 to 8 s for 128x128, 64^3, shaded, 1/16 voxel (the issue asks for ~30 s at most).
check(seconds[-1] < 30.0, "reference at 1/16 voxel took %.1f s < 30 s" % seconds[-1])

win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), head_image, size=SIZE,
                                  blend="maximum")
win.Render()
_, steps, _ = R.convergence(ren, vol, [1.0, 0.5, 0.25, 0.125])
print("convergence, maximum: %s dB" % " ".join("%.2f" % s for s in steps))
check(all(b > a for a, b in zip(steps, steps[1:])) and steps[-1] > 45.0,
      "maximum intensity converges (last step %.2f dB > 45 dB)" % steps[-1])


# --- 2. Cross-check against the GPU mappers --------------------------------------------
def render(mapper_class, image, **kw):
    mapper = mapper_class()
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(D)
    win, ren, vol = scenes.make_scene(mapper, image, size=SIZE, **kw)
    return t.to_numpy(t.capture(win)), ren, vol, win


# name, image, scene keywords, thresholds (vtk/fine, vtk/same-d, vdls/fine, vdls/same-d)
CASES = [
    ("composite, shaded", head_image, dict(blend="composite", shade=True), (44, 53, 44, 57)),
    ("composite", head_image, dict(blend="composite", shade=False), (43, 56, 43, 57)),
    ("maximum", head_image, dict(blend="maximum", shade=False), (49, 56, 49, 56)),
    ("minimum (M-L)", ml_image, dict(blend="minimum", shade=False), (42, 51, 42, 51)),
    ("average", head_image, dict(blend="average", shade=False), (55, 56, 55, 56)),
    ("additive", head_image, dict(blend="additive", shade=False), (56, 56, 56, 56)),
]

composite_scene = None
for name, image, kw, thresholds in CASES:
    t0 = time.time()
    theirs, ren, vol, win = render(vtk.vtkGPUVolumeRayCastMapper, image, **kw)
    ours, _, _, _ = render(vdls.vtkVDLSVolumeMapper, image, **kw)
    fine = np.round(R.render(ren, vol, D / 4))
    same = np.round(R.render(ren, vol, D, placement="mapper"))
    got = (R.psnr(theirs, fine), R.psnr(theirs, same), R.psnr(ours, fine), R.psnr(ours, same))
    print("%-18s vtk/fine %6.2f  vtk/same-d %6.2f  vdls/fine %6.2f  vdls/same-d %6.2f  "
          "(%.1f s)" % ((name,) + got + (time.time() - t0,)))
    labels = ("vtkGPUVolumeRayCastMapper vs fine reference",
              "vtkGPUVolumeRayCastMapper vs same-d reference",
              "vtkVDLSVolumeMapper vs fine reference", "vtkVDLSVolumeMapper vs same-d reference")
    for label, value, threshold in zip(labels, got, thresholds):
        check(value >= threshold, "%s: %s %.2f dB >= %d dB" % (name, label, value, threshold))
    if name == "composite, shaded":
        composite_scene = (theirs, ren, vol, win, thresholds)

# Negative controls: plausible bugs in a renderer must fall below the thresholds.
theirs, ren, vol, win, thresholds = composite_scene
prop = vol.GetProperty()
prop.SetScalarOpacityUnitDistance(1.25)
wrong_unit = R.psnr(theirs, np.round(R.render(ren, vol, D, placement="mapper")))
prop.SetScalarOpacityUnitDistance(1.0)
vol.SetPosition(0.25, 0.0, 0.0)
wrong_shift = R.psnr(theirs, np.round(R.render(ren, vol, D, placement="mapper")))
vol.SetPosition(0.0, 0.0, 0.0)
prop.ShadeOff()
wrong_shade = R.psnr(theirs, np.round(R.render(ren, vol, D, placement="mapper")))
prop.ShadeOn()
print("negative controls vs vtkGPUVolumeRayCastMapper (same-d): unit distance x1.25 %.2f dB, "
      "shifted 1/4 voxel %.2f dB, unshaded %.2f dB" % (wrong_unit, wrong_shift, wrong_shade))
check(max(wrong_unit, wrong_shift, wrong_shade) < thresholds[1],
      "every negative control is below the same-d threshold %d dB" % thresholds[1])


# --- 3. Geometry, lighting and data conventions ----------------------------------------
# The parts of the scene the head above does not exercise, on the 32^3 head (spacing
# (1, 1.3, 0.8), origin (3, -2, 5), SampleDistance 0.4, 96x96), against the same-d
# reference: extent start (5, -3, 2), a direction matrix (rotation about z), a vtkVolume
# matrix (rotation, anisotropic scale, translation), a negative spacing, gradient opacity,
# a second (directional, coloured) light with specular, 8-bit data (with the mappers'
# 256/255 integer scaling in the reference), nearest interpolation, the average blend with
# PlainMean, FinalColorWindow/Level 0.7/0.4. Measured for vtkVDLSVolumeMapper: 60.6, 60.6,
# 63.0, 64.7, 60.6 (before space leaping; 24.1 since), 55.0, 60.5, 56.4, 60.3, inf, 60.6 dB
# (largest difference 0 to 7 levels): thresholds 5 dB below (55 for inf).
# vtkGPUVolumeRayCastMapper printed, not asserted (measured 51.7, 51.7, 36.0, 39.5, 18.5,
# 53.2, 30.2, 51.0, 44.1, 76.3, 48.9 dB: its shading under direction and volume matrices,
# negative spacing and non-head lights follow other conventions).
# MAPPER BUG (negative spacing fails since space leaping came in): the space-leaping hull
# picks front and back faces by face culling, and a negative determinant of index -> clip
# swaps them (with SpaceLeaping off the image matches again: 89.5 dB against positive
# spacing, see TestVDLSExtremes).
print("geometry, lighting and data conventions (same-d reference, 0.4 voxel)")
small = phantoms.ct_head_array((32, 32, 32))
for variant, threshold in (("plain", 55), ("extent start", 55), ("direction matrix", 57),
                           ("volume matrix", 59), ("negative spacing", 55),
                           ("gradient opacity", 50), ("second light", 55), ("uint8", 51),
                           ("nearest", 55), ("plain mean", 55), ("final colour", 55)):
    got = []
    for mapper_class in (vdls.vtkVDLSVolumeMapper, vtk.vtkGPUVolumeRayCastMapper):
        arr = small if variant == "uint8" else small.astype(np.float32)
        image = phantoms.to_image(
            arr, spacing=(1.0, -1.3 if variant == "negative spacing" else 1.3, 0.8),
            origin=(3.0, -2.0, 5.0),
            extent_start=(5, -3, 2) if variant == "extent start" else (0, 0, 0))
        if variant == "direction matrix":
            image.SetDirectionMatrix(0.8, -0.6, 0, 0.6, 0.8, 0, 0, 0, 1)
        mapper = mapper_class()
        mapper.AutoAdjustSampleDistancesOff()
        mapper.SetSampleDistance(0.4)
        kw = {}
        if variant == "nearest":
            kw = dict(interpolation="nearest")
        if variant == "plain mean":
            kw = dict(blend="average", shade=False)
            if hasattr(mapper, "PlainMeanOn"):
                mapper.PlainMeanOn()  # VTK's mapper has none: its weighted mean is compared
        win, ren, vol = scenes.make_scene(mapper, image, size=96, **kw)
        if variant == "final colour":
            mapper.SetFinalColorWindow(0.7)
            mapper.SetFinalColorLevel(0.4)
        if variant == "volume matrix":
            vol.RotateZ(25)
            vol.RotateX(10)
            vol.SetScale(1.0, 1.5, 0.7)
            vol.SetPosition(4.0, 1.0, -3.0)
            ren.ResetCamera()
            ren.GetActiveCamera().Azimuth(35)
            ren.ResetCameraClippingRange()
        if variant == "gradient opacity":
            g = vtk.vtkPiecewiseFunction()
            g.AddPoint(0.0, 0.0)
            g.AddPoint(60.0, 1.0)
            vol.GetProperty().SetGradientOpacity(g)
        if variant == "second light":
            light = vtk.vtkLight()
            light.SetPosition(100.0, 0.0, 0.0)
            light.SetFocalPoint(0.0, 0.0, 0.0)
            light.SetDiffuseColor(1.0, 0.5, 0.5)
            light.SetIntensity(0.6)
            ren.AddLight(light)
            vol.GetProperty().SetSpecular(0.8)
            vol.GetProperty().SetSpecularPower(8.0)
        img = t.to_numpy(t.capture(win))
        ref = R.render(ren, vol, 0.4, placement="mapper",
                       vtk_integer_scaling=(variant == "uint8"))
        got.append((R.psnr(img, np.round(ref)), float(np.abs(img - ref).max())))
    check(got[0][0] >= threshold,
          "%s: vtkVDLSVolumeMapper %.2f dB (>= %d), largest difference %.0f; "
          "vtkGPUVolumeRayCastMapper %.2f dB (not asserted)"
          % (variant, got[0][0], threshold, got[0][1], got[1][0]))

if failures:
    print("\n".join(failures), file=sys.stderr)
    sys.exit(1)
print("TestReferenceRenderer passed")
