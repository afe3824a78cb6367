"""The main job: render a generated CT-like head with space-leaping boxes from the
homo-region filter, and print what it found.

    /usr/bin/python3 -m vdls.demo --output vdls-demo.png [--size 512] [--shape 128]
"""

import argparse
import sys
import time

import vtk

import vdls
from vdls import phantoms


def head_transfer_functions():
    color = vtk.vtkColorTransferFunction()
    for v, r, g, b in ((0, 0, 0, 0), (55, 0.55, 0.25, 0.15), (95, 0.9, 0.55, 0.45),
                       (165, 1.0, 0.85, 0.3), (210, 1.0, 1.0, 0.95)):
        color.AddRGBPoint(v, r, g, b)
    opacity = vtk.vtkPiecewiseFunction()
    for v, a in ((0, 0.0), (40, 0.0), (55, 0.05), (90, 0.0), (150, 0.0), (165, 0.5),
                 (200, 0.15), (210, 0.3), (255, 0.3)):
        opacity.AddPoint(v, a)
    return color, opacity


def progress_printer(label):
    def report(obj, _event):
        sys.stdout.write("\r%s: %3d%%" % (label, int(100 * obj.GetProgress())))
        sys.stdout.flush()
    return report


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default="vdls-demo.png")
    parser.add_argument("--size", type=int, default=512, help="image size in pixels")
    parser.add_argument("--shape", type=int, default=128, help="phantom size in voxels")
    args = parser.parse_args(argv)

    image = phantoms.ct_head((args.shape,) * 3)
    color, opacity = head_transfer_functions()

    regions = vdls.vtkHomoRegionFilter()
    regions.SetInputData(image)
    regions.GenerateGeometryOff()
    regions.AddObserver("ProgressEvent", progress_printer("homo-regions"))
    t0 = time.perf_counter()
    regions.Update()
    t_regions = time.perf_counter() - t0
    print()
    boxes = vtk.vtkIntArray()
    nboxes = regions.ComputeVisibleBoxes(opacity, 64, boxes)
    n = image.GetNumberOfPoints()
    print("homo-regions: %d regions in %.3f s (%.1f M voxels/s)"
          % (regions.GetNumberOfRegions(), t_regions, n / t_regions / 1e6))
    print("space leaping: %d boxes cover %.1f%% of the volume"
          % (nboxes, 100.0 * regions.GetLastCoveredVoxels() / n))

    mapper = vtk.vtkGPUVolumeRayCastMapper()
    mapper.SetInputData(image)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    outlines = vtk.vtkAppendPolyData()
    for b in range(nboxes):
        e = [boxes.GetComponent(b, c) for c in range(6)]
        cube = vtk.vtkOutlineSource()
        cube.SetBounds(e[0], e[1], e[2], e[3], e[4], e[5])
        outlines.AddInputConnection(cube.GetOutputPort())
    outline_mapper = vtk.vtkPolyDataMapper()
    outline_mapper.SetInputConnection(outlines.GetOutputPort())
    outline_actor = vtk.vtkActor()
    outline_actor.SetMapper(outline_mapper)
    outline_actor.GetProperty().SetColor(0.2, 0.8, 1.0)

    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    if nboxes:
        renderer.AddActor(outline_actor)
    renderer.SetBackground(0.08, 0.08, 0.12)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(args.size, args.size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Azimuth(35)
    renderer.GetActiveCamera().Elevation(25)
    renderer.ResetCameraClippingRange()
    t0 = time.perf_counter()
    window.Render()
    t_render = time.perf_counter() - t0
    print("rendered %dx%d with vtkGPUVolumeRayCastMapper in %.2f s" % (args.size, args.size, t_render))

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(args.output)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
