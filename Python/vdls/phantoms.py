# SPDX-License-Identifier: BSD-3-Clause
"""Generated volumes for demos, tests and benchmarks: no data files needed.

Every function returns a ``vtkImageData`` with one point-scalar array named ``scalars``.
"""

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData


def to_image(array, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), extent_start=(0, 0, 0)):
    """Wraps a numpy array indexed [k, j, i] (z slowest) as vtkImageData point scalars."""
    array = np.ascontiguousarray(array)
    nz, ny, nx = array.shape
    image = vtkImageData()
    i0, j0, k0 = extent_start
    image.SetExtent(i0, i0 + nx - 1, j0, j0 + ny - 1, k0, k0 + nz - 1)
    image.SetSpacing(*spacing)
    image.SetOrigin(*origin)
    # int8 is VTK_SIGNED_CHAR (plain VTK_CHAR is platform dependent and VTK's GPU mapper
    # refuses it).
    vtk_type = 15 if array.dtype == np.int8 else None  # VTK_SIGNED_CHAR
    vtk_array = numpy_support.numpy_to_vtk(array.ravel(), deep=True, array_type=vtk_type)
    vtk_array.SetName("scalars")
    image.GetPointData().SetScalars(vtk_array)
    return image


def ct_head_array(shape=(128, 128, 128), seed=1, noise=4.0):
    """A CT-like head, uint8, indexed [k, j, i]: air, skin, skull, brain, ventricles,
    vessels and a dense lesion, with mild acquisition noise."""
    nz, ny, nx = shape
    rng = np.random.default_rng(seed)
    z, y, x = np.meshgrid(np.linspace(-1, 1, nz), np.linspace(-1, 1, ny), np.linspace(-1, 1, nx),
                          indexing="ij")
    r = np.sqrt((x / 0.82) ** 2 + (y / 0.92) ** 2 + (z / 0.86) ** 2)
    v = np.zeros(shape, dtype=np.float64)
    v[r < 1.0] = 55.0                                # skin / soft tissue
    v[(r < 0.93)] = 210.0                            # skull
    brain = r < 0.84
    v[brain] = 95.0 + 8.0 * np.sin(9 * x[brain]) * np.cos(7 * y[brain]) * np.sin(5 * z[brain])
    vent = ((x / 0.12) ** 2 + ((y - 0.05) / 0.35) ** 2 + (z / 0.2) ** 2) < 1.0
    v[vent & brain] = 60.0                           # ventricles (fluid)
    for cx, cy, cz, rad in ((0.35, -0.3, 0.2, 0.13), (-0.4, 0.25, -0.25, 0.09)):
        lesion = ((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) < rad ** 2
        v[lesion] = 165.0
    # Vessels: thin tubes along z.
    for cx, cy in ((0.15, 0.4), (-0.2, -0.45)):
        tube = ((x - cx) ** 2 + (y - cy) ** 2) < 0.03 ** 2
        v[tube & brain] = 180.0
    v += rng.normal(0.0, noise, shape) * (v > 0)
    return np.clip(v, 0, 255).astype(np.uint8)


def ct_head(shape=(128, 128, 128), spacing=(1.0, 1.0, 1.0), **kw):
    """vtkImageData of :func:`ct_head_array`."""
    return to_image(ct_head_array(shape, **kw), spacing=spacing)


def helix_array(nx=2200, n=40, dtype=np.uint8):
    """A long volume, n x n in section and nx voxels along x: a bright helix (4 turns) around
    a dimmer banded core, indexed [k, j, i]; 2200 x 40 x 40 is over a 2048 3D texture limit."""
    x = np.arange(nx)[None, None, :]
    y = np.arange(n)[None, :, None]
    z = np.arange(n)[:, None, None]
    c, r = 0.5 * n, 0.275 * n
    cy = c + r * np.cos(2 * np.pi * x / (nx / 4.0))
    cz = c + r * np.sin(2 * np.pi * x / (nx / 4.0))
    v = 230 * np.exp(-((y - cy) ** 2 + (z - cz) ** 2) / (0.0113 * n * n)) + \
        60 * np.exp(-((y - c) ** 2 + (z - c) ** 2) / (0.019 * n * n)) * (0.5 + 0.5 * np.cos(x / 14.3))
    return np.clip(v, 0, 255).astype(dtype)


def helix(nx=2200, n=40, spacing=(0.1, 1.0, 1.0)):
    """vtkImageData of :func:`helix_array` (by default 0.1 x 1 x 1 spacing: 220 x 40 x 40)."""
    return to_image(helix_array(nx, n), spacing=spacing)


def marschner_lobb_array(n=41, fm=6.0, alpha=0.25, dtype=np.float32):
    """The Marschner-Lobb test signal on [-1, 1]^3, values in [0, 1]."""
    t = np.linspace(-1, 1, n)
    z, y, x = np.meshgrid(t, t, t, indexing="ij")
    rho = np.cos(2 * np.pi * fm * np.cos(np.pi * np.sqrt(x * x + y * y) / 2))
    v = (1 - np.sin(np.pi * z / 2) + alpha * (1 + rho)) / (2 * (1 + alpha))
    return v.astype(dtype)


def blobs_array(n=96, count=12, seed=3, dtype=np.uint8):
    """Sparse Gaussian blobs in empty space: the case space leaping is for."""
    rng = np.random.default_rng(seed)
    t = np.arange(n, dtype=np.float64)
    z, y, x = np.meshgrid(t, t, t, indexing="ij")
    v = np.zeros((n, n, n))
    for _ in range(count):
        c = rng.uniform(0.15 * n, 0.85 * n, 3)
        s = rng.uniform(0.03 * n, 0.07 * n)
        v += np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / (2 * s * s))
    v = 255.0 * np.clip(v, 0, 1)
    return v.astype(dtype)
