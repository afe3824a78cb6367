# SPDX-License-Identifier: BSD-3-Clause
"""A scene written for vtkGPUVolumeRayCastMapper, with only the class name swapped, gives
the same picture: the drop-in promise, in the default settings a user gets."""

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes


def render(mapper_class, **settings):
    reader_output = phantoms.ct_head((48, 56, 40), spacing=(1.0, 0.9, 1.3))
    mapper = mapper_class()          # <- the only line that differs
    for key, value in settings.items():
        getattr(mapper, "Set" + key)(value)
    mapper.SetInputData(reader_output)
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(0, 0, 0, 0)
    color.AddRGBPoint(95, 0.9, 0.5, 0.4)
    color.AddRGBPoint(210, 1, 1, 0.9)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(0, 0)
    opacity.AddPoint(80, 0)
    opacity.AddPoint(210, 0.4)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.ShadeOn()
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.AddVolume(volume)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(160, 140)
    win.AddRenderer(ren)
    ren.ResetCamera()
    ren.GetActiveCamera().Azimuth(60)
    return t.capture(win), mapper


vtk_image, _ = render(vtk.vtkGPUVolumeRayCastMapper)
vdls_image, mapper = render(vdls.vtkVDLSVolumeMapper)
p = t.psnr(vdls_image, vtk_image)
print("drop-in PSNR against vtkGPUVolumeRayCastMapper: %.2f dB; %d samples in %d passes"
      % (p, mapper.GetNumberOfSamplesLastRender(), mapper.GetNumberOfPassesLastRender()))
if p < 40.0:
    t.fail("the swapped scene differs from VTK's: %.2f dB < 40 dB" % p)
t.compare(vdls_image, "TestVDLSDropIn", threshold=2.0)

# Settings scripts written for vtkGPUVolumeRayCastMapper use, with VTK's meaning.
variants = (
    ({"FinalColorWindow": 2.0, "FinalColorLevel": 0.3}, 40.0),
    ({"AutoAdjustSampleDistances": 0, "LockSampleDistanceToInputSpacing": 1}, 40.0),
    ({"AutoAdjustSampleDistances": 0, "SampleDistance": 0.3}, 40.0),
    ({"UseJittering": 1}, 30.0),  # both jitter, with different noise
)
for settings, minimum in variants:
    a, _ = render(vtk.vtkGPUVolumeRayCastMapper, **settings)
    b, _ = render(vdls.vtkVDLSVolumeMapper, **settings)
    q = t.psnr(b, a)
    print("%-60s %.2f dB" % (settings, q))
    if q < minimum:
        t.fail("%s: %.2f dB < %.1f dB against VTK" % (settings, q, minimum))

# Code typed on vtkGPUVolumeRayCastMapper takes VDLS, and VTK's methods are there.
mapper = vdls.vtkVDLSVolumeMapper()
if not mapper.IsA("vtkGPUVolumeRayCastMapper") or not isinstance(
        mapper, vtk.vtkGPUVolumeRayCastMapper):
    t.fail("vtkVDLSVolumeMapper is not a vtkGPUVolumeRayCastMapper")
if vtk.vtkGPUVolumeRayCastMapper.SafeDownCast(mapper) is None:
    t.fail("SafeDownCast to vtkGPUVolumeRayCastMapper fails")
for method in ("SetMaskInput", "SetMaskTypeToLabelMap", "SetRenderToImage", "GetColorImage",
               "GetDepthImage", "SetUseDepthPass", "GetDepthPassContourValues",
               "SetMaxMemoryInBytes", "SetMaxMemoryFraction", "SetReportProgress",
               "SetColorRangeType", "SetScalarOpacityRangeType", "SetGradientOpacityRangeType",
               "SetMinimumImageSampleDistance", "SetMaximumImageSampleDistance",
               "SetGlobalIlluminationReach", "SetVolumetricScatteringBlending",
               "SetTransfer2DYAxisArray", "GetInputCount", "GetTransformedInput",
               "GetBoundsFromPort", "CreateCanonicalView", "IsRenderSupported",
               "SetDepthImageScalarTypeToFloat", "SetClampDepthToBackface"):
    if not hasattr(mapper, method):
        t.fail("vtkGPUVolumeRayCastMapper's %s is missing" % method)


# ScalarMode / SelectScalarArray: a second point array drawn by name, as VTK draws it.
def two_arrays(mapper_class, by_name):
    image = phantoms.ct_head((40, 40, 40))
    other = vtk.vtkFloatArray()
    other.DeepCopy(image.GetPointData().GetScalars())
    other.SetName("other")
    for i in range(other.GetNumberOfTuples()):
        other.SetValue(i, 255.0 - other.GetValue(i))
    image.GetPointData().AddArray(other)
    mapper = mapper_class()
    if by_name:
        mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectScalarArray("other")
    mapper.SetInputData(image)
    win, ren, vol = scenes.make_scene(mapper, image, size=96)
    return t.to_numpy(t.capture(win))


ours, theirs = two_arrays(vdls.vtkVDLSVolumeMapper, True), two_arrays(
    vtk.vtkGPUVolumeRayCastMapper, True)
active = two_arrays(vdls.vtkVDLSVolumeMapper, False)
p, q = t.psnr(ours, theirs), t.psnr(ours, active)
print("SelectScalarArray('other'): %.2f dB against VTK, %.2f dB from the active scalars" % (p, q))
if p < 40.0 or q > 30.0:
    t.fail("SelectScalarArray: %.2f dB against VTK (< 40) or %.2f dB from the active "
           "scalars (> 30: the array was not used)" % (p, q))
print("TestVDLSDropIn passed")
