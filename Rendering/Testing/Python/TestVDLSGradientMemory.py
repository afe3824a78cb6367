# SPDX-License-Identifier: BSD-3-Clause
"""Shaded volumes within VTK's bytes of texture per voxel + 1 for every scalar type, and the
compact gradient atlas as accurate as gradients on the fly against the float64 reference.

The compact atlas quantises value and gradient on scales of each brick's own: 16-bit values
and 10-bit gradients (R16 + RGB10_A2) for every type (bytes for 8-bit data lost up to 15 dB
where values saturate, the saturated blobs below). Held against the float64 reference at the same sample distance, as the 8-bit atlas is
in TestVDLSAccelerations: the compact atlas within 1 dB of gradients on the fly, the exact
one at least as close. By default the atlas is used only within
MaximumExtraVolumeBytesPerVoxel (1) above the plain texture; otherwise gradients go on the
fly, and GetVolumeTextureBytes() stays within the bound either way. A transfer-function edit
refreshes the 16-bit compact atlas in place. A NaN voxel forbids quantising: such data takes
the exact atlas, or the fly."""

import numpy as np

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

N = 48
SIZE = 144
base = phantoms.ct_head_array((N, N, N)).astype(np.float64)
rng = np.random.default_rng(5)
VOLUMES = {  # name: (array, VTK's bytes per voxel)
    "uint8": (base.astype(np.uint8), 1),
    "int16": (np.clip(base * 8 - 1024 + rng.normal(0, 6, base.shape), -1024, 3071)
              .astype(np.int16), 2),
    "uint16": (np.clip(base * 200 + rng.normal(0, 40, base.shape), 0, 65535).astype(np.uint16), 2),
    "float32": ((base / 255.0 * 3.7 + 0.01 * rng.normal(0, 1, base.shape)).astype(np.float32), 4),
    # Blobs saturated at 255 (plateaus inside steep halos): a brick's gradients from steep to
    # tiny, which 8-bit gradients on the brick's scale drew as dark rims (40.6 dB on the
    # benchmark's blobs, 55.3 with 10-bit gradients).
    "uint8 saturated blobs": (phantoms.blobs_array(N, count=6, seed=4), 1),
}
UNLIMITED = 1e30


def render(image, **settings):
    mapper = vdls.vtkVDLSVolumeMapper()
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    win, ren, vol = scenes.make_scene(mapper, image, size=SIZE)
    return t.to_numpy(t.capture(win)), mapper, win, ren, vol


keep = []  # windows alive, so that each mapper keeps its textures for the byte counts
for name, (array, vtk_bytes) in VOLUMES.items():
    image = phantoms.to_image(array)
    voxels = float(array.size)
    compact, cm, win, ren, vol = render(image, MaximumExtraVolumeBytesPerVoxel=UNLIMITED)
    reference = np.round(R.render(ren, vol, cm.GetSampleDistance(), placement="mapper"))
    exact, em, *rest = render(image, MaximumExtraVolumeBytesPerVoxel=UNLIMITED,
                              CompactGradients=False)
    keep.append(rest)
    fly, fm, *rest = render(image, PrecomputedGradients=False)
    keep.append(rest)
    default, dm, *rest = render(image)
    keep.append(rest)
    p_compact, p_exact, p_fly, p_default = (R.psnr(x, reference)
                                            for x in (compact, exact, fly, default))
    p_vs_fly, p_vs_exact = t.psnr(compact, fly), t.psnr(compact, exact)
    per_voxel = [m.GetVolumeTextureBytes() / voxels for m in (cm, em, fm, dm)]
    print("%-7s against the float64 reference: compact %.2f dB, exact %.2f, on the fly %.2f, "
          "default %.2f (atlas %s); volume texture B/voxel %.2f, %.2f, %.2f, default %.2f "
          "(bound %d); compact %.1f dB from on the fly, %.1f from exact" % (
              name, p_compact, p_exact, p_fly, p_default,
              "used" if dm.GetGradientAtlasUsedLastRender() else "not used",
              *per_voxel, vtk_bytes + 1, p_vs_fly, p_vs_exact))
    if not (cm.GetGradientAtlasUsedLastRender() and em.GetGradientAtlasUsedLastRender()):
        t.fail("%s: the atlas was not used with an unlimited budget" % name)
    if p_compact < p_fly - 1.0:
        t.fail("%s: the compact atlas loses over 1 dB: %.2f against %.2f" % (name, p_compact, p_fly))
    if p_exact < p_fly - 0.1:
        t.fail("%s: the exact atlas is less accurate than on the fly: %.2f < %.2f" % (
            name, p_exact, p_fly))
    if per_voxel[3] > vtk_bytes + 1:
        t.fail("%s: %.2f bytes of volume texture per voxel by default, above VTK's %d + 1" % (
            name, per_voxel[3], vtk_bytes))
    if dm.GetGradientAtlasUsedLastRender() != (per_voxel[0] <= vtk_bytes + 1):
        t.fail("%s: the default should use the compact atlas exactly when it fits" % name)
    best = p_compact if dm.GetGradientAtlasUsedLastRender() else p_fly
    if abs(p_default - best) > 0.01:
        t.fail("%s: the default picture is neither the atlas's nor the fly's" % name)
    zero, zm, *rest = render(image, MaximumExtraVolumeBytesPerVoxel=0.0)
    keep.append(rest)
    if zm.GetGradientAtlasUsedLastRender() or zm.GetVolumeTextureBytes() / voxels > vtk_bytes + 0.01:
        t.fail("%s: a budget of 0 still holds the atlas" % name)

# Sparse data (blobs in empty space): the compact atlas fits the bound and is used.
blobs = phantoms.blobs_array(64, count=5).astype(np.float64)
for name, array, vtk_bytes in (("uint8", blobs.astype(np.uint8), 1),
                                ("int16", (blobs * 12 - 1000).astype(np.int16), 2)):
    _, m, *rest = render(phantoms.to_image(array))
    keep.append(rest)
    per_voxel = m.GetVolumeTextureBytes() / float(array.size)
    print("sparse %s: atlas %s, %.2f B/voxel" % (
        name, "used" if m.GetGradientAtlasUsedLastRender() else "not used", per_voxel))
    if not m.GetGradientAtlasUsedLastRender() or per_voxel > vtk_bytes + 1:
        t.fail("sparse %s: the compact atlas should fit the bound and be used" % name)
    # Pre-integration keeps the plain texture beside the atlas: the bound holds for both.
    _, pm, *rest = render(phantoms.to_image(array), PreIntegration=True)
    keep.append(rest)
    pre = pm.GetVolumeTextureBytes() / float(array.size)
    print("sparse %s, pre-integrated: atlas %s, %.2f B/voxel" % (
        name, "used" if pm.GetGradientAtlasUsedLastRender() else "not used", pre))
    if pre > vtk_bytes + 1:
        t.fail("sparse %s, pre-integrated: %.2f B/voxel, above the bound" % (name, pre))

# A transfer-function edit on 16-bit data: the compact atlas refreshed in place (or rebuilt)
# draws what a fresh mapper draws.
image = phantoms.to_image(VOLUMES["int16"][0])
_, em, win, ren, vol = render(image, MaximumExtraVolumeBytesPerVoxel=UNLIMITED)
opacity = vol.GetProperty().GetScalarOpacity()
lo, hi = image.GetPointData().GetScalars().GetRange()
opacity.RemoveAllPoints()  # bone only: fewer visible bricks
opacity.AddPoint(lo, 0.0)
opacity.AddPoint(lo + 0.78 * (hi - lo), 0.0)
opacity.AddPoint(lo + 0.85 * (hi - lo), 0.6)
opacity.AddPoint(hi, 0.6)
t.capture(win)


def unbounded():
    m = vdls.vtkVDLSVolumeMapper()
    m.SetMaximumExtraVolumeBytesPerVoxel(UNLIMITED)
    return m


q = t.psnr_against_fresh(win, vol, unbounded)
print("int16 after an opacity edit: %d builds, %d refreshes; %.1f dB from a fresh mapper" % (
    em.GetNumberOfGradientAtlasBuilds(), em.GetNumberOfGradientAtlasRefreshes(), q))
if em.GetNumberOfGradientAtlasRefreshes() < 1 or q < 50:
    t.fail("int16: the edit did not refresh the compact atlas, or it draws another picture")

# A NaN voxel: no quantised atlas; the exact one where the budget allows, the same picture.
array = VOLUMES["float32"][0].copy()
array[N // 2, N // 2, N // 3] = np.nan
image = phantoms.to_image(array)
nan_atlas, nm, *rest = render(image, MaximumExtraVolumeBytesPerVoxel=UNLIMITED)
keep.append(rest)
nan_fly, _, *rest = render(image, PrecomputedGradients=False)
keep.append(rest)
nan_default, ndm, *rest = render(image)
keep.append(rest)
q, qd = t.psnr(nan_atlas, nan_fly), t.psnr(nan_default, nan_fly)
print("float32 with a NaN: atlas %.2f B/voxel, %.1f dB from on the fly; default %.2f B/voxel, "
      "%.1f dB" % (nm.GetVolumeTextureBytes() / array.size, q,
                   ndm.GetVolumeTextureBytes() / array.size, qd))
if not nm.GetGradientAtlasUsedLastRender() or nm.GetVolumeTextureBytes() / array.size < 6.5:
    t.fail("a NaN: the exact (16-byte) atlas expected with an unlimited budget")
if q < 50 or qd < 50 or ndm.GetVolumeTextureBytes() / array.size > 5:
    t.fail("a NaN: another picture, or the default above the bound")
print("TestVDLSGradientMemory passed")
