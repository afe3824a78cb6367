# SPDX-License-Identifier: BSD-3-Clause
"""What else VTK's GPU mapper draws or reports: the slice blend mode (a vtkPlane as the
volume property's slice function), RenderToImage's colour and depth images, the NATIVE range
types, the interactive reduction from the renderer's time budget (AutoAdjustSampleDistances,
Minimum/MaximumImageSampleDistance), and the events (render start and end, UpdateShaderEvent
with the layer-pass program)."""

import numpy as np
import vtk
from vtk.util import numpy_support as ns

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()
IMAGE = phantoms.ct_head((40, 40, 40))
SIZE = 96


def make(mapper_class, shade=True, **kw):
    mapper = mapper_class()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=SIZE, shade=shade, **kw)
    return mapper, win, ren, vol


def picture(win):
    return t.to_numpy(t.capture(win)).astype(float)


print("slice blend mode")


def slice_picture(mapper_class, normal, shade):
    mapper, win, ren, vol = make(mapper_class, shade=shade)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(0, 0.0)
    opacity.AddPoint(40, 1.0)
    opacity.AddPoint(255, 1.0)
    vol.GetProperty().SetScalarOpacity(opacity)
    plane = vtk.vtkPlane()
    plane.SetOrigin(21, 18, 20)
    plane.SetNormal(*normal)
    vol.GetProperty().SetSliceFunction(plane)
    mapper.SetBlendModeToSlice()
    win.Render()
    return picture(win), np.array(ren.GetBackground()) * 255, R.render(ren, vol)


# VTK's slice is 26-27 dB from the reference (see the README): VDLS must be closer to it by
# 3 dB or more.
for normal, shade in (((1, 0.3, 0.2), False), ((0.2, -0.4, 1), True)):
    ours, background, exact = slice_picture(vdls.vtkVDLSVolumeMapper, normal, shade)
    theirs = slice_picture(vtk.vtkGPUVolumeRayCastMapper, normal, shade)[0]
    shown = (np.abs(ours - background).max(axis=2) > 8).mean()
    p, q = R.psnr(ours, exact), R.psnr(theirs, exact)
    check(p >= 35.0 and p >= q + 3.0 and shown > 0.1,
          "a slice with normal %s (%s): %.1f dB against the reference (>= 35; VTK %.1f, %.1f "
          "from VDLS); %.0f%% of the pixels show it" % (
              normal, "shaded" if shade else "unshaded", p, q, R.psnr(ours, theirs),
              100 * shown))
mapper, win, ren, vol = make(vdls.vtkVDLSVolumeMapper)
errors = t.collect_messages(mapper, "ErrorEvent")["ErrorEvent"]
mapper.SetBlendModeToSlice()
win.Render()
check(len(errors) == 1 and "SliceFunction" in errors[0] and
      mapper.GetNumberOfSamplesLastRender() == 0,
      "the slice blend mode without a slice function: an error naming it, nothing drawn")

print("RenderToImage")


def images(mapper, win, **settings):
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    mapper.RenderToImageOn()
    win.Render()
    color, depth = vtk.vtkImageData(), vtk.vtkImageData()
    mapper.GetColorImage(color)
    mapper.GetDepthImage(depth)
    def array(image):
        w, h, _ = image.GetDimensions()
        return ns.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)
    return array(color), array(depth)[..., 0], depth.GetScalarTypeAsString()


ours_mapper, ours_win, ours_ren, _ = make(vdls.vtkVDLSVolumeMapper, background=(1, 1, 1))
ours_win.Render()
window_picture = picture(ours_win)
color, depth, depth_type = images(ours_mapper, ours_win)
theirs_mapper, theirs_win, theirs_ren, _ = make(vtk.vtkGPUVolumeRayCastMapper, background=(1, 1, 1))
theirs_win.Render()
theirs_window_picture = picture(theirs_win)
vtk_color, vtk_depth, vtk_type = images(theirs_mapper, theirs_win)
# The colour image holds the premultiplied colour over the volume's box (transparent white
# outside it, as VTK documents): composited over white it is the window's picture.
over_white = np.clip(color[..., :3].astype(float) + (255.0 - color[..., 3:4]), 0, 255)
p_self = R.psnr(over_white, window_picture)
p_vtk = R.psnr(color.astype(float), vtk_color.astype(float))
check(color.shape == (SIZE, SIZE, 4) and color.dtype == np.uint8 and p_self >= 50.0 and
      p_vtk >= 40.0,
      "the colour image: RGBA bytes, premultiplied; composited over white it is the window's "
      "picture (%.1f dB, >= 50); %.1f dB from VTK's colour image, RGBA (>= 40)"
      % (p_self, p_vtk))
check(bool(np.all(color[..., 3][depth >= 1.0] == 0)) and color[..., 3].max() > 200,
      "its alpha is the volume's opacity, 0 where no sample shows")
both = (depth < 1.0) & (vtk_depth < 1.0)
coverage = ((depth < 1.0) != (vtk_depth < 1.0)).mean()
err = np.abs(depth - vtk_depth)[both]
check(depth_type == vtk_type == "float" and coverage < 0.01 and both.sum() > 500 and
      err.max() < 0.005,
      "the depth image: %s (VTK %s), the first visible sample's window depth at %d pixels; "
      "covers VTK's but at %.2f%% of the pixels (< 1%%), at most %.4f from VTK's (< 0.005)"
      % (depth_type, vtk_type, both.sum(), 100 * coverage, err.max()))
clamped = images(ours_mapper, ours_win, ClampDepthToBackface=1)[1]
behind = (depth >= 1.0) & (clamped < 1.0)
check(behind.sum() > 100 and bool(np.all(clamped[depth < 1.0] == depth[depth < 1.0])),
      "ClampDepthToBackface: %d transparent rays get the depth where they leave the volume, "
      "the others keep theirs" % behind.sum())
short = images(ours_mapper, ours_win, ClampDepthToBackface=0,
               DepthImageScalarType=vtk.VTK_UNSIGNED_SHORT)[1]
check(short.dtype == np.uint16 and np.abs(short / 65535.0 - depth).max() < 2e-4,
      "DepthImageScalarType unsigned short: the same depths in 16 bits")
ours_mapper.RenderToImageOff()
ours_win.Render()
check(R.psnr(picture(ours_win), window_picture) == float("inf"),
      "RenderToImage off: the window's picture again")

print("NATIVE range types")


def native_picture(mapper_class, native):
    mapper, win, ren, vol = make(mapper_class)
    prop = vol.GetProperty()
    # Functions over part of the scalar range, without clamping: SCALAR reads them as zero
    # beyond their range, NATIVE within it.
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(60, 0.0)
    opacity.AddPoint(120, 0.3)
    opacity.ClampingOff()
    prop.SetScalarOpacity(opacity)
    gradient = vtk.vtkPiecewiseFunction()
    gradient.AddPoint(0, 0.2)
    gradient.AddPoint(6, 1.0)
    prop.SetGradientOpacity(gradient)
    if native:
        mapper.SetScalarOpacityRangeType(mapper.NATIVE)
        mapper.SetGradientOpacityRangeType(mapper.NATIVE)
        mapper.SetColorRangeType(mapper.NATIVE)
    win.Render()
    # The reference at the mapper's own samples: the transfer functions' reading alone.
    return picture(win), R.render(ren, vol, placement="mapper")


for native in (False, True):
    ours, exact = native_picture(vdls.vtkVDLSVolumeMapper, native)
    other = native_picture(vdls.vtkVDLSVolumeMapper, not native)[0]
    theirs = native_picture(vtk.vtkGPUVolumeRayCastMapper, native)[0]
    p, q = R.psnr(ours, exact), R.psnr(theirs, exact)
    check(p >= 45.0 and R.psnr(ours, other) < 35.0,
          "%s range types: %.1f dB against the reference at the same samples (>= 45; VTK's "
          "%.1f); "
          "%.1f dB from VTK's; %.1f dB from the other range type (< 35: they differ)" % (
              "NATIVE" if native else "SCALAR", p, q, R.psnr(ours, theirs),
              R.psnr(ours, other)))

print("the interactive reduction (AutoAdjustSampleDistances)")
mapper, win, ren, vol = make(vdls.vtkVDLSVolumeMapper)
still = None
for _ in range(3):
    win.Render()
    still = picture(win)
check(mapper.GetImageSampleDistanceLastRender() == 1.0,
      "at rest (the window's default budget): full quality, image sample distance 1")
full_time = mapper.GetTimeToDraw()


def interact(fraction, frames=6):
    """Frames with the window asking for `fraction` of the last full-quality frame's time
    (one prop: the volume gets the whole budget)."""
    win.SetDesiredUpdateRate(1.0 / (fraction * full_time))
    for _ in range(frames):
        win.Render()


# A budget of a fifth of the frame: the next frames coarsen, the image sample distance first.
# Which step fits depends on this machine's frame times (the pure model's choice is
# unit-tested in TestVDLSPureAlgorithms; the timings are the interaction benchmark's): only
# that the image gets coarser is asserted here.
interact(0.2)
isd, sd = mapper.GetImageSampleDistanceLastRender(), mapper.GetSampleDistanceLastRender()
check(isd > 1.0, "a budget of a fifth of a frame: image sample distance %.1f (> 1), sample "
      "distance %.2f" % (isd, sd))
mapper.SetMaximumImageSampleDistance(2.0)
interact(1e-6)  # no step fits: the coarsest
check(mapper.GetImageSampleDistanceLastRender() == 2.0 and mapper.GetSampleDistanceLastRender() > 1.5,
      "MaximumImageSampleDistance 2 bounds it: %.1f, and then the sample distance grows "
      "(%.2f)" % (mapper.GetImageSampleDistanceLastRender(), mapper.GetSampleDistanceLastRender()))
ratio = [0.0, 0.0, 0.0]
mapper.GetReductionRatio(ratio)
check(ratio == [1.0, 1.0, 1.0], "GetReductionRatio stays (1, 1, 1): the data is never "
      "resampled (vtkSmartVolumeMapper resamples it otherwise)")
win.SetDesiredUpdateRate(0.0001)  # at rest (VTK's default still update rate)
for _ in range(3):
    win.Render()
check(mapper.GetImageSampleDistanceLastRender() == 1.0 and
      R.psnr(picture(win), still) == float("inf"),
      "back at rest: the full-quality picture again, to the pixel")
mapper.AutoAdjustSampleDistancesOff()
win.SetDesiredUpdateRate(1e6)
win.Render()
check(mapper.GetImageSampleDistanceLastRender() == 1.0,
      "AutoAdjustSampleDistances off: the budget changes nothing")

print("events")
mapper, win, ren, vol = make(vdls.vtkVDLSVolumeMapper)
seen = []
mapper.AddObserver(vtk.vtkCommand.VolumeMapperRenderStartEvent, lambda o, e: seen.append("start"))
mapper.AddObserver(vtk.vtkCommand.VolumeMapperRenderEndEvent, lambda o, e: seen.append("end"))
programs = []


def on_update(caller, event, program=None):
    # A user's uniform: here one of VDLS's own, the shading coefficients (ambient,
    # diffuse, specular, power), with the diffuse one set to 0.
    programs.append(program.SetUniform4fv("u_shading", 1, [0.1, 0.0, 0.0, 1.0]))


on_update.CallDataType = vtk.VTK_OBJECT
win.Render()
before = picture(win)
seen.clear()
tag = mapper.AddObserver(vtk.vtkCommand.UpdateShaderEvent, on_update)
win.Render()
check(seen == ["start", "end"], "render start and end events: %s" % seen)
check(programs and all(programs) and R.psnr(picture(win), before) < 30.0,
      "UpdateShaderEvent gives the layer-pass program (%d time(s), once per layer pass): a "
      "uniform set there changes the picture (%.1f dB)" % (len(programs),
                                                           R.psnr(picture(win), before)))
mapper.RemoveObserver(tag)

check.finish("all image checks passed")
