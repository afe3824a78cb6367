# SPDX-License-Identifier: BSD-3-Clause
"""vdls-render: render a volume file offscreen into a PNG with the VDLS mapper.

    vdls-render head.vti                          # composite, ct-head preset, head.png
    vdls-render head.nii.gz --blend maximum --size 800 600 -o mip.png
    vdls-render scan.mha --preset ct-bone --azimuth 90 --mapper gpu
    vdls-render scan.nrrd --window 40 400 --frames 8  # time 8 rotating frames

Reads any volume VTK reads, by extension: .vti (vtkXMLImageDataReader), .mha/.mhd
(vtkMetaImageReader), .nii/.nii.gz (vtkNIFTIImageReader), .nrrd/.nhdr (vtkNrrdReader),
.slc (vdls.volumefiles' own decoder, not vtkSLCReader) and legacy .vtk
(vtkStructuredPointsReader; the file must hold structured points / image data).

Damaged files: before a reader sees a file, `vdls.volumefiles.check_file` checks what its
header declares (positive sizes within limits and memory, a known element type, at least
the declared bytes of data); VTK's readers run in a child process, so that a crash inside
one is reported as an error; the errors and warnings VTK emits while reading, the reader's
error code and the image read against the header are checked afterwards. A file that does
not pass is an error that names the file and the fault, never a picture. The volume needs one point-scalar component (``--array`` picks a
point array by name, ``--component`` one component of a multi-component array).

Transfer-function presets (``--preset``):

* ``ct-head``: the project's CT-like table (skin, soft tissue, lesions, bone), placed at
  fixed fractions of the data's scalar range (relative; the default for composite and
  iso-surface, and what ``vdls.demo`` and the examples use).
* ``ct-bone``, ``ct-soft-tissue``: absolute Hounsfield units, for CT data stored in HU
  (bone from about 150 HU; soft tissue from -160 to 240 HU).
* ``mr``: relative to the scalar range (an opacity ramp from 10 % of the range, warm
  grey colours).
* ``mr-brain``: relative, for a skull-stripped T1 brain (the MNI152 template of
  ``vdls.demo``): the cortex opaque and shaded, white matter below it.
* ``grey-ramp``: relative, the paper's semi-transparent filter R = G = B = alpha = D over
  the whole range (the default for maximum, minimum, average and additive).

``--window LO HI`` is a grey ramp over [LO, HI] in data units instead of a preset.

Exit status: 0 on success, 2 for a usage or input error or any other failure (one line
"vdls-render: error: ..." on stderr; ``--debug`` adds the traceback).
"""

import argparse
import sys
import time
import traceback

from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
# The OpenGL implementations behind the abstract render window and GPU mapper.
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

from vdls.errors import InputError
from vdls.pictures import grab, write_image
from vdls.presets import PRESETS, volume_property
from vdls.progress import Progress
from vdls.readers import READERS, as_text, check_input, output_stem, read_volume
from vdls.scenes import BLEND_SETTERS, MAPPERS, check_display, make_mapper

PROG = "vdls-render"

# Blend modes vtkFixedPointVolumeRayCastMapper implements.
FIXED_BLENDS = ("composite", "maximum", "minimum", "additive")


def positive_int(text):
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError("must be a positive integer, got %s" % text)
    return value


def positive_float(text):
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError("must be positive, got %s" % text)
    return value


def build_parser():
    doc = __doc__.split("\n\n")
    parser = argparse.ArgumentParser(
        prog=PROG, description=doc[0].split(": ", 1)[1],
        epilog="Presets: ct-head (relative to the scalar range; default for composite and "
               "isosurface), ct-bone and ct-soft-tissue (Hounsfield units), mr, mr-brain "
               "and grey-ramp (relative; grey-ramp is the default for the other blends).")
    parser.add_argument("input", help="volume file: " + " ".join(sorted(READERS)))
    parser.add_argument("-o", "--output", help="image file to write (.png; default "
                        "<input stem>.png in the current directory)")
    parser.add_argument("--blend", choices=sorted(BLEND_SETTERS),
                        help="blend mode (default composite; isosurface with --iso)")
    tf = parser.add_mutually_exclusive_group()
    tf.add_argument("--preset", choices=PRESETS, help="transfer-function preset")
    tf.add_argument("--window", nargs=2, type=float, metavar=("LO", "HI"),
                    help="grey ramp (colour and opacity) over [LO, HI] in data units")
    parser.add_argument("--iso", type=float, metavar="VALUE",
                        help="iso value (implies --blend isosurface; default 60%% of the "
                             "scalar range)")
    parser.add_argument("--size", nargs=2, type=positive_int, default=(512, 512),
                        metavar=("W", "H"), help="image size in pixels (default 512 512)")
    parser.add_argument("--azimuth", type=float, default=35.0,
                        help="camera azimuth in degrees about the view up (default 35)")
    parser.add_argument("--elevation", type=float, default=25.0,
                        help="camera elevation in degrees (default 25)")
    parser.add_argument("--zoom", type=positive_float, default=1.0,
                        help="camera zoom factor (default 1)")
    parser.add_argument("--parallel", action="store_true", help="parallel projection")
    parser.add_argument("--shade", action=argparse.BooleanOptionalAction, default=True,
                        help="shading for composite and isosurface (default on)")
    parser.add_argument("--sample-distance", type=positive_float, metavar="D",
                        help="ray sample distance in world units (default: automatic, "
                             "the smallest spacing)")
    parser.add_argument("--mapper", choices=MAPPERS, default="vdls",
                        help="vtkVDLSVolumeMapper (default), vtkGPUVolumeRayCastMapper or "
                             "vtkFixedPointVolumeRayCastMapper")
    parser.add_argument("--array", metavar="NAME", help="point array to render (default: "
                        "the active scalars)")
    parser.add_argument("--component", type=int, metavar="K",
                        help="component of multi-component scalars to render")
    parser.add_argument("--background", nargs=3, type=float, default=(0.1, 0.1, 0.15),
                        metavar=("R", "G", "B"), help="background colour (0..1)")
    parser.add_argument("--frames", type=positive_int, metavar="N",
                        help="also time N frames rotating about the view up; prints fps")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress or result line")
    parser.add_argument("--debug", action="store_true",
                        help="on an error, also print the Python traceback")
    return parser


def render(args, progress):
    """Reads, renders and writes as `args` says; returns the result line."""
    check_input(args.input)  # before anything else is set up
    output = args.output or output_stem(args.input) + ".png"
    if not output.lower().endswith((".png", ".jpg", ".jpeg")):
        raise InputError("%s: the output must be a .png (or .jpg) file" % output)
    if args.blend is None:
        args.blend = "isosurface" if args.iso is not None else "composite"
    if args.iso is not None and args.blend != "isosurface":
        raise InputError("--iso is for --blend isosurface, not %s" % args.blend)
    if args.mapper == "fixed" and args.blend not in FIXED_BLENDS:
        raise InputError("--mapper fixed has no %s blend (it has: %s)"
                         % (args.blend, ", ".join(FIXED_BLENDS)))
    image = read_volume(args.input, progress, args.array, args.component)
    mapper = make_mapper(args.mapper, args.blend, args.sample_distance)
    prop, (lo, hi) = volume_property(image, args.blend, args.preset, args.window, args.shade,
                                     args.iso, prog=PROG)
    mapper.SetInputData(image)

    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(*args.background)
    window = vtkRenderWindow()
    check_display(window)
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(*args.size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    camera = renderer.GetActiveCamera()
    camera.Azimuth(args.azimuth)
    camera.Elevation(args.elevation)
    camera.OrthogonalizeViewUp()
    if args.parallel:
        camera.ParallelProjectionOn()
    camera.Zoom(args.zoom)
    renderer.ResetCameraClippingRange()

    progress.show("rendering...")
    t0 = time.perf_counter()
    window.Render()
    seconds = time.perf_counter() - t0
    picture = grab(window)
    samples = mapper.GetNumberOfSamplesLastRender() if args.mapper == "vdls" else None

    fps = None
    if args.frames:
        t1 = time.perf_counter()
        for i in range(args.frames):
            progress.show("rendering... frame %d/%d" % (i + 1, args.frames))
            camera.Azimuth(360.0 / args.frames)
            window.Render()
        fps = args.frames / (time.perf_counter() - t1)
        if args.mapper == "vdls":
            samples = mapper.GetNumberOfSamplesLastRender()

    write_image(picture, output)
    dims = image.GetDimensions()
    line = "%dx%d %s, %s mapper, %dx%dx%d volume [%g, %g], %.3f s" % (
        args.size[0], args.size[1], args.blend, args.mapper, dims[0], dims[1], dims[2],
        lo, hi, seconds)
    if samples is not None:
        line += ", %.3g M samples" % (samples / 1e6)
    if fps is not None:
        line += ", %d frames at %.2f fps" % (args.frames, fps)
        if samples is not None:
            line += " (%.3g M samples/s)" % (samples * fps / 1e6)
    return line + " -> " + output


def main(argv=None):
    """Command-line entry point; returns the exit status (0, or 2 for errors).

    Every failure, expected (InputError) or not (any other exception), ends in one line
    "vdls-render: error: ..." on stderr and status 2; with --debug the traceback follows.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    progress = Progress(quiet=args.quiet)
    try:
        line = render(args, progress)
    except Exception as error:  # noqa: B902: every failure is one line
        progress.clear()
        if isinstance(error, InputError):
            text = str(error)
        else:
            text = "%s: %s" % (type(error).__name__, as_text(str(error)) or "(no message)")
            text += "" if args.debug else " (--debug shows where)"
        text = " ".join(text.split())   # one line, whatever the message holds
        sys.stderr.write("%s: error: %s\n" % (PROG, text))
        if args.debug:
            traceback.print_exc(file=sys.stderr)
        sys.stderr.flush()
        return 2
    progress.done(line)
    return 0



if __name__ == "__main__":
    sys.exit(main())
