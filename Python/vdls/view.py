# SPDX-License-Identifier: BSD-3-Clause
"""vdls-view: look around a volume interactively with the VDLS mapper.

    vdls-view head.nii.gz                 # a volume file (what vdls-render reads)
    vdls-view                             # the MNI152 template of vdls.demo (or the phantom)
    vdls-view scan.mha --blend maximum --preset grey-ramp --size 1024 768

Mouse: VTK's trackball camera (left: rotate, middle or shift-left: pan, right or wheel:
zoom). Keys: b the next blend mode, p the next transfer-function preset, a the
accelerations on/off (space leaping, brick skipping, the screen quadtree, early ray
termination), r reset the camera, Esc or q quit. The two lines at the bottom give the mapper's
state, the frame rate and the samples evaluated in the last frame.

Exit status: 0, or 2 for a usage or input error (one line "vdls-view: error: ...").
"""

import argparse
import sys
import time
import traceback

from vtkmodules.vtkInteractionStyle import vtkInteractorStyleTrackballCamera
from vtkmodules.vtkRenderingCore import (vtkRenderer, vtkRenderWindow,
                                         vtkRenderWindowInteractor, vtkTextActor, vtkVolume)
import vtkmodules.vtkRenderingFreeType  # noqa: F401 (text actors)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

from vdls import datasets, phantoms, presets, readers, scenes
from vdls.errors import InputError
from vdls.progress import Progress

PROG = "vdls-view"
BLENDS = ("composite", "maximum", "minimum", "average", "additive", "isosurface")
# The accelerations 'a' switches (the mapper's boolean settings).
ACCELERATIONS = ("SpaceLeaping", "BrickSkipping", "ScreenQuadtree", "EarlyRayTermination")
HELP = "b blend   p preset   a accelerations   r reset camera   Esc quit"


class Viewer:
    """A window with `image` drawn by vtkVDLSVolumeMapper, a trackball camera, the keys of
    the module's description and a status line (a vtkTextActor). `interactor` is ready for
    Start() or for recorded events."""

    def __init__(self, image, name, blend="composite", preset=None, size=(800, 700),
                 view_up_axis=1):
        import vdls
        self.image, self.name = image, name
        self.blend = blend
        self.preset = preset or presets.default_preset(blend)
        self.accelerations = True
        self.frame_seconds = None
        self.done = False
        self.mapper = vdls.vtkVDLSVolumeMapper()
        self.mapper.SetInputData(image)
        self.volume = vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(0.1, 0.1, 0.15)
        self.renderer.AddVolume(self.volume)
        self.status = vtkTextActor()
        self.status.SetPosition(8, 8)
        self.status.GetTextProperty().SetFontSize(15)
        self.status.GetTextProperty().SetFontFamilyToCourier()
        self.renderer.AddActor2D(self.status)
        self.help = vtkTextActor()
        self.help.SetInput(HELP)
        self.help.GetTextProperty().SetFontSize(12)
        self.help.GetTextProperty().SetColor(0.7, 0.7, 0.75)
        self.help.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
        self.help.SetPosition(0.01, 0.96)
        self.renderer.AddActor2D(self.help)
        self.window = vtkRenderWindow()
        scenes.check_display(self.window)
        self.window.SetSize(*size)
        self.window.SetMultiSamples(0)
        self.window.SetWindowName("%s: %s" % (PROG, name))
        self.window.AddRenderer(self.renderer)
        self.interactor = vtkRenderWindowInteractor()
        self.interactor.SetRenderWindow(self.window)
        self.interactor.SetInteractorStyle(vtkInteractorStyleTrackballCamera())
        # The style's own keys (p: pick, a/j/t: modes, w/s: wireframe/surface, ...) would
        # clash with ours: the viewer takes every key itself.
        self.interactor.RemoveObservers("CharEvent")
        self.interactor.AddObserver("KeyPressEvent", self.on_key)
        self.renderer.AddObserver("StartEvent", self.on_start)
        self.window.AddObserver("StartEvent", self.on_window_start)
        self.window.AddObserver("EndEvent", self.on_window_end)
        self.view_up_axis = view_up_axis
        self.apply()
        self.reset_camera()

    # --- state -------------------------------------------------------------------------
    def apply(self):
        """Sets the mapper and property from the blend, the preset and the accelerations."""
        getattr(self.mapper, scenes.BLEND_SETTERS[self.blend])()
        prop, _ = presets.volume_property(self.image, self.blend, self.preset, prog=PROG)
        if self.blend == "isosurface":
            opacity = prop.GetScalarOpacity()     # an opaque surface in the preset's colours
            lo, hi = self.image.GetPointData().GetScalars().GetRange()
            opacity.RemoveAllPoints()
            opacity.AddPoint(lo, 1.0)
            opacity.AddPoint(hi, 1.0)
        self.volume.SetProperty(prop)
        for name in ACCELERATIONS:
            getattr(self.mapper, "Set" + name)(self.accelerations)

    def reset_camera(self):
        scenes.look_at(self.renderer, self.image.GetBounds(), self.view_up_axis,
                       azimuth=-35 if self.view_up_axis == 2 else 35, elevation=25,
                       zoom=1.3)

    def status_line(self):
        samples = self.mapper.GetNumberOfSamplesLastRender()
        fps = ("%.2f fps (%.0f ms)" % (1.0 / self.frame_seconds, 1000 * self.frame_seconds)
               if self.frame_seconds else "- fps")
        # No "|": VTK's text renderer takes it as a column separator.
        return "%s, %s, %s, accelerations %s\n%s, %.2f M samples/frame" % (
            self.name, self.blend, self.preset, "on" if self.accelerations else "off", fps,
            samples / 1e6)

    # --- events ------------------------------------------------------------------------
    def on_window_start(self, *_):
        self.t0 = time.perf_counter()

    def on_window_end(self, *_):
        self.frame_seconds = time.perf_counter() - self.t0

    def on_start(self, *_):
        # The previous frame's numbers: this frame's are known only once it is drawn.
        self.status.SetInput(self.status_line())

    def on_key(self, interactor, _event):
        key = interactor.GetKeySym() or ""
        if key in ("Escape", "q", "Q"):
            self.done = True
            interactor.TerminateApp()
            return
        if key in ("b", "B"):
            self.blend = BLENDS[(BLENDS.index(self.blend) + 1) % len(BLENDS)]
        elif key in ("p", "P"):
            self.preset = presets.PRESETS[(presets.PRESETS.index(self.preset) + 1)
                                          % len(presets.PRESETS)]
        elif key in ("a", "A"):
            self.accelerations = not self.accelerations
        elif key in ("r", "R"):
            self.reset_camera()
        else:
            return
        self.apply()
        self.window.Render()
        self.window.Render()      # once more: the status line then gives the new state's frame

    def start(self):
        self.interactor.Initialize()
        self.window.Render()
        self.interactor.Start()


def load(args, progress):
    """(image, name, view-up axis) of the file, or of the MNI152 scan, or the phantom."""
    if args.input:
        image = readers.read_volume(args.input, progress, args.array, args.component)
        return image, args.input.split("/")[-1], 1
    image, description = datasets.mni152(say=progress.done)
    if image is not None:
        progress.done("scan: " + description)
        return image, "MNI152", 2
    progress.done("no file given and the MNI152 template is not available (%s): the "
                  "generated phantom" % description)
    return phantoms.ct_head((128,) * 3), "phantom", 1


def build_parser():
    doc = __doc__.split("\n\n")
    parser = argparse.ArgumentParser(prog=PROG, description=doc[0].split(": ", 1)[1],
                                     epilog=doc[2].replace("\n", " "))
    parser.add_argument("input", nargs="?", help="volume file: " + " ".join(
        sorted(readers.READERS)) + " (default: the MNI152 template, else the phantom)")
    parser.add_argument("--blend", choices=BLENDS, default="composite", help="first blend mode")
    parser.add_argument("--preset", choices=presets.PRESETS,
                        help="first preset (default: mr-brain for the MNI152 template, "
                             "else ct-head, or grey-ramp for the projections)")
    parser.add_argument("--size", nargs=2, type=int, default=(800, 700), metavar=("W", "H"))
    parser.add_argument("--array", metavar="NAME", help="point array to render")
    parser.add_argument("--component", type=int, metavar="K",
                        help="component of multi-component scalars to render")
    parser.add_argument("--debug", action="store_true",
                        help="on an error, also print the Python traceback")
    return parser


def make_viewer(argv=None, progress=None):
    """The Viewer for the command line `argv`, not started (what the tests drive)."""
    args = build_parser().parse_args(argv)
    if min(args.size) <= 0:
        raise InputError("--size W H must be positive (got %d %d)" % tuple(args.size))
    progress = progress or Progress()
    image, name, up = load(args, progress)
    preset = args.preset or ("mr-brain" if name == "MNI152" else None)
    return Viewer(image, name, args.blend, preset, tuple(args.size), up)


def main(argv=None):
    debug = "--debug" in (sys.argv[1:] if argv is None else argv)
    try:
        viewer = make_viewer(argv)
        viewer.start()
    except Exception as error:  # noqa: B902: every failure is one line
        text = str(error) if isinstance(error, InputError) else "%s: %s" % (
            type(error).__name__, error)
        sys.stderr.write("%s: error: %s\n" % (PROG, " ".join(text.split())))
        if debug:
            traceback.print_exc(file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
