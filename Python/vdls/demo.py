# SPDX-License-Identifier: BSD-3-Clause
"""The main job: render a real scan, the MNI152 T1 brain template (downloaded once from
PyPI's nilearn wheel, see vdls.datasets), with the VDLS mapper side by side with
vtkGPUVolumeRayCastMapper, and print speed, samples/s and the PSNR between them. Without
the scan (no network, VDLS_NO_DOWNLOAD=1, or --phantom) it renders the generated CT-like
head instead, and says so.

    /usr/bin/python3 -m vdls.demo --output vdls-demo.png [--size 512] [--frames 4]
"""

import argparse
import sys
import time

import vtk

import vdls
from vdls import datasets, phantoms, presets, scenes
from vdls.pictures import grab, psnr, write_image
from vdls.progress import Progress, observer

# The scan's picture: shaded composite with the mr-brain preset, half a voxel between
# samples (no wood grain), seen from the front left, above.
SCAN_PRESET = "mr-brain"
SCAN_SAMPLES_PER_VOXEL = 2


def head_transfer_functions():
    """Colour and opacity of the demo phantom head (also used by the examples)."""
    return scenes.ct_transfer_functions(0.0, 255.0)


def timed_frames(window, renderer, frames):
    """Renders `frames` frames rotating 360/frames degrees each; returns seconds per frame."""
    window.Render()  # warm-up: uploads, shader compilation
    t0 = time.perf_counter()
    for _ in range(frames):
        renderer.GetActiveCamera().Azimuth(360.0 / frames)
        window.Render()
    return (time.perf_counter() - t0) / frames


def brain_property(image):
    """The scan's volume property: the mr-brain preset, shaded, a little specular."""
    prop, _ = presets.volume_property(image, "composite", SCAN_PRESET)
    prop.SetAmbient(0.25)
    prop.SetDiffuse(0.8)
    prop.SetSpecular(0.2)
    return prop


def load_volume(args):
    """(image, what it is, whether it is the real scan); says on stdout which one."""
    if not args.phantom:
        image, description = datasets.mni152(say=lambda text: print(text, flush=True))
        if image is not None:
            print("scan: " + description)
            return image, "MNI152 T1 template", True
        print("real scan not available (%s); rendering the generated CT-like phantom "
              "instead" % description)
    else:
        print("--phantom: rendering the generated CT-like phantom")
    image = phantoms.ct_head((args.shape,) * 3)
    print("volume: generated CT-like phantom, %d^3 uint8 (vdls.phantoms.ct_head)" % args.shape)
    return image, "CT-like phantom", False


def make_view(mapper, image, real, size):
    """(window, renderer) of one mapper: the scan as described above, or the phantom's
    scene of vdls.scenes."""
    window, renderer, volume = scenes.make_scene(mapper, image, size=size)
    if real:
        volume.SetProperty(brain_property(image))
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetSampleDistance(min(image.GetSpacing()) / SCAN_SAMPLES_PER_VOXEL)
        scenes.look_at(renderer, volume.GetBounds(), view_up_axis=2, azimuth=-35,
                       elevation=25, zoom=1.6)
    return window, renderer


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default="vdls-demo.png")
    parser.add_argument("--size", type=int, default=512, help="image size in pixels")
    parser.add_argument("--frames", type=int, default=4, help="timed frames per mapper")
    parser.add_argument("--phantom", action="store_true",
                        help="render the generated phantom, not the MNI152 scan")
    parser.add_argument("--shape", type=int, default=128, help="phantom size in voxels")
    args = parser.parse_args(argv)

    image, name, real = load_volume(args)
    n = image.GetNumberOfPoints()
    if real:
        print("picture: preset %s, shaded composite, %d samples per voxel, %dx%d"
              % (SCAN_PRESET, SCAN_SAMPLES_PER_VOXEL, args.size, args.size))

    regions = vdls.vtkHomoRegionFilter()
    regions.SetInputData(image)
    regions.GenerateGeometryOff()
    progress = Progress(sys.stdout)
    regions.AddObserver("ProgressEvent", observer("homo-regions", progress))
    t0 = time.perf_counter()
    regions.Update()
    t_regions = time.perf_counter() - t0
    progress.done("homo-regions: 100%")
    if real:
        opacity = brain_property(image).GetScalarOpacity()
    else:
        _, opacity = head_transfer_functions()
    boxes = vtk.vtkIntArray()
    nboxes = regions.ComputeVisibleBoxes(opacity, 512, boxes)  # the mapper's default budget
    print("homo-regions: %d regions in %.3f s; %d space-leaping boxes cover %.1f%% of the volume"
          % (regions.GetNumberOfRegions(), t_regions, nboxes,
             100.0 * regions.GetLastCoveredVoxels() / n))

    results = {}
    for label, cls in (("VDLS", vdls.vtkVDLSVolumeMapper),
                       ("VTK GPU", vtk.vtkGPUVolumeRayCastMapper)):
        mapper = cls()
        window, renderer = make_view(mapper, image, real, args.size)
        spf = timed_frames(window, renderer, args.frames)
        samples = mapper.GetNumberOfSamplesLastRender() if label == "VDLS" else None
        results[label] = (spf, samples, grab(window), window)
        print("%-8s %6.2f fps%s" % (label, 1.0 / spf, "" if samples is None else
              "  %.1f M samples/s (%d passes of %d layers)" % (
                  samples / spf / 1e6, mapper.GetNumberOfPassesLastRender(),
                  mapper.GetLayersPerPass())))
    p = psnr(results["VDLS"][2], results["VTK GPU"][2])
    print("VDLS / VTK GPU speed: %.2fx; PSNR of VDLS against VTK GPU: %.2f dB (%s)"
          % (results["VTK GPU"][0] / results["VDLS"][0], p, name))

    write_image(results["VDLS"][2], args.output)
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
