# SPDX-License-Identifier: BSD-3-Clause
"""Bad input gives a clear VTK error and draws nothing: no crash, no garbage."""

import numpy as np
import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

background = np.array([0.1, 0.1, 0.15]) * 255


def check(image, expected):
    mapper = vdls.vtkVDLSVolumeMapper()
    errors = t.collect_messages(mapper, "ErrorEvent")["ErrorEvent"]
    good = phantoms.to_image(phantoms.ct_head_array((16, 16, 16)))
    win, ren, vol = scenes.make_scene(mapper, good, size=64)
    mapper.SetInputData(image)
    pixels = t.to_numpy(t.capture(win))
    text = " ".join(errors)
    drew = np.abs(pixels - background).max() > 2
    print("%-24s error=%s drew=%s" % (expected, bool(errors), drew))
    if not errors or expected not in text:
        t.fail("no error saying '%s' (got: %s)" % (expected, text.strip()))
    if drew or mapper.GetNumberOfSamplesLastRender() != 0:
        t.fail("something was drawn for bad input '%s'" % expected)


five = vtk.vtkImageData()  # 1 to 4 components are drawn (as VTK's mapper)
five.SetDimensions(8, 8, 8)
five.AllocateScalars(vtk.VTK_FLOAT, 5)
check(five, "components")

cells = vtk.vtkImageData()  # cell scalars with a value per point, not per cell
cells.SetDimensions(8, 8, 8)
arr = vtk.vtkFloatArray()
arr.SetNumberOfTuples(8 * 8 * 8)
arr.Fill(1.0)
cells.GetCellData().SetScalars(arr)
check(cells, "do not match the image's cells")

check(vtk.vtkImageData(), "empty")

one = vtk.vtkImageData()
one.SetDimensions(1, 1, 1)
one.AllocateScalars(vtk.VTK_UNSIGNED_CHAR, 1)
check(one, "single voxel")

bits = vtk.vtkImageData()
bits.SetDimensions(8, 8, 8)
b = vtk.vtkBitArray()
b.SetNumberOfTuples(512)
bits.GetPointData().SetScalars(b)
check(bits, "Unsupported scalar type")

check(phantoms.to_image(phantoms.ct_head_array((8, 8, 8)), spacing=(1.0, 0.0, 1.0)), "singular")
print("TestVDLSBadInput passed")


# Images whose extent does not match their scalars (issue #17: a damaged file read through
# the API), and absurd extents whose point count vtkIdType cannot hold.
def mismatched(extent, tuples, vtk_type=vtk.VTK_UNSIGNED_CHAR):
    image = vtk.vtkImageData()
    image.SetExtent(*extent)
    array = vtk.vtkDataArray.CreateDataArray(vtk_type)
    array.SetNumberOfTuples(tuples)
    array.Fill(100)
    image.GetPointData().SetScalars(array)
    return image


check(mismatched((0, 15, 0, 15, 0, 15), 1000), "1000 tuples for the 4096 points")
check(mismatched((0, 7, 0, 7, 0, 7), 5000), "5000 tuples for the 512 points")
check(mismatched((0, 7, 0, 7, 0, 7), 511, vtk.VTK_FLOAT), "511 tuples for the 512 points")
check(mismatched((0, 99999, 0, 99999, 0, 99999), 4096), "more than an image can hold")
# 2^21 x 2^21 x (2^22 + 1) points: vtkIdType's product wraps to 2^42.
check(mismatched((0, 2 ** 21 - 1, 0, 2 ** 21 - 1, 0, 2 ** 22), 4096),
      "more than an image can hold")
print("TestVDLSBadInput passed (mismatched extents)")
