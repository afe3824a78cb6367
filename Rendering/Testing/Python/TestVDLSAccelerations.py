# SPDX-License-Identifier: BSD-3-Clause
"""Each acceleration (homo-region space leaping, brick skipping, screen quadtree, early ray
termination) saves work, as the statistics show, and turning it off changes the image by less than the
quality tolerance. Precomputed gradients are as accurate as gradients on the fly against
the float64 reference. A transfer-function edit re-queries the regions without rescanning."""

import vtk

import numpy as np

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

TOLERANCE_DB = 50.0  # on/off must agree this well (the images differ by rounding only)
image = phantoms.ct_head((64, 64, 64))
# The gradient atlas whatever memory it takes (by default it is used only within VTK's bytes
# per voxel + 1, which this small head's visible bricks exceed: TestVDLSGradientMemory).
ATLAS = {"MaximumExtraVolumeBytesPerVoxel": 1e30}


def atlas_mapper():
    mapper = vdls.vtkVDLSVolumeMapper()
    mapper.SetMaximumExtraVolumeBytesPerVoxel(1e30)
    return mapper


def render(**settings):
    mapper = vdls.vtkVDLSVolumeMapper()
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    win, ren, vol = scenes.make_scene(mapper, image, size=160)
    return t.capture(win), mapper, win, vol


full, fm, _, _ = render()
basic, bm, _, _ = render(SpaceLeaping=False, ScreenQuadtree=False, EarlyRayTermination=False,
                         BrickSkipping=False)
p = t.psnr(full, basic)
print("all on vs all off: %.1f dB; samples %d vs %d; fragments %d vs %d" % (
    p, fm.GetNumberOfSamplesLastRender(), bm.GetNumberOfSamplesLastRender(),
    fm.GetNumberOfRayFragmentsLastRender(), bm.GetNumberOfRayFragmentsLastRender()))
if p < TOLERANCE_DB:
    t.fail("accelerations change the image: %.1f dB" % p)

# The quadtree's defaults are coarse (64-pixel leaves, tuned for llvmpipe): on this small
# image it is tested with 16-pixel leaves, on and off alike.
fine_tree = {"QuadtreeLeafSize": 16, "QuadtreeMergeThreshold": 16}
# Space leaping against the samples without it, brick skipping off in both: with it on the
# bricks skip nearly every sample that the hull's boxes leave out (the evaluated counts then
# differ by a sample or two), which says nothing about space leaping.
checks = (("SpaceLeaping", "GetNumberOfSamplesLastRender", {"BrickSkipping": False}),
          ("BrickSkipping", "GetNumberOfSamplesLastRender", {}),
          ("EarlyRayTermination", "GetNumberOfSamplesLastRender", {}),
          ("ScreenQuadtree", "GetNumberOfRayFragmentsLastRender", fine_tree))
for name, stat, extra in checks:
    on, onm, _, _ = render(**extra) if extra else (full, fm, None, None)
    off, om, _, _ = render(**dict(extra, **{name: False}))
    q = t.psnr(on, off)
    saved = getattr(om, stat)() - getattr(onm, stat)()
    print("%-20s off: %.1f dB from on; %s saves %d" % (name, q, stat[3:], saved))
    if q < TOLERANCE_DB:
        t.fail("%s changes the image: %.1f dB" % (name, q))
    if saved <= 0:
        t.fail("%s saves nothing" % name)

# Precomputed gradients. Exact (CompactGradients off) they are the on-the-fly gradient read
# with float filtering weights, where llvmpipe filters the 8-bit volume with 8-bit weights,
# so the images differ by more than rounding (47-48 dB on the CT phantom): each is held
# against the float64 reference at the same sample distance, and the exact atlas must be
# at least as close. Compact (the default: 6 bytes a stored voxel, 16-bit values and 10-bit
# gradients on per-brick scales) must stay within the 1 dB quality tolerance of gradients on the fly.
_, on_m, win_on, vol_on = render(**ATLAS)
ren_on = win_on.GetRenderers().GetFirstRenderer()
reference = np.round(R.render(ren_on, vol_on, on_m.GetSampleDistance(), placement="mapper"))
compact = t.to_numpy(t.capture(win_on))
exact, em, win_exact, _ = render(CompactGradients=False, **ATLAS)
off, om, win_off, _ = render(PrecomputedGradients=False)
p_compact, p_exact, p_off = (R.psnr(compact, reference), R.psnr(t.to_numpy(exact), reference),
                             R.psnr(t.to_numpy(off), reference))
print("PrecomputedGradients against the float64 reference: compact %.2f dB, exact %.2f dB, "
      "on the fly %.2f dB; volume textures %d, %d, %d bytes" % (
          p_compact, p_exact, p_off, on_m.GetVolumeTextureBytes(), em.GetVolumeTextureBytes(),
          om.GetVolumeTextureBytes()))
if p_exact < p_off - 0.1:
    t.fail("exact precomputed gradients are less accurate than on the fly: %.2f < %.2f dB"
           % (p_exact, p_off))
if p_compact < p_off - 1.0:
    t.fail("compact gradients lose over 1 dB: %.2f against %.2f dB" % (p_compact, p_off))
if not 0 < om.GetVolumeTextureBytes() < on_m.GetVolumeTextureBytes() < em.GetVolumeTextureBytes():
    t.fail("volume texture bytes: on the fly < compact < exact expected")
if not on_m.GetGradientAtlasUsedLastRender() or om.GetGradientAtlasUsedLastRender():
    t.fail("the atlas was not used where asked for, or used with PrecomputedGradients off")

# Back-to-front traversal ("over" blending, bricks and atlas skipped backwards) draws the
# same picture, with the atlas and with bricks over the plain volume.
for extra in (ATLAS, {"PrecomputedGradients": False}):
    front, _, _, _ = render(**extra)
    back, _, _, _ = render(TraversalOrder=1, **extra)
    q = t.psnr(front, back)
    print("back to front %s: %.1f dB from front to back" % (extra or "(defaults)", q))
    if q < TOLERANCE_DB:
        t.fail("back-to-front traversal changes the image: %.1f dB" % q)

# A transfer-function edit: new boxes, same region scan.
img, mapper, win, vol = render(**ATLAS)
boxes_before = mapper.GetNumberOfProxyBoxesLastRender()
samples_before = mapper.GetNumberOfSamplesLastRender()
opacity = vol.GetProperty().GetScalarOpacity()
opacity.RemoveAllPoints()
opacity.AddPoint(0, 0)
opacity.AddPoint(200, 0)
opacity.AddPoint(215, 0.6)   # bone only
opacity.AddPoint(255, 0.6)
t.capture(win)
print("after TF edit: scans %d, boxes %d -> %d, samples %d -> %d" % (
    mapper.GetNumberOfRegionScans(), boxes_before, mapper.GetNumberOfProxyBoxesLastRender(),
    samples_before, mapper.GetNumberOfSamplesLastRender()))
if mapper.GetNumberOfRegionScans() != 1:
    t.fail("a transfer-function edit rescanned the voxels")
# Fewer visible bricks: the gradient atlas is refreshed in place (pages only), not rebuilt,
# and draws what a new mapper draws from scratch with the same transfer function.
q = t.psnr_against_fresh(win, vol, atlas_mapper)
print("atlas after the edit: %d builds, %d refreshes; %.1f dB from a fresh mapper" % (
    mapper.GetNumberOfGradientAtlasBuilds(), mapper.GetNumberOfGradientAtlasRefreshes(), q))
if mapper.GetNumberOfGradientAtlasBuilds() != 1 or mapper.GetNumberOfGradientAtlasRefreshes() < 1:
    t.fail("the edit rebuilt the atlas instead of refreshing it")
if q < TOLERANCE_DB:
    t.fail("the refreshed atlas draws another picture: %.1f dB" % q)
# More visible bricks again: refreshed or rebuilt, as the free slots allow; the same picture.
opacity.RemoveAllPoints()
opacity.AddPoint(0, 0)
opacity.AddPoint(40, 0)
opacity.AddPoint(60, 0.05)
opacity.AddPoint(255, 0.6)
q = t.psnr_against_fresh(win, vol, atlas_mapper)
print("after widening: %d builds, %d refreshes; %.1f dB from a fresh mapper" % (
    mapper.GetNumberOfGradientAtlasBuilds(), mapper.GetNumberOfGradientAtlasRefreshes(), q))
if q < TOLERANCE_DB:
    t.fail("the atlas after widening draws another picture: %.1f dB" % q)
# Everything transparent: nothing drawn, no samples.
opacity.RemoveAllPoints()
opacity.AddPoint(0, 0)
opacity.AddPoint(255, 0)
blank = t.to_numpy(t.capture(win))
if mapper.GetNumberOfSamplesLastRender() != 0 or abs(blank - blank[0, 0]).max() > 0:
    t.fail("an all-transparent transfer function drew something")
print("TestVDLSAccelerations passed")

# Maximum and minimum intensity: the bricks' extremes with the coarse bound draw the picture
# of every sample, with fewer samples, in one pass per ray; LayersPerPass warns there.
for blend in ("maximum", "minimum"):
    shots = {}
    for name, settings in (("on", {}), ("off", {"BrickSkipping": False}),
                           ("layers", {"LayersPerPass": 32})):
        mapper = vdls.vtkVDLSVolumeMapper()
        for key, value in settings.items():
            getattr(mapper, "Set" + key)(value)
        messages = t.collect_messages(mapper, "WarningEvent")
        win, _, _ = scenes.make_scene(mapper, image, blend, size=160, shade=False)
        shots[name] = (t.capture(win), mapper, messages["WarningEvent"])
    (on, onm, onw), (off, om, _), (layers, lm, lw) = shots["on"], shots["off"], shots["layers"]
    q, ql = t.psnr(on, off), t.psnr(on, layers)
    print("%s: bricks off %.1f dB from on, samples %d vs %d; LayersPerPass 32 %.1f dB, %d pass(es)"
          % (blend, q, onm.GetNumberOfSamplesLastRender(), om.GetNumberOfSamplesLastRender(), ql,
             lm.GetNumberOfPassesLastRender()))
    if q < TOLERANCE_DB or ql < TOLERANCE_DB:
        t.fail("%s: the extremes change the image: %.1f, %.1f dB" % (blend, q, ql))
    if onm.GetNumberOfSamplesLastRender() >= om.GetNumberOfSamplesLastRender():
        t.fail("%s: the extremes save no samples" % blend)
    if lm.GetNumberOfPassesLastRender() != 1 or onw or not any("LayersPerPass" in m for m in lw):
        t.fail("%s: LayersPerPass: %d passes, warnings %s / %s" % (
            blend, lm.GetNumberOfPassesLastRender(), onw, lw))

# Additive and average: a brick whose values are all transparent is skipped, exactly (its
# samples add nothing; average counts them, when AverageIPScalarRange holds every value);
# back-to-front traversal draws the same picture (it orders composite only). A narrower
# AverageIPScalarRange or the plain mean (which adds the transparent samples' values) skip
# nothing. (The CT phantom's air is its lowest value, transparent: air bricks.)
lo, hi = image.GetPointData().GetScalars().GetRange()
for blend, extra, skips in (("additive", {}, True), ("average", {}, True),
                            ("average", {"AverageIPScalarRange": (lo + 10.0, hi)}, False),
                            ("average", {"PlainMean": True}, False)):
    shots = {}
    for name, settings in (("on", {}), ("off", {"BrickSkipping": False}),
                           ("back to front", {"TraversalOrder": 1})):
        mapper = vdls.vtkVDLSVolumeMapper()
        for key, value in dict(extra, **settings).items():
            getattr(mapper, "Set" + key)(*(value if isinstance(value, tuple) else (value,)))
        win, _, _ = scenes.make_scene(mapper, image, blend, size=160, shade=False)
        shots[name] = (t.capture(win), mapper.GetNumberOfSamplesLastRender())
    (on, son), (off, soff), (btf, sbtf) = shots["on"], shots["off"], shots["back to front"]
    q, qb = t.psnr(on, off), t.psnr(on, btf)
    label = blend + (" " + ", ".join(extra) if extra else "")
    print("%s: bricks off %.1f dB from on, samples %d vs %d; back to front %.1f dB"
          % (label, q, son, soff, qb))
    if q < TOLERANCE_DB or qb < TOLERANCE_DB:
        t.fail("%s: brick skipping or the traversal order changes the image: %.1f, %.1f dB"
               % (label, q, qb))
    if (son < soff) != skips:
        t.fail("%s: brick skipping should %s samples: %d vs %d"
               % (label, "save" if skips else "not save", son, soff))
print("additive and average brick skipping passed")
