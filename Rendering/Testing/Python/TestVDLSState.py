# SPDX-License-Identifier: BSD-3-Clause
"""Only what a scene needs is redone: an unchanged volume is not re-uploaded, a
transfer-function edit rebuilds only the tables (and the gradient atlas only when the visible
bricks change), a camera move redoes only the ray set-up; only the volume texture the passes
read is held; ReleaseGraphicsResources frees everything and the next render brings it back."""

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

image = phantoms.ct_head((32, 32, 32))
mapper = vdls.vtkVDLSVolumeMapper()
# The gradient atlas whatever memory it takes (by default only within VTK's bytes per voxel
# + 1, which this small head's visible bricks exceed).
mapper.SetMaximumExtraVolumeBytesPerVoxel(1e30)
win, ren, vol = scenes.make_scene(mapper, image, size=96)
first = t.capture(win)


def counts():
    return (mapper.GetNumberOfVolumeUploads(), mapper.GetNumberOfGradientAtlasBuilds(),
            mapper.GetNumberOfTableBuilds())


# Shaded composite reads value and gradient from the atlas: no plain volume upload.
if counts() != (0, 1, 1):
    t.fail("first render: %d uploads, %d atlas builds, %d table builds" % counts())
ren.GetActiveCamera().Azimuth(20)
moved = t.capture(win)
if counts() != (0, 1, 1):
    t.fail("a camera move re-uploaded the volume or rebuilt the tables")
if t.psnr(moved, first) > 60:
    t.fail("the camera move did not change the picture")
vol.GetProperty().GetRGBTransferFunction().AddRGBPoint(120, 0.2, 0.9, 0.2)
t.capture(win)
if counts() != (0, 1, 2):
    t.fail("a colour edit re-uploaded the volume (%d, %d) or did not rebuild the tables (%d)"
           % counts())
vol.GetProperty().GetScalarOpacity().AddPoint(120, 0.8)
t.capture(win)
if counts()[0] != 0 or counts()[2] != 3:
    t.fail("an opacity edit uploaded the plain volume or did not rebuild the tables")
print("atlas builds after the opacity edit: %d" % counts()[1])
builds = counts()[1]
image.GetPointData().GetScalars().Modified()
t.capture(win)
if counts()[1] != builds + 1:
    t.fail("modified scalars did not rebuild the atlas (%d builds)" % counts()[1])
with_atlas = mapper.GetVolumeTextureBytes()
vol.GetProperty().ShadeOff()
t.capture(win)
if mapper.GetNumberOfVolumeUploads() != 1 or not mapper.GetVolumeTextureBytes() < with_atlas:
    t.fail("unshaded: %d uploads, %d volume texture bytes (atlas %d): the atlas is still held"
           % (mapper.GetNumberOfVolumeUploads(), mapper.GetVolumeTextureBytes(), with_atlas))
# The gradient atlas refreshed in place: a 16^3 volume of 8 bricks with a value per brick
# (215, 185, ..., 5, falling with the brick index, so that the one-voxel overlap with the
# upper neighbours adds only lower values); an opacity step shows the bricks above it. Raising the step
# hides bricks (pages only), lowering it again shows bricks that were never stored (their
# texels go into free slots): both must draw what a fresh mapper draws.
blocks = vtk.vtkImageData()
blocks.SetDimensions(16, 16, 16)
values = vtk.vtkUnsignedCharArray()
values.SetNumberOfTuples(16 ** 3)
for k in range(16):
    for j in range(16):
        for i in range(16):
            values.SetValue((k * 16 + j) * 16 + i, 215 - 30 * (i // 8 + 2 * (j // 8) + 4 * (k // 8)))
blocks.GetPointData().SetScalars(values)
bm = vdls.vtkVDLSVolumeMapper()
bm.SetMaximumExtraVolumeBytesPerVoxel(1e30)
bwin, bren, bvol = scenes.make_scene(bm, blocks, size=64)


def step_at(v):
    op = bvol.GetProperty().GetScalarOpacity()
    op.RemoveAllPoints()
    op.AddPoint(0, 0)
    op.AddPoint(v, 0)
    op.AddPoint(v + 1, 0.8)
    op.AddPoint(255, 0.8)


def atlas_mapper():
    m = vdls.vtkVDLSVolumeMapper()
    m.SetMaximumExtraVolumeBytesPerVoxel(1e30)
    return m


def against_fresh(what):
    q = t.psnr_against_fresh(bwin, bvol, atlas_mapper)
    print("%s: atlas builds %d, refreshes %d, %.1f dB from a fresh mapper" % (
        what, bm.GetNumberOfGradientAtlasBuilds(), bm.GetNumberOfGradientAtlasRefreshes(), q))
    if q < 50:
        t.fail("%s: the refreshed atlas draws another picture (%.1f dB)" % (what, q))


step_at(150)
against_fresh("step at 150")
step_at(200)
against_fresh("step at 200 (fewer bricks)")
step_at(20)
against_fresh("step at 20 (bricks never stored before)")
if bm.GetNumberOfGradientAtlasBuilds() != 1 or bm.GetNumberOfGradientAtlasRefreshes() != 2:
    t.fail("the edits rebuilt the atlas (%d builds, %d refreshes; 1 and 2 expected)" % (
        bm.GetNumberOfGradientAtlasBuilds(), bm.GetNumberOfGradientAtlasRefreshes()))

bytes_before = mapper.GetTextureBytes()
mapper.ReleaseGraphicsResources(win)
if mapper.GetTextureBytes() != 0:
    t.fail("ReleaseGraphicsResources left %d bytes" % mapper.GetTextureBytes())
again = t.capture(win)
if mapper.GetNumberOfSamplesLastRender() <= 0 or mapper.GetTextureBytes() != bytes_before:
    t.fail("render after ReleaseGraphicsResources")
print("texture bytes: %d, of them volume %d (%.2f per voxel, unshaded)" % (
    mapper.GetTextureBytes(), mapper.GetVolumeTextureBytes(),
    mapper.GetVolumeTextureBytes() / 32 ** 3))
print("TestVDLSState passed")
