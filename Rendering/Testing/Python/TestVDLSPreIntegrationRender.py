# SPDX-License-Identifier: BSD-3-Clause
"""PreIntegration on a sharp opacity spike (Marschner-Lobb, shaded): closer to the float64
reference than point classification at the same sample distance; a smooth ramp no less
accurate (within 0.3 dB, at 1 and 4 voxels); the float64 reference's exact integral of the piecewise-linear
segments agrees with the picture; space leaping and brick skipping (with and without
pre-integration), back-to-front traversal, gradients on the fly, the quadtree, early ray
termination and the number of layers per pass leave the picture as it is (segments cross
skipped bricks and passes); and it is ignored, with a warning, where it does not apply (two
components, maximum intensity)."""

import numpy as np
import vtk

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

image = phantoms.to_image(phantoms.marschner_lobb_array(40))
keep = []


def set_functions(volume, kind):
    color = vtk.vtkColorTransferFunction()
    opacity = vtk.vtkPiecewiseFunction()
    if kind == "spike":
        for x, a in ((0.0, 0.0), (0.49, 0.0), (0.5, 0.95), (0.51, 0.0), (1.0, 0.0)):
            opacity.AddPoint(x, a)
        color.AddRGBPoint(0.0, 1.0, 0.95, 0.85)
    else:
        for x, a in ((0.0, 0.0), (0.25, 0.0), (1.0, 0.35)):
            opacity.AddPoint(x, a)
        color.AddRGBPoint(0.0, 0.9, 0.5, 0.3)
        color.AddRGBPoint(1.0, 1.0, 1.0, 0.9)
    volume.GetProperty().SetColor(color)
    volume.GetProperty().SetScalarOpacity(opacity)


def render(kind="spike", distance=1.0, **settings):
    mapper = vdls.vtkVDLSVolumeMapper()
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(distance)
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    win, ren, vol = scenes.make_scene(mapper, image, size=128)
    set_functions(vol, kind)
    win.Render()
    keep.append(win)
    return t.to_numpy(t.capture(win)), ren, vol


# The bound for smooth functions: pre-integration no less accurate (within 0.3 dB),
# also with segments 4 voxels long, each shaded at its centroid (the float64 model of the
# shading before, with the mean of the ends' gradients, lost 3.6 dB to point sampling there
# on the trade-off study's 64^3 Marschner-Lobb).
references = {}
for kind, gain, distance in (("spike", 3.0, 1.0), ("ramp", -0.3, 1.0), ("ramp", -0.3, 4.0)):
    off, ren, vol = render(kind, distance)
    if kind not in references:
        references[kind] = R.render(ren, vol, sample_distance=0.0625)
    on, _, _ = render(kind, distance, PreIntegration=1)
    p_off, p_on = R.psnr(off, references[kind]), R.psnr(on, references[kind])
    print("%s at %g voxel: %.2f dB off, %.2f dB on" % (kind, distance, p_off, p_on))
    if not p_on >= p_off + gain:
        t.fail("%s at %g voxel: pre-integration %.2f dB against %.2f dB without" % (
            kind, distance, p_on, p_off))

# The implementation against its own model: the float64 reference integrates each segment
# of the mapper's lattice exactly for a value varying linearly along it (render_segments).
on, ren, vol = render("spike", distance=2.0, PreIntegration=1)
p = R.psnr(on, R.render_segments(ren, vol, 2.0))
print("spike at 2 voxels: %.1f dB from the exact segment integral" % p)
if p < 45.0:
    t.fail("pre-integration: %.1f dB from the exact segment integral" % p)

# Every acceleration leaves the picture as it is: the segments that leave or enter a skipped
# brick or the hull read their skipped end from the volume texture, and the hull holds the
# bricks where only interpolation between invisible voxels reaches the spike (point
# sampling too).
plain = dict(SpaceLeaping=0, BrickSkipping=0)
for pre in (0, 1):
    off, _, _ = render(PreIntegration=pre, **plain)
    for name, settings in (("space leaping", dict(BrickSkipping=0)),
                           ("brick skipping", dict(SpaceLeaping=0)), ("both", {})):
        other, _, _ = render(PreIntegration=pre, **settings)
        p = R.psnr(other, off)
        print("PreIntegration %d, %s on against off: %.1f dB" % (pre, name, p))
        if p < 60.0:
            t.fail("PreIntegration %d: %s changes the picture (%.1f dB)" % (pre, name, p))

# The gradient atlas (beside the volume texture while pre-integrating: memory for speed)
# against gradients on the fly: the centroid's gradient read from the atlas, or where the
# centroid lies across the face of an empty brick, from the read end's brick next to it.
atlas, _, vol_atlas = render(PreIntegration=1, MaximumExtraVolumeBytesPerVoxel=1e6)
if not vol_atlas.GetMapper().GetGradientAtlasUsedLastRender():
    t.fail("pre-integration: the gradient atlas was not used")
fly, _, _ = render(PreIntegration=1, MaximumExtraVolumeBytesPerVoxel=1e6, PrecomputedGradients=0)
p = R.psnr(atlas, fly)
print("gradient atlas against gradients on the fly: %.1f dB" % p)
if p < 50.0:
    t.fail("pre-integration: the gradient atlas %.1f dB from gradients on the fly" % p)

same = {
    "back to front": dict(TraversalOrder=1),
    "no quadtree, no termination": dict(ScreenQuadtree=0, EarlyRayTermination=0),
    "gradients on the fly": dict(PrecomputedGradients=0),
    "5 layers per pass": dict(LayersPerPass=5),
}
on, _, _ = render(PreIntegration=1)
for name, settings in same.items():
    other, _, _ = render(PreIntegration=1, **settings)
    p = R.psnr(other, on)
    print("%s: %.1f dB from the default" % (name, p))
    if p < 45.0:
        t.fail("pre-integration with %s: %.1f dB from the default" % (name, p))

# Two components: point classification, one warning.
from vtkmodules.util import numpy_support
two = phantoms.to_image(phantoms.marschner_lobb_array(24))
ml = numpy_support.vtk_to_numpy(two.GetPointData().GetScalars())
pair = numpy_support.numpy_to_vtk(np.stack([ml, 1.0 - ml], axis=1).copy(), deep=True)
two.GetPointData().SetScalars(pair)
mapper = vdls.vtkVDLSVolumeMapper()
mapper.SetPreIntegration(1)
messages = t.collect_messages(mapper, "WarningEvent")
win, ren, vol = scenes.make_scene(mapper, two, size=64)
win.Render()
win.Render()
warned = [m for m in messages["WarningEvent"] if "PreIntegration" in m]
print("two components:", warned)
if len(warned) != 1:
    t.fail("two components: %d PreIntegration warnings" % len(warned))
# Maximum intensity classifies samples: one warning, naming the setting.
mapper = vdls.vtkVDLSVolumeMapper()
mapper.SetPreIntegration(1)
messages = t.collect_messages(mapper, "WarningEvent")
win, ren, vol = scenes.make_scene(mapper, image, blend="maximum", size=64)
win.Render()
win.Render()
warned = [m for m in messages["WarningEvent"] if "PreIntegration" in m]
print("maximum intensity:", warned)
if len(warned) != 1:
    t.fail("maximum intensity: %d PreIntegration warnings" % len(warned))
print("TestVDLSPreIntegrationRender passed")
