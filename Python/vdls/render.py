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
not pass is an error that names the file and the fault, never a picture.

What is drawn: the active point scalars, or ``--array NAME``; ``--cell-data`` takes them
from the cell data instead (one value per cell). An array of 2 to 4 components is drawn as
independent components (each over its own range, in its own colour, or with ``--preset``'s
functions), ``--component K`` draws one of them, ``--rgba`` draws 4 components as RGBA
colour (opacity from the fourth) or 2 as luminance and alpha. ``--mask FILE`` reads a mask
volume of the same dimensions: binary (outside it is transparent), or with ``--labels`` a
label map (each label value its own colour, blended in by ``--mask-blend F``).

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

from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume)
# The OpenGL implementations behind the abstract render window and GPU mapper.
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

from vdls.errors import InputError
from vdls.pictures import grab, write_image
from vdls.presets import PRESETS, components_property, volume_property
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


def component_mode(scalars, rgba):
    """independent, la or rgba for the 2-4 component `scalars` (`rgba`: --rgba given)."""
    if not rgba:
        return "independent"
    return "rgba" if scalars.GetNumberOfComponents() == 4 else "la"


# Label colours of --labels (label 1, 2, ...; repeated past the last).
LABEL_COLORS = ((0.9, 0.25, 0.2), (0.25, 0.8, 0.3), (0.3, 0.45, 0.95), (0.95, 0.8, 0.2),
                (0.7, 0.35, 0.85), (0.2, 0.8, 0.8))


def mask_volume(mapper, prop, image, args, progress):
    """--mask FILE (--labels, --mask-blend): the mask volume on `mapper`, its labels' colours
    on `prop`."""
    if args.mapper == "fixed":
        raise InputError("--mapper fixed has no masks")
    mask = read_volume(args.mask, progress)
    if mask.GetDimensions() != image.GetDimensions():
        raise InputError("%s: the mask is %s, the volume %s: they must have the same "
                         "dimensions" % (args.mask, "x".join(map(str, mask.GetDimensions())),
                                         "x".join(map(str, image.GetDimensions()))))
    mapper.SetMaskInput(mask)
    if not args.labels:
        mapper.SetMaskTypeToBinary()
        return
    mapper.SetMaskTypeToLabelMap()
    mapper.SetMaskBlendFactor(args.mask_blend)
    top = int(min(mask.GetPointData().GetScalars().GetRange()[1], 255))
    lo, hi = image.GetPointData().GetScalars().GetRange()
    for label in range(1, top + 1):
        color = vtkColorTransferFunction()
        color.AddRGBPoint(lo, *LABEL_COLORS[(label - 1) % len(LABEL_COLORS)])
        color.AddRGBPoint(hi, *LABEL_COLORS[(label - 1) % len(LABEL_COLORS)])
        prop.SetLabelColor(label, color)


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
    parser.add_argument("--cell-data", action="store_true",
                        help="draw a cell array (the active cell scalars, or --array NAME)")
    parser.add_argument("--rgba", action="store_true",
                        help="dependent components: 4 as RGBA colour (opacity from the "
                             "fourth), 2 as luminance and alpha")
    parser.add_argument("--mask", metavar="FILE",
                        help="mask volume of the same dimensions (binary: outside it is "
                             "transparent)")
    parser.add_argument("--labels", action="store_true",
                        help="the mask is a label map: each label its own colour")
    parser.add_argument("--mask-blend", type=float, default=1.0, metavar="F",
                        help="label map blend factor (0: labels unseen, 1: label colours)")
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
    image = read_volume(args.input, progress, args.array, args.component, cells=args.cell_data,
                        components=True)
    mapper = make_mapper(args.mapper, args.blend, args.sample_distance)
    data = image.GetCellData() if args.cell_data else image.GetPointData()
    scalars = data.GetScalars()
    if scalars.GetNumberOfComponents() > 1 or args.rgba:
        if args.mapper == "fixed" and not args.rgba:
            raise InputError("--mapper fixed draws several components only as --rgba")
        prop, (lo, hi) = components_property(scalars, component_mode(scalars, args.rgba),
                                             args.blend, args.preset, args.window, args.shade)
    else:
        prop, (lo, hi) = volume_property(image, args.blend, args.preset, args.window,
                                         args.shade, args.iso, prog=PROG, scalars=scalars)
    mapper.SetInputData(image)
    if args.cell_data:
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectScalarArray(scalars.GetName())
    if args.mask:
        mask_volume(mapper, prop, image, args, progress)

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
