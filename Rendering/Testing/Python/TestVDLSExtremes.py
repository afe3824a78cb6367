"""vtkVDLSVolumeMapper at the extremes: scale, far origins, anisotropy, slabs, tiny sample
distances, non-finite scalars, degenerate transfer functions, windows and cameras, rays
along faces and through corners, and volumes beyond the 3D texture limit. Each check prints
what it measured; the thresholds are measurements on this machine (Mesa llvmpipe, VTK 9.2)
with the margin stated beside them.

References come from Testing/Python/vdls_reference.py (CPU, float64): "same-d" places the
samples as the mapper does at the mapper's sample distance (everything but quadrature error
is compared), "fine" is the midpoint rule at a small step (what the image should converge
to). Volumes are float32 unless the check is about another type, with transfer functions
over a fixed range (scenes.ct_transfer_functions(0, 255)) so that non-finite voxels cannot
move them.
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
# the image must not depend on s. Measured: inf at 1e3 and 1e6, 89.5 dB at 1e-3, 92.6 dB
# at 1e-6 (float rounding). Threshold 40 dB (the issue's).
print("scale invariance (32^3 head, shaded, SampleDistance 0.5 voxel)")
win, ren, vol, mapper = scene(head)
base = shot(win)
for s in (1e-6, 1e-3, 1e3, 1e6):
    win, ren, vol, mapper = scene(head, spacing=(s, s, s), d=0.5 * s, unit=s)
    p = R.psnr(shot(win), base)
    check(p >= 40.0, "spacing %g: PSNR %.2f dB against spacing 1 (>= 40)" % (s, p))

# --- Far origins -----------------------------------------------------------------------
# Measured: inf (identical) for VDLS at 1e5, 1e6, 1e7. vtkGPUVolumeRayCastMapper, not
# asserted: 59.3, 39.2, 30.3 dB.
print("far origins (camera reset on the volume)")
vtk_base = shot(scene(head, mapper_class=vtk.vtkGPUVolumeRayCastMapper)[0])
for o in (1e5, 1e6, 1e7):
    p = R.psnr(shot(scene(head, origin=(o, o, o))[0]), base)
    pv = R.psnr(shot(scene(head, origin=(o, o, o),
                           mapper_class=vtk.vtkGPUVolumeRayCastMapper)[0]), vtk_base)
    check(p >= 40.0, "origin %g: PSNR %.2f dB against the origin (>= 40); "
          "vtkGPUVolumeRayCastMapper gives %.2f dB (not asserted)" % (o, p, pv))

# --- Anisotropic spacing 1:1:25 --------------------------------------------------------
# 32x32x8 voxels at spacing (1, 1, 25), shaded (the gradient goes through the inverse
# transpose of a very anisotropic matrix). Measured 64.9 dB against same-d and 48.3 dB
# against the fine reference (0.1); its difference is the mapper's quadrature error at 0.5
# (same-d vs fine 48.5 dB). Thresholds 5 dB below. vtkGPUVolumeRayCastMapper: 54.3 / 47.7.
print("anisotropic spacing 1:1:25")
aniso = phantoms.ct_head_array((8, 32, 32)).astype(np.float32)
win, ren, vol, mapper = scene(aniso, spacing=(1.0, 1.0, 25.0))
img = shot(win)
p_same = R.psnr(img, np.round(same_d(ren, vol, mapper)))
p_fine = R.psnr(img, np.round(R.render(ren, vol, 0.1)))
check(p_same >= 59.0, "PSNR %.2f dB against the same-d reference (>= 59)" % p_same)
check(p_fine >= 43.0, "PSNR %.2f dB against the fine reference (>= 43)" % p_fine)

# --- One- and two-voxel slabs ----------------------------------------------------------
# 32x32x1 (the box is padded to +-0.5 voxel) and 32x32x2. Measured 64.1 dB against same-d
# for both, 44.3 / 44.0 dB against the fine reference (0.01; quadrature at 0.5 on a
# 1-voxel-thick slab). Nothing outside the box's projection (grown by one pixel) may differ
# from the background. vtkGPUVolumeRayCastMapper, not asserted, printed.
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
# 0.01 voxel on the 32^3 head, 64x64: ~4400 layers. Measured: 60.3 dB against the fine
# reference (midpoint 0.05, itself 70.6 dB from the same-d reference at 0.01), and 37.8 dB
# against the mapper's 0.5-voxel image, which is exactly the 0.5 image's own quadrature
# error (0.5 image vs fine reference: 37.8 dB). Thresholds 5 dB below (55, 33). Layers:
# the largest floor(L / d) over the rays, from the reference's ray geometry, within 1%.
print("tiny sample distance (0.01 voxel)")
win, ren, vol, mapper = scene(head, d=0.01, size=64)
tiny = shot(win)
layers = mapper.GetNumberOfLayersLastRender()
sc = R.Scene(ren, vol)
_, _, t0, t1, wpt = sc.rays()
expected = int(np.max(np.floor(np.where(t1 >= t0, (t1 - t0) * wpt, 0.0) / 0.01)))
fine = R.render(ren, vol, 0.05)
coarse = shot(scene(head, d=0.5, size=64)[0])
p_fine = R.psnr(tiny, np.round(fine))
p_coarse = R.psnr(tiny, coarse)
check(abs(layers - expected) <= 0.01 * expected and layers >= 3000,
      "GetNumberOfLayersLastRender() = %d, expected %d (>= 3000), %d passes"
      % (layers, expected, mapper.GetNumberOfPassesLastRender()))
check(p_fine >= 55.0, "PSNR %.2f dB against the fine reference (>= 55)" % p_fine)
check(p_coarse >= 33.0, "PSNR %.2f dB against the 0.5-voxel image (>= 33; the 0.5 image "
      "is %.2f dB from the fine reference)" % (p_coarse, R.psnr(coarse, np.round(fine))))

# --- NaN and +-Inf scalars -------------------------------------------------------------
# NaN in the air next to the skin, +Inf in the air on the other side, -Inf in the brain.
# Each poisons only the samples in its 8 cells (skipped: transparent), and shading reaches
# one voxel further (central differences), so the image may differ from the clean one only
# within the projections of the cubes voxel +- 2 (grown by one pixel). The image must also
# match the reference (non-finite samples skipped): measured 60.6 dB against same-d,
# threshold 55. A block of NaN (all voxels with i >= 20, through the head): measured
# 61.4 dB against same-d, threshold 55; its pixels whose rays meet no finite cell must be the
# background exactly.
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
# against same-d: 66.9 / 75.2 dB (unshaded / shaded) for the two nodes, 62.7 / 63.8 dB for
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
# Box [0, 31]^3. On a face: the eye exactly in the plane z = 31 (and x = 0) looking in;
# near plane = the front face (clipping range set so that near = 49 exactly); near plane
# inside the volume; eye inside (reset near plane, and near = 1e-3). Measured against
# same-d: 53.1, 53.4, 62.8, 62.7, 52.9, 51.5 dB; thresholds 5 dB below the lowest of each
# kind (47 with the eye in the volume, where the view is dominated by a few magnified
# voxels and llvmpipe's filtering precision shows; 57 otherwise), largest difference <= 8
# (measured 2 to 5). With the eye inside, the mapper's first sample one step past the near
# plane is a visible quadrature error (the fine reference is 26 to 29 dB away at 0.5 voxel;
# 36 dB at 0.25, 47 dB at 0.125): printed for the first case, not asserted.
print("cameras")
for label, pos, focal, near, angle, threshold in (
        ("eye on face z=31", (15.5, 15.5, 31.0), (15.5, 15.5, 0.0), None, 60, 47),
        ("eye on face x=0", (0.0, 12.0, 17.0), (31.0, 15.5, 15.5), None, 60, 47),
        ("near plane = front face", (15.5, 15.5, 80.0), (15.5, 15.5, 0.0), 49.0, 30, 57),
        ("near plane inside", (15.5, 15.5, 80.0), (15.5, 15.5, 0.0), 60.0, 30, 57),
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
# All other pixels: PSNR against same-d, measured on the mapper before writing this
# (printed), threshold 5 dB below. Then a diagonal view, odd window, whose centre ray runs
# exactly through the corners (31, 31, 31) and (0, 0, 0), perspective and parallel:
# measured 54.2 / 56.6 dB against same-d, threshold 49, and the centre pixel within 2
# levels of the reference.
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
    rest = ~tie
    p = R.psnr(img[rest], np.round(ref[rest]))
    worst = float(np.abs(img[rest] - ref[rest]).max())
    check(bool(np.isfinite(img).all()) and neither == 0,
          "axis-aligned parallel, shade %d: %d rays in a face plane: %d integrated as inside, "
          "%d background, %d neither (0)" % (shade, tie.sum(), as_inside.sum(),
                                              as_outside.sum(), neither))
    check(p >= 50.0, "axis-aligned parallel, shade %d: other pixels PSNR %.2f dB against "
          "same-d (>= 50), largest difference %.1f" % (shade, p, worst))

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
# 1 x 1 x (limit + 1) 8-bit voxels: a clear error naming the limit, nothing drawn, no
# samples. 1 x 1 x limit renders (the control: the refusal is about the limit).
print("3D texture limit")
win, ren, vol, mapper = scene(head, size=48)
win.Render()
limit = vtkTextureObject.GetMaximumTextureSize3D(win)
errors = []


@vtk.calldata_type(vtk.VTK_STRING)
def on_error(obj, event, message):
    errors.append(message)


mapper.AddObserver("ErrorEvent", on_error)
for dims, refuse in (((1, 1, limit + 1), True), ((limit + 1, 1, 1), True),
                     ((1, 1, limit), False)):
    del errors[:]
    arr = np.full(dims[::-1], 200, dtype=np.uint8)
    mapper.SetInputData(phantoms.to_image(arr))
    ren.ResetCamera()
    img = shot(win)
    bg = background_of(win, vol)
    text = " ".join(errors)
    samples = mapper.GetNumberOfSamplesLastRender()
    if refuse:
        check("texture size limit" in text and str(limit) in text and np.array_equal(img, bg)
              and samples == 0,
              "%dx%dx%d (limit %d): error %r, nothing drawn: %s, samples %d"
              % (dims + (limit, text.strip().splitlines()[-1] if text else "",
                         np.array_equal(img, bg), samples)))
    else:
        check(not errors and samples > 0,
              "%dx%dx%d renders: %d errors, %d samples" % (dims + (len(errors), samples)))

print("%.1f s" % (time.time() - START))
if failures:
    print("\n".join(failures), file=sys.stderr)
    sys.exit(1)
print("TestVDLSExtremes passed")
