# SPDX-License-Identifier: BSD-3-Clause
"""The paper's six post-shaded filters, each in VTK's terms, as a 3x2 montage.

    python3 six_filters.py [OUTPUT.png] [--size 256] [--shape 96]

Iso-surface band, arbitrary lookup table, maximum, minimum, mean value and the
semi-transparent filter R = G = B = alpha = D, rendered by vdls.vtkVDLSVolumeMapper on the
generated CT-like head (see README.md, "The paper's six post-shaded filters"). The minimum
looks inside the brain: everywhere else the air around the head is the minimum of every ray.
"""

import argparse
import sys

import vtk

import vdls
from vdls import phantoms, pictures, scenes


def band(lo, hi, eps=1.0):
    """Iso-surface band [lo, hi]: opaque inside the band, transparent outside."""
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(lo - eps, 0.0)
    opacity.AddPoint(lo, 1.0)
    opacity.AddPoint(hi, 1.0)
    opacity.AddPoint(hi + eps, 0.0)
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.95, 0.85, 0.65)
    color.AddRGBPoint(hi, 1.0, 0.95, 0.85)
    return color, opacity


def brain_block(image):
    """The central block of the head, inside the brain (for the minimum filter)."""
    voi = vtk.vtkExtractVOI()
    voi.SetInputData(image)
    n = image.GetDimensions()
    voi.SetVOI(int(0.3 * n[0]), int(0.7 * n[0]), int(0.3 * n[1]), int(0.7 * n[1]),
               int(0.3 * n[2]), int(0.7 * n[2]))
    voi.Update()
    return voi.GetOutput()


def filters(image):
    """(label, data, blend, colour, opacity, shade, plain mean) of the six filters."""
    lo, hi = image.GetPointData().GetScalars().GetRange()
    brain = brain_block(image)
    blo, bhi = brain.GetPointData().GetScalars().GetRange()
    return [
        ("iso-surface band [190, 255]", image, "composite") + band(190, 255) + (True, False),
        ("arbitrary lookup table", image, "composite")
        + scenes.ct_transfer_functions(lo, hi) + (True, False),
        ("maximum", image, "maximum") + scenes.grey_ramp(lo, hi) + (False, False),
        ("minimum (inside the brain)", brain, "minimum") + scenes.grey_ramp(blo, bhi)
        + (False, False),
        ("mean value sum(D)/N", image, "average") + scenes.grey_ramp(lo, 0.5 * hi)
        + (False, True),
        ("semi-transparent R=G=B=a=D", image, "composite") + scenes.grey_ramp(lo, hi)
        + (False, False),
    ]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="example-six-filters.png")
    parser.add_argument("--size", type=int, default=256, help="pixels per panel")
    parser.add_argument("--shape", type=int, default=96, help="phantom size in voxels")
    args = parser.parse_args(argv)

    image = phantoms.ct_head((args.shape,) * 3)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(3 * args.size, 2 * args.size)
    for i, (label, data, blend, color, opacity, shade, plain) in enumerate(filters(image)):
        mapper = vdls.vtkVDLSVolumeMapper()
        mapper.SetInputData(data)
        getattr(mapper, scenes.BLEND_SETTERS[blend])()
        mapper.SetPlainMean(plain)
        prop = vtk.vtkVolumeProperty()
        prop.SetColor(color)
        prop.SetScalarOpacity(opacity)
        prop.SetInterpolationTypeToLinear()
        prop.SetShade(shade)
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)
        renderer = vtk.vtkRenderer()
        col, row = i % 3, 1 - i // 3
        renderer.SetViewport(col / 3.0, row / 2.0, (col + 1) / 3.0, (row + 1) / 2.0)
        renderer.SetBackground(0.1, 0.1, 0.15)
        renderer.AddVolume(volume)
        text = vtk.vtkTextActor()
        text.SetInput(label)
        text.GetTextProperty().SetFontSize(max(10, args.size // 18))
        text.SetPosition(6, 6)
        renderer.AddActor2D(text)
        window.AddRenderer(renderer)
        renderer.ResetCamera()
        renderer.GetActiveCamera().Azimuth(35)
        renderer.GetActiveCamera().Elevation(25)
        renderer.GetActiveCamera().OrthogonalizeViewUp()
        # The minimum and mean show the whole box; the others only the head inside it.
        renderer.GetActiveCamera().Zoom(1.0 if blend in ("minimum", "average") else 1.35)
        renderer.ResetCameraClippingRange()
    window.Render()

    pictures.write_image(pictures.grab(window), args.output)
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
