# SPDX-License-Identifier: BSD-3-Clause
"""Pictures for examples and documents: a window's pixels as numpy, text labels on panels,
montages written as PNG, and the PSNR between two pictures.

    panels = [pictures.label(pictures.grab(win), "vdls")]
    pictures.save_montage(panels, "out.png")
"""

import numpy as np
import vtk
from vtkmodules.util import numpy_support

from vdls.render import grab as grab_image
from vdls.render import write_image


def grab(window):
    """The window's colour buffer as a float RGB array [rows, cols, 3], row 0 at the bottom."""
    image = grab_image(window)
    w, h, _ = image.GetDimensions()
    return numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(
        h, w, -1)[:, :, :3].astype(float)


def label(panel, text, size=None, margin=4, font="courier"):
    """`panel` (RGB array, row 0 at the bottom) with white `text` in its lower left."""
    prop = vtk.vtkTextProperty()
    prop.SetFontSize(size or max(8, panel.shape[1] // 28))
    if font == "courier":
        prop.SetFontFamilyToCourier()
    prop.SetColor(1, 1, 1)
    glyphs = vtk.vtkImageData()
    vtk.vtkTextRenderer.GetInstance().RenderString(prop, text, glyphs, [0, 0], 72)
    w, h = glyphs.GetDimensions()[:2]
    rgba = numpy_support.vtk_to_numpy(glyphs.GetPointData().GetScalars()).reshape(h, w, 4)
    h, w = min(h, panel.shape[0] - margin), min(w, panel.shape[1] - margin)
    alpha = rgba[:h, :w, 3:4] / 255.0
    out = panel.copy()
    box = out[margin:margin + h, margin:margin + w]
    out[margin:margin + h, margin:margin + w] = (1 - alpha) * box + alpha * rgba[:h, :w, :3]
    return out


def save_montage(panels, path):
    """The RGB arrays `panels` side by side (row 0 at the bottom), as a PNG at `path`."""
    montage = np.clip(np.concatenate(panels, axis=1), 0, 255).astype(np.uint8)
    image = vtk.vtkImageData()
    image.SetDimensions(montage.shape[1], montage.shape[0], 1)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(montage.reshape(-1, 3), deep=True))
    write_image(image, path)


def psnr(a, b, peak=255.0):
    """PSNR in dB between two pictures (arrays or RGB vtkImageData); inf when equal."""
    def arr(x):
        if isinstance(x, vtk.vtkImageData):
            return numpy_support.vtk_to_numpy(x.GetPointData().GetScalars()).astype(float)
        return np.asarray(x, dtype=float)
    mse = float(np.mean((arr(a) - arr(b)) ** 2))
    return float("inf") if mse == 0 else 10 * np.log10(peak ** 2 / mse)
