"""Drop-in: one scene written for vtkGPUVolumeRayCastMapper, rendered as written and with
the class name swapped for vdls.vtkVDLSVolumeMapper, side by side with their difference.

    python3 drop_in.py [OUTPUT.png] [--size 320] [--shape 96]

Prints the PSNR between the two pictures and the time of a frame of each.
"""

import argparse
import sys
import time

import numpy as np
import vtk
from vtkmodules.util import numpy_support

import vdls
from vdls import phantoms


def render(mapper_class, image, size):
    """The scene, written once; only `mapper_class` changes. Returns (RGB array, s)."""
    mapper = mapper_class()                      # <- the only line that differs
    mapper.SetInputData(image)
    mapper.SetBlendModeToComposite()
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(0, 0, 0, 0)
    color.AddRGBPoint(60, 0.6, 0.3, 0.2)
    color.AddRGBPoint(95, 0.9, 0.55, 0.45)
    color.AddRGBPoint(165, 1.0, 0.8, 0.3)
    color.AddRGBPoint(210, 1, 1, 0.9)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(0, 0)
    opacity.AddPoint(40, 0)
    opacity.AddPoint(55, 0.02)
    opacity.AddPoint(90, 0.0)
    opacity.AddPoint(160, 0.0)
    opacity.AddPoint(170, 0.6)
    opacity.AddPoint(200, 0.05)
    opacity.AddPoint(220, 0.1)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.1, 0.1, 0.15)
    renderer.AddVolume(volume)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(size, size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Azimuth(40)
    renderer.GetActiveCamera().Elevation(20)
    renderer.GetActiveCamera().OrthogonalizeViewUp()
    renderer.GetActiveCamera().Zoom(1.3)
    window.Render()                              # first frame: uploads, shaders
    t0 = time.perf_counter()
    window.Render()
    seconds = time.perf_counter() - t0
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    out = grab.GetOutput()
    rgb = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars())
    return rgb.reshape(size, size, 3).astype(np.float64), seconds


def label(panel, text):
    """`panel` (RGB array, row 0 at the bottom) with `text` written in its lower left."""
    prop = vtk.vtkTextProperty()
    prop.SetFontSize(max(10, panel.shape[1] // 22))
    prop.SetColor(1, 1, 1)
    glyphs = vtk.vtkImageData()
    dims = [0, 0]
    vtk.vtkTextRenderer.GetInstance().RenderString(prop, text, glyphs, dims, 72)
    w, h = glyphs.GetDimensions()[:2]
    rgba = numpy_support.vtk_to_numpy(glyphs.GetPointData().GetScalars()).reshape(h, w, 4)
    h, w = min(h, panel.shape[0] - 6), min(w, panel.shape[1] - 6)
    alpha = rgba[:h, :w, 3:4] / 255.0
    out = panel.copy()
    out[6:6 + h, 6:6 + w] = (1 - alpha) * out[6:6 + h, 6:6 + w] + alpha * rgba[:h, :w, :3]
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="example-drop-in.png")
    parser.add_argument("--size", type=int, default=320, help="pixels per panel")
    parser.add_argument("--shape", type=int, default=96, help="phantom size in voxels")
    args = parser.parse_args(argv)

    image = phantoms.ct_head((args.shape,) * 3)
    vtk_rgb, vtk_s = render(vtk.vtkGPUVolumeRayCastMapper, image, args.size)
    vdls_rgb, vdls_s = render(vdls.vtkVDLSVolumeMapper, image, args.size)
    mse = np.mean((vtk_rgb - vdls_rgb) ** 2)
    psnr = float("inf") if mse == 0 else 10 * np.log10(255.0 ** 2 / mse)
    print("vtkGPUVolumeRayCastMapper %.3f s/frame, vtkVDLSVolumeMapper %.3f s/frame; "
          "PSNR %.2f dB" % (vtk_s, vdls_s, psnr))

    diff = np.clip(8.0 * np.abs(vtk_rgb - vdls_rgb), 0, 255)
    panels = [label(vtk_rgb, "vtk.vtkGPUVolumeRayCastMapper"),
              label(vdls_rgb, "vdls.vtkVDLSVolumeMapper"),
              label(diff, "difference x8 (PSNR %.1f dB)" % psnr)]
    montage = np.concatenate(panels, axis=1).astype(np.uint8)
    out = vtk.vtkImageData()
    out.SetDimensions(montage.shape[1], montage.shape[0], 1)
    out.GetPointData().SetScalars(numpy_support.numpy_to_vtk(montage.reshape(-1, 3), deep=True))
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(args.output)
    writer.SetInputData(out)
    writer.Write()
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
