# SPDX-License-Identifier: BSD-3-Clause
"""vtkHomoRegionFilter given images whose extent does not match their scalars, absurd
extents, and scalars it cannot hold: a VTK error (ErrorEvent) and no output, never a crash
or regions computed from memory past the array."""

import vtk

import vdls
import vdls_testing as t


def image(extent, tuples, vtk_type=vtk.VTK_UNSIGNED_CHAR, components=1):
    result = vtk.vtkImageData()
    result.SetExtent(*extent)
    array = vtk.vtkDataArray.CreateDataArray(vtk_type)
    array.SetNumberOfComponents(components)
    array.SetNumberOfTuples(tuples)
    if vtk_type != vtk.VTK_BIT:
        array.Fill(100)
    result.GetPointData().SetScalars(array)
    return result


def check(data, expected):
    regions = vdls.vtkHomoRegionFilter()
    regions.SetInputData(data)
    errors = t.collect_messages(regions, "ErrorEvent")["ErrorEvent"]
    # The executive reports the failed request too: keep it off the test's output.
    executive_log = vtk.vtkStringOutputWindow()
    previous = vtk.vtkOutputWindow.GetInstance()
    vtk.vtkOutputWindow.SetInstance(executive_log)
    verbosity = vtk.vtkLogger.GetCurrentVerbosityCutoff()
    vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)
    try:
        regions.Update()
    finally:
        vtk.vtkOutputWindow.SetInstance(previous)
        vtk.vtkLogger.SetStderrVerbosity(verbosity)
    text = " ".join(errors)
    output = regions.GetOutput()
    print("%-36s errors=%d regions=%d points=%d" % (expected, len(errors),
          regions.GetNumberOfRegions(), output.GetNumberOfPoints()))
    if not errors or expected not in text:
        t.fail("no error saying '%s' (got: %s)" % (expected, text.strip()))
    if regions.GetNumberOfRegions() != 0 or output.GetNumberOfPoints() != 0 or \
            output.GetNumberOfCells() != 0:
        t.fail("output for bad input '%s'" % expected)


check(image((0, 15, 0, 15, 0, 15), 1000), "1000 tuples for the 4096 points")
check(image((0, 7, 0, 7, 0, 7), 5000), "5000 tuples for the 512 points")
check(image((0, 7, 0, 7, 0, 7), 511, vtk.VTK_FLOAT), "511 tuples for the 512 points")
check(image((0, 99999, 0, 99999, 0, 99999), 4096), "more than an image can hold")
# 2^21 x 2^21 x (2^22 + 1) points: vtkIdType's product wraps to 2^42.
check(image((0, 2 ** 21 - 1, 0, 2 ** 21 - 1, 0, 2 ** 22), 4096), "more than an image can hold")
check(image((0, 7, 0, 7, 0, 7), 256, components=2), "2 components")
check(image((0, 7, 0, 7, 0, 7), 512, vtk.VTK_BIT), "Unsupported scalar type")
check(vtk.vtkImageData(), "empty")

# After all that, a good image still gives regions.
good = image((0, 7, 0, 7, 0, 7), 512)
regions = vdls.vtkHomoRegionFilter()
regions.SetInputData(good)
regions.Update()
if regions.GetNumberOfRegions() < 1:
    t.fail("a good image gives no regions")
print("TestHomoRegionBadInput passed")
