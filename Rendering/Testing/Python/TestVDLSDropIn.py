"""A scene written for vtkGPUVolumeRayCastMapper, with only the class name swapped, gives
the same picture: the drop-in promise, in the default settings a user gets."""

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms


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
print("TestVDLSDropIn passed")
