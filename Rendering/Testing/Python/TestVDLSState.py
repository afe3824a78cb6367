"""Only what a scene needs is redone: an unchanged volume is not re-uploaded, a
transfer-function edit rebuilds only the tables, a camera move redoes only the ray set-up;
ReleaseGraphicsResources frees everything and the next render brings it back."""

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

image = phantoms.ct_head((32, 32, 32))
mapper = vdls.vtkVDLSVolumeMapper()
win, ren, vol = scenes.make_scene(mapper, image, size=96)
first = t.capture(win)
if mapper.GetNumberOfVolumeUploads() != 1 or mapper.GetNumberOfTableBuilds() != 1:
    t.fail("first render: %d uploads, %d table builds" % (mapper.GetNumberOfVolumeUploads(),
                                                          mapper.GetNumberOfTableBuilds()))
ren.GetActiveCamera().Azimuth(20)
moved = t.capture(win)
if mapper.GetNumberOfVolumeUploads() != 1 or mapper.GetNumberOfTableBuilds() != 1:
    t.fail("a camera move re-uploaded the volume or rebuilt the tables")
if t.psnr(moved, first) > 60:
    t.fail("the camera move did not change the picture")
vol.GetProperty().GetScalarOpacity().AddPoint(120, 0.8)
t.capture(win)
if mapper.GetNumberOfVolumeUploads() != 1 or mapper.GetNumberOfTableBuilds() != 2:
    t.fail("a transfer-function edit re-uploaded the volume or did not rebuild the tables")
image.GetPointData().GetScalars().Modified()
t.capture(win)
if mapper.GetNumberOfVolumeUploads() != 2:
    t.fail("modified scalars were not re-uploaded")
bytes_before = mapper.GetTextureBytes()
mapper.ReleaseGraphicsResources(win)
if mapper.GetTextureBytes() != 0:
    t.fail("ReleaseGraphicsResources left %d bytes" % mapper.GetTextureBytes())
again = t.capture(win)
if mapper.GetNumberOfSamplesLastRender() <= 0 or mapper.GetTextureBytes() != bytes_before:
    t.fail("render after ReleaseGraphicsResources")
# 8-bit data with shading holds one byte per voxel of volume texture (no gradient volume).
volume_bytes = 32 ** 3
print("texture bytes: %d (volume %d)" % (mapper.GetTextureBytes(), volume_bytes))
print("TestVDLSState passed")
