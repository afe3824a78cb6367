# SPDX-License-Identifier: BSD-3-Clause
"""vtkVDLSVolumeMapper at the extremes: scale, far origins, anisotropy, slabs, tiny sample
distances, non-finite scalars, degenerate transfer functions, windows and cameras, rays
along faces and through corners, and volumes beyond the 3D texture limit (partitions). Each check prints
what it measured; the thresholds are measurements on this machine (Mesa llvmpipe, VTK 9.2)
with the margin stated beside them.

References come from Testing/Python/vdls_reference.py (CPU, float64): "same-d" places the
samples as the mapper does at the mapper's sample distance (everything but quadrature error
is compared), "fine" is the midpoint rule at a small step (what the image should converge
to). Volumes are float32 unless the check is about another type, with transfer functions
over a fixed range (scenes.ct_transfer_functions(0, 255)) so that non-finite voxels cannot
move them. Besides the issue's list: gradient opacity under scaling and mirroring, and data
values scaled by 1e-30 .. 1e30.

Checks marked MAPPER BUG below fail with the mapper at commit 9c7f72e (each comment says
why); they are left in so that they pass once the mapper is fixed.
"""

import sys
import time

import numpy as np
import vtk
from scipy import ndimage
from vtkmodules.vtkRenderingOpenGL2 import vtkTextureObject

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

START = time.time()
failures = []


def check(ok, message):
    print(("  ok      " if ok else "  FAILED  ") + message)
    if not ok:
        failures.append(message)


def scene(arr, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), d=0.5, unit=1.0, size=96,
          mapper_class=vdls.vtkVDLSVolumeMapper, shade=True, blend="composite"):
    """(window, renderer, volume, mapper): scenes.make_scene's camera (reset on the volume,
    azimuth 35, elevation 25), AutoAdjustSampleDistances off, SampleDistance d and
    ScalarOpacityUnitDistance unit (world units), the CT transfer functions over [0, 255]."""
    mapper = mapper_class()
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(d)
    image = phantoms.to_image(arr, spacing=spacing, origin=origin)
    win, ren, vol = scenes.make_scene(mapper, image, size=size, shade=shade, blend=blend)
    prop = vol.GetProperty()
    prop.SetScalarOpacityUnitDistance(unit)
    if blend == "composite":
        color, opacity = scenes.ct_transfer_functions(0.0, 255.0)
        prop.SetColor(color)
        prop.SetScalarOpacity(opacity)
    return win, ren, vol, mapper


def shot(win):
    return t.to_numpy(t.capture(win))


def background_of(win, vol):
    vol.VisibilityOff()
    bg = shot(win)
    vol.VisibilityOn()
    return bg


def same_d(ren, vol, mapper):
    return R.render(ren, vol, mapper.GetSampleDistance(), placement="mapper")


def box_mask(ren, vol, dilate=1):
    """Pixels whose rays meet the (padded) index box, grown by `dilate` pixels."""
    sc = R.Scene(ren, vol)
    _, _, t0, t1, _ = sc.rays()
    hit = (t1 >= t0).reshape(sc.height, sc.width)
    return ndimage.binary_dilation(hit, iterations=dilate) if dilate else hit


def voxel_footprint(ren, vol, ijk, radius, pad=1):
    """Pixel mask of the projection of the index cube ijk +- radius (bounding rectangle,
    padded by `pad` pixels)."""
    sc = R.Scene(ren, vol)
    to_clip = np.linalg.inv(sc.clip_to_index)
    xs, ys = [], []
    for c in range(8):
        p = np.array([ijk[a] + (radius if (c >> a) & 1 else -radius) for a in range(3)] + [1.0])
        q = to_clip @ p
        xs.append((q[0] / q[3] + 1) * 0.5 * sc.width - 0.5)
        ys.append((q[1] / q[3] + 1) * 0.5 * sc.height - 0.5)
    mask = np.zeros((sc.height, sc.width), dtype=bool)
    x0, x1 = int(np.floor(min(xs))) - pad, int(np.ceil(max(xs))) + pad
    y0, y1 = int(np.floor(min(ys))) - pad, int(np.ceil(max(ys))) + pad
    mask[max(y0, 0):max(y1 + 1, 0), max(x0, 0):max(x1 + 1, 0)] = True
    return mask


head = phantoms.ct_head_array((32, 32, 32)).astype(np.float32)

# --- Scale invariance ------------------------------------------------------------------
# The same voxels at spacing s, with SampleDistance 0.5 s and unit distance s, camera reset:
# the image must not depend on s. Measured: 21.1, 89.5, 87.8, 87.8 dB at 1e-6, 1e-3, 1e3,
# 1e6 (85.6 dB at 1e-6 before the mapper's near-plane change of 557af86; elsewhere a few
# pixels one level apart: float rounding). Threshold 40 dB (the issue's).
# MAPPER BUG (fails at 1e-6): every ray starts at depth near + max(0.001 (far - near),
# 1000 FLT_EPSILON); at spacing 1e-6 the clipping range is (5.1e-5, 1.7e-4), so the absolute
# floor 1.19e-4 puts the start at 99.4% of the range, behind most of the volume (SpaceLeaping
# off: 33.1 dB). VTK's own mapper, whose offset applies only with the eye inside: 85.6 dB.
print("scale invariance (32^3 head, shaded, SampleDistance 0.5 voxel)")
win, ren, vol, mapper = scene(head)
base = shot(win)
for s in (1e-6, 1e-3, 1e3, 1e6):
    win, ren, vol, mapper = scene(head, spacing=(s, s, s), d=0.5 * s, unit=s)
    p = R.psnr(shot(win), base)
    check(p >= 40.0, "spacing %g: PSNR %.2f dB against spacing 1 (>= 40)" % (s, p))

# --- Far origins -----------------------------------------------------------------------
# Measured: inf (identical images) for VDLS at 1e5, 1e6, 1e7. vtkGPUVolumeRayCastMapper,
# not asserted: 58.7, 38.9, 30.3 dB. Threshold 40 dB (the issue's).
print("far origins (camera reset on the volume)")
vtk_base = shot(scene(head, mapper_class=vtk.vtkGPUVolumeRayCastMapper)[0])
for o in (1e5, 1e6, 1e7):
    p = R.psnr(shot(scene(head, origin=(o, o, o))[0]), base)
    pv = R.psnr(shot(scene(head, origin=(o, o, o),
                           mapper_class=vtk.vtkGPUVolumeRayCastMapper)[0]), vtk_base)
    check(p >= 40.0, "origin %g: PSNR %.2f dB against the origin (>= 40); "
          "vtkGPUVolumeRayCastMapper gives %.2f dB (not asserted)" % (o, p, pv))

# --- Gradient opacity under scale and mirroring ---------------------------------------
# The same world-space field must give the same image however it is described. Gradient
# opacity (G: 0 at |g| = 0 to 1 at 60 per voxel) on the shaded head: spacing s (as above),
# the vtkVolume scaled by s instead (spacing 1), both with SampleDistance 0.5 s and unit
# distance s; and an axis mirrored: the array flipped in j with spacing -1.3 and the origin
# moved, against spacing +1.3, with space leaping (the default) and without. Measured:
# spacing s: 92.6 / 92.6 dB (s = 1e-3, 1e3); vtkVolume scale s: 35.4 / 22.9 dB; mirrored:
# 26.2 dB with space leaping, 89.5 dB without, 25.2 dB with gradient opacity (leaping off).
# Threshold 40 dB. The reference (gradient per mean |spacing| in the image's physical
# space, VTK's convention) is invariant in all of these (> 290 dB).
# MAPPER BUG 1 (fails: vtkVolume scale, mirrored with gradient opacity): the gradient
# opacity argument is |gradient in view space| (through the vtkVolume matrix) times the
# mean of the *signed* input spacings, so a vtkVolume scale and a negative spacing change it.
# MAPPER BUG 2 (fails: mirrored with space leaping): the space-leaping hull takes front and
# back faces by face culling, which a negative determinant of index -> clip swaps.
print("gradient opacity under scale and mirroring")


def gradient_opacity(vol):
    g = vtk.vtkPiecewiseFunction()
    g.AddPoint(0.0, 0.0)
    g.AddPoint(60.0, 1.0)
    vol.GetProperty().SetGradientOpacity(g)


def go_scene(spacing_scale=1.0, volume_scale=1.0):
    s = spacing_scale * volume_scale
    win, ren, vol, mapper = scene(head, spacing=(spacing_scale,) * 3, d=0.5 * s, unit=s)
    vol.SetScale(volume_scale, volume_scale, volume_scale)
    ren.ResetCamera()
    ren.GetActiveCamera().Azimuth(35)
    ren.GetActiveCamera().Elevation(25)
    ren.ResetCameraClippingRange()
    gradient_opacity(vol)
    return shot(win)


go_base = go_scene()
for s in (1e-3, 1e3):
    p_spacing = R.psnr(go_scene(spacing_scale=s), go_base)
    p_volume = R.psnr(go_scene(volume_scale=s), go_base)
    check(p_spacing >= 40.0, "gradient opacity, spacing %g: PSNR %.2f dB (>= 40)" % (s, p_spacing))
    check(p_volume >= 40.0,
          "gradient opacity, vtkVolume scale %g: PSNR %.2f dB (>= 40)" % (s, p_volume))
for with_go, leaping in ((False, True), (False, False), (True, False)):
    shots = []
    for arr, sy, oy in ((head, 1.3, -2.0), (np.ascontiguousarray(head[:, ::-1, :]), -1.3,
                                            -2.0 + 31 * 1.3)):
        win, ren, vol, mapper = scene(arr, spacing=(1.0, sy, 0.8), origin=(3.0, oy, 5.0))
        mapper.SetSpaceLeaping(leaping)
        if with_go:
            gradient_opacity(vol)
        shots.append(shot(win))
    p = R.psnr(shots[0], shots[1])
    check(p >= 40.0, "mirrored j axis (spacing -1.3 vs +1.3), gradient opacity %s, space "
          "leaping %s: PSNR %.2f dB (>= 40)" % ("on" if with_go else "off",
                                                "on" if leaping else "off", p))

# --- Data scale ------------------------------------------------------------------------
# The head's values times 10^e (float32), transfer functions scaled alike: the same image.
# Measured unshaded: identical images at every scale. Shaded: inf for 1e-17 .. 1e17 (probed
# while writing this), 37.6 dB at 1e-20, 20.5 dB at 1e-30, 1e20 and 1e30. Threshold 40 dB.
# MAPPER BUG (fails, shaded): the shader's gradient is in data units per world unit, and
# length() of it in float32 overflows (|g| > ~1e19) or underflows (|g| < ~1e-19), which
# leaves only the ambient term.
print("data scale (values and transfer functions times 1e-30 .. 1e30)")


def scaled_scene(factor, shade):
    win, ren, vol, mapper = scene((head * np.float32(factor)).astype(np.float32), size=64,
                                  shade=shade)
    color, opacity = scenes.ct_transfer_functions(0.0, 255.0 * factor)
    vol.GetProperty().SetColor(color)
    vol.GetProperty().SetScalarOpacity(opacity)
    return shot(win)


for shade in (False, True):
    unit_image = scaled_scene(1.0, shade)
    for factor in (1e-30, 1e-20, 1e20, 1e30):
        p = R.psnr(scaled_scene(factor, shade), unit_image)
        check(p >= 40.0, "values x %g, shade %s: PSNR %.2f dB against x 1 (>= 40)"
              % (factor, "on" if shade else "off", p))

# --- Anisotropic spacing 1:1:25 --------------------------------------------------------
# 32x32x8 voxels at spacing (1, 1, 25), shaded (the gradient goes through the inverse
# transpose of a very anisotropic matrix). Measured 64.6 dB against same-d and 48.4 dB
# against the fine reference (0.1); the latter is the mapper's quadrature error at 0.5
# (same-d vs fine 48.5 dB). Thresholds ~5 dB below. vtkGPUVolumeRayCastMapper, measured
# while writing this: 54.3 / 47.7 dB.
print("anisotropic spacing 1:1:25")
aniso = phantoms.ct_head_array((8, 32, 32)).astype(np.float32)
win, ren, vol, mapper = scene(aniso, spacing=(1.0, 1.0, 25.0))
img = shot(win)
p_same = R.psnr(img, np.round(same_d(ren, vol, mapper)))
p_fine = R.psnr(img, np.round(R.render(ren, vol, 0.1)))
check(p_same >= 59.0, "PSNR %.2f dB against the same-d reference (>= 59)" % p_same)
check(p_fine >= 43.0, "PSNR %.2f dB against the fine reference (>= 43)" % p_fine)

# --- One- and two-voxel slabs ----------------------------------------------------------
# 32x32x1 (the box is padded to +-0.5 voxel) and 32x32x2. Measured 63.8 / 63.5 dB against
# same-d, 45.1 / 44.7 dB against the fine reference (0.01; quadrature at 0.5 on a slab one
# voxel thick), 600 / 605 pixels drawn. Thresholds ~5 dB below. Nothing outside the box's
# projection (grown by one pixel) may differ from the background. vtkGPUVolumeRayCastMapper
# against same-d, not asserted: 37.7 / 58.5 dB.
print("one- and two-voxel slabs")
for k in (1, 2):
    slab = np.ascontiguousarray(head[14:14 + k])
    win, ren, vol, mapper = scene(slab)
    img = shot(win)
    bg = background_of(win, vol)
    outside = ~box_mask(ren, vol)
    stray = int(np.sum(np.any(img[outside] != bg[outside], axis=1)))
    drawn = int(np.sum(np.any(img != bg, axis=2)))
    p_same = R.psnr(img, np.round(same_d(ren, vol, mapper)))
    p_fine = R.psnr(img, np.round(R.render(ren, vol, 0.01)))
    theirs = shot(scene(slab, mapper_class=vtk.vtkGPUVolumeRayCastMapper)[0])
    p_vtk = R.psnr(theirs, np.round(same_d(ren, vol, mapper)))
    check(stray == 0 and drawn > 100,
          "%d voxel: %d pixels drawn, %d outside the slab's projection (0)" % (k, drawn, stray))
    check(p_same >= 58.0 and p_fine >= 39.0,
          "%d voxel: PSNR %.2f dB against same-d (>= 58), %.2f dB against fine (>= 39); "
          "vtkGPUVolumeRayCastMapper %.2f dB against same-d (not asserted)"
          % (k, p_same, p_fine, p_vtk))

# --- Tiny sample distance --------------------------------------------------------------
# 0.01 voxel on the 32^3 head, 64x64: 4355 layers in 273 passes. Measured: 60.2 dB against
# the fine reference (midpoint 0.05, itself 70.6 dB from the same-d reference at 0.01), and
# 37.6 dB against the mapper's 0.5-voxel image, which is the 0.5 image's own quadrature
# error (0.5 image vs fine reference: 37.6 dB). Thresholds ~5 dB below (55, 33). Layers:
# with space leaping off, the largest floor(L / d) over the rays, from the reference's ray
# geometry, within 1% (measured: equal); with space leaping (the default) the rays are
# clipped to the visible boxes, fewer layers (measured 3301), the same sample lattice, so
# the same image (measured: PSNR against leaping off printed; threshold 55).
print("tiny sample distance (0.01 voxel)")
win, ren, vol, mapper = scene(head, d=0.01, size=64)
mapper.SpaceLeapingOff()
tiny = shot(win)
layers = mapper.GetNumberOfLayersLastRender()
passes = mapper.GetNumberOfPassesLastRender()
mapper.SpaceLeapingOn()
tiny_leaping = shot(win)
layers_leaping = mapper.GetNumberOfLayersLastRender()
sc = R.Scene(ren, vol)
_, _, t0, t1, wpt = sc.rays()
expected = int(np.max(np.floor(np.where(t1 >= t0, (t1 - t0) * wpt, 0.0) / 0.01)))
fine = R.render(ren, vol, 0.05)
coarse = shot(scene(head, d=0.5, size=64)[0])
p_fine = R.psnr(tiny, np.round(fine))
p_coarse = R.psnr(tiny, coarse)
p_leap = R.psnr(tiny_leaping, tiny)
check(abs(layers - expected) <= 0.01 * expected and layers >= 3000,
      "space leaping off: GetNumberOfLayersLastRender() = %d, expected %d (>= 3000), %d passes"
      % (layers, expected, passes))
check(1000 <= layers_leaping <= layers and p_leap >= 55.0,
      "space leaping on: %d layers (1000 .. %d), PSNR %.2f dB against leaping off (>= 55)"
      % (layers_leaping, layers, p_leap))
check(p_fine >= 55.0, "PSNR %.2f dB against the fine reference (>= 55)" % p_fine)
check(p_coarse >= 33.0, "PSNR %.2f dB against the 0.5-voxel image (>= 33; the 0.5 image "
      "is %.2f dB from the fine reference)" % (p_coarse, R.psnr(coarse, np.round(fine))))

# --- NaN and +-Inf scalars -------------------------------------------------------------
# NaN in the air next to the skin, +Inf in the air on the other side, -Inf in the brain.
# Each poisons only the samples in its 8 cells (skipped: transparent), and shading reaches
# one voxel further (central differences), so the image may differ from the clean one only
# within the projections of the cubes voxel +- 2 (grown by one pixel). The image must also
# match the reference (non-finite samples skipped): measured 56 pixels changed (all inside),
# largest change 32 levels, 60.6 dB against same-d, threshold 55. A block of NaN (all
# voxels with i >= 20, through the head): measured 61.0 dB against same-d, threshold 55;
# its pixels whose rays meet no finite cell (1379) must be the background exactly.
print("NaN and +-Inf scalars")
win0, ren0, vol0, _ = scene(head)
clean = shot(win0)
poisoned = head.copy()
spots = {"NaN": (2, 16, 16), "+Inf": (29, 14, 16), "-Inf": (16, 20, 16)}  # (i, j, k)
for (name, (i, j, k)), value in zip(spots.items(), (np.nan, np.inf, -np.inf)):
    poisoned[k, j, i] = value
win, ren, vol, mapper = scene(poisoned)
img = shot(win)
allowed = np.zeros(img.shape[:2], dtype=bool)
for ijk in spots.values():
    allowed |= voxel_footprint(ren, vol, ijk, 2.0)
changed = np.any(img != clean, axis=2)
p_same = R.psnr(img, np.round(same_d(ren, vol, mapper)))
check(int(np.sum(changed & ~allowed)) == 0,
      "%d pixels changed, %d of them outside the non-finite voxels' neighbourhoods (0); "
      "largest change %.0f" % (changed.sum(), np.sum(changed & ~allowed),
                               np.abs(img - clean).max()))
check(p_same >= 55.0, "PSNR %.2f dB against the reference, non-finite skipped (>= 55)"
      % p_same)
block = head.copy()
block[:, :, 20:] = np.nan
win, ren, vol, mapper = scene(block)
img = shot(win)
bg = background_of(win, vol)
p_same = R.psnr(img, np.round(same_d(ren, vol, mapper)))
# Rays that meet no finite cell: every cell from i = 19 on has a NaN corner, so rays that
# miss the box of voxels i <= 19 (grown by a pixel) see only NaN and must show background.
finite_part = phantoms.to_image(np.ascontiguousarray(head[:, :, :20]))
vol_finite = vtk.vtkVolume()
probe = vdls.vtkVDLSVolumeMapper()
probe.SetInputData(finite_part)
vol_finite.SetMapper(probe)
vol_finite.SetProperty(vol.GetProperty())
only_nan = ~box_mask(ren, vol_finite) & box_mask(ren, vol, dilate=0)
bad = int(np.sum(np.any(img[only_nan] != bg[only_nan], axis=1)))
check(p_same >= 55.0 and bad == 0,
      "NaN block: PSNR %.2f dB against the reference (>= 55); %d of %d NaN-only pixels "
      "not background (0)" % (p_same, bad, only_nan.sum()))

# --- Transfer functions ----------------------------------------------------------------
print("degenerate transfer functions")
win, ren, vol, mapper = scene(head)
opacity = vol.GetProperty().GetScalarOpacity()
opacity.RemoveAllPoints()
opacity.AddPoint(0.0, 0.0)
opacity.AddPoint(255.0, 0.0)
img = shot(win)
bg = background_of(win, vol)
check(np.array_equal(img, bg), "all-transparent: largest difference from the background "
      "%.0f (0), %d samples" % (np.abs(img - bg).max(), mapper.GetNumberOfSamplesLastRender()))
# A binary step at 150, as two nodes 0.01 apart and as one node of sharpness 1. Measured
# against same-d: 67.5 / 76.0 dB (unshaded / shaded) for the two nodes, 62.7 / 63.8 dB for
# sharpness 1 (the reference evaluates that one through a dense table). Threshold 57. The
# fine reference is far (25.7 dB for the hard step): a step needs a small sample distance
# in any ray caster; printed, not asserted.
for label, nodes in (("two nodes", ((0, 0, 0.5, 0), (149.99, 0, 0.5, 0), (150, 1, 0.5, 0),
                                    (255, 1, 0.5, 0))),
                     ("sharpness 1", ((0, 0, 0.5, 0), (150, 1, 0.5, 1.0), (255, 1, 0.5, 0)))):
    for shade in (False, True):
        win, ren, vol, mapper = scene(head, shade=shade)
        opacity = vol.GetProperty().GetScalarOpacity()
        opacity.RemoveAllPoints()
        for x, y, mid, sharp in nodes:
            opacity.AddPoint(x, y, mid, sharp)
        img = shot(win)
        bg = background_of(win, vol)
        cover = float(np.mean(np.any(img != bg, axis=2)))
        p_same = R.psnr(img, np.round(same_d(ren, vol, mapper)))
        check(p_same >= 57.0 and cover > 0.1,
              "step (%s, shade %d): PSNR %.2f dB against same-d (>= 57), %.0f%% of the window "
              "drawn" % (label, shade, p_same, 100 * cover))

# --- Windows ---------------------------------------------------------------------------
# 1x1: the single ray equals the reference within 2 levels (measured 0.2). 1000x20 and
# 20x1000: measured 77.3 dB against same-d (mostly background), threshold 70.
print("windows")
for size in ((1, 1), (1000, 20), (20, 1000)):
    win, ren, vol, mapper = scene(head)
    win.SetSize(*size)
    ren.ResetCamera()
    ren.GetActiveCamera().Azimuth(35)
    ren.GetActiveCamera().Elevation(25)
    ren.ResetCameraClippingRange()
    img = shot(win)
    ref = same_d(ren, vol, mapper)
    worst = float(np.abs(img - ref).max())
    p = R.psnr(img, np.round(ref))
    ok = img.shape[:2] == (size[1], size[0]) and mapper.GetNumberOfSamplesLastRender() > 0
    if size == (1, 1):
        check(ok and worst <= 2.0, "1x1: pixel %s, reference %s" % (img[0, 0], ref[0, 0].round(1)))
    else:
        check(ok and p >= 70.0, "%dx%d: PSNR %.2f dB against same-d (>= 70), largest "
              "difference %.1f" % (size + (p, worst)))

# --- Cameras ---------------------------------------------------------------------------
# Box [0, 31]^3, 64x64. On a face: the eye exactly in the plane z = 31 (and x = 0) looking
# in; near plane = the front face (clipping range set so that near = 49 exactly); near
# plane inside the volume; eye inside (reset near plane, and near = 1e-3). Measured against
# same-d: 53.2, 53.4, 56.2, 55.8, 52.9, 51.3 dB; thresholds ~5 dB below the lowest of each
# kind (47 with the eye in the volume, 51 otherwise), largest difference <= 8 levels
# (measured 1.5 to 3.8). With the eye inside, the mapper's first sample one step past the near
# plane is a visible quadrature error (the fine reference is 26 to 29 dB away at 0.5 voxel;
# 36 dB at 0.25, 47 dB at 0.125): printed for the first case, not asserted.
print("cameras")
for label, pos, focal, near, angle, threshold in (
        ("eye on face z=31", (15.5, 15.5, 31.0), (15.5, 15.5, 0.0), None, 60, 47),
        ("eye on face x=0", (0.0, 12.0, 17.0), (31.0, 15.5, 15.5), None, 60, 47),
        ("near plane = front face", (15.5, 15.5, 80.0), (15.5, 15.5, 0.0), 49.0, 30, 51),
        ("near plane inside", (15.5, 15.5, 80.0), (15.5, 15.5, 0.0), 60.0, 30, 51),
        ("eye inside", (14.0, 16.0, 17.0), (40.0, 20.0, 10.0), None, 60, 47),
        ("eye inside, near 1e-3", (14.0, 16.0, 17.0), (40.0, 20.0, 10.0), 1e-3, 60, 47)):
    win, ren, vol, mapper = scene(head, size=64)
    cam = ren.GetActiveCamera()
    cam.SetPosition(*pos)
    cam.SetFocalPoint(*focal)
    cam.SetViewUp(0.0, 1.0, 0.0)
    cam.SetViewAngle(angle)
    ren.ResetCameraClippingRange()
    if near is not None:
        cam.SetClippingRange(near, cam.GetClippingRange()[1])
    img = shot(win)
    ref = same_d(ren, vol, mapper)
    p = R.psnr(img, np.round(ref))
    worst = float(np.abs(img - ref).max())
    extra = ""
    if label == "eye on face z=31":
        extra = "; fine reference %.2f dB (not asserted)" % R.psnr(
            img, np.round(R.render(ren, vol, 0.05)))
    check(p >= threshold and worst <= 8.0 and mapper.GetNumberOfSamplesLastRender() > 0,
          "%s: PSNR %.2f dB against same-d (>= %d), largest difference %.1f (<= 8)%s"
          % (label, p, threshold, worst, extra))

# --- Rays along faces, edges and through corners ---------------------------------------
# A smooth field that is dense up to the faces. Axis-aligned parallel projection, 64x64,
# 0.5 voxel per pixel, pixel centres exactly on the planes x = 0, 31 and y = 0, 31: those
# rays run inside a face (and along an edge at the corners of the square). A ray exactly in
# the plane of a face is a tie between "inside" (the reference's closed box: the face's
# integral) and "outside" (background); the mapper rasterizes the proxy's back face with
# GL's fill convention, which includes the bottom/left edges and excludes the top/right
# ones, so either is accepted there (within 3 levels), and the count of each is printed.
# Measured: 252 such rays, 127 inside (x = 0 and y = 0), 125 background (x = 31, y = 31).
# All other pixels: PSNR against same-d, measured 54.3 / 54.3 dB (unshaded / shaded),
# threshold 48. Then a diagonal view, odd window, whose centre ray runs exactly through the
# corners (31, 31, 31) and (0, 0, 0), perspective and parallel: measured 54.1 / 56.6 dB
# against same-d, threshold 49, and the centre pixel within 2 levels of the reference
# (measured 0.5).
print("rays along faces and through corners")
zz, yy, xx = np.meshgrid(np.arange(32.0), np.arange(32.0), np.arange(32.0), indexing="ij")
smooth = (0.5 + 0.25 * np.sin(xx / 5.0) * np.cos(yy / 7.0) + 0.2 * (zz / 31.0 - 0.5))
smooth = smooth.astype(np.float32)


def smooth_scene(size, shade):
    win, ren, vol, mapper = scene(smooth, size=size, shade=shade)
    prop = vol.GetProperty()
    color = prop.GetRGBTransferFunction(0)
    color.RemoveAllPoints()
    color.AddRGBPoint(0.0, 0.1, 0.2, 1.0)
    color.AddRGBPoint(1.0, 1.0, 0.8, 0.2)
    opacity = prop.GetScalarOpacity(0)
    opacity.RemoveAllPoints()
    opacity.AddPoint(0.0, 0.0)
    opacity.AddPoint(1.0, 0.15)
    return win, ren, vol, mapper


for shade in (False, True):
    win, ren, vol, mapper = smooth_scene(64, shade)
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    cam.SetPosition(15.25, 15.25, 100.0)
    cam.SetFocalPoint(15.25, 15.25, 15.5)
    cam.SetViewUp(0.0, 1.0, 0.0)
    cam.SetParallelScale(16.0)
    ren.ResetCameraClippingRange()
    img = shot(win)
    bg = background_of(win, vol)
    ref = same_d(ren, vol, mapper)
    sc = R.Scene(ren, vol)
    a, d, _, _, _ = sc.rays()
    scale = np.linalg.norm(d, axis=1)[:, None]
    along = (np.abs(d) <= 1e-9 * scale) & ((np.abs(a - sc.box_lo) <= 1e-6) |
                                           (np.abs(a - sc.box_hi) <= 1e-6))
    tie = np.any(along, axis=1).reshape(sc.height, sc.width)
    as_inside = np.all(np.abs(img - ref) <= 3.0, axis=2) & tie
    as_outside = np.all(np.abs(img - bg) <= 3.0, axis=2) & tie & ~as_inside
    neither = int(tie.sum() - as_inside.sum() - as_outside.sum())
    on_hi = np.any(along & (np.abs(a - sc.box_hi) <= 1e-6), axis=1).reshape(tie.shape)
    print("  rays in a face plane: on the low faces %d inside / %d background, on the high "
          "faces %d inside / %d background" % (np.sum(as_inside & ~on_hi),
                                               np.sum(as_outside & ~on_hi),
                                               np.sum(as_inside & on_hi),
                                               np.sum(as_outside & on_hi)))
    rest = ~tie
    p = R.psnr(img[rest], np.round(ref[rest]))
    worst = float(np.abs(img[rest] - ref[rest]).max())
    check(bool(np.isfinite(img).all()) and neither == 0,
          "axis-aligned parallel, shade %d: %d rays in a face plane: %d integrated as inside, "
          "%d background, %d neither (0)" % (shade, tie.sum(), as_inside.sum(),
                                              as_outside.sum(), neither))
    check(p >= 48.0, "axis-aligned parallel, shade %d: other pixels PSNR %.2f dB against "
          "same-d (>= 48), largest difference %.1f" % (shade, p, worst))

for projection in ("perspective", "parallel"):
    win, ren, vol, mapper = smooth_scene(65, False)
    cam = ren.GetActiveCamera()
    cam.SetPosition(60.0, 60.0, 60.0)
    cam.SetFocalPoint(15.5, 15.5, 15.5)
    cam.SetViewUp(0.0, 0.0, 1.0)
    if projection == "parallel":
        cam.ParallelProjectionOn()
        cam.SetParallelScale(30.0)
    ren.ResetCameraClippingRange()
    img = shot(win)
    ref = same_d(ren, vol, mapper)
    p = R.psnr(img, np.round(ref))
    centre = float(np.abs(img[32, 32] - ref[32, 32]).max())
    check(p >= 49.0 and centre <= 2.0,
          "corner-to-corner centre ray, %s: PSNR %.2f dB against same-d (>= 49), centre "
          "pixel %s vs %s" % (projection, p, img[32, 32], ref[32, 32].round(1)))

# --- Beyond the 3D texture limit -------------------------------------------------------
# 1 x 1 x (limit + 1) and (limit + 1) x 1 x 1 8-bit voxels: drawn by 2 partitions, no
# error (their pictures against references: TestVDLSPartitions); 1 x 1 x limit is one
# texture.
print("3D texture limit")
win, ren, vol, mapper = scene(head, size=48)
win.Render()
limit = vtkTextureObject.GetMaximumTextureSize3D(win)
errors = []


@vtk.calldata_type(vtk.VTK_STRING)
def on_error(obj, event, message):
    errors.append(message)


mapper.AddObserver("ErrorEvent", on_error)
for dims, parts in (((1, 1, limit + 1), 2), ((limit + 1, 1, 1), 2), ((1, 1, limit), 1)):
    del errors[:]
    arr = np.full(dims[::-1], 200, dtype=np.uint8)
    mapper.SetInputData(phantoms.to_image(arr))
    ren.ResetCamera()
    img = shot(win)
    bg = background_of(win, vol)
    samples = mapper.GetNumberOfSamplesLastRender()
    got = mapper.GetNumberOfPartitionsLastRender()
    check(not errors and samples > 0 and got == parts and not np.array_equal(img, bg),
          "%dx%dx%d (limit %d): %d partitions (%d), %d errors, %d samples, drawn: %s"
          % (dims + (limit, got, parts, len(errors), samples, not np.array_equal(img, bg))))

print("%.1f s" % (time.time() - START))
if failures:
    print("\n".join(failures), file=sys.stderr)
    sys.exit(1)
print("TestVDLSExtremes passed")
