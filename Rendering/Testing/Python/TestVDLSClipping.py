# SPDX-License-Identifier: BSD-3-Clause
"""Clipping planes and cropping, as a scene written for vtkGPUVolumeRayCastMapper uses them:
the same picture as VTK's (PSNR >= 40 dB), or, where they differ more, a picture closer than
VTK's to the float64 reference (vdls_reference at an eighth of the sample distance: the
converged integral) -- VTK is then the one that is wrong; the accelerations exact under
every cut (all on against all off >= 50 dB); and the cuts' exact properties (a plane moves
no sample, invalid crop planes draw nothing) checked to the pixel.

Where VTK was found wrong here (measured, 112x112, SampleDistance 0.5): additive blending
and minimum intensity with cropping (VTK paints the cropped-away part of the box opaque
black, and classifies the empty minimum of a ray that meets only cropped samples as the
largest value: 28.6 and 11.3 dB against the reference, VDLS 44.1 and 65.6); clipped cut
faces (VTK moves each ray's start onto the plane, shifting its lattice: additive 34.8 dB
against the reference, VDLS 42.0; six planes, composite, 38.0 against 41.4; maximum 39.0
against 40.4)."""

import numpy as np
import vtk

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()


IMAGE = phantoms.ct_head((48, 52, 44), spacing=(1.0, 0.9, 1.2))
B = IMAGE.GetBounds()
C = [0.5 * (B[0] + B[1]), 0.5 * (B[2] + B[3]), 0.5 * (B[4] + B[5])]
L = [B[1] - B[0], B[3] - B[2], B[5] - B[4]]
# Cropping planes at about a third and two thirds of each axis (data coordinates).
THIRDS = [B[0] + 0.3 * L[0], B[0] + 0.7 * L[0], B[2] + 0.35 * L[1], B[2] + 0.65 * L[1],
          B[4] + 0.3 * L[2], B[4] + 0.72 * L[2]]


def plane(origin, normal):
    p = vtk.vtkPlane()
    p.SetOrigin(*origin)
    p.SetNormal(*normal)
    return p


def render(mapper_class, planes=(), crop=None, blend="composite", inside=False,
           accelerations=True, camera=None, size=112, reference=False, image=None,
           jitter=False):
    image = image or IMAGE
    mapper = mapper_class()
    mapper.SetUseJittering(jitter)
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(0.5)
    if not accelerations:
        # The exact accelerations (the gradient atlas is an encoding, on in both: its
        # accuracy is TestVDLSAccelerations' subject).
        for name in ("SpaceLeaping", "BrickSkipping", "ScreenQuadtree", "EarlyRayTermination"):
            getattr(mapper, "Set" + name)(False)
    for p in planes:
        mapper.AddClippingPlane(p)
    if crop is not None:
        region, flags = crop
        mapper.CroppingOn()
        mapper.SetCroppingRegionPlanes(*region)
        mapper.SetCroppingRegionFlags(flags)
    win, ren, vol = scenes.make_scene(mapper, image, blend=blend, size=size, inside=inside)
    if camera:
        camera(ren.GetActiveCamera())
        ren.ResetCameraClippingRange()
    image = t.to_numpy(t.capture(win))
    if reference:
        # The converged integral: the midpoint rule at an eighth of the mapper's distance.
        return image, mapper, np.round(R.render(ren, vol, sample_distance=0.0625))
    return image, mapper


def background():
    win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), IMAGE, size=112)
    vol.VisibilityOff()
    return t.to_numpy(t.capture(win))


def compare(name, **scene):
    """VDLS against VTK's GPU mapper (>= 40 dB) and against itself without accelerations
    (>= 50 dB) on one scene."""
    ref, _ = render(vtk.vtkGPUVolumeRayCastMapper, **scene)
    img, mapper = render(vdls.vtkVDLSVolumeMapper, **scene)
    plain, _ = render(vdls.vtkVDLSVolumeMapper, accelerations=False, **scene)
    p, q = t.psnr(img, ref), t.psnr(img, plain)
    if p >= 40.0:
        check(True, "%s: %.2f dB against vtkGPUVolumeRayCastMapper (>= 40)" % (name, p))
    else:
        _, _, exact = render(vdls.vtkVDLSVolumeMapper, reference=True, **scene)
        ours, theirs = t.psnr(img, exact), t.psnr(ref, exact)
        check(ours > theirs, "%s: %.2f dB against vtkGPUVolumeRayCastMapper (< 40): the float64 "
              "reference decides: VDLS %.2f dB, VTK %.2f dB from it (VDLS must be closer)"
              % (name, p, ours, theirs))
    check(q >= 50.0, "%s: accelerations on against off %.2f dB (>= 50)" % (name, q))
    return img, mapper


print("clipping planes")
full, _ = render(vdls.vtkVDLSVolumeMapper)
one, m1 = compare("1 plane", planes=[plane(C, (1, 0.3, 0.2))])
check(t.psnr(one, full) < 30.0, "1 plane changes the picture (%.1f dB from unclipped)"
      % t.psnr(one, full))
compare("3 planes", planes=[plane(C, (1, 0, 0)), plane(C, (0, -1, 0)),
                            plane((C[0], C[1], C[2] + 0.2 * L[2]), (0.2, 0.1, -1))])
six = [plane((B[0] + 0.15 * L[0], 0, 0), (1, 0, 0)), plane((B[1] - 0.1 * L[0], 0, 0), (-1, 0, 0)),
       plane((0, B[2] + 0.2 * L[1], 0), (0, 1, 0)), plane((0, B[3] - 0.25 * L[1], 0), (0, -1, 0)),
       plane((0, 0, B[4] + 0.1 * L[2]), (0, 0, 1)), plane((0, 0, B[5] - 0.3 * L[2]), (0, 0, -1))]
compare("6 planes", planes=six)
compare("9 planes (more than VTK's 8 are honoured by VDLS; VTK's first 8 here)",
        planes=six[:6] + [plane(C, (1, 1, 0)), plane(C, (-1, 1, 0.5))])


def look_along_x(cam):
    cam.SetFocalPoint(*C)
    cam.SetPosition(C[0] - 3 * L[0], C[1], C[2])
    cam.SetViewUp(0, 0, 1)


# A plane containing the view direction (the camera looks along x; the plane's normal is y):
# rays in it graze it, half of the image is cut.
compare("plane parallel to the view rays", planes=[plane(C, (0, 1, 0))], camera=look_along_x)


def eye_on_plane(cam):
    look_along_x(cam)
    cam.Azimuth(20)


# A plane through the eye position, at an angle to the view direction.
def eye_plane():
    win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), IMAGE, size=112)
    eye_on_plane(ren.GetActiveCamera())
    return plane(ren.GetActiveCamera().GetPosition(), (0.3, 1, 0.2))


compare("plane through the eye", planes=[eye_plane()], camera=eye_on_plane)
compare("camera inside, 1 plane", planes=[plane(C, (0, 0.4, 1))], inside=True)
for blend in ("maximum", "minimum", "average", "additive", "isosurface"):
    compare("1 plane, %s" % blend, planes=[plane(C, (1, 0.3, 0.2))], blend=blend)

# A plane moves no sample: one that keeps the whole volume gives the unclipped picture.
keep_all, _ = render(vdls.vtkVDLSVolumeMapper, planes=[plane((B[0] - 1, 0, 0), (1, 0.2, 0))])
check(t.psnr(keep_all, full) == float("inf"),
      "a plane keeping the whole volume leaves the picture unchanged (%.2f dB)"
      % t.psnr(keep_all, full))
jittered, _ = render(vdls.vtkVDLSVolumeMapper, jitter=True)
jittered_cut, _ = render(vdls.vtkVDLSVolumeMapper, jitter=True,
                         planes=[plane((B[0] - 1, 0, 0), (1, 0.2, 0))])
check(t.psnr(jittered, jittered_cut) == float("inf"),
      "with jittering too, a plane keeping the whole volume leaves the picture unchanged")
bg = background()
none, m = render(vdls.vtkVDLSVolumeMapper, planes=[plane((B[0] - 1, 0, 0), (-1, 0, 0))])
check(t.psnr(none, bg) == float("inf") and m.GetNumberOfSamplesLastRender() == 0,
      "a plane whose kept side misses the volume draws nothing (%d samples)"
      % m.GetNumberOfSamplesLastRender())
check(m1.GetNumberOfSamplesLastRender() > 0, "the clipped scene evaluated %d samples"
      % m1.GetNumberOfSamplesLastRender())

print("cropping")
named = (("sub-volume", 0x0002000), ("fence", 0x2ebfeba), ("inverted fence", 0x5140145),
         ("cross", 0x0417410), ("inverted cross", 0x7be8bef),
         ("arbitrary: corners", 0x4000001 | 0x0000004 | 0x1000000),
         ("arbitrary: an L of slabs", 0x00001ff | 0x0492492))
images = {}
for name, flags in named:
    images[name], _ = compare("crop %s" % name, crop=(THIRDS, flags))
compare("crop sub-volume, camera inside", crop=(THIRDS, 0x0002000), inside=True)
compare("crop fence, camera inside", crop=(THIRDS, 0x2ebfeba), inside=True)
for blend in ("maximum", "minimum", "average", "additive", "isosurface"):
    compare("crop fence, %s" % blend, crop=(THIRDS, 0x2ebfeba), blend=blend)
# A plane and cropping together (the cut opens what early termination, the hull and the
# bricks hid before).
compare("crop with planes and flags together", planes=[plane(C, (0, 0, 1))],
        crop=(THIRDS, 0x2ebfeba))

# A mirrored axis (negative spacing): the regions keep their meaning in data coordinates.
MIRRORED = phantoms.ct_head((48, 52, 44), spacing=(1.0, -0.9, 1.2))
MB = MIRRORED.GetBounds()
mirrored_planes = [MB[0] + 0.3 * L[0], MB[0] + 0.7 * L[0], MB[2] + 0.2 * L[1],
                   MB[2] + 0.55 * L[1], MB[4] + 0.3 * L[2], MB[4] + 0.72 * L[2]]
compare("crop fence, y spacing negative", crop=(mirrored_planes, 0x2ebfeba), image=MIRRORED)
compare("crop corners, y spacing negative", crop=(mirrored_planes, 0x4000001 | 0x0000004),
        image=MIRRORED)

# Box-shaped flags are a box clip: the same picture as six clipping planes of the box.
box_planes = [plane((THIRDS[0], 0, 0), (1, 0, 0)), plane((THIRDS[1], 0, 0), (-1, 0, 0)),
              plane((0, THIRDS[2], 0), (0, 1, 0)), plane((0, THIRDS[3], 0), (0, -1, 0)),
              plane((0, 0, THIRDS[4]), (0, 0, 1)), plane((0, 0, THIRDS[5]), (0, 0, -1))]
as_planes, _ = render(vdls.vtkVDLSVolumeMapper, planes=box_planes)
p = t.psnr(images["sub-volume"], as_planes)
check(p >= 60.0, "sub-volume crop against the six planes of its box: %.2f dB (>= 60)" % p)
# Invalid planes (xmin >= xmax) draw nothing, as in VTK; so do flags that keep no region.
invalid = list(THIRDS)
invalid[0], invalid[1] = invalid[1], invalid[0]
img, m = render(vdls.vtkVDLSVolumeMapper, crop=(invalid, 0x0002000))
check(t.psnr(img, bg) == float("inf"), "invalid crop planes draw nothing")
img, m = render(vdls.vtkVDLSVolumeMapper, crop=(THIRDS, 0))
check(t.psnr(img, bg) == float("inf"), "crop flags 0 draw nothing")
# Planes outside the bounds are clamped to them: a crop box larger than the volume keeps it.
around = [B[0] - 1, B[1] + 1, B[2] - 1, B[3] + 1, B[4] - 1, B[5] + 1]
img, _ = render(vdls.vtkVDLSVolumeMapper, crop=(around, 0x0002000))
check(t.psnr(img, full) == float("inf"), "a crop box around the volume keeps all of it")

check.finish("all clipping and cropping checks passed")
