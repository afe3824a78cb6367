# SPDX-License-Identifier: BSD-3-Clause
"""Picking and selection see the volume as they see it with vtkGPUVolumeRayCastMapper:
vtkPropPicker at five pixels (the volume, geometry in front of it, the background, the
volume's transparent corner, its edge), a hardware cell selection of a volume and a sphere
(the same nodes, the sphere's cells VTK's, the volume's cells valid and where the picture
shows it), and vtkVolumePicker (on the CPU, from the mapper's clipping planes and cropping) agrees
with the picture."""

import numpy as np
import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()
IMAGE = phantoms.ct_head((40, 40, 40))
SIZE = 96


def scene(mapper_class, cut=False):
    mapper = mapper_class()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=SIZE)
    sphere = vtk.vtkSphereSource()
    sphere.SetCenter(50, 10, 30)
    sphere.SetRadius(9)
    sm = vtk.vtkPolyDataMapper()
    sm.SetInputConnection(sphere.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(sm)
    ren.AddActor(actor)
    if cut:
        plane = vtk.vtkPlane()
        plane.SetOrigin(19.5, 19.5, 19.5)
        plane.SetNormal(-0.6, 0.2, -0.7)
        mapper.AddClippingPlane(plane)
        mapper.CroppingOn()
        mapper.SetCroppingRegionPlanes(8, 30, 6, 32, 4, 36)
        mapper.SetCroppingRegionFlagsToSubVolume()
    ren.ResetCamera()
    win.Render()
    return win, ren, vol, actor


def world_to_display(ren, point):
    c = vtk.vtkCoordinate()
    c.SetCoordinateSystemToWorld()
    c.SetValue(*point)
    return c.GetComputedDisplayValue(ren)


def prop_pick(ren, x, y, vol, actor):
    picker = vtk.vtkPropPicker()
    picker.Pick(x, y, 0, ren)
    prop = picker.GetViewProp()
    return "volume" if prop is vol else "sphere" if prop is actor else "nothing"


print("vtkPropPicker")
ours, theirs = scene(vdls.vtkVDLSVolumeMapper), scene(vtk.vtkGPUVolumeRayCastMapper)
win, ren, vol, actor = ours
pixels = {
    "the volume's centre": world_to_display(ren, (19.5, 19.5, 19.5)),
    "the sphere": world_to_display(ren, (50, 10, 39)),
    "the background": (2, SIZE - 3),
    "the volume's transparent corner": world_to_display(ren, (0.5, 0.5, 39.5)),
    "the volume's edge": world_to_display(ren, (19.5, 19.5, 5.0)),
}
expected = {"the volume's centre": "volume", "the sphere": "sphere",
            "the background": "nothing"}
for name, (x, y) in pixels.items():
    a = prop_pick(ren, x, y, vol, actor)
    b = prop_pick(theirs[1], x, y, theirs[2], theirs[3])
    check(a == b and expected.get(name, a) == a,
          "at %s (%d, %d): VDLS picks %s, VTK %s" % (name, x, y, a, b))

print("hardware selection of cells")


def select(win, ren, vol, actor):
    """{"volume": cell ids, "sphere": cell ids} of a cell selection of the whole window."""
    selector = vtk.vtkHardwareSelector()
    selector.SetRenderer(ren)
    selector.SetArea(0, 0, SIZE - 1, SIZE - 1)
    selector.SetFieldAssociation(vtk.vtkDataObject.FIELD_ASSOCIATION_CELLS)
    selection = selector.Select()
    out = {}
    for i in range(selection.GetNumberOfNodes()):
        node = selection.GetNode(i)
        prop = node.GetProperties().Get(vtk.vtkSelectionNode.PROP())
        name = "volume" if prop is vol else "sphere" if prop is actor else "other"
        ids = node.GetSelectionList()
        out[name] = {int(ids.GetTuple1(k)) for k in range(ids.GetNumberOfTuples())}
    return out


ours_sel, theirs_sel = select(*ours), select(*theirs)
check(sorted(ours_sel) == sorted(theirs_sel) == ["sphere", "volume"],
      "a cell selection over the volume and a sphere: nodes %s (VTK %s)"
      % (sorted(ours_sel), sorted(theirs_sel)))
sphere_cells = ours_sel.get("sphere", set())
check(sphere_cells == theirs_sel.get("sphere"),
      "the sphere's %d selected cells are VTK's (the volume hides none of them)"
      % len(sphere_cells))
cells = sorted(ours_sel.get("volume", ()))
n_cells = IMAGE.GetNumberOfCells()
check(cells and cells[0] >= 0 and cells[-1] < n_cells and len(cells) > 300,
      "%d volume cells selected, all cells of the image (%d .. %d of %d; VTK selects %d, the "
      "cells where its rays stop)" % (len(cells), cells[0] if cells else -1,
                                      cells[-1] if cells else -1, n_cells,
                                      len(theirs_sel.get("volume", ()))))
# Each selected cell is a visible one: its centre projects where the picture shows the
# volume, to within two pixels (the cell's centre is up to half a voxel off the sample, and
# the picture's faint rim is not counted as shown).
win, ren, vol, actor = ours
picture = t.to_numpy(t.capture(win)).astype(float)
shown = np.abs(picture - np.array(ren.GetBackground()) * 255).max(axis=2) > 12
dims = [d - 1 for d in IMAGE.GetDimensions()]
on_picture = 0
for c in cells:
    ijk = (c % dims[0] + 0.5, (c // dims[0]) % dims[1] + 0.5, c // (dims[0] * dims[1]) + 0.5)
    x, y = (int(round(v)) for v in world_to_display(ren, ijk)[:2])
    on_picture += 0 <= x < SIZE and 0 <= y < SIZE and shown[max(0, y - 2):y + 3,
                                                           max(0, x - 2):x + 3].any()
check(on_picture == len(cells),
      "%d of %d selected cells lie where the picture shows the volume" % (on_picture, len(cells)))

print("vtkVolumePicker agrees with the picture (clipping plane and cropping)")
win, ren, vol, actor = scene(vdls.vtkVDLSVolumeMapper, cut=True)
actor.VisibilityOff()
win.Render()
picture = t.to_numpy(t.capture(win)).astype(float)
background = np.array(ren.GetBackground()) * 255
shown = np.abs(picture - background).max(axis=2) > 12
hidden = np.abs(picture - background).max(axis=2) < 1
picker = vtk.vtkVolumePicker()
picker.SetVolumeOpacityIsovalue(0.1)
agree = total = 0
for y in range(2, SIZE, 3):
    for x in range(2, SIZE, 3):
        if not (shown[y, x] or hidden[y, x]):
            continue  # faint pixels: either answer is right
        hit = picker.Pick(x, y, 0, ren) and picker.GetProp3D() is vol
        agree += hit == shown[y, x]
        total += 1
check(agree >= 0.97 * total and shown.sum() > 300,
      "vtkVolumePicker hits the volume where the picture shows it at %d of %d pixels (>= 97%%)"
      % (agree, total))

check.finish("all picking checks passed")
