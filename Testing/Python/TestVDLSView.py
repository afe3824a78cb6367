# SPDX-License-Identifier: BSD-3-Clause
"""vdls-view, the interactive viewer, driven by a recorded interaction
(vtkInteractorEventRecorder playing an event string) under Xvfb: a trackball rotation
turns the camera and changes the picture; 'b' switches the blend mode, 'p' the preset, 'a'
the accelerations (more samples, the same picture); the status line names the state and
gives the frame rate and the samples per frame, and is drawn in the lower left; the volume
fills the centre of the window; Esc quits. The launcher answers --help and a bad file with
one error line and status 2.

    python3 TestVDLSView.py <build>/bin/vdls-view
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from vtkmodules.vtkIOImage import vtkNIFTIImageWriter
from vtkmodules.vtkRenderingCore import vtkInteractorEventRecorder

import vdls_testing as t
from vdls import phantoms, pictures, view

LAUNCHER = sys.argv[1]
W, H = 400, 360
check = t.Checks()

work = tempfile.mkdtemp(prefix="TestVDLSView-")
scan = os.path.join(work, "head.nii.gz")
writer = vtkNIFTIImageWriter()
writer.SetFileName(scan)
writer.SetInputData(phantoms.ct_head((64, 64, 64)))
writer.Write()

viewer = view.make_viewer([scan, "--size", str(W), str(H)])
viewer.interactor.Initialize()
viewer.window.Render()
viewer.window.Render()            # a second frame: the status line has the first one's time
recorder = vtkInteractorEventRecorder()
recorder.SetInteractor(viewer.interactor)


def play(*events):
    """Plays `events` (VTK's event-stream lines without the header) and returns the
    picture of the last render."""
    recorder.SetInputString("# StreamVersion 1.1\n" + "\n".join(events) + "\n")
    recorder.ReadFromInputStringOn()
    recorder.Play()
    return pictures.grab(viewer.window)


def key(sym):
    code = ord(sym) if len(sym) == 1 else 27
    return ["KeyPressEvent %d %d 0 %d 1 %s" % (W // 2, H // 2, code, sym),
            "CharEvent %d %d 0 %d 1 %s" % (W // 2, H // 2, code, sym),
            "KeyReleaseEvent %d %d 0 %d 1 %s" % (W // 2, H // 2, code, sym)]


def rotation(dx, dy):
    x, y = W // 2, H // 2
    moves = ["MouseMoveEvent %d %d 0 0 0 0" % (x + dx * i // 8, y + dy * i // 8)
             for i in range(1, 9)]
    return (["MouseMoveEvent %d %d 0 0 0 0" % (x, y), "LeftButtonPressEvent %d %d 0 0 0 0"
             % (x, y)] + moves + ["LeftButtonReleaseEvent %d %d 0 0 0 0" % (x + dx, y + dy)])


def scene(picture):
    """The picture without the text lines (status at the bottom, keys at the top)."""
    return picture[50:H - 25]


def samples():
    return viewer.mapper.GetNumberOfSamplesLastRender()


first = pictures.grab(viewer.window)
status = viewer.status.GetInput()
print("status line:", status)
check(re.search(r"head\.nii\.gz, composite, ct-head, accelerations on\n"
                r"[\d.]+ fps \(\d+ ms\), [\d.]+ M samples/frame", status or "") is not None,
      "the status line names the file, blend, preset and accelerations, fps and samples")
background = first[H - 2, W - 2]
fg = np.any(np.abs(first - background) > 10, axis=2)
centre = fg[H // 3:2 * H // 3, W // 3:2 * W // 3].mean()
check(centre > 0.9, "the volume fills the centre third (%.0f%%)" % (100 * centre))
text = first[2:26, 4:300]
bright = np.all(text > 200, axis=2).sum()
check(bright > 100, "the status line is drawn in the lower left (%d bright pixels)" % bright)

camera = viewer.renderer.GetActiveCamera()
before = camera.GetPosition()
turned = play(*(rotation(90, 0) + rotation(0, -40)))
moved = np.linalg.norm(np.subtract(camera.GetPosition(), before))
check(moved > 1.0, "the trackball rotation moved the camera (%.1f world units)" % moved)
check(pictures.psnr(turned, first) < 30, "the rotated picture differs (%.1f dB from the first)"
      % pictures.psnr(turned, first))

on_samples = samples()
mip = play(*key("b"))
check(viewer.blend == "maximum" and viewer.mapper.GetBlendMode() ==
      viewer.mapper.MAXIMUM_INTENSITY_BLEND, "'b' switches to the maximum intensity blend")
check(pictures.psnr(mip, turned) < 25, "the maximum intensity picture differs (%.1f dB)"
      % pictures.psnr(mip, turned))
play(*key("b"))
check(viewer.blend == "minimum", "'b' again: minimum")
for _ in range(4):
    play(*key("b"))
check(viewer.blend == "composite", "six 'b's go round the six blend modes")
preset = viewer.preset
recolored = play(*key("p"))
check(viewer.preset != preset and viewer.preset in viewer.status_line(),
      "'p' switches the preset (%s -> %s)" % (preset, viewer.preset))
check(pictures.psnr(recolored, turned) < 30, "the new preset changes the picture (%.1f dB)"
      % pictures.psnr(recolored, turned))
play(*key("p"))
on_picture = play(*key("p"))
on_samples = samples()
off_picture = play(*key("a"))
off_samples = samples()
check(not viewer.mapper.GetSpaceLeaping() and not viewer.mapper.GetScreenQuadtree()
      and "accelerations off" in viewer.status.GetInput(), "'a' switches the accelerations off")
check(off_samples > 1.2 * on_samples, "without them more samples per frame (%.2f M, with "
      "them %.2f M)" % (off_samples / 1e6, on_samples / 1e6))
check(pictures.psnr(scene(off_picture), scene(on_picture)) > 45,
      "and the same picture (%.1f dB, the text lines left out)"
      % pictures.psnr(scene(off_picture), scene(on_picture)))
play(*key("a"))
check(viewer.mapper.GetSpaceLeaping(), "'a' again switches them on")
pictures.write_image(pictures.grab(viewer.window), os.path.join(t.OUTPUT_DIR,
                                                                 "TestVDLSView.png"))
check(not viewer.done, "not done before Esc")
play(*key("Escape"))
check(viewer.done, "Esc quits")

proc = subprocess.run([LAUNCHER, "--help"], capture_output=True, text=True, timeout=60)
check(proc.returncode == 0 and "b the next blend mode" in " ".join(proc.stdout.split()),
      "vdls-view --help lists the keys")
proc = subprocess.run([LAUNCHER, os.path.join(work, "missing.nii.gz")], capture_output=True,
                      text=True, timeout=60)
check(proc.returncode == 2 and proc.stderr.strip().splitlines() ==
      ["vdls-view: error: %s: no such file" % os.path.join(work, "missing.nii.gz")],
      "a missing file: one error line, status 2 (%r)" % proc.stderr.strip())
shutil.rmtree(work, ignore_errors=True)
check.finish("TestVDLSView passed")
sys.exit(0)
