# SPDX-License-Identifier: BSD-3-Clause
"""Scenes of every kind of data besides one scalar component, for TestVDLSDataKinds and
Testing/Benchmarks/BenchDataKinds.py: several components (independent, LA, RGBA), masks
(binary, a label map of three labels), 2D transfer functions (over gradient magnitude, over a
second array), cell data. Smooth generated volumes (Gaussian blobs), nothing read from disk.

    img, prop, mask, setup = vdls_datakinds.scene("LA (uint8, shaded)", n=40)
    mapper.SetInputData(img); mapper.SetMaskInput(mask) if mask else None; setup(mapper)
"""

import numpy as np
import vtk
from vtk.util import numpy_support as ns

from vdls import scenes

N = 40  # default edge of the volumes
COLORS = [(1.0, 0.25, 0.1), (0.1, 1.0, 0.3), (0.25, 0.35, 1.0), (1.0, 0.9, 0.2)]


def blobs(seed, n=None):
    """A smooth field in [0, 1]: a few Gaussian blobs."""
    n = n or N
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(float) / (n - 1)
    rng = np.random.default_rng(seed)
    out = np.zeros((n, n, n))
    for _ in range(6):
        c = rng.uniform(0.2, 0.8, 3)
        r = rng.uniform(0.08, 0.22)
        out += np.exp(-(((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / r ** 2))
    return out / out.max()


def image(components, dtype=np.uint8, scale=255.0, name="s", n=None):
    n = n or N
    arr = np.stack([blobs(10 + c, n) for c in range(components)], axis=-1)
    img = vtk.vtkImageData()
    img.SetDimensions(n, n, n)
    img.SetSpacing(1.0, 1.0, 1.0)
    a = ns.numpy_to_vtk((arr * scale).astype(dtype).reshape(-1, components), deep=1)
    a.SetName(name)
    img.GetPointData().SetScalars(a)
    return img


def ramp(lo, hi, rgb, peak, start=0.3):
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.1, 0.1, 0.1)
    color.AddRGBPoint(hi, *rgb)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(lo + start * (hi - lo), 0.0)
    opacity.AddPoint(hi, peak)
    return color, opacity


def make_property(img, independent=True, shade=True, weights=(1.0, 0.6, 0.8, 0.5)):
    prop = vtk.vtkVolumeProperty()
    prop.SetInterpolationTypeToLinear()
    prop.SetIndependentComponents(independent)
    if shade:
        prop.ShadeOn()
    scalars = img.GetPointData().GetScalars()
    n = scalars.GetNumberOfComponents()
    for c in range(n if independent else 1):
        lo, hi = scalars.GetRange(c)
        color, opacity = ramp(lo, hi, COLORS[c], 0.5 - 0.08 * c, 0.25 + 0.05 * c)
        prop.SetColor(c, color)
        prop.SetScalarOpacity(c, opacity)
        if independent:
            prop.SetComponentWeight(c, weights[c])
        prop.SetAmbient(c, 0.1 + 0.05 * c)
        prop.SetDiffuse(c, 0.9 - 0.1 * c)
        prop.SetSpecular(c, 0.2 * (c % 2))
        prop.SetSpecularPower(c, 10.0 + 10 * c)
    if not independent:
        lo, hi = scalars.GetRange(n - 1)
        prop.SetScalarOpacity(0, ramp(lo, hi, (1, 1, 1), 0.5)[1])
    return prop


def label_mask(labels=True, n=None):
    """Three labels (left half 1, a right block 2, another right block 3), or a binary
    mask keeping the left half."""
    n = n or N
    m = np.zeros((n, n, n), np.uint8)
    m[:, :, : n // 2] = 1
    if labels:
        m[:, n // 3:, n // 2:] = 2
        m[: n // 2, : n // 3, n // 2:] = 3
    mask = vtk.vtkImageData()
    mask.SetDimensions(n, n, n)
    a = ns.numpy_to_vtk(m.ravel(), deep=1)
    a.SetName("mask")
    mask.GetPointData().SetScalars(a)
    return mask


def label_functions(prop):
    for label, rgb in ((1, (1.0, 0.2, 0.2)), (2, (0.2, 1.0, 0.2)), (3, (0.3, 0.3, 1.0))):
        color = vtk.vtkColorTransferFunction()
        color.AddRGBPoint(0, *rgb)
        color.AddRGBPoint(255, 1, 1, 1)
        prop.SetLabelColor(label, color)
        if label != 2:  # label 2 keeps the property's opacity
            opacity = vtk.vtkPiecewiseFunction()
            opacity.AddPoint(0, 0.0)
            opacity.AddPoint(50, 0.0)
            opacity.AddPoint(255, 0.9 if label == 1 else 0.25)
            prop.SetLabelScalarOpacity(label, opacity)


def transfer_2d(w=64, h=32):
    tf = vtk.vtkImageData()
    tf.SetDimensions(w, h, 1)
    x, y = np.meshgrid(np.linspace(0, 1, w), np.linspace(0, 1, h))
    rgba = np.zeros((h, w, 4), np.float32)
    rgba[..., 0] = x
    rgba[..., 1] = 1.0 - y
    rgba[..., 2] = 0.4 + 0.4 * y
    rgba[..., 3] = np.clip((x - 0.25) * 1.6, 0, 1) * np.clip(0.2 + 2.5 * y, 0, 1) * 0.5
    tf.GetPointData().SetScalars(ns.numpy_to_vtk(rgba.reshape(-1, 4), deep=1))
    return tf


def scene(kind, n=None):
    """(image, property, mask or None, mapper set-up) of scene `kind` (KINDS), edge `n`."""
    n = n or N
    mask, setup = None, lambda m: None
    if kind == "independent 2 (uint8)":
        img = image(2, n=n)
        prop = make_property(img, shade=False)
    elif kind == "independent 3 (float, shaded)":
        img = image(3, np.float32, 1.0, n=n)
        prop = make_property(img)
    elif kind == "independent 4 (uint16, shaded)":
        img = image(4, np.uint16, 4000.0, n=n)
        prop = make_property(img)
    elif kind == "independent 3, maximum intensity":
        img = image(3, n=n)
        prop = make_property(img, shade=False)
        setup = lambda m: m.SetBlendModeToMaximumIntensity()  # noqa: E731
    elif kind == "independent 3, minimum intensity":
        img = image(3, n=n)
        prop = make_property(img, shade=False)
        for c in range(3):  # the low values show, in the component's colour
            lo, hi = img.GetPointData().GetScalars().GetRange(c)
            prop.GetScalarOpacity(c).RemoveAllPoints()
            prop.GetScalarOpacity(c).AddPoint(lo, 0.9 - 0.2 * c)
            prop.GetScalarOpacity(c).AddPoint(hi, 0.1)
            prop.GetRGBTransferFunction(c).RemoveAllPoints()
            prop.GetRGBTransferFunction(c).AddRGBPoint(lo, *COLORS[c])
            prop.GetRGBTransferFunction(c).AddRGBPoint(hi, 0.1, 0.1, 0.1)
        setup = lambda m: m.SetBlendModeToMinimumIntensity()  # noqa: E731
    elif kind == "independent 2, additive":
        img = image(2, np.float32, 1.0, n=n)
        prop = make_property(img, shade=False)
        setup = lambda m: m.SetBlendModeToAdditive()  # noqa: E731
    elif kind == "independent 4, average":
        img = image(4, np.uint16, 4000.0, n=n)
        prop = make_property(img, shade=False)
        setup = lambda m: m.SetBlendModeToAverageIntensity()  # noqa: E731
    elif kind == "LA (uint8, shaded)":
        img = image(2, n=n)
        prop = make_property(img, independent=False)
    elif kind == "RGBA (uint8, shaded)":
        img = image(4, n=n)
        prop = make_property(img, independent=False)
    elif kind == "cell data (uint8, shaded)":
        values = (blobs(10, n - 1) * 255).astype(np.uint8)
        img = vtk.vtkImageData()
        img.SetDimensions(n, n, n)
        cells = ns.numpy_to_vtk(values.ravel(), deep=1)
        cells.SetName("cells")
        img.GetCellData().SetScalars(cells)
        ranges = vtk.vtkImageData()  # the same values as points, for the functions' range
        ranges.SetDimensions(n - 1, n - 1, n - 1)
        ranges.GetPointData().SetScalars(cells)
        prop = make_property(ranges)
        setup = lambda m: m.SetScalarModeToUseCellData()  # noqa: E731
    elif kind == "binary mask (int16)":
        img = image(1, np.int16, 3000.0, n=n)
        prop = make_property(img)
        mask = label_mask(labels=False, n=n)
        setup = lambda m: m.SetMaskTypeToBinary()  # noqa: E731
    elif kind == "label map, 3 labels, blend 0.5":
        img = image(1, n=n)
        prop = make_property(img)
        label_functions(prop)
        mask = label_mask(n=n)

        def setup(m):
            m.SetMaskTypeToLabelMap()
            m.SetMaskBlendFactor(0.5)
    elif kind == "2D over gradient magnitude":
        img = image(1, n=n)
        prop = make_property(img)
        prop.SetTransferFunctionMode(vtk.vtkVolumeProperty.TF_2D)
        prop.SetTransferFunction2D(transfer_2d())
    elif kind == "2D over a second array":
        img = image(1, n=n)
        second = ns.numpy_to_vtk((blobs(99, n) * 200).astype(np.uint8).ravel(), deep=1)
        second.SetName("second")
        img.GetPointData().AddArray(second)
        prop = make_property(img, shade=False)
        prop.SetTransferFunctionMode(vtk.vtkVolumeProperty.TF_2D)
        prop.SetTransferFunction2D(transfer_2d())
        setup = lambda m: m.SetTransfer2DYAxisArray("second")  # noqa: E731
    else:
        raise ValueError(kind)
    return img, prop, mask, setup




KINDS = ("independent 2 (uint8)", "independent 3 (float, shaded)",
         "independent 4 (uint16, shaded)", "independent 3, maximum intensity",
         "independent 3, minimum intensity", "independent 2, additive", "independent 4, average",
         "LA (uint8, shaded)", "RGBA (uint8, shaded)", "cell data (uint8, shaded)",
         "binary mask (int16)", "label map, 3 labels, blend 0.5",
         "2D over gradient magnitude", "2D over a second array")


def window_for(mapper, kind, n=None, size=96, use_mask=True, change=None):
    """`mapper` on scene `kind` (edge `n`) in a `size`^2 offscreen window of its own:
    returns (window, renderer, volume), the camera reset; `change(mapper, image, property)`
    alters the scene first."""
    img, prop, mask, setup = scene(kind, n)
    mapper.SetInputData(img)
    if mask is not None and use_mask:
        mapper.SetMaskInput(mask)
    setup(mapper)
    if change is not None:
        change(mapper, img, prop)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    window, renderer = scenes.render_window(size)
    renderer.AddVolume(volume)
    renderer.ResetCamera()
    return window, renderer, volume
