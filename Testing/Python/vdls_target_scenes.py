# SPDX-License-Identifier: BSD-3-Clause
"""Scenes that did not calibrate vtkVDLSVolumeMapper's accuracy-target error model (the
trade-off study's volumes and functions did), for TestVDLSAccuracyTarget and the study's
validation (TradeOffStudy.py --target). Each function returns (image, colour function,
opacity function, view keywords of vdls.scenes.make_scene)."""

import numpy as np
import vtk

from vdls import phantoms
from vdls.presets import ct_transfer_functions


def wavelet():
    source = vtk.vtkRTAnalyticSource()
    source.SetWholeExtent(0, 47, 0, 47, 0, 47)
    source.Update()
    image = source.GetOutput()
    lo, hi = image.GetScalarRange()
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.2, 0.6, 1.0)
    color.AddRGBPoint(hi, 1.0, 0.8, 0.3)
    opacity = vtk.vtkPiecewiseFunction()
    for u, a in ((0.0, 0.0), (0.37, 0.0), (0.38, 0.8), (0.39, 0.0), (0.60, 0.0), (0.615, 0.6),
                 (0.63, 0.0), (1.0, 0.0)):
        opacity.AddPoint(lo + u * (hi - lo), a)
    return image, color, opacity, dict(azimuth=60, elevation=10)


def shell():
    n = 40
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32)
    r = np.sqrt((x - 20.3) ** 2 + (y - 19.1) ** 2 + (2.0 * (z - 19.7)) ** 2)  # spacing 2 in z
    image = phantoms.to_image(np.cos(r / 3.0).astype(np.float32), spacing=(1.0, 1.0, 2.0))
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(-1.0, 0.9, 0.9, 0.9)
    color.AddRGBPoint(1.0, 0.9, 0.9, 0.9)
    opacity = vtk.vtkPiecewiseFunction()
    for v, a in ((-1.0, 0.0), (0.45, 0.0), (0.5, 0.5), (0.6, 0.5), (0.65, 0.0), (1.0, 0.0)):
        opacity.AddPoint(v, a)
    return image, color, opacity, dict(azimuth=20, elevation=40)


def ct():
    image = phantoms.ct_head((64, 64, 64))
    lo, hi = image.GetScalarRange()
    color, opacity = ct_transfer_functions(lo, hi)
    return image, color, opacity, dict(azimuth=-30, elevation=-20)


SCENES = (("wavelet", wavelet), ("shell", shell), ("CT phantom, CT preset", ct))
