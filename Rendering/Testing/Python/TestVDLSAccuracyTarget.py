# SPDX-License-Identifier: BSD-3-Clause
"""SetTargetError on scenes that did not calibrate the error model (the trade-off study's
volumes and functions did): a wavelet with two opacity spikes, a spherical shell on
anisotropic voxels with a narrow band, the CT phantom with the CT preset from below. Each
still picture lands within 3 dB of the requested PSNR against the float64 reference's
converged integral, and
GetEstimatedErrorLastRender() within 3 dB of what was measured; a higher target takes a
shorter sample distance; a target beyond reach and a blend mode the model does not cover
each warn once, naming TargetError."""

import vtk

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import pictures, scenes
from vdls_target_scenes import SCENES, ct


def render(scene, **settings):
    image, color, opacity, view = scene
    mapper = vdls.vtkVDLSVolumeMapper()
    mapper.SetAutoAdjustSampleDistances(0)
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    win, ren, vol = scenes.make_scene(mapper, image, size=128, **view)
    vol.GetProperty().SetColor(color)
    vol.GetProperty().SetScalarOpacity(opacity)
    win.Render()
    return mapper, win, ren, vol


for name, make in SCENES:
    scene = make()
    _, win, ren, vol = render(scene)
    # The converged integral (exact piecewise-linear segments 1/8 long), as the trade-off
    # study measures: point sampling misses thin opacity spikes between its samples.
    reference = R.render_segments(ren, vol, 0.125)
    distances = []
    for target in (32.0, 38.0):
        mapper, win, _, _ = render(scene, TargetError=target)
        measured = R.psnr(pictures.grab(win), reference)
        estimate = mapper.GetEstimatedErrorLastRender()
        d = mapper.GetSampleDistanceLastRender()
        distances.append(d)
        print("%s, target %.0f dB: sample distance %.3f, pre-integration %d, estimated %.1f dB, "
              "measured %.1f dB" % (name, target, d, mapper.GetPreIntegrationLastRender(),
                                    estimate, measured))
        if abs(measured - target) > 3.0:
            t.fail("%s: target %.0f dB, measured %.1f dB" % (name, target, measured))
        if abs(estimate - measured) > 3.0:
            t.fail("%s: estimated %.1f dB, measured %.1f dB" % (name, estimate, measured))
    if not distances[1] < distances[0]:
        t.fail("%s: 38 dB does not take a shorter sample distance than 32 dB" % name)

# Beyond reach, and a blend mode without the model: one warning each.
scene = ct()
for settings, words in ((dict(TargetError=95.0), "beyond"),
                        (dict(TargetError=35.0, BlendMode=vtk.vtkVolumeMapper.MAXIMUM_INTENSITY_BLEND),
                         "composite")):
    mapper = vdls.vtkVDLSVolumeMapper()
    messages = t.collect_messages(mapper, "WarningEvent")
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    win, ren, vol = scenes.make_scene(mapper, scene[0], size=64,
                                      blend="maximum" if "BlendMode" in settings else "composite")
    win.Render()
    win.Render()
    warned = [m for m in messages["WarningEvent"] if "TargetError" in m and words in m]
    print(settings, warned)
    if len(warned) != 1:
        t.fail("%s: %d TargetError warnings" % (settings, len(warned)))
print("TestVDLSAccuracyTarget passed")
