# SPDX-License-Identifier: BSD-3-Clause
"""Volumes too big for one texture are drawn by partitions (vdlsPartitions.h): each a box of
the volume with a border, drawn in visibility order.

- 2200 x 40 x 40 voxels, over llvmpipe's 3D texture size of 2048 (over 2048, set as
  MaximumTextureSize, where the context allows more): drawn by 2 partitions, against the
  float64 reference at the mapper's samples (>= 50 dB: what a volume of one texture gets in
  TestVDLSCellData), and against 3 partitions (>= 60 dB); unshaded and pre-integrated
  composite, maximum intensity.
- An artificially small limit (MaximumTextureSize 24 on 64^3: hundreds of partitions) draws
  the picture of one texture (>= 60 dB; composite differs from one texture only where early
  ray termination stops a ray at another sample) in every blend mode, shaded, pre-integrated,
  back to front, parallel projection, camera inside, cell data, two components; an unchanged
  frame uploads nothing.
- A memory budget (MaximumVolumeTextureBytes) under the volume: the partitions share one
  texture within the budget, uploaded as each is drawn, the same picture.
- What cannot be partitioned is refused with a clear error: a limit too small for the
  borders.
"""

import numpy as np
import vtk
from vtkmodules.vtkRenderingOpenGL2 import vtkTextureObject

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()


def draw(image, size=160, settings=None, **scene):
    """The picture of a new VDLS mapper with `settings` (name: value), its mapper and scene."""
    mapper = vdls.vtkVDLSVolumeMapper()
    messages = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    for key, value in (settings or {}).items():
        getattr(mapper, "Set" + key)(value)
    win, ren, vol = scenes.make_scene(mapper, image, size=size, **scene)
    return t.capture(win), mapper, (win, ren, vol), messages


# --- 2200 x 40 x 40 ---------------------------------------------------------------------
print("2200 x 40 x 40")
LONG = phantoms.helix()
probe = vtk.vtkRenderWindow()
probe.SetOffScreenRendering(1)
probe.Render()
limit = vtkTextureObject.GetMaximumTextureSize3D(probe)
probe.Finalize()
natural = {} if limit < 2200 else {"MaximumTextureSize": 2048}
for name, scene, settings in (
        ("unshaded composite", dict(shade=False), {}),
        ("maximum intensity", dict(blend="maximum", shade=False), {}),
        ("pre-integrated shaded composite", dict(), {"PreIntegration": True})):
    picture, mapper, (win, ren, vol), messages = draw(LONG, 200, dict(natural, **settings), **scene)
    parts = mapper.GetNumberOfPartitionsLastRender()
    if settings.get("PreIntegration"):
        exact = R.render_segments(ren, vol, mapper.GetSampleDistanceLastRender())
    else:
        exact = R.render(ren, vol, placement="mapper")
    p_ref = R.psnr(t.to_numpy(picture).astype(float), exact)
    three, mapper3 = draw(LONG, 200, dict(settings, MaximumTextureSize=800), **scene)[:2]
    p_three = t.psnr(picture, three)
    check(parts == 2 and mapper3.GetNumberOfPartitionsLastRender() == 3 and p_ref >= 50.0 and
          p_three >= 60.0 and not messages["ErrorEvent"] and not messages["WarningEvent"],
          "%s (texture limit %d): %d partitions (2), %.1f dB from the reference (>= 50), "
          "%.1f dB from %d partitions (>= 60), %d errors, %d warnings"
          % (name, natural.get("MaximumTextureSize", limit), parts, p_ref, p_three,
             mapper3.GetNumberOfPartitionsLastRender(), len(messages["ErrorEvent"]),
             len(messages["WarningEvent"])))

# --- An artificially small limit ----------------------------------------------------------
print("64^3 at MaximumTextureSize 24 against one texture")
HEAD = phantoms.ct_head((64, 64, 64))
CELLS = phantoms.ct_head((65, 65, 65))  # point scalars for the transfer functions' range
cell_array = HEAD.GetPointData().GetScalars().NewInstance()
cell_array.DeepCopy(HEAD.GetPointData().GetScalars())
cell_array.SetName("cells")
CELLS.GetCellData().SetScalars(cell_array)
TWO = vtk.vtkImageData()
TWO.DeepCopy(HEAD)
first = HEAD.GetPointData().GetScalars()
pair = vtk.vtkUnsignedCharArray()
pair.SetNumberOfComponents(2)
pair.SetNumberOfTuples(first.GetNumberOfTuples())
values = np.frombuffer(memoryview(first), dtype=np.uint8)
np.frombuffer(memoryview(pair), dtype=np.uint8)[:] = np.stack([values, 255 - values], 1).ravel()
TWO.GetPointData().SetScalars(pair)
cases = [(blend, HEAD, dict(blend=blend, shade=blend in ("composite", "isosurface")), {})
         for blend in ("composite", "maximum", "minimum", "average", "additive", "isosurface")]
cases += [("unshaded composite", HEAD, dict(shade=False), {}),
          ("pre-integrated", HEAD, dict(), {"PreIntegration": True}),
          ("back to front", HEAD, dict(shade=False), {"TraversalOrder": 1}),
          ("parallel projection", HEAD, dict(parallel=True), {}),
          ("camera inside", HEAD, dict(inside=True), {}),
          ("cell data", CELLS, dict(shade=False), {"ScalarMode": vtk.VTK_SCALAR_MODE_USE_CELL_DATA}),
          ("two components", TWO, dict(shade=False), {})]
for name, image, scene, settings in cases:
    one, mapper1 = draw(image, 128, settings, **scene)[:2]
    small, mapper, (win, ren, vol), messages = draw(
        image, 128, dict(settings, MaximumTextureSize=24), **scene)
    parts = mapper.GetNumberOfPartitionsLastRender()
    p = t.psnr(one, small)
    uploads = mapper.GetNumberOfVolumeUploads()
    win.Render()
    again = mapper.GetNumberOfVolumeUploads() - uploads
    check(mapper1.GetNumberOfPartitionsLastRender() == 1 and parts >= 27 and p >= 60.0 and
          again == 0 and not messages["ErrorEvent"] and mapper.GetVolumeTextureBytes() > 0,
          "%s: %d partitions, %.1f dB from one texture (>= 60), %d uploads in an unchanged frame, "
          "%d errors" % (name, parts, p, again, len(messages["ErrorEvent"])))

# --- A memory budget ----------------------------------------------------------------------
print("a memory budget under the volume")
one = draw(HEAD, 128, {}, shade=False)[0]
budget = 64 ** 3 / 3.0
small, mapper, (win, ren, vol), messages = draw(
    HEAD, 128, {"MaximumVolumeTextureBytes": budget}, shade=False)
parts = mapper.GetNumberOfPartitionsLastRender()
volume_bytes = mapper.GetVolumeTextureBytes()
uploads = mapper.GetNumberOfVolumeUploads()
win.Render()
per_frame = mapper.GetNumberOfVolumeUploads() - uploads
p = t.psnr(one, small)
# (The brick textures, a byte per brick, are counted beside the volume texture.)
bricks = (64 // 8) ** 3
check(parts >= 3 and volume_bytes <= budget + bricks and per_frame == parts and p >= 60.0 and
      not messages["ErrorEvent"],
      "budget %d bytes: %d partitions, %d bytes of volume texture, %d uploads a frame (one "
      "per partition), %.1f dB from one texture (>= 60)"
      % (budget, parts, volume_bytes, per_frame, p))

# --- Refusals -----------------------------------------------------------------------------
print("what cannot be partitioned")
picture, mapper, scene, messages = draw(HEAD, 64, {"MaximumTextureSize": 8}, shade=False)
text = " ".join(messages["ErrorEvent"])
check("cannot be partitioned" in text and "8 texels per axis" in text and
      mapper.GetNumberOfSamplesLastRender() == 0,
      "MaximumTextureSize 8 (under the borders): error %r, nothing drawn"
      % (text.strip().splitlines()[-1] if text else ""))

check.finish("TestVDLSPartitions passed")
