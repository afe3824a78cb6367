# SPDX-License-Identifier: BSD-3-Clause
"""Baseline images of vtkVDLSVolumeMapper for every blend mode, perspective and parallel,
the camera inside the volume, opaque geometry in the scene, and every scalar type, each
also held against vtkGPUVolumeRayCastMapper rendering the same scene in this process."""

import sys

import numpy as np
import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

head = phantoms.ct_head_array((64, 64, 64))
failures = []


def run(name, image, min_psnr, **kw):
    win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), image, size=192, **kw)
    ours = t.capture(win)
    mapper = vol.GetMapper()
    ref_win, _, _ = scenes.make_scene(vtk.vtkGPUVolumeRayCastMapper(), image, size=192, **kw)
    theirs = t.capture(ref_win)
    p = t.psnr(ours, theirs)
    status = "ok"
    try:
        t.compare(ours, "TestVDLSScenes_" + name, threshold=2.0)
    except t.ImageMismatch as e:
        status = "BASELINE MISMATCH"
        failures.append(str(e))
    if p < min_psnr:
        status = "TOO FAR FROM VTK"
        failures.append("%s: PSNR %.2f dB against vtkGPUVolumeRayCastMapper < %.1f" % (name, p, min_psnr))
    if mapper.GetNumberOfSamplesLastRender() <= 0:
        failures.append("%s: no samples" % name)
    print("%-22s PSNR vs VTK %6.2f dB  samples %9d  passes %3d  %s" % (
        name, p, mapper.GetNumberOfSamplesLastRender(), mapper.GetNumberOfPassesLastRender(), status))


image = phantoms.to_image(head)
# Thresholds: measured PSNR against VTK's mapper minus a margin of ~5 dB; the differences
# left are silhouette pixels and float rounding.
for blend, min_psnr in (("composite", 45), ("maximum", 60), ("minimum", 60), ("average", 45),
                        ("additive", 45), ("isosurface", 55)):
    run(blend, image, min_psnr, blend=blend)
run("parallel", image, 47, parallel=True)
run("inside", image, 38, inside=True)
run("opaque", image, 42, opaque=True)
run("opaque_msaa", image, 42, opaque=True, multisamples=8)  # depth read from MSAA samples
run("nearest", image, 40, interpolation="nearest")

# Every scalar type: the same field, shifted and scaled into the type.
for dtype, scale, offset in ((np.int8, 1, -128), (np.uint16, 200, 0), (np.int16, 100, -12000),
                             (np.int32, 1000, -50000), (np.float32, 0.01, 0), (np.float64, 3.5, -1e3)):
    arr = (head.astype(np.float64) * scale + offset).astype(dtype)
    run("type_" + np.dtype(dtype).name, phantoms.to_image(arr), 40)

if failures:
    print("\n".join(failures), file=sys.stderr)
    sys.exit(1)
print("TestVDLSScenes passed")
