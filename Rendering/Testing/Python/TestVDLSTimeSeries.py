# SPDX-License-Identifier: BSD-3-Clause
"""A time series (TimeSeriesAdaptive): a playback (a new scalar array every frame) is drawn
without the homo-region pass, rays clipped to the hull of the visible bricks, and every frame
is the picture that every acceleration gives (a mapper with TimeSeriesAdaptive off, within the
acceleration tolerance); once a step stays TimeSeriesSettleFrames frames the region pass and
its hull come back; a single edit of still data is drawn with every acceleration at once; with
the regions in the background, the bricks' hull stands in until they are ready."""

import time

import numpy as np
import vtk
from vtkmodules.util import numpy_support

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

TOLERANCE_DB = 50.0  # as TestVDLSAccelerations: accelerations are exact up to rounding
N = 64
BRICKS, REGIONS = vdls.vtkVDLSVolumeMapper.HULL_BRICKS, vdls.vtkVDLSVolumeMapper.HULL_REGIONS
check = t.Checks()


def step_scalars(step):
    """Step `step` of a CT-like series: the noise redrawn, a dense ball moving across."""
    a = phantoms.ct_head_array((N, N, N), seed=1 + step).astype(np.float64)
    z, y, x = np.meshgrid(*(np.linspace(-1, 1, N),) * 3, indexing="ij")
    ball = (x - (-0.4 + 0.15 * step)) ** 2 + (y + 0.2) ** 2 + (z - 0.1) ** 2 < 0.15 ** 2
    a[ball] = 170.0
    v = numpy_support.numpy_to_vtk(np.clip(a, 0, 255).astype(np.uint8).ravel(), deep=True)
    v.SetName("scalars")
    return v


STEPS = [step_scalars(s) for s in range(6)]


def scene(**settings):
    mapper = vdls.vtkVDLSVolumeMapper()
    # The gradient atlas whatever its memory (64^3 is too small for the default bound):
    # the playback is checked to rebuild it at every step.
    mapper.SetMaximumExtraVolumeBytesPerVoxel(1e30)
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    image = phantoms.ct_head((N, N, N))
    image.GetPointData().SetScalars(STEPS[0])
    win, ren, vol = scenes.make_scene(mapper, image, size=128)
    return mapper, image, win


def frame(win):
    """One render (t.capture's render draws twice) and its picture."""
    win.Render()
    return t.capture(win, render=False)


def show(image, scalars):
    image.GetPointData().SetScalars(scalars)
    image.Modified()


# The mapper under test and the reference: every acceleration at every frame (the region pass
# on the render thread in both, so that the counts are exact).
light_mapper, light_image, light_win = scene(BackgroundSpaceLeaping=False)
full_mapper, full_image, full_win = scene(BackgroundSpaceLeaping=False, TimeSeriesAdaptive=False)
# Without any hull: what the bricks' hull saves.
open_mapper, open_image, open_win = scene(SpaceLeaping=False)
check(light_mapper.GetTimeSeriesAdaptive() and light_mapper.GetTimeSeriesSettleFrames() == 3,
      "TimeSeriesAdaptive on and 3 settle frames by default")

# Playback: one frame a step.
worst = float("inf")
for s, scalars in enumerate(STEPS):
    show(light_image, scalars)
    show(full_image, scalars)
    show(open_image, scalars)
    a, b = frame(light_win), frame(full_win)
    frame(open_win)
    q = t.psnr(a, b)
    worst = min(worst, q)
    print("step %d: light %d, boxes %d (full %d), region scans %d (full %d), samples %d (full %d), "
          "%.1f dB" % (s, light_mapper.GetTimeSeriesPlaybackLastRender(),
                       light_mapper.GetNumberOfProxyBoxesLastRender(),
                       full_mapper.GetNumberOfProxyBoxesLastRender(),
                       light_mapper.GetNumberOfRegionScans(), full_mapper.GetNumberOfRegionScans(),
                       light_mapper.GetNumberOfSamplesLastRender(),
                       full_mapper.GetNumberOfSamplesLastRender(), q))
    if s == 0:
        check(not light_mapper.GetTimeSeriesPlaybackLastRender(), "the first data is drawn in full")
    else:
        check(light_mapper.GetTimeSeriesPlaybackLastRender(),
              "step %d of a playback is drawn light" % s)
        check(light_mapper.GetHullLastRender() == BRICKS and
              light_mapper.GetNumberOfLayersLastRender() <
              open_mapper.GetNumberOfLayersLastRender(),
              "step %d: rays clipped to the bricks' hull (%d layers, %d without a hull)" % (
                  s, light_mapper.GetNumberOfLayersLastRender(),
                  open_mapper.GetNumberOfLayersLastRender()))
    check(q >= TOLERANCE_DB, "step %d: %.1f dB from every acceleration" % (s, q))
check(light_mapper.GetNumberOfRegionScans() == 1,
      "no region pass during the playback (%d scans, the first data's only)"
      % light_mapper.GetNumberOfRegionScans())
check(full_mapper.GetNumberOfRegionScans() == len(STEPS),
      "TimeSeriesAdaptive off: a region pass every step (%d)" % full_mapper.GetNumberOfRegionScans())
check(light_mapper.GetNumberOfGradientAtlasBuilds() == len(STEPS),
      "the gradient atlas built for every step (%d)" % light_mapper.GetNumberOfGradientAtlasBuilds())

# The data stays: light until the third frame of the step, then the region pass and its hull.
frame(light_win)
check(light_mapper.GetTimeSeriesPlaybackLastRender() and light_mapper.GetNumberOfRegionScans() == 1,
      "the second frame of the last step is still light")
a = frame(light_win)
b = frame(full_win)
q = t.psnr(a, b)
check(not light_mapper.GetTimeSeriesPlaybackLastRender() and
      light_mapper.GetNumberOfRegionScans() == 2,
      "settled after 3 frames: the region pass runs (%d scans)" % light_mapper.GetNumberOfRegionScans())
check(light_mapper.GetHullLastRender() == REGIONS and
      light_mapper.GetNumberOfProxyBoxesLastRender() == full_mapper.GetNumberOfProxyBoxesLastRender(),
      "settled: the regions' hull, as with every acceleration (%d boxes, %d)" % (
          light_mapper.GetNumberOfProxyBoxesLastRender(),
          full_mapper.GetNumberOfProxyBoxesLastRender()))
check(q >= TOLERANCE_DB, "settled: %.1f dB from every acceleration" % q)

# A single edit of still data: every acceleration from its first frame.
show(light_image, STEPS[0])
show(full_image, STEPS[0])
q = t.psnr(frame(light_win), frame(full_win))
check(not light_mapper.GetTimeSeriesPlaybackLastRender() and
      light_mapper.GetNumberOfRegionScans() == 3,
      "an edit after still data is drawn in full (%d scans)" % light_mapper.GetNumberOfRegionScans())
check(q >= TOLERANCE_DB, "the edit: %.1f dB from every acceleration" % q)

# TimeSeriesSettleFrames 1: never light.
light_mapper.SetTimeSeriesSettleFrames(1)
for s in (1, 2):
    show(light_image, STEPS[s])
    frame(light_win)
    check(not light_mapper.GetTimeSeriesPlaybackLastRender(), "settle frames 1: step %d in full" % s)
light_mapper.SetTimeSeriesSettleFrames(3)

# With the region pass in the background (the default): a playback stops the pass of the first
# data, the pictures stay right, and after the data settles the regions' hull comes back.
bg_mapper, bg_image, bg_win = scene()
ref_mapper, ref_image, ref_win = scene(BackgroundSpaceLeaping=False, TimeSeriesAdaptive=False)
for s, scalars in enumerate(STEPS):
    show(bg_image, scalars)
    show(ref_image, scalars)
    q = t.psnr(frame(bg_win), frame(ref_win))
    check(q >= TOLERANCE_DB, "background, step %d: %.1f dB from every acceleration" % (s, q))
    check(bg_mapper.GetHullLastRender() == BRICKS,
          "background, step %d: the bricks' hull (the first data's before its regions)" % s)
scans = bg_mapper.GetNumberOfRegionScans()
check(scans <= 1, "background: no region pass started during the playback (%d)" % scans)
start = time.time()
while time.time() - start < 60:
    a = frame(bg_win)
    if not bg_mapper.GetTimeSeriesPlaybackLastRender() and bg_mapper.GetHullLastRender() == REGIONS:
        break
    time.sleep(0.05)
q = t.psnr(a, t.capture(ref_win, render=False))
print("background: regions' hull after %.2f s, %d scans" % (time.time() - start,
                                                            bg_mapper.GetNumberOfRegionScans()))
check(bg_mapper.GetNumberOfRegionScans() == scans + 1 and bg_mapper.GetHullLastRender() == REGIONS
      and bg_mapper.GetNumberOfProxyBoxesLastRender() == ref_mapper.GetNumberOfProxyBoxesLastRender(),
      "background: the regions' hull back after the data settled (%d boxes, %d)" % (
          bg_mapper.GetNumberOfProxyBoxesLastRender(),
          ref_mapper.GetNumberOfProxyBoxesLastRender()))
check(q >= TOLERANCE_DB, "background, settled: %.1f dB from every acceleration" % q)
check.finish("TestVDLSTimeSeries passed (worst playback frame %.1f dB)" % worst)
