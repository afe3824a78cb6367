# SPDX-License-Identifier: BSD-3-Clause
"""Opaque polygonal geometry inside a volume: a needle through the head and a ring that
cuts through its skin, rendered with vdls.vtkVDLSVolumeMapper.

    python3 opaque_geometry.py [OUTPUT.png] [--size 512] [--shape 96] [--mapper gpu]

Every ray of the volume stops at the depth of the opaque surfaces (in single-sampled
windows: see README.md, Limits): the volume in front of a surface is blended over it, the
volume behind it is hidden. Prints the PSNR against vtkGPUVolumeRayCastMapper on the same
scene.
"""

import argparse
import sys

import vtk

import vdls
from vdls import phantoms, pictures


def transfer_functions():
    """Faint skin, a faint skull, and the lesions and vessels nearly opaque. Returns
    (colour, scalar opacity, gradient opacity): the gradient opacity hides the sharp
    skull boundaries, whose interpolated values cross the lesions' range."""
    color = vtk.vtkColorTransferFunction()
    for v, r, g, b in ((0, 0, 0, 0), (55, 0.7, 0.4, 0.3), (95, 0.9, 0.6, 0.5),
                       (160, 1.0, 0.3, 0.2), (185, 1.0, 0.45, 0.3), (192, 0.9, 0.85, 0.75),
                       (210, 1, 1, 0.9)):
        color.AddRGBPoint(v, r, g, b)
    opacity = vtk.vtkPiecewiseFunction()
    for v, a in ((0, 0), (40, 0), (55, 0.02), (70, 0), (150, 0), (160, 0.8), (185, 0.8),
                 (192, 0.0), (200, 0.012), (220, 0.015)):
        opacity.AddPoint(v, a)
    gradient = vtk.vtkPiecewiseFunction()
    gradient.AddPoint(0, 1.0)
    gradient.AddPoint(25, 1.0)
    gradient.AddPoint(45, 0.0)
    gradient.AddPoint(255, 0.0)
    return color, opacity, gradient


def geometry(bounds):
    """A needle along a diagonal through the centre, and a ring around the head."""
    c = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
         0.5 * (bounds[4] + bounds[5])]
    size = bounds[1] - bounds[0]
    needle = vtk.vtkCylinderSource()
    needle.SetRadius(0.025 * size)
    needle.SetHeight(1.5 * size)
    needle.SetResolution(32)
    place = vtk.vtkTransform()
    place.Translate(*c)
    place.RotateZ(-35)
    place.RotateX(30)
    moved = vtk.vtkTransformPolyDataFilter()
    moved.SetInputConnection(needle.GetOutputPort())
    moved.SetTransform(place)

    torus = vtk.vtkParametricTorus()
    torus.SetRingRadius(0.42 * size)
    torus.SetCrossSectionRadius(0.03 * size)
    ring = vtk.vtkParametricFunctionSource()
    ring.SetParametricFunction(torus)
    ring.SetUResolution(96)
    ring.SetVResolution(16)
    ring_place = vtk.vtkTransform()
    ring_place.Translate(*c)
    ring_place.RotateX(90)
    ring_moved = vtk.vtkTransformPolyDataFilter()
    ring_moved.SetInputConnection(ring.GetOutputPort())
    ring_moved.SetTransform(ring_place)

    actors = []
    for source, rgb in ((moved, (0.75, 0.8, 0.85)), (ring_moved, (0.25, 0.55, 1.0))):
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(source.GetOutputPort())
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().SetColor(*rgb)
        actor.GetProperty().SetSpecular(0.4)
        actor.GetProperty().SetSpecularPower(30)
        actors.append(actor)
    return actors


def render(mapper, image, size):
    """The scene with `mapper`; returns the picture as an RGB vtkImageData."""
    mapper.SetInputData(image)
    color, opacity, gradient = transfer_functions()
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetGradientOpacity(gradient)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.1, 0.1, 0.15)
    renderer.AddVolume(volume)
    for actor in geometry(image.GetBounds()):
        renderer.AddActor(actor)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)          # opaque depth reaches the rays only without MSAA
    window.SetSize(size, size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    camera = renderer.GetActiveCamera()
    camera.Azimuth(30)
    camera.Elevation(20)
    camera.OrthogonalizeViewUp()
    camera.Zoom(1.25)
    renderer.ResetCameraClippingRange()
    window.Render()
    return pictures.grab(window)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="example-opaque-geometry.png")
    parser.add_argument("--size", type=int, default=512, help="image size in pixels")
    parser.add_argument("--shape", type=int, default=96, help="phantom size in voxels")
    parser.add_argument("--mapper", choices=("vdls", "gpu"), default="vdls",
                        help="mapper of the written picture (default vdls)")
    parser.add_argument("--no-compare", action="store_true",
                        help="skip the vtkGPUVolumeRayCastMapper comparison")
    args = parser.parse_args(argv)

    image = phantoms.ct_head((args.shape,) * 3)
    classes = {"vdls": vdls.vtkVDLSVolumeMapper, "gpu": vtk.vtkGPUVolumeRayCastMapper}
    picture = render(classes[args.mapper](), image, args.size)
    if not args.no_compare:
        other = "gpu" if args.mapper == "vdls" else "vdls"
        reference = render(classes[other](), image, args.size)
        print("PSNR %s against %s: %.2f dB" % (args.mapper, other,
                                                pictures.psnr(picture, reference)))
    pictures.write_image(picture, args.output)
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
