# SPDX-License-Identifier: BSD-3-Clause
"""The main job: render a generated CT-like head with the VDLS mapper, side by side with
vtkGPUVolumeRayCastMapper, and print speed, samples/s and PSNR.

    /usr/bin/python3 -m vdls.demo --output vdls-demo.png [--size 512] [--shape 128]
"""

import argparse
import sys
import time

import vtk

import vdls
from vdls import phantoms, scenes
from vdls.pictures import grab, psnr, write_image
from vdls.progress import Progress, observer


def head_transfer_functions():
    """Colour and opacity of the demo head (also used by the examples)."""
    return scenes.ct_transfer_functions(0.0, 255.0)


def timed_frames(window, renderer, frames):
    """Renders `frames` frames rotating 360/frames degrees each; returns seconds per frame."""
    window.Render()  # warm-up: uploads, shader compilation
    t0 = time.perf_counter()
    for _ in range(frames):
        renderer.GetActiveCamera().Azimuth(360.0 / frames)
        window.Render()
    return (time.perf_counter() - t0) / frames


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default="vdls-demo.png")
    parser.add_argument("--size", type=int, default=512, help="image size in pixels")
    parser.add_argument("--shape", type=int, default=128, help="phantom size in voxels")
    parser.add_argument("--frames", type=int, default=4, help="timed frames per mapper")
    args = parser.parse_args(argv)

    image = phantoms.ct_head((args.shape,) * 3)
    n = image.GetNumberOfPoints()

    regions = vdls.vtkHomoRegionFilter()
    regions.SetInputData(image)
    regions.GenerateGeometryOff()
    progress = Progress(sys.stdout)
    regions.AddObserver("ProgressEvent", observer("homo-regions", progress))
    t0 = time.perf_counter()
    regions.Update()
    t_regions = time.perf_counter() - t0
    progress.done("homo-regions: 100%")
    _, opacity = head_transfer_functions()
    boxes = vtk.vtkIntArray()
    nboxes = regions.ComputeVisibleBoxes(opacity, 512, boxes)  # the mapper's default budget
    print("homo-regions: %d regions in %.3f s; %d space-leaping boxes cover %.1f%% of the volume"
          % (regions.GetNumberOfRegions(), t_regions, nboxes,
             100.0 * regions.GetLastCoveredVoxels() / n))

    results = {}
    for name, cls in (("VDLS", vdls.vtkVDLSVolumeMapper), ("VTK GPU", vtk.vtkGPUVolumeRayCastMapper)):
        mapper = cls()
        window, renderer, _ = scenes.make_scene(mapper, image, size=args.size)
        spf = timed_frames(window, renderer, args.frames)
        samples = mapper.GetNumberOfSamplesLastRender() if name == "VDLS" else None
        results[name] = (spf, samples, grab(window), window)
        print("%-8s %6.2f fps%s" % (name, 1.0 / spf, "" if samples is None else
              "  %.1f M samples/s (%d passes of %d layers)" % (
                  samples / spf / 1e6, mapper.GetNumberOfPassesLastRender(),
                  mapper.GetLayersPerPass())))
    p = psnr(results["VDLS"][2], results["VTK GPU"][2])
    print("VDLS / VTK GPU speed: %.2fx; PSNR of VDLS against VTK GPU: %.2f dB"
          % (results["VTK GPU"][0] / results["VDLS"][0], p))

    write_image(results["VDLS"][2], args.output)
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
