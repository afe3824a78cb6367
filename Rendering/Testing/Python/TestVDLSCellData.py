# SPDX-License-Identifier: BSD-3-Clause
"""Cell data, as vtkGPUVolumeRayCastMapper draws it: the scalar mode selecting the cell
scalars (UseCellData) or a cell array by name or by index (UseCellFieldData,
SelectScalarArray), one value per cell at its centre, nearest (constant over each cell) or
linear between the centres. Against VTK's mapper (>= 40 dB) and the float64 reference at the
same samples (>= 50 dB); the cell picture is not the point picture; a cell array of the wrong
size is an error that draws nothing."""

import numpy as np
import vtk
from vtk.util import numpy_support as ns

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()
IMAGE = phantoms.ct_head((33, 33, 33))  # point scalars: another head
cells = ns.numpy_to_vtk(phantoms.ct_head_array((32, 32, 32)).ravel().astype(np.float32), deep=1)
cells.SetName("density")
IMAGE.GetCellData().AddArray(cells)


def picture(mapper_class, interpolation, mode, shade=True):
    mapper = mapper_class()
    messages = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=96, interpolation=interpolation,
                                      shade=shade)
    IMAGE.GetCellData().SetActiveScalars("density" if mode == "cell scalars" else None)
    if mode == "cell scalars":
        mapper.SetScalarModeToUseCellData()
    elif mode == "cell array by name":
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectScalarArray("density")
    elif mode == "cell array by index":
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectScalarArray(0)
    win.Render()
    image = t.to_numpy(t.capture(win)).astype(float)
    exact = R.render(ren, vol, placement="mapper") if mapper_class is vdls.vtkVDLSVolumeMapper \
        else None
    return image, exact, messages


for interpolation in ("nearest", "linear"):
    points = picture(vdls.vtkVDLSVolumeMapper, interpolation, "point scalars")[0]
    for mode in ("cell scalars", "cell array by name", "cell array by index"):
        ours, exact, messages = picture(vdls.vtkVDLSVolumeMapper, interpolation, mode)
        theirs = picture(vtk.vtkGPUVolumeRayCastMapper, interpolation, mode)[0]
        p_vtk, p_ref, p_points = R.psnr(ours, theirs), R.psnr(ours, exact), R.psnr(ours, points)
        check(p_vtk >= 40.0 and p_ref >= 50.0 and p_points < 35.0 and
              not messages["WarningEvent"] and not messages["ErrorEvent"],
              "%s, %s: %.1f dB from VTK (>= 40), %.1f from the reference at the same samples "
              "(>= 50), %.1f from the point picture (< 35), no message" % (
                  mode, interpolation, p_vtk, p_ref, p_points))

print("a cell array of the wrong size")
bad = vtk.vtkImageData()
bad.DeepCopy(IMAGE)
wrong = vtk.vtkFloatArray()
wrong.SetName("density")
wrong.SetNumberOfTuples(100)
wrong.Fill(1.0)
bad.GetCellData().RemoveArray("density")
bad.GetCellData().AddArray(wrong)
mapper = vdls.vtkVDLSVolumeMapper()
errors = t.collect_messages(mapper, "ErrorEvent")["ErrorEvent"]
win, ren, vol = scenes.make_scene(mapper, bad, size=48)
mapper.SetScalarModeToUseCellFieldData()
mapper.SelectScalarArray("density")
win.Render()
check(errors and "cells" in errors[0] and mapper.GetNumberOfSamplesLastRender() == 0,
      "an error naming the cells, nothing drawn: %s" % (errors[0].split("): ")[-1][:150]
                                                        if errors else "none"))

check.finish("all cell-data checks passed")
