# SPDX-License-Identifier: BSD-3-Clause
"""Test helpers: capture a render window, compare against a baseline with an explicit
threshold, save the test image and a difference image on failure, and PSNR.

Baselines live in the directory named by VDLS_BASELINE_DIR (set by ctest); failed images
go to VDLS_TEST_OUTPUT_DIR.
"""

import os
import sys

import numpy as np
from vtkmodules.vtkImagingCore import vtkImageExtractComponents
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter

from vdls import pictures
# The package's PSNR and picture conversions, under the names the tests use.
from vdls.pictures import as_array as to_numpy  # noqa: F401
from vdls.pictures import psnr  # noqa: F401
from vdls.pictures import to_image as array_to_image  # noqa: F401

BASELINE_DIR = os.environ.get("VDLS_BASELINE_DIR", os.path.join(os.getcwd(), "Baseline"))
OUTPUT_DIR = os.environ.get("VDLS_TEST_OUTPUT_DIR", os.getcwd())


class ImageMismatch(AssertionError):
    """An image differs from its baseline by more than the threshold."""


def capture(window, render=True):
    """The window's colour buffer as an RGB vtkImageData (of a new render, or with
    render=False of the last one)."""
    return pictures.to_image(pictures.grab(window, render=render))


def psnr_against_fresh(window, volume, make_mapper):
    """PSNR between what `volume`'s mapper draws now and what a new mapper from
    `make_mapper()`, on the same input, draws from scratch in its place (state left by
    earlier renders must not change the picture)."""
    mapper = volume.GetMapper()
    now = capture(window)
    fresh = make_mapper()
    if mapper.GetNumberOfInputConnections(0):
        fresh.SetInputConnection(mapper.GetInputConnection(0, 0))
    else:
        fresh.SetInputData(mapper.GetInput())
    volume.SetMapper(fresh)
    try:
        scratch = capture(window)
    finally:
        volume.SetMapper(mapper)
    return psnr(now, scratch)


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    if image.GetNumberOfScalarComponents() > 3:
        rgb = vtkImageExtractComponents()
        rgb.SetInputData(image)
        rgb.SetComponents(0, 1, 2)
        rgb.Update()
        image = rgb.GetOutput()
    return image


def write_png(image, path):
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()


def image_error(test, baseline):
    """The error metric of a comparison: root-mean-square difference in 8-bit units
    (0 = identical, 255 = black against white everywhere), and the largest channel error."""
    a, b = to_numpy(test), to_numpy(baseline)
    if a.shape != b.shape:
        return float("inf"), float("inf")
    d = np.abs(a - b)
    return float(np.sqrt(np.mean(d * d))), float(d.max())


def compare(test, name, threshold, baseline_dir=None):
    """Compares `test` (vtkImageData or render window) with `<baseline_dir>/<name>.png`.

    Passes when the RMS difference is at most `threshold` (8-bit units). Otherwise, and when
    the baseline is missing or of another size, it writes `<name>.png` (the test image) and
    `<name>.diff.png` (the absolute difference, amplified x4) to OUTPUT_DIR and raises
    ImageMismatch. Returns the RMS error.
    """
    if not hasattr(test, "GetPointData"):
        test = capture(test)
    baseline_dir = baseline_dir or BASELINE_DIR
    path = os.path.join(baseline_dir, name + ".png")
    os.makedirs(OUTPUT_DIR, exist_ok=True)
    out_test = os.path.join(OUTPUT_DIR, name + ".png")
    if not os.path.exists(path):
        write_png(test, out_test)
        raise ImageMismatch("no baseline %s; test image written to %s" % (path, out_test))
    baseline = read_png(path)
    rms, worst = image_error(test, baseline)
    if rms <= threshold:
        return rms
    write_png(test, out_test)
    if rms != float("inf"):
        diff = np.clip(4.0 * np.abs(to_numpy(test) - to_numpy(baseline)), 0, 255)
        write_png(array_to_image(diff.astype(np.uint8)), os.path.join(OUTPUT_DIR, name + ".diff.png"))
    raise ImageMismatch("%s: RMS error %.3f > threshold %.3f (max channel error %.0f); "
                        "test image in %s" % (name, rms, threshold, worst, out_test))


def fail(message):
    print("FAILED:", message, file=sys.stderr)
    sys.exit(1)


class Checks:
    """A test's checks: each prints ok / FAILED with its message; finish() fails the test
    (listing the failed ones) if any failed, else prints `passed`."""

    def __init__(self):
        self.failures = []

    def __call__(self, ok, message):
        print(("  ok      " if ok else "  FAILED  ") + message)
        if not ok:
            self.failures.append(message)
        return ok

    def finish(self, passed, fail_with=None):
        if self.failures:
            (fail_with or fail)("%d check(s) failed:\n  " % len(self.failures) +
                                "\n  ".join(self.failures))
        print(passed)


def collect_messages(obj, *events):
    """Lists of the messages `obj` sends with each of `events` ("WarningEvent",
    "ErrorEvent"), filled as they come: {event: [message, ...]}."""
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_STRING
    got = {e: [] for e in events}

    def observer(event):
        @calldata_type(VTK_STRING)
        def on(caller, name, message):
            got[event].append(message)
        return on

    for e in events:
        obj.AddObserver(e, observer(e))
    return got
