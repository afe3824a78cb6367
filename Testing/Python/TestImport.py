# SPDX-License-Identifier: BSD-3-Clause
"""`import vtk, vdls` works with /usr/bin/python3 and the classes work with vtk objects."""
import vtk
import vdls

assert isinstance(vdls.__version__, str) and vdls.__version__.count(".") == 2, vdls.__version__

image = vtk.vtkImageData()
image.SetDimensions(4, 4, 4)
image.AllocateScalars(vtk.VTK_UNSIGNED_CHAR, 1)
scalars = image.GetPointData().GetScalars()
for n in range(64):
    scalars.SetValue(n, 7 if n < 32 else 9)   # two slabs of 4x4x2

f = vdls.vtkHomoRegionFilter()
f.SetInputData(image)
f.Update()
assert f.GetNumberOfRegions() == 2, f.GetNumberOfRegions()
assert isinstance(f.GetOutput(), vtk.vtkPolyData)

table = vdls.vtkVDLSTransferFunctionTable()
opacity = vtk.vtkPiecewiseFunction()
opacity.AddPoint(0, 0.0)
opacity.AddPoint(1, 1.0)
table.SetNumberOfEntries(2)
table.SetRange(0, 1)
assert table.Build(None, opacity)
print("vdls", vdls.__version__, "imports and runs")
