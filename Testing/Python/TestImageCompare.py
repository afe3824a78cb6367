# SPDX-License-Identifier: BSD-3-Clause
"""The comparison helper passes on the right baseline, and fails, writing the test and
difference images, on a broken or a missing one."""
import os
import tempfile

import vtk
import vdls_testing as t


def scene():
    sphere = vtk.vtkSphereSource()
    sphere.SetThetaResolution(32)
    sphere.SetPhiResolution(32)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(sphere.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(0.9, 0.5, 0.2)
    ren = vtk.vtkRenderer()
    ren.AddActor(actor)
    ren.SetBackground(0.1, 0.1, 0.2)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(128, 128)
    win.SetMultiSamples(0)
    win.AddRenderer(ren)
    return win


image = t.capture(scene())
rms = t.compare(image, "TestImageCompare", threshold=2.0)
print("right baseline: RMS", rms)

with tempfile.TemporaryDirectory() as broken_dir:
    # A broken baseline: the right one with a white square painted into it.
    arr = t.to_numpy(t.read_png(os.path.join(t.BASELINE_DIR, "TestImageCompare.png")))
    arr[40:80, 40:80, :] = 255
    t.write_png(t.array_to_image(arr.astype("uint8")), os.path.join(broken_dir, "TestImageCompare.png"))
    try:
        t.compare(image, "TestImageCompare", threshold=2.0, baseline_dir=broken_dir)
        t.fail("a broken baseline passed")
    except t.ImageMismatch as e:
        print("broken baseline fails as it should:", e)
    for suffix in (".png", ".diff.png"):
        if not os.path.exists(os.path.join(t.OUTPUT_DIR, "TestImageCompare" + suffix)):
            t.fail("no %s written on failure" % suffix)

with tempfile.TemporaryDirectory() as empty_dir:
    try:
        t.compare(image, "TestImageCompare", threshold=2.0, baseline_dir=empty_dir)
        t.fail("a missing baseline passed")
    except t.ImageMismatch as e:
        print("missing baseline fails as it should:", e)

# A different picture of the same size must not pass either.
other = scene()
other.GetRenderers().GetFirstRenderer().SetBackground(0.3, 0.3, 0.3)
try:
    t.compare(other, "TestImageCompare", threshold=2.0)
    t.fail("a different scene passed")
except t.ImageMismatch:
    pass
print("TestImageCompare passed")
