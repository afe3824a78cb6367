# SPDX-License-Identifier: BSD-3-Clause
"""Pictures: a window's pixels as numpy, numpy pictures as vtkImageData and PNG files, text
labels on panels, montages, and the PSNR between two pictures. The package's (and the
tests', benchmarks' and examples') one window capture and one PSNR.

    picture = pictures.grab(window)             # float array [rows, cols, 3], row 0 at the bottom
    pictures.write_image(pictures.label(picture, "vdls"), "out.png")
    pictures.psnr(picture, pictures.grab(other_window))
"""

import os

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkJPEGWriter, vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkTextProperty, vtkTextRenderer,
                                         vtkWindowToImageFilter)
import vtkmodules.vtkRenderingFreeType  # noqa: F401 (vtkTextRenderer's implementation)

from vdls.errors import InputError


def grab(window, render=False):
    """The window's colour buffer as a float RGB array [rows, cols, 3], row 0 at the bottom:
    of the last render, or with render=True of a new one."""
    capture = vtkWindowToImageFilter()
    capture.SetInput(window)
    capture.SetInputBufferTypeToRGB()
    capture.ReadFrontBufferOff()
    capture.SetShouldRerender(1 if render else 0)
    if render:
        window.Render()
    capture.Update()
    return as_array(capture.GetOutput())


def as_array(image):
    """An image's scalars as a float array [rows, cols, components], row 0 at the bottom
    (a copy)."""
    dims = image.GetDimensions()
    scalars = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    return scalars.astype(np.float64).reshape(dims[1], dims[0], -1)


def to_image(picture):
    """A picture [rows, cols, components] (row 0 at the bottom; values 0..255, rounded and
    clipped) as an unsigned-char vtkImageData; a vtkImageData is returned as it is."""
    if isinstance(picture, vtkImageData):
        return picture
    picture = np.asarray(picture)
    if picture.ndim == 2:
        picture = picture[:, :, None]
    rows, cols, comps = picture.shape
    if picture.dtype != np.uint8:
        picture = np.clip(np.rint(picture), 0, 255).astype(np.uint8)
    image = vtkImageData()
    image.SetDimensions(cols, rows, 1)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(
        np.ascontiguousarray(picture).reshape(-1, comps), deep=True))
    return image


def write_image(picture, path):
    """Writes a picture (array or vtkImageData) as a .png or .jpg file; an InputError for
    another ending, a missing directory or a failed write."""
    lower = path.lower()
    if lower.endswith(".png"):
        writer = vtkPNGWriter()
    elif lower.endswith((".jpg", ".jpeg")):
        writer = vtkJPEGWriter()
    else:
        raise InputError("%s: the output must be a .png (or .jpg) file" % path)
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise InputError("%s: the directory %s does not exist" % (path, directory))
    writer.SetFileName(path)
    writer.SetInputData(to_image(picture))
    writer.Write()
    if writer.GetErrorCode() != 0 or not os.path.exists(path):
        raise InputError("%s: could not write the image" % path)


def psnr_of_mse(mse, peak=255.0):
    """PSNR in dB of a mean squared error; inf for 0."""
    return float("inf") if mse == 0 else float(10.0 * np.log10(peak * peak / mse))


def psnr(a, b, peak=255.0):
    """PSNR in dB between two pictures (arrays or vtkImageData of the same shape); inf when
    they are equal."""
    a = as_array(a) if isinstance(a, vtkImageData) else np.asarray(a, dtype=np.float64)
    b = as_array(b) if isinstance(b, vtkImageData) else np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        raise ValueError("shape mismatch %s vs %s" % (a.shape, b.shape))
    return psnr_of_mse(float(np.mean((a - b) ** 2)), peak)


def label(panel, text, size=None, margin=4, font="courier"):
    """`panel` (RGB array, row 0 at the bottom) with white `text` in its lower left."""
    prop = vtkTextProperty()
    prop.SetFontSize(size or max(8, panel.shape[1] // 28))
    if font == "courier":
        prop.SetFontFamilyToCourier()
    prop.SetColor(1, 1, 1)
    glyphs = vtkImageData()
    vtkTextRenderer.GetInstance().RenderString(prop, text, glyphs, [0, 0], 72)
    w, h = glyphs.GetDimensions()[:2]
    rgba = numpy_support.vtk_to_numpy(glyphs.GetPointData().GetScalars()).reshape(h, w, 4)
    h, w = min(h, panel.shape[0] - margin), min(w, panel.shape[1] - margin)
    alpha = rgba[:h, :w, 3:4] / 255.0
    out = np.array(panel, dtype=np.float64)
    box = out[margin:margin + h, margin:margin + w]
    out[margin:margin + h, margin:margin + w] = (1 - alpha) * box + alpha * rgba[:h, :w, :3]
    return out


def save_montage(panels, path):
    """The RGB arrays `panels` side by side (row 0 at the bottom), as a PNG at `path`."""
    write_image(np.concatenate(panels, axis=1), path)
