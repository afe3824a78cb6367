# SPDX-License-Identifier: BSD-3-Clause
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

Clipping planes and cropping (section 4, ~10 s): vtkGPUVolumeRayCastMapper against the same-d
reference on a smooth analytic volume, for one plane, three planes, a grazing plane, an
edge-on plane (parallel projection), the sub-volume crop, the fence crop and an arbitrary
region mask (composite: 40 dB, the PSNRs in section 4's comment); exact properties of the
reference in every blend mode and placement (a plane that keeps everything, one that keeps
nothing, an empty cropping box, the sub-volume crop equal to the clip by its box's six
planes); and the midpoint rule converging over clipped and cropped segments (measured
59.9, 70.6, 82.6 dB for h = 0.8 ... 0.1). VTK 9.2 places its clipping and cropping planes
up to half a voxel from their documented places (see section 4): the reference does not
imitate that.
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
# Measured 5 to 8 s for 128x128, 64^3, shaded, 1/16 voxel on an idle machine (the issue
# asked for ~30 s at most; 30 s was missed under a loaded suite). Speed is the benchmarks'
# business: this only guards against a pathological slowdown (a loop gone quadratic).
check(seconds[-1] < 300.0, "reference at 1/16 voxel took %.1f s (< 300 s: no pathological "
      "slowdown)" % seconds[-1])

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


# --- 4. Clipping planes and cropping -----------------------------------------------------
# vtkGPUVolumeRayCastMapper against the same-d reference on an analytic volume (blob_array:
# 32 x 28 x 36 float32, spacing (1, 1.3, 0.8), origin (3, -2, 5)), 96x96, SampleDistance
# 0.4, composite shaded (asserted: 40 dB) and maximum intensity (printed). Each case also
# checks that the reference without the clip or crop is below 40 dB (so the case tests
# something), and prints "vtk frame": the PSNR once the reference's planes are moved to
# where VTK 9.2 acts on them and its rays start on the clipping planes as VTK's do
# (vtk_frame). Measured (composite / vtk frame / unclipped; maximum / vtk frame):
#   one plane                 49.65 / 57.44 / 27.96;  51.36 / 56.64
#   three planes              46.04 / 51.57 / 26.03;  34.28 / 47.84
#   grazing plane             40.72 / 54.72 / 26.27;  54.15 / 57.77
#   edge-on plane (parallel)  58.43 / 58.43 / 27.25;  57.62 / 57.62
#   sub-volume crop           43.91 / 62.37 / 26.75;  33.97 / 61.48
#   fence crop                48.48 / 57.11 / 32.27;  53.85 / 56.81
#   crop flags 0x2a5c3b1      50.70 / 59.11 / 26.49;  47.64 / 58.40
# VTK DISAGREES (VTK 9.2, not the reference): its GPU mapper tests clipping and cropping at
# a point other than the sample it takes, as if the sample at index q of an axis with n
# voxels were at (q + 0.5) (n - 1) / n: its planes act up to half a voxel from their
# documented place (none at the volume's centre, half a voxel at the faces). The reference
# keeps the documented places (world planes; cropping planes in data coordinates), which
# the crop / six-plane identity below ties together; the gap between the two columns is
# VTK's displacement (the remaining "vtk frame" differences: silhouette pixels, and VTK's
# rays restarting on the plane). Where the cut shows much (the grazing plane, the
# sub-volume, maximum intensity) it costs the most: maximum intensity is 34 dB for three
# planes and the sub-volume, which is why it is printed, not asserted.
print("clipping planes and cropping (vtkGPUVolumeRayCastMapper, same-d reference, 0.4)")
CLIP_D = 0.4


def blob_array(shape):
    """A smooth analytic volume [k, j, i] in [0, 255]: a blob on a slow 3-D sinusoid, faded
    to 0 at the faces of the box (so that no silhouette of the box is bright)."""
    nz, ny, nx = shape
    z, y, x = np.meshgrid(np.linspace(-1, 1, nz), np.linspace(-1, 1, ny),
                          np.linspace(-1, 1, nx), indexing="ij")
    fade = (1 - x ** 8) * (1 - y ** 8) * (1 - z ** 8)
    v = fade * (0.6 * np.exp(-(x * x + 1.2 * y * y + 0.9 * z * z)) + 0.4 * (
        0.5 + 0.5 * np.sin(2.5 * x + 1.0) * np.cos(2.0 * y - 0.5) * np.sin(2.2 * z + 0.3)))
    return (255.0 * v / v.max()).astype(np.float32)


blob = phantoms.to_image(blob_array((36, 28, 32)), spacing=(1.0, 1.3, 0.8),
                         origin=(3.0, -2.0, 5.0))
blob_lo = np.array(blob.GetBounds()[0::2])
blob_size = np.array(blob.GetBounds()[1::2]) - blob_lo


def at(fx, fy, fz):
    """A point of the blob's bounds, by fractions of its extent on each axis."""
    return blob_lo + blob_size * np.array([fx, fy, fz])


def plane(origin, normal):
    p = vtk.vtkPlane()
    p.SetOrigin(*origin)
    p.SetNormal(*normal)
    return p


def set_planes(mapper, *planes):
    collection = vtk.vtkPlaneCollection()
    for p in planes:
        collection.AddItem(p)
    mapper.SetClippingPlanes(collection)


CROP_BOX = (0.2, 0.75, 0.15, 0.65, 0.3, 0.85)  # fractions: xmin, xmax, ymin, ymax, ...


def set_crop(mapper, flags, box=CROP_BOX):
    lo, hi = at(*box[0::2]), at(*box[1::2])
    mapper.CroppingOn()
    mapper.SetCroppingRegionPlanes(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])
    mapper.SetCroppingRegionFlags(flags)


def clip_scene(blend="composite", parallel=False):
    mapper = vtk.vtkGPUVolumeRayCastMapper()
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(CLIP_D)
    win, ren, vol = scenes.make_scene(mapper, blob, size=96, blend=blend,
                                      shade=(blend == "composite"), parallel=parallel)
    return win, ren, vol, mapper


def grazing(mapper, ren):
    # Through the volume, off its centre, nearly containing the view direction: the rays
    # near it meet it at grazing angles (perspective).
    cam = ren.GetActiveCamera()
    dop = np.array(cam.GetDirectionOfProjection())
    side = np.cross(dop, np.array(cam.GetViewUp()))
    set_planes(mapper, plane(at(0.4, 0.45, 0.55), side / np.linalg.norm(side) + 0.05 * dop))


def vtk_frame(scene):
    """The scene with its planes where VTK 9.2's GPU mapper puts them, and its rays started
    on the clipping planes as VTK starts them: VTK tests a sample at index q (n voxels on the
    axis) for clipping and cropping as if it were at (q + 0.5) (n - 1) / n."""
    s = (np.array(blob.GetDimensions(), dtype=np.float64) - 1) / np.array(blob.GetDimensions())
    scene.clip_planes = [(m * s, c + 0.5 * float(m @ s)) for m, c in scene.clip_planes]
    if scene.crop is not None:
        lo, hi, flags = scene.crop
        scene.crop = (lo / s - 0.5, hi / s - 0.5, flags)
    if scene.clip_planes:
        a, d, t_entry, t_exit, wpt = scene.rays()
        c_lo, c_hi = scene.clip_interval(a, d)
        t0, t1 = np.maximum(t_entry, c_lo), np.minimum(t_exit, c_hi)
        scene.rays = lambda: (a, d, t0, t1, wpt)
        scene.clip_planes = []
    return scene


# name, setup(mapper, renderer), parallel projection
CLIP_CASES = [
    ("one plane", lambda m, r: set_planes(m, plane(at(0.62, 0.5, 0.5), (-1.0, 0.3, 0.2))),
     False),
    ("three planes", lambda m, r: set_planes(
        m, plane(at(0.7, 0.5, 0.5), (-1.0, 0.2, 0.0)), plane(at(0.5, 0.3, 0.5), (0.1, 1.0, 0.3)),
        plane(at(0.5, 0.5, 0.75), (0.0, -0.2, -2.0))), False),
    ("grazing plane", grazing, False),
    ("edge-on plane (parallel)", lambda m, r: set_planes(m, plane(at(0.4, 0.45, 0.55), np.cross(
        r.GetActiveCamera().GetDirectionOfProjection(), r.GetActiveCamera().GetViewUp()))),
     True),
    ("sub-volume crop", lambda m, r: set_crop(m, 0x0002000), False),
    ("fence crop", lambda m, r: set_crop(m, 0x2ebfeba, box=(0.35, 0.6, 0.4, 0.7, 0.3, 0.55)),
     False),
    ("crop flags 0x2a5c3b1", lambda m, r: set_crop(
        m, 0x2a5c3b1, box=(-0.1, 0.6, 0.3, 1.2, 0.2, 0.7)), False),
]
for name, setup, parallel in CLIP_CASES:
    t0 = time.time()
    got = []
    for blend in ("composite", "maximum"):
        win, ren, vol, mapper = clip_scene(blend, parallel)
        setup(mapper, ren)
        img = t.to_numpy(t.capture(win))
        scene = R.Scene(ren, vol)
        ref = np.round(scene.render(CLIP_D, placement="mapper"))
        moved = np.round(vtk_frame(scene).render(CLIP_D, placement="mapper"))
        got.append((R.psnr(img, ref), R.psnr(img, moved)))
        if blend == "composite":  # negative control: the reference without the clip or crop
            scene = R.Scene(ren, vol)
            scene.clip_planes, scene.crop = [], None
            unclipped = R.psnr(img, np.round(scene.render(CLIP_D, placement="mapper")))
    check(got[0][0] >= 40.0 and unclipped < 40.0,
          "%s: composite %.2f dB (>= 40; vtk frame %.2f; unclipped reference %.2f < 40), "
          "maximum %.2f dB (vtk frame %.2f, not asserted) (%.1f s)"
          % (name, got[0][0], got[0][1], unclipped, got[1][0], got[1][1], time.time() - t0))

# Exact properties, in every blend mode and both placements (the reference alone): a plane
# that keeps everything changes nothing, one whose kept side misses the volume leaves the
# background, as does an empty cropping box (xmin > xmax, or zmin = zmax), and the
# sub-volume crop is the clip by the six planes of its box (measured: largest difference
# 2.5e-12 of 255).
t0 = time.time()
box_lo, box_hi = at(*CROP_BOX[0::2]), at(*CROP_BOX[1::2])
below = at(0.5, 0.5, 0.5) - np.array([0.0, 0.0, 100.0])
wrong = {"keep": [], "miss": [], "empty": [], "sub": []}
largest = 0.0
for blend in ("composite", "maximum", "minimum", "average", "additive"):
    win, ren, vol, mapper = clip_scene(blend)
    win.Render()
    bg = 255.0 * np.array(ren.GetBackground())
    for placement in ("mapper", "midpoint"):
        def ref():
            return R.render(ren, vol, CLIP_D, placement=placement)
        plain = ref()
        set_planes(mapper, plane(below, (0.1, 0.2, 1.0)))
        keep_all = ref()
        set_planes(mapper, plane(below, (-0.1, -0.2, -1.0)))
        keep_none = ref()
        set_planes(mapper, *[plane(box_lo, e) for e in np.eye(3)],
                   *[plane(box_hi, -e) for e in np.eye(3)])
        six_planes = ref()
        mapper.RemoveAllClippingPlanes()
        set_crop(mapper, 0x0002000)
        sub_volume = ref()
        mapper.SetCroppingRegionPlanes(box_hi[0], box_lo[0], box_lo[1], box_hi[1], box_lo[2],
                                       box_hi[2])
        empty_box = ref()
        mapper.SetCroppingRegionPlanes(box_lo[0], box_hi[0], box_lo[1], box_hi[1], box_lo[2],
                                       box_lo[2])
        flat_box = ref()  # zmin == zmax
        mapper.CroppingOff()
        label = "%s/%s" % (blend, placement)
        if not np.array_equal(keep_all, plain):
            wrong["keep"].append(label)
        if not (np.all(keep_none == bg) and not np.all(plain == bg)):
            wrong["miss"].append(label)
        if not (np.all(empty_box == bg) and np.all(flat_box == bg)):
            wrong["empty"].append(label)
        err = float(np.abs(sub_volume - six_planes).max())
        largest = max(largest, err)
        if not (err < 1e-9 and np.abs(sub_volume - plain).max() > 1.0):
            wrong["sub"].append(label)


def where(key):
    return "(5 blend modes x 2 placements)" + \
        ("" if not wrong[key] else "; wrong in " + " ".join(wrong[key]))


check(not wrong["keep"], "a plane that keeps everything gives exactly the unclipped image %s"
      % where("keep"))
check(not wrong["miss"], "a plane whose kept side misses the volume gives the background %s"
      % where("miss"))
check(not wrong["empty"], "an empty cropping box (xmin > xmax, zmin = zmax) gives the "
      "background %s" % where("empty"))
check(not wrong["sub"], "the sub-volume crop is the clip by the six planes of its box, largest "
      "difference %.1e < 1e-9 %s (%.1f s)" % (largest, where("sub"), time.time() - t0))
# VTK agrees on the two empty cases.
win, ren, vol, mapper = clip_scene()
bg = np.round(255.0 * np.array(ren.GetBackground()))
set_planes(mapper, plane(below, (-0.1, -0.2, -1.0)))
check(np.all(t.to_numpy(t.capture(win)) == bg),
      "vtkGPUVolumeRayCastMapper: a plane whose kept side misses the volume leaves the "
      "background")
mapper.RemoveAllClippingPlanes()
set_crop(mapper, 0x0002000)
mapper.SetCroppingRegionPlanes(box_hi[0], box_lo[0], box_lo[1], box_hi[1], box_lo[2],
                               box_hi[2])
check(np.all(t.to_numpy(t.capture(win)) == bg),
      "vtkGPUVolumeRayCastMapper: an empty cropping box leaves the background")

# The midpoint rule over clipped segments and cropped pieces converges.
win, ren, vol, mapper = clip_scene()
set_planes(mapper, plane(at(0.62, 0.5, 0.5), (-1.0, 0.3, 0.2)))
set_crop(mapper, 0x2a5c3b1, box=(-0.1, 0.6, 0.3, 1.2, 0.2, 0.7))
win.Render()
_, steps, _ = R.convergence(ren, vol, [0.8, 0.4, 0.2, 0.1])
check(all(b > a for a, b in zip(steps, steps[1:])) and steps[-1] > 70.0,
      "clipped and cropped midpoint rule converges (%s dB)" % ", ".join("%.2f" % x for x in steps))

if failures:
    print("\n".join(failures), file=sys.stderr)
    sys.exit(1)
print("TestReferenceRenderer passed")
