# SPDX-License-Identifier: BSD-3-Clause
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

import vdls
from vdls import phantoms, pictures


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
    return pictures.grab(window), seconds


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="example-drop-in.png")
    parser.add_argument("--size", type=int, default=320, help="pixels per panel")
    parser.add_argument("--shape", type=int, default=96, help="phantom size in voxels")
    args = parser.parse_args(argv)

    image = phantoms.ct_head((args.shape,) * 3)
    vtk_rgb, vtk_s = render(vtk.vtkGPUVolumeRayCastMapper, image, args.size)
    vdls_rgb, vdls_s = render(vdls.vtkVDLSVolumeMapper, image, args.size)
    psnr = pictures.psnr(vtk_rgb, vdls_rgb)
    print("vtkGPUVolumeRayCastMapper %.3f s/frame, vtkVDLSVolumeMapper %.3f s/frame; "
          "PSNR %.2f dB" % (vtk_s, vdls_s, psnr))

    diff = np.clip(8.0 * np.abs(vtk_rgb - vdls_rgb), 0, 255)
    def label(panel, text):
        return pictures.label(panel, text, size=max(10, args.size // 22), margin=6, font=None)

    panels = [label(vtk_rgb, "vtk.vtkGPUVolumeRayCastMapper"),
              label(vdls_rgb, "vdls.vtkVDLSVolumeMapper"),
              label(diff, "difference x8 (PSNR %.1f dB)" % psnr)]
    pictures.save_montage(panels, args.output)
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
