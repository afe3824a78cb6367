# SPDX-License-Identifier: BSD-3-Clause
"""A CPU reference renderer in float64 for the volume rendering integral that
vtkVDLSVolumeMapper (and vtkGPUVolumeRayCastMapper) evaluate, for tests.

    window.Render()                       # the scene as the mapper saw it
    ref = vdls_reference.render(renderer, volume, sample_distance=0.05)
    psnr(vdls_testing.to_numpy(vdls_testing.capture(window)), np.round(ref))

It reads everything from the scene, after a render: the renderer's active camera (the
composite projection matrix for the renderer's aspect ratio, inverted in double to unproject
pixel centres at NDC z = -1 and z = +1), the input's index-to-world matrix (extent start,
origin, spacing, direction) and the vtkVolume's matrix, the volume property (colour and
scalar opacity functions, gradient opacity, interpolation type, shading coefficients), the
renderer's lights, two-sided lighting and background, and the mapper's blend mode, average
range, plain-mean flag, clipping planes and cropping. Conventions are those of the VDLS
shaders (Rendering/shaders/vdlsRaySetupFS.glsl, vdlsLayerPassFS.glsl, vdlsResolveFS.glsl),
and for clipping and cropping those of vtkGPUVolumeRayCastMapper's documentation and shader
(see the last of these points for where VTK 9.2's picture departs from them):

* rays run from the near plane to the far plane of the camera's clipping range and are
  clipped to the index box (voxel centres 0 .. n-1, an axis with a single voxel padded to
  +-0.5) by a slab test; the index box is where the texture is sampled, clamped to the edge
  voxels. As VTK's (and the mapper's), rays start no nearer than the near plane pushed
  inward by 0.001 (far - near), which matters with the eye inside (VTK's further floor of
  1000 FLT_EPSILON world units is left out: it would make the image depend on the units);
* composite: front-to-back emission-absorption, premultiplied colour C += T a c,
  T *= 1 - a, with the opacity corrected for the step h as a' = 1 - (1 - a)^(h / u)
  (u = ScalarOpacityUnitDistance), then blended over the background, C + T bg;
* maximum / minimum: the extreme sampled value is classified (uncorrected opacity) and
  blended over the background;
* average: opaque grey, the mean over the samples whose value lies in the mapper's
  AverageIPScalarRange of a(v) s(v) (or of s(v) with PlainMean), s(v) = (v - lo)/(hi - lo)
  the value normalised over the finite data range [lo, hi]; background where no sample lies
  in the range;
* additive: opaque grey, clamp(sum of min(1, a h / u) s(v), 0, 1); background where the
  ray meets no finite sample;
* non-finite samples (NaN, +-Inf voxels; interpolation spreads them over their cells) are
  skipped: transparent;
* the mapper's FinalColorWindow / FinalColorLevel (w, l) map a premultiplied colour (c, a)
  to (c / w + (0.5 - l / w) a, a), clamped to [0, 1] before it is blended (as a fixed-point
  window does);
* shading (composite, ShadeOn): gradient by central differences one voxel apart of the
  interpolated field, taken to view space with the inverse transpose; normal = -gradient;
  Phong with ambient ka A c (A white for VTK's default lighting, one headlight of intensity
  1, else the sum of the lights' ambient colours x intensities), diffuse kd max(n.l, 0) c Ld, specular ks max(r.v, 0)^p Ls,
  r = 2 (n.l) n - l; v is the direction from the ray's first sample to the eye position,
  as VTK takes it (so also in parallel projection), and a headlight shines along v (midpoint
  placement: from the entry; the mapper with space leaping takes its first sample after the
  skipped part, which moves v a little in parallel projection only; with clipping planes:
  from the first sample the planes keep, midpoint placement from the clipped entry, as VTK
  starts its rays on the plane; cropping does not move it); positional lights shine
  from their view-space position to each sample, attenuated by 1 / (a0 + a1 d + a2 d^2) and,
  with a cone of 90 degrees or less, zero outside it and cos^exponent to its axis inside
  (VTK's model); other lights are directional; two-sided lighting flips n.l; result clamped to [0, 1]. A zero or
  non-finite gradient gives the ambient term only;
* gradient opacity: multiplies a by G(clamp(|g| * mean |spacing|, r0, r1)), [r0, r1] =
  [0, (hi - lo) / 4] (the mapper's GradientOpacityRangeType SCALAR) or G's own range
  (NATIVE; NATIVE scalar opacity reads the function within its range likewise), |g| the
  gradient magnitude in the image's physical space (index -> physical: direction and
  spacing, not the vtkVolume's matrix), as VTK's GPU mapper: a gradient per mean voxel, so
  that neither the vtkVolume matrix nor the sign of a spacing changes the image;
* clipping planes (the mapper's vtkPlaneCollection, any number of planes; VTK's shader takes
  at most 8): each vtkPlane's origin o and normal n (normalised; a zero normal clips
  nothing) are in world coordinates, after the vtkVolume's matrix, and keep the points x
  with dot(n, x - o) >= 0 (VTK clips where dot(n, o - x) > 0). The kept part of a ray is one
  interval of its parameter (the intersection of half-spaces); the ray is clipped to it
  without moving the sample lattice: placement="mapper" keeps its samples at entry + k h
  (k = 1 .. n over the unclipped box segment) and evaluates those inside the interval, the
  midpoint rule integrates over the clipped segment. A ray whose clipped segment is empty
  is background. VTK instead moves its ray start onto the plane, which shifts its lattice
  by a fraction of a step;
* cropping (the mapper's Cropping on): if xmin >= xmax, ymin >= ymax or zmin >= zmax in
  CroppingRegionPlanes, or no region flag is set, nothing of the volume is drawn (VTK's
  ValidateRender). Otherwise the planes, in the input's data coordinates (origin + spacing
  index, before the vtkVolume's matrix), are clamped into input.GetBounds() (as VTK: both
  planes of an axis into [min, max], which for planes that overlap the bounds is
  max(xmin, min), min(xmax, max)) and taken to index space as VTK's shader takes them: the
  point with the plane's coordinate on its axis and 0 elsewhere through the physical-to-
  index matrix (inverse of GetIndexToPhysicalMatrix, so with the direction matrix),
  that axis' component, less the extent start. A sample at index position p lies in region
  r = c_x + 3 c_y + 9 c_z, c_a = 0 where p_a < lo_a, 1 where lo_a <= p_a < hi_a, 2 where
  p_a >= hi_a, and is kept where bit r of CroppingRegionFlags is set (VTK_CROP_SUBVOLUME
  0x0002000 keeps region 13 only; fence 0x2ebfeba, inverted fence 0x5140145, cross
  0x0417410, inverted cross 0x7be8bef). placement="mapper" tests each lattice sample; the
  midpoint rule splits the clipped segment where it crosses the cropping planes (up to 7
  pieces, each inside one region) and integrates over each kept piece with its own steps
  (the average blend then weights its samples by their step);
* a sample that is clipped or cropped is skipped in every blend mode: transparent, not
  counted for the average or the additive sum, not a candidate for the maximum or minimum;
  a sample must be kept by both. A ray with no sample left is background;
* VTK 9.2's vtkGPUVolumeRayCastMapper tests both clipping and cropping at a point other than
  the sample it takes: as measured against this reference (TestReferenceRenderer), its planes
  act as if the sample at index q on an axis of n voxels were at (q + 0.5) (n - 1) / n, a
  frame scaled by (n - 1) / n about the volume's centre, so that its planes sit up to half
  a voxel from their documented place (none at the centre, half a voxel at the box faces).
  The reference keeps the documented places.

The integral is evaluated by the midpoint rule: a ray segment of world length L inside the
box gets n = ceil(L / h) samples at the centres of n equal steps h' = L / n <= h, each
weighted by the corrected opacity for h'. This converges as h -> 0 (tests print the PSNR
between successive halvings). ``placement="mapper"`` instead places the samples as the
mapper does (the first one step h past the entry, n = max(floor(L / h), 1), opacity for h),
which separates quadrature error from everything else when a mapper image is compared.

Transfer functions are evaluated in float64 exactly (np.interp over their nodes) when their
nodes are plain (midpoint 0.5, sharpness 0, RGB colour space); otherwise from a dense table
(GetValue / GetColor at 2^16 + 1 values plus the node positions, interpolated linearly
between them). Integer data are used at their true
values; ``vtk_integer_scaling=True`` applies the mapper's VTKCompatibleIntegerScaling (8-bit
values times 256/255, 16-bit times 65536/65535, signed types 128/127, 32768/32767).

Cell data (the mapper's scalar mode selecting a cell array): one value per cell at the
cell's centre (cell i at index coordinate i + 0.5), nearest or trilinear between the centres,
clamped to the edge cells, as VTK's mapper reads a cell texture.

Several components (composite only), masks and 2D transfer functions follow the mapper's
definitions: see _classify_components, _classify_labels, _read_mask and _read_transfer_2d
(opacities are corrected for the step in every table, label and 2D ones included, which
VTK's mapper does only for its 1D tables).

Not covered: iso-surface blending, opaque geometry in the scene, ImageSampleDistance other
than 1. Speed settings are not imitated: the reference has
no jittering, and no early ray termination (it stops a ray when its transmittance falls
below 1e-7), so a mapper's termination threshold (vtkVDLSVolumeMapper 0.99 by default,
VTK's 1 - 1/255) shows as error against it.

Also a command line check of convergence:

    python3 vdls_reference.py   (under Xvfb)   prints the successive-refinement PSNRs.
"""

import math
import time
import warnings

import numpy as np
import vtkmodules.vtkCommonCore
from vtkmodules.util import numpy_support
from vtkmodules.vtkRenderingCore import vtkAbstractMapper

from vdls.pictures import psnr  # noqa: F401 (the package's one PSNR, R.psnr in the tests)

_INT_SCALING = {
    "uint8": 256.0 / 255.0,
    "int8": 128.0 / 127.0,
    "uint16": 65536.0 / 65535.0,
    "int16": 32768.0 / 32767.0,
}

_ALL_REGIONS = (1 << 27) - 1  # the 27 cropping regions' flags


def _matrix(m):
    """vtkMatrix4x4 -> 4x4 float64 numpy array (row-major, as VTK)."""
    return np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)], dtype=np.float64)


# --------------------------------------------------------------------------------------
# Transfer functions in float64
# --------------------------------------------------------------------------------------

class Function1D:
    """A scalar -> R^k function as breakpoints (xs, ys[:, k]) for np.interp."""

    def __init__(self, xs, ys, left=None, right=None):
        self.xs = np.asarray(xs, dtype=np.float64)
        self.ys = np.asarray(ys, dtype=np.float64).reshape(len(self.xs), -1)
        self.left = left
        self.right = right

    def __call__(self, v):
        v = np.asarray(v, dtype=np.float64)
        out = np.empty(v.shape + (self.ys.shape[1],))
        if len(self.xs) == 0:
            out[...] = 0.0
            return out
        for c in range(self.ys.shape[1]):
            left = None if self.left is None else self.left[c]
            right = None if self.right is None else self.right[c]
            out[..., c] = np.interp(v, self.xs, self.ys[:, c], left=left, right=right)
        return out


def _dense_points(lo, hi, nodes):
    pts = [np.linspace(lo, hi, 65537)]
    if len(nodes):
        pts.append(np.asarray(nodes, dtype=np.float64))
    return np.unique(np.concatenate(pts))


def piecewise(f, lo, hi, native=False):
    """vtkPiecewiseFunction -> Function1D with one component. `native` (the mapper's NATIVE
    range type): read within the function's own range, as if it clamped."""
    n = f.GetSize()
    if n == 0:
        return Function1D([], np.zeros((0, 1)))
    nodes = np.array([[0.0] * 4 for _ in range(n)])
    for i in range(n):
        node = [0.0] * 4
        f.GetNodeValue(i, node)
        nodes[i] = node
    clamp = bool(f.GetClamping()) or native
    outside = None if clamp else [0.0]
    plain = np.all(np.abs(nodes[:, 2] - 0.5) < 1e-12) and np.all(nodes[:, 3] == 0.0)
    if plain:
        return Function1D(nodes[:, 0], nodes[:, 1], outside, outside)
    x0, x1 = min(lo, nodes[0, 0]), max(hi, nodes[-1, 0])
    xs = _dense_points(x0, x1, nodes[:, 0])
    ys = np.array([f.GetValue(x) for x in xs])
    return Function1D(xs, ys, outside, outside)


def color(c, lo, hi):
    """vtkColorTransferFunction -> Function1D with three components (clamped to [0, 1], as
    the mapper's table)."""
    n = c.GetSize()
    if n == 0:
        return Function1D([], np.zeros((0, 3)))
    nodes = np.zeros((n, 6))
    for i in range(n):
        node = [0.0] * 6
        c.GetNodeValue(i, node)
        nodes[i] = node
    plain = (c.GetColorSpace() == 1 and np.all(np.abs(nodes[:, 4] - 0.5) < 1e-12) and
             np.all(nodes[:, 5] == 0.0))  # 1: VTK_CTF_RGB
    if plain:
        return Function1D(nodes[:, 0], np.clip(nodes[:, 1:4], 0, 1))
    x0, x1 = min(lo, nodes[0, 0]), max(hi, nodes[-1, 0])
    xs = _dense_points(x0, x1, nodes[:, 0])
    ys = np.array([c.GetColor(x) for x in xs])
    return Function1D(xs, np.clip(ys, 0, 1))


# --------------------------------------------------------------------------------------
# Sampling the volume
# --------------------------------------------------------------------------------------

class _Field:
    """Point scalars (and optional central differences) sampled in continuous index space
    (voxel i at coordinate i), trilinear or nearest, clamped to the edge voxels."""

    def __init__(self, values, gradients, linear, offset=0.0):
        if values.ndim == 3:
            values = values[..., None]
        self.components = values.shape[3]
        self.dims = np.array(values.shape[2::-1])  # nx, ny, nz
        self.offset = offset  # cell data: voxel i at index coordinate i + 0.5
        # Channels: the components, then each component's gradient (x, y, z).
        chans = [values[..., c] for c in range(self.components)]
        if gradients:
            nz, ny, nx = values.shape[:3]
            for c in range(self.components):
                for axis, n in ((2, nx), (1, ny), (0, nz)):
                    v = values[..., c]
                    up = np.take(v, np.minimum(np.arange(n) + 1, n - 1), axis=axis)
                    down = np.take(v, np.maximum(np.arange(n) - 1, 0), axis=axis)
                    # 0.5 (f(p + e) - f(p - e)) of the interpolated field equals the
                    # interpolated difference of the edge-clamped shifted volumes: it is
                    # linear in the voxels.
                    with np.errstate(invalid="ignore"):
                        chans.append(0.5 * (up - down))
        self.data = np.stack([c.ravel() for c in chans], axis=1)
        self.linear = linear

    def __call__(self, p):
        """p: (M, 3) index coordinates -> (M, C)."""
        p = p - self.offset
        nx, ny, nz = self.dims
        if not self.linear:
            i = np.clip(np.floor(p + 0.5), 0, self.dims - 1).astype(np.int64)
            return self.data[(i[:, 2] * ny + i[:, 1]) * nx + i[:, 0]]
        q = np.clip(p, 0, self.dims - 1)
        i0 = np.minimum(np.floor(q), np.maximum(self.dims - 2, 0)).astype(np.int64)
        f = q - i0
        i1 = np.minimum(i0 + 1, self.dims - 1)
        d = self.data
        out = 0.0
        with np.errstate(invalid="ignore"):
            for cz in (0, 1):
                z = i1[:, 2] if cz else i0[:, 2]
                wz = f[:, 2] if cz else 1.0 - f[:, 2]
                for cy in (0, 1):
                    y = i1[:, 1] if cy else i0[:, 1]
                    wy = f[:, 1] if cy else 1.0 - f[:, 1]
                    row = (z * ny + y) * nx
                    wzy = wz * wy
                    out = out + d[row + i0[:, 0]] * (wzy * (1.0 - f[:, 0]))[:, None]
                    out = out + d[row + i1[:, 0]] * (wzy * f[:, 0])[:, None]
        return out


# --------------------------------------------------------------------------------------
# The scene
# --------------------------------------------------------------------------------------

class Scene:
    """Everything the integral needs, read from a rendered renderer and volume."""

    def __init__(self, renderer, volume, size=None, interpolation=None,
                 vtk_integer_scaling=False):
        mapper = volume.GetMapper()
        image = mapper.GetInput()
        prop = volume.GetProperty()
        self.blend = mapper.GetBlendMode()
        if self.blend not in (0, 1, 2, 3, 4, 6):
            raise NotImplementedError("blend mode %d" % self.blend)
        if hasattr(mapper, "GetImageSampleDistance") and mapper.GetImageSampleDistance() != 1:
            raise NotImplementedError("ImageSampleDistance != 1")
        self.plain_mean = bool(getattr(mapper, "GetPlainMean", lambda: False)())
        window = float(getattr(mapper, "GetFinalColorWindow", lambda: 1.0)())
        self.final_window = window if window != 0.0 else 1.0
        self.final_level = float(getattr(mapper, "GetFinalColorLevel", lambda: 0.5)())
        self.average_range = tuple(mapper.GetAverageIPScalarRange())

        # Scalars, in data units, indexed [k, j, i]: the array the mapper's scalar mode selects
        # (point data, or cell data: one value per cell, at its centre).
        dims = image.GetDimensions()
        flag = vtkmodules.vtkCommonCore.reference(0)
        scalars = vtkAbstractMapper.GetScalars(
            image, mapper.GetScalarMode(), mapper.GetArrayAccessMode(), mapper.GetArrayId(),
            mapper.GetArrayName(), flag)
        if scalars is None:
            scalars = image.GetPointData().GetScalars()
        self.cell_data = int(flag) == 1
        grid = [max(d - 1, 1) for d in dims] if self.cell_data else list(dims)
        raw = numpy_support.vtk_to_numpy(scalars)
        self.components = scalars.GetNumberOfComponents()
        values = raw.astype(np.float64).reshape(grid[2], grid[1], grid[0], self.components)
        self.integer_scale = 1.0
        if vtk_integer_scaling and raw.dtype.name in _INT_SCALING:
            self.integer_scale = _INT_SCALING[raw.dtype.name]
            values = values * self.integer_scale
        values[~np.isfinite(values)] = np.nan
        self.ranges = []
        for c in range(self.components):
            finite = values[..., c][np.isfinite(values[..., c])]
            lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
            if not hi > lo:
                hi = lo + 1e-6
            self.ranges.append((lo, hi))
        lo, hi = self.ranges[0]
        self.lo, self.hi = lo, hi
        if self.components == 1:
            values = values[..., 0]
            self.mode = "single"
        elif prop.GetIndependentComponents():
            self.mode = "independent"
        elif self.components in (2, 4):
            self.mode = "la" if self.components == 2 else "rgba"
        else:
            raise ValueError("dependent components need 2 or 4 components")
        if self.mode not in ("single", "independent") and self.blend != 0:
            raise NotImplementedError("dependent components: composite blending only")
        if self.mode == "independent" and self.blend == 6:
            raise NotImplementedError("several components: no slice blending")

        # Transfer functions.
        if prop.GetColorChannels(0) == 1:
            g = piecewise(prop.GetGrayTransferFunction(0), lo, hi)
            self.color = Function1D(g.xs, np.repeat(np.clip(g.ys, 0, 1), 3, axis=1))
        else:
            self.color = color(prop.GetRGBTransferFunction(0), lo, hi)
        mapper = volume.GetMapper()
        native = getattr(mapper, "NATIVE", 1)
        range_type = lambda name: getattr(mapper, "Get%sRangeType" % name, lambda: 0)()
        self.opacity = piecewise(prop.GetScalarOpacity(0), lo, hi,
                                 native=range_type("ScalarOpacity") == native)
        self.unit = prop.GetScalarOpacityUnitDistance(0)
        composite = self.blend == 0
        self.gradient_opacity = None
        if composite and prop.HasGradientOpacity(0):
            # VTK: the table spans [0, a quarter of the scalar range] (SCALAR) or the
            # function's own range (NATIVE); |g| is clamped to it.
            g = prop.GetGradientOpacity(0)
            self.gradient_range = (0.0, 0.25 * (hi - lo))
            if range_type("GradientOpacity") == native and g.GetSize() > 0:
                self.gradient_range = tuple(g.GetRange())
            self.gradient_opacity = piecewise(g, *self.gradient_range)
        self.shade = self.blend in (0, 6) and bool(prop.GetShade(0))
        self.slice_plane = None
        if self.blend == 6:
            plane = prop.GetSliceFunction()
            if plane is None or not plane.IsA("vtkPlane"):
                raise ValueError("the slice blend mode needs a vtkPlane")
            self.slice_plane = (np.array(plane.GetOrigin()), np.array(plane.GetNormal()))
        self.ka, self.kd = prop.GetAmbient(0), prop.GetDiffuse(0)
        self.ks, self.power = prop.GetSpecular(0), prop.GetSpecularPower(0)
        if interpolation is None:
            interpolation = "linear" if prop.GetInterpolationType() == 1 else "nearest"
        self._read_components(prop, range_type, native)
        self._read_mask(mapper, image, prop, range_type, native, interpolation)
        self._read_transfer_2d(mapper, image, prop, interpolation, vtk_integer_scaling)
        need_gradient = self.shade or self.gradient_opacity is not None or \
            any(c["gradient_opacity"] is not None for c in self.per_component) or \
            self.label_gradient or (self.table_2d is not None and self.y_field is None)
        self.field = _Field(values, need_gradient, interpolation == "linear",
                            offset=0.5 if self.cell_data else 0.0)

        # Geometry: index -> world -> clip, all in double.
        ext = image.GetExtent()
        shift = np.eye(4)
        shift[:3, 3] = (ext[0], ext[2], ext[4])
        self.index_to_world = _matrix(volume.GetMatrix()) @ \
            _matrix(image.GetIndexToPhysicalMatrix()) @ shift
        if not abs(np.linalg.det(self.index_to_world[:3, :3])) > 0:
            raise ValueError("singular index-to-world matrix")
        spacing = image.GetSpacing()
        self.mean_spacing = float(np.mean(np.abs(spacing)))
        self.gradient_to_physical = np.linalg.inv(
            _matrix(image.GetIndexToPhysicalMatrix())[:3, :3]).T
        n = np.array(dims, dtype=np.float64) - 1
        self.box_lo = np.where(n > 0, 0.0, -0.5)
        self.box_hi = np.where(n > 0, n, 0.5)

        if size is None:
            size = renderer.GetSize()
        self.width, self.height = int(size[0]), int(size[1])
        camera = renderer.GetActiveCamera()
        aspect = renderer.GetTiledAspectRatio()
        world_to_clip = _matrix(camera.GetCompositeProjectionTransformMatrix(aspect, -1, 1))
        self.clip_to_index = np.linalg.inv(world_to_clip @ self.index_to_world)
        world_to_view = _matrix(camera.GetModelViewTransformMatrix())
        self.index_to_view_affine = world_to_view @ self.index_to_world
        self.index_to_view = self.index_to_view_affine[:3, :3]
        # VTK's start of rays for an eye inside the volume: the near plane pushed inward by
        # a thousandth of the clipping range (t runs from the near to the far plane). VTK
        # also floors the push at 1000 FLT_EPSILON world units, a float-precision device that
        # depends on the scene's scale: the reference leaves it out, so that its image does
        # not depend on the units.
        near, far = camera.GetClippingRange()
        self.t_start = 0.001 if far > near else 0.0
        self.gradient_to_view = np.linalg.inv(self.index_to_view).T
        self._read_clipping(mapper)
        self._read_cropping(mapper, image, ext)

        # Lights: every switched-on light (no cap); headlights shine along the ray (marked
        # by a zero direction).
        self.lights = []
        lights = renderer.GetLights()
        lights.InitTraversal()
        for _ in range(lights.GetNumberOfItems()):
            light = lights.GetNextItem()
            if not light.GetSwitch():
                continue
            direction = np.zeros(3)
            if not light.LightTypeIsHeadlight():
                p = np.array(light.GetTransformedPosition())
                f = np.array(light.GetTransformedFocalPoint())
                direction = world_to_view[:3, :3] @ (p - f)
                norm = np.linalg.norm(direction)
                direction = direction / norm if norm > 0 else np.array([0.0, 0.0, 1.0])
            k = light.GetIntensity()
            spot = None
            if light.GetPositional():
                # VTK's positional light: from its view-space position to the sample,
                # attenuated by 1 / (a0 + a1 d + a2 d^2); with a cone of 90 degrees or less,
                # zero outside the cone and cos^exponent (to its axis) inside.
                p = np.array(light.GetTransformedPosition())
                f = np.array(light.GetTransformedFocalPoint())
                position = world_to_view[:3, :3] @ p + world_to_view[:3, 3]
                axis = world_to_view[:3, :3] @ (f - p)
                norm = np.linalg.norm(axis)
                axis = axis / norm if norm > 0 else np.array([0.0, 0.0, -1.0])
                cone = light.GetConeAngle()
                spot = (position, axis, np.array(light.GetAttenuationValues()),
                        math.cos(math.radians(cone)) if cone <= 90.0 else None,
                        light.GetExponent())
            self.lights.append((direction, k * np.array(light.GetDiffuseColor()),
                                k * np.array(light.GetSpecularColor()), spot))
        if not self.lights and renderer.GetAutomaticLightCreation():
            self.lights.append((np.zeros(3), np.ones(3), np.ones(3), None))  # VTK's default
        # Ambient light: white for VTK's default lighting (one switched-on headlight of
        # intensity 1, whose ambient colour VTK ignores), else the sum of the lights'
        # ambient colours times their intensities; reflected as ka x ambient x the colour
        # (VTK's mapper leaves out the colour with such lights).
        on = [l for l in (lights.GetItemAsObject(i) for i in range(lights.GetNumberOfItems()))
              if l.GetSwitch()]
        if not on or (len(on) == 1 and on[0].LightTypeIsHeadlight() and
                      on[0].GetIntensity() == 1.0):
            self.ambient = np.ones(3)
        else:
            self.ambient = sum(l.GetIntensity() * np.array(l.GetAmbientColor()) for l in on)
        self.two_sided = bool(renderer.GetTwoSidedLighting())
        self.background = np.array(renderer.GetBackground(), dtype=np.float64)

    def _read_components(self, prop, range_type, native):
        """Several components: per component (independent) or per role (LA, RGBA) the
        functions, ranges, unit distances, weights and shading coefficients."""
        self.per_component = []
        if self.mode == "single":
            return
        n = self.components
        last = n - 1
        for c in range(n):
            independent = self.mode == "independent"
            f = c if independent else 0
            lo, hi = self.ranges[c]
            entry = {"weight": prop.GetComponentWeight(c) if independent else 1.0,
                     "ka": prop.GetAmbient(f), "kd": prop.GetDiffuse(f),
                     "ks": prop.GetSpecular(f), "power": prop.GetSpecularPower(f),
                     "color": None, "opacity": None, "gradient_opacity": None}
            if independent or (self.mode == "la" and c == 0):
                if prop.GetColorChannels(f) == 1:
                    g = piecewise(prop.GetGrayTransferFunction(f), lo, hi)
                    entry["color"] = Function1D(g.xs, np.repeat(np.clip(g.ys, 0, 1), 3, axis=1))
                else:
                    entry["color"] = color(prop.GetRGBTransferFunction(f), lo, hi)
            if independent or c == last:
                entry["opacity"] = piecewise(prop.GetScalarOpacity(f), lo, hi,
                                             native=range_type("ScalarOpacity") == native)
                entry["unit"] = prop.GetScalarOpacityUnitDistance(c)
            if (independent or c == 0) and prop.HasGradientOpacity(f):
                g = prop.GetGradientOpacity(f)
                # Dependent components: the first component's gradient, as VTK's mapper
                # takes it, over a quarter of its range, read against a quarter of the last
                # component's range.
                top = self.ranges[c if independent else last]
                entry["gradient_range"] = (0.0, 0.25 * (top[1] - top[0]))
                entry["gradient_scale"] = 1.0 if independent else \
                    (top[1] - top[0]) / (hi - lo)
                if range_type("GradientOpacity") == native and g.GetSize() > 0:
                    entry["gradient_range"] = tuple(g.GetRange())
                    entry["gradient_scale"] = 1.0
                entry["gradient_opacity"] = piecewise(g, *entry["gradient_range"])
            self.per_component.append(entry)

    def _read_mask(self, mapper, image, prop, range_type, native, interpolation):
        """MaskInput: a binary mask (samples whose nearest mask voxel is not above 0 are
        skipped) or a label map (one component, composite): label L's functions (or the
        property's where it has none), blended as f label + (1 - f) unlabelled."""
        self.mask_field = None
        self.labels = {}
        self.label_gradient = False
        mask = mapper.GetMaskInput() if hasattr(mapper, "GetMaskInput") else None
        if mask is None:
            return
        m = numpy_support.vtk_to_numpy(mask.GetPointData().GetScalars()).astype(np.float64)
        dims = mask.GetDimensions()
        self.mask_field = _Field(m.reshape(dims[2], dims[1], dims[0]), False, False)
        self.mask_label = mapper.GetMaskType() == 1 and self.mode == "single" and self.blend == 0
        self.mask_blend = min(1.0, max(0.0, mapper.GetMaskBlendFactor()))
        if not self.mask_label:
            return
        lo, hi = self.lo, self.hi
        for label in range(1, 4096):
            c = prop.GetLabelColor(label)
            o = prop.GetLabelScalarOpacity(label)
            g = prop.GetLabelGradientOpacity(label)
            if c is None and o is None and g is None:
                continue
            self.labels[label] = (
                color(c, lo, hi) if c is not None else self.color,
                piecewise(o, lo, hi, native=range_type("ScalarOpacity") == native)
                if o is not None else self.opacity,
                piecewise(g, 0.0, 0.25 * (hi - lo)) if g is not None else None)
            self.label_gradient = self.label_gradient or g is not None

    def _read_transfer_2d(self, mapper, image, prop, interpolation, vtk_integer_scaling):
        """TransferFunctionMode 2D: the RGBA image over (value normalised over the range,
        gradient magnitude x mean spacing over [0, a quarter of the range]) or (value, the
        Transfer2DYAxisArray normalised over its range), read bilinearly between texel
        centres (nearest with nearest interpolation), opacity corrected for the step."""
        self.table_2d = None
        self.y_field = None
        if prop.GetTransferFunctionMode() != 1:
            return
        tf = prop.GetTransferFunction2D()
        w, h, _ = tf.GetDimensions()
        self.table_2d = np.clip(numpy_support.vtk_to_numpy(
            tf.GetPointData().GetScalars()).astype(np.float64).reshape(h, w, 4), 0.0, 1.0)
        self.table_2d_linear = interpolation == "linear"
        name = mapper.GetTransfer2DYAxisArray()
        if name:
            a = image.GetPointData().GetArray(name)
            y = numpy_support.vtk_to_numpy(a)
            scale = _INT_SCALING.get(y.dtype.name, 1.0) if vtk_integer_scaling else 1.0
            y = y.astype(np.float64) * scale
            lo, hi = float(np.nanmin(y)), float(np.nanmax(y))
            hi = hi if hi > lo else lo + 1e-6
            dims = image.GetDimensions()
            self.y_field = _Field(((y - lo) / (hi - lo)).reshape(dims[2], dims[1], dims[0]),
                                  False, interpolation == "linear")

    def _lookup_2d(self, x, y):
        """The 2D table at normalised coordinates (x, y): (M, 4)."""
        t = self.table_2d
        h, w, _ = t.shape
        u = np.clip(x, 0.0, 1.0) * w - 0.5
        v = np.clip(y, 0.0, 1.0) * h - 0.5
        if not self.table_2d_linear:
            i = np.clip(np.floor(u + 0.5), 0, w - 1).astype(np.int64)
            j = np.clip(np.floor(v + 0.5), 0, h - 1).astype(np.int64)
            return t[j, i]
        u, v = np.clip(u, 0, w - 1), np.clip(v, 0, h - 1)
        i0 = np.minimum(np.floor(u), max(w - 2, 0)).astype(np.int64)
        j0 = np.minimum(np.floor(v), max(h - 2, 0)).astype(np.int64)
        i1, j1 = np.minimum(i0 + 1, w - 1), np.minimum(j0 + 1, h - 1)
        fu, fv = (u - i0)[:, None], (v - j0)[:, None]
        return (t[j0, i0] * (1 - fu) + t[j0, i1] * fu) * (1 - fv) + \
            (t[j1, i0] * (1 - fu) + t[j1, i1] * fu) * fv

    def _read_clipping(self, mapper):
        """The mapper's clipping planes as index-space half-spaces dot(m, q) + c >= 0 (kept
        side), from world planes dot(n, x - o) >= 0 with x = A q + b (A, b: index -> world)."""
        self.clip_planes = []
        planes = mapper.GetClippingPlanes()
        if planes is None:
            return
        A = self.index_to_world[:3, :3]
        b = self.index_to_world[:3, 3]
        for i in range(planes.GetNumberOfItems()):
            plane = planes.GetItem(i)
            n = np.array(plane.GetNormal(), dtype=np.float64)
            o = np.array(plane.GetOrigin(), dtype=np.float64)
            norm = np.linalg.norm(n)
            if not (norm > 0 and np.isfinite(norm) and np.all(np.isfinite(o))):
                continue  # VTK normalises it to NaNs, which clip nothing
            n = n / norm
            self.clip_planes.append((A.T @ n, float(n @ (b - o))))

    def _read_cropping(self, mapper, image, ext):
        """The mapper's cropping: planes in the reference's index space (lo, hi per axis)
        and the region flags; `crop_nothing` where nothing of the volume is drawn."""
        self.crop = None
        self.crop_nothing = False
        if not mapper.GetCropping():
            return
        planes = [float(p) for p in mapper.GetCroppingRegionPlanes()]
        flags = int(mapper.GetCroppingRegionFlags()) & _ALL_REGIONS
        if any(not planes[2 * a] < planes[2 * a + 1] for a in range(3)) or flags == 0:
            self.crop_nothing = True  # VTK's ValidateRender: an empty box renders nothing
            return
        if flags == _ALL_REGIONS:
            return  # every region kept: no cropping
        bounds = image.GetBounds()
        for a in range(3):  # VTK clamps both planes of an axis into the bounds
            for k in (2 * a, 2 * a + 1):
                planes[k] = min(max(planes[k], bounds[2 * a]), bounds[2 * a + 1])
        # As VTK's shader: each plane value as the point with that coordinate on its axis
        # and 0 elsewhere, taken to index space; that axis' component.
        physical_to_index = np.linalg.inv(_matrix(image.GetIndexToPhysicalMatrix()))
        lo, hi = np.zeros(3), np.zeros(3)
        for a in range(3):
            for k, out in ((0, lo), (1, hi)):
                point = np.array([0.0, 0.0, 0.0, 1.0])
                point[a] = planes[2 * a + k]
                q = physical_to_index @ point
                out[a] = q[a] / q[3] - ext[2 * a]
        self.crop = (lo, hi, flags)

    def crop_keep(self, p):
        """Whether index-space positions p (M, 3) lie in a kept cropping region. The regions
        are those of the data coordinates: on an axis whose index runs against them (a
        negative spacing or a mirroring direction) region 0 (below the lower plane) is at
        the high indices."""
        lo, hi, flags = self.crop
        flip = lo > hi
        lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
        c = np.where(p < lo, 0, np.where(p < hi, 1, 2))
        c = np.where(flip, 2 - c, c)
        region = c[:, 0] + 3 * c[:, 1] + 9 * c[:, 2]
        return (np.right_shift(flags, region) & 1) == 1

    def clip_interval(self, a, d):
        """Per ray (index-space origin a, direction d, as from rays()), the interval
        [lo, hi] of the ray parameter t kept by every clipping plane (lo > hi: empty)."""
        lo = np.full(len(a), -np.inf)
        hi = np.full(len(a), np.inf)
        for m, c in self.clip_planes:
            f0 = a @ m + c       # kept where f0 + t f1 >= 0
            f1 = d @ m
            with np.errstate(divide="ignore", invalid="ignore"):
                t = -f0 / f1
            lo = np.where(f1 > 0, np.maximum(lo, t), lo)
            hi = np.where(f1 < 0, np.minimum(hi, t), hi)
            lo = np.where((f1 == 0) & (f0 < 0), np.inf, lo)  # parallel, on the clipped side
        return lo, hi

    # ---------------------------------------------------------------------------------
    def rays(self):
        """Per pixel (row-major from the bottom row): index-space origin on the near plane,
        direction to the far plane, the entry/exit parameters and the world length of a
        unit of t."""
        w, h = self.width, self.height
        x = (np.arange(w) + 0.5) / w * 2.0 - 1.0
        y = (np.arange(h) + 0.5) / h * 2.0 - 1.0
        X, Y = np.meshgrid(x, y)
        ndc = np.stack([X.ravel(), Y.ravel()], axis=1)

        def unproject(z):
            q = np.concatenate([ndc, np.full((len(ndc), 1), z), np.ones((len(ndc), 1))],
                               axis=1) @ self.clip_to_index.T
            return q[:, :3] / q[:, 3:4]

        a = unproject(-1.0)
        b = unproject(1.0)
        d = b - a
        with np.errstate(divide="ignore", invalid="ignore"):
            t0 = (self.box_lo - a) / d
            t1 = (self.box_hi - a) / d
        tn = np.minimum(t0, t1)
        tf = np.maximum(t0, t1)
        # Rays parallel to a pair of faces: inside the slab (closed) or missing it.
        parallel = d == 0
        inside = (a >= self.box_lo) & (a <= self.box_hi)
        tn = np.where(parallel, np.where(inside, -np.inf, np.inf), tn)
        tf = np.where(parallel, np.where(inside, np.inf, -np.inf), tf)
        t_entry = np.maximum(tn.max(axis=1), self.t_start)
        t_exit = np.minimum(tf.min(axis=1), 1.0)  # the far plane
        world_per_t = np.linalg.norm(d @ self.index_to_world[:3, :3].T, axis=1)
        return a, d, t_entry, t_exit, world_per_t

    # ---------------------------------------------------------------------------------
    def _gradient_weight(self, grad, scale=1.0):
        """|g| in the image's physical space x mean spacing (VTK's gradient-opacity axis)."""
        with np.errstate(invalid="ignore"):
            gw = np.linalg.norm(grad @ self.gradient_to_physical.T, axis=1) * \
                self.mean_spacing * scale
        return np.where(np.isfinite(gw), gw, 0.0)

    def _correct(self, a, step, unit):
        if self.blend != 0:
            return a
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(a >= 1.0, 1.0, -np.expm1(np.log1p(-a) * (step / unit)))

    def _classify(self, v, step, ray_dir_view, grad, p_view=None, labels=None, y=None):
        """Colour and opacity (corrected for the per-sample world step `step`) of samples
        (p_view: their view-space positions, for positional lights; labels: the label map's
        value at each; y: the 2D transfer function's second array at each)."""
        if self.components > 1:
            return self._classify_components(v, step, ray_dir_view, grad, p_view)
        ok = np.isfinite(v)
        vv = np.where(ok, v, self.lo)
        if self.table_2d is not None:
            x = (vv - self.lo) / (self.hi - self.lo)
            if y is None:
                y = self._gradient_weight(grad) / (0.25 * (self.hi - self.lo))
            rgba = self._lookup_2d(x, y)
            rgb, a = rgba[:, :3], rgba[:, 3]
        else:
            rgb = self.color(vv)
            a = np.clip(self.opacity(vv)[:, 0], 0.0, 1.0)
        if self.gradient_opacity is not None and self.table_2d is None:
            gw = np.clip(self._gradient_weight(grad), *self.gradient_range)
            a = a * self.gradient_opacity(gw)[:, 0]
        a = np.where(ok, self._correct(a, step, self.unit), 0.0)
        if labels is not None:
            return self._classify_labels(vv, ok, step, ray_dir_view, grad, p_view, labels, rgb, a)
        if self.shade:
            rgb = self._shade(rgb, grad, ray_dir_view, p_view)
        rgb = np.where(ok[:, None], rgb, 0.0)
        return rgb, a

    def _classify_labels(self, vv, ok, step, view_dir, grad, p_view, labels, rgb, a):
        """A label map over the unlabelled colour (rgb, a): a sample labelled L (1 .. the
        largest label with functions) takes f x label L's colour + (1 - f) x the unlabelled
        one (where that shows), both shaded; label L's gradient opacity only its own."""
        if self.shade:
            rgb = self._shade(rgb, grad, view_dir, p_view)
        largest = max(self.labels) if self.labels else 0
        f = self.mask_blend
        out_rgb, out_a = rgb.copy(), a.copy()
        for label in range(1, largest + 1):
            sel = (labels == label) & ok
            if f <= 0.0 or not np.any(sel):
                continue
            cf, of, gf = self.labels.get(label, (self.color, self.opacity, None))
            lr = cf(vv[sel])
            la = np.clip(of(vv[sel])[:, 0], 0.0, 1.0)
            if gf is not None:
                gw = np.clip(self._gradient_weight(grad[sel]), 0.0, 0.25 * (self.hi - self.lo))
                la = la * gf(gw)[:, 0]
            la = self._correct(la, step[sel] if np.ndim(step) else step, self.unit)
            if self.shade:
                lr = self._shade(lr, grad[sel], view_dir[sel],
                                 p_view[sel] if p_view is not None else None)
            shows = (a[sel] > 0.0)[:, None]
            out_rgb[sel] = f * lr + (1.0 - f) * np.where(shows, rgb[sel], 0.0)
            out_a[sel] = f * la + (1.0 - f) * np.where(shows[:, 0], a[sel], 0.0)
        return np.where(ok[:, None], out_rgb, 0.0), out_a

    def _classify_components(self, v, step, view_dir, grad, p_view):
        """Several components (composite): independent, each through its own functions,
        gradient opacity and shading, combined as VTK's mapper: premultiplied colour
        sum(c_i a_i w_i), opacity sum(a_i^2) / sum(a_i w_i) (at most 1); LA: colour of the
        first, opacity of the second; RGBA: the first three normalised over their ranges
        as the colour, opacity of the fourth; dependent components shade and take gradient
        opacity with the first component's gradient (VTK's)."""
        ok = np.all(np.isfinite(v), axis=1)
        n = self.components
        vv = np.stack([np.where(ok, v[:, c], self.ranges[c][0]) for c in range(n)], axis=1)

        def gradient_opacity(e, c):
            if e["gradient_opacity"] is None:
                return 1.0
            gw = np.clip(self._gradient_weight(grad[:, c], e["gradient_scale"]),
                         *e["gradient_range"])
            return e["gradient_opacity"](gw)[:, 0]

        def shade(rgb, e, c):
            if not self.shade:
                return rgb
            return self._shade(rgb, grad[:, c], view_dir, p_view,
                               (e["ka"], e["kd"], e["ks"], e["power"]))

        if self.mode == "independent":
            premultiplied = np.zeros((len(v), 3))
            total = np.zeros(len(v))
            squares = np.zeros(len(v))
            for c, e in enumerate(self.per_component):
                if e["weight"] <= 0.0:
                    continue
                a = np.clip(e["opacity"](vv[:, c])[:, 0], 0.0, 1.0) * gradient_opacity(e, c)
                a = self._correct(a, step, e["unit"])
                rgb = shade(e["color"](vv[:, c]), e, c)
                premultiplied += rgb * (a * e["weight"])[:, None]
                total += a * e["weight"]
                squares += a * a
            with np.errstate(divide="ignore", invalid="ignore"):
                alpha = np.where(total > 0, np.minimum(1.0, squares / total), 0.0)
                rgb = np.where((alpha > 0)[:, None], premultiplied / alpha[:, None], 0.0)
        else:
            first, last = self.per_component[0], self.per_component[-1]
            a = np.clip(last["opacity"](vv[:, n - 1])[:, 0], 0.0, 1.0) * \
                gradient_opacity(first, 0)
            alpha = self._correct(a, step, last["unit"])
            if self.mode == "la":
                rgb = first["color"](vv[:, 0])
            else:
                rgb = np.clip(np.stack([(vv[:, c] - self.ranges[c][0]) /
                                        (self.ranges[c][1] - self.ranges[c][0])
                                        for c in range(3)], axis=1), 0.0, 1.0)
            rgb = shade(rgb, first, 0)
        alpha = np.where(ok, alpha, 0.0)
        return np.where(ok[:, None], rgb, 0.0), alpha

    def _fold_extremes(self, old, vm):
        """The rays' extremes so far (`old`, NaN: none yet) with their samples `vm` (rays x
        samples [x components], NaN: skipped) folded in: the maximum or the minimum."""
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN rows
            seg = np.nanmax(vm, axis=1) if self.blend == 1 else np.nanmin(vm, axis=1)
        pick = np.fmax if self.blend == 1 else np.fmin
        return np.where(np.isnan(old), seg, pick(old, seg))

    def _accumulate_components(self, ra, kk, valid, v, st, extreme, total, number):
        """Several independent components, maximum / minimum (each component's extreme),
        additive and average (the weighted sum over the components of opacity x s: linear,
        so it sums per sample; average over the whole AverageIPScalarRange only)."""
        nc = self.components
        vm = np.full(kk.shape + (nc,), np.nan)
        vm[valid] = v
        if self.blend in (1, 2):
            extreme[ra] = self._fold_extremes(extreme[ra], vm)
            return
        if self.blend == 3 and any(self.average_range[0] > lo / self.integer_scale or
                                   self.average_range[1] < hi / self.integer_scale
                                   for lo, hi in self.ranges):
            raise NotImplementedError("several components: average over a partial range")
        ok = np.all(np.isfinite(vm), axis=2)
        w = np.zeros(kk.shape)
        for c, e in enumerate(self.per_component):
            lo, hi = self.ranges[c]
            x = np.where(ok, vm[..., c], lo)
            sn = (x - lo) / (hi - lo)
            alpha = np.clip(e["opacity"](x.ravel())[:, 0], 0, 1).reshape(x.shape)
            if self.blend == 3:
                term = sn if self.plain_mean else alpha * sn
            else:
                term = np.minimum(1.0, alpha * (st / e["unit"])) * sn
            w += e["weight"] * term
        total[ra] += np.sum(np.where(ok, w, 0.0), axis=1)
        number[ra] += np.sum(ok, axis=1)

    def _shade(self, rgb, grad, view_dir, p_view=None, coefficients=None):
        with np.errstate(invalid="ignore", divide="ignore"):
            g = grad @ self.gradient_to_view.T
            length = np.linalg.norm(g, axis=1)
            valid = length > 0  # False for NaN too: ambient only, as the shader
            normal = np.where(valid[:, None], -g / np.where(valid, length, 1.0)[:, None], 0.0)
        ka, kd, ks, power = coefficients or (self.ka, self.kd, self.ks, self.power)
        result = ka * self.ambient * rgb
        for direction, diffuse, specular, spot in self.lights:
            ldir = view_dir if not np.any(direction) else np.broadcast_to(direction, rgb.shape)
            attenuation = np.ones(len(rgb))
            if spot is not None:
                position, axis, k, cone_cos, exponent = spot
                to_light = position - p_view
                d = np.linalg.norm(to_light, axis=1)
                ldir = np.where((d > 0)[:, None], to_light / np.where(d > 0, d, 1.0)[:, None],
                                view_dir)
                attenuation = 1.0 / np.maximum(k[0] + k[1] * d + k[2] * d * d, 1e-30)
                if cone_cos is not None:
                    cone_dot = -np.sum(ldir * axis, axis=1)
                    attenuation = np.where(cone_dot >= cone_cos, attenuation * np.power(
                        np.maximum(cone_dot, 0.0), exponent), 0.0)
            ndotl = np.sum(normal * ldir, axis=1)
            lit_ndotl = np.abs(ndotl) if self.two_sided else ndotl
            lit = valid & (lit_ndotl > 0)
            result = result + np.where(lit, kd * attenuation * lit_ndotl, 0.0)[:, None] * \
                diffuse * rgb
            r = 2.0 * ndotl[:, None] * normal - ldir
            rdotv = np.sum(r * view_dir, axis=1)
            spec = lit & (rdotv > 0)
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                term = np.where(spec, ks * attenuation *
                                np.power(np.where(spec, rdotv, 1.0), power), 0.0)
            result = result + term[:, None] * specular
        return np.clip(result, 0.0, 1.0)

    # ---------------------------------------------------------------------------------
    def render(self, sample_distance, placement="midpoint", chunk=1024, segment=64,
               termination=1e-7):
        """The image as float64 RGB in [0, 255], shape [height, width, 3], row 0 at the
        bottom (the layout of vdls_testing.to_numpy)."""
        if placement not in ("midpoint", "mapper"):
            raise ValueError(placement)
        a, d, t_entry, t_exit, wpt = self.rays()
        if self.blend == 6:
            return self._slice(a, d, t_entry, t_exit)
        n_pix = len(a)
        h = float(sample_distance)
        c_lo, c_hi = self.clip_interval(a, d)
        t0 = np.maximum(t_entry, c_lo)  # the clipped segment [t0, t1] of the box's
        t1 = np.minimum(t_exit, c_hi)
        hit = (t_exit >= t_entry) & (t1 >= t0) & (not self.crop_nothing)
        # Each ray's samples as pieces: sample k < count of piece j lies at the world
        # distance base + (koff + k) step from the box entry.
        crop_pieces = placement == "midpoint" and self.crop is not None
        shape = (n_pix, 7 if crop_pieces else 1)
        base, step = np.zeros(shape), np.zeros(shape)
        koff, count = np.zeros(shape, dtype=np.int64), np.zeros(shape, dtype=np.int64)
        view = np.zeros(n_pix)  # world distance from the entry of the shading view point
        w = wpt[hit]
        if placement == "midpoint" and not crop_pieces:
            # The midpoint rule over the clipped segment.
            length = (t1[hit] - t0[hit]) * w
            count[hit, 0] = np.maximum(np.ceil(length / h - 1e-9), 1).astype(np.int64)
            step[hit, 0] = length / count[hit, 0]
            view[hit] = (t0[hit] - t_entry[hit]) * w
            base[hit, 0] = view[hit] + 0.5 * step[hit, 0]
        elif crop_pieces:
            # The clipped segment split where it crosses the cropping planes (up to 7
            # pieces, each in one region): the midpoint rule over each kept piece.
            s0, s1, ah, dh = t0[hit], t1[hit], a[hit], d[hit]
            lo, hi, _ = self.crop
            ts = [s0]
            for axis in range(3):
                for plane in (lo[axis], hi[axis]):
                    with np.errstate(divide="ignore", invalid="ignore"):
                        t = (plane - ah[:, axis]) / dh[:, axis]
                    ts.append(np.clip(np.where(np.isfinite(t), t, s0), s0, s1))
            ts.append(s1)
            ts = np.sort(np.stack(ts, axis=1), axis=1)
            pa, pb = ts[:, :-1], ts[:, 1:]
            mid = ah[:, None, :] + (0.5 * (pa + pb))[:, :, None] * dh[:, None, :]
            keep = self.crop_keep(mid.reshape(-1, 3)).reshape(pa.shape) & (pb > pa)
            length = (pb - pa) * w[:, None]
            n = np.where(keep, np.maximum(np.ceil(length / h - 1e-9), 1), 0).astype(np.int64)
            count[hit] = n
            step[hit] = np.where(n > 0, length / np.maximum(n, 1), 0.0)
            base[hit] = (pa - t_entry[hit, None]) * w[:, None] + 0.5 * step[hit]
            view[hit] = (s0 - t_entry[hit]) * w
        else:
            # The mapper's lattice over the whole box segment (entry + k h, k = 1 .. n);
            # the clipping keeps the samples whose distance lies in [lo, hi].
            length = (t_exit[hit] - t_entry[hit]) * w
            n = np.maximum(np.floor(length / h), 1)
            with np.errstate(invalid="ignore"):
                k_lo = np.clip(np.ceil((c_lo[hit] - t_entry[hit]) * w / h), 1, n + 1)
                k_hi = np.clip(np.floor((c_hi[hit] - t_entry[hit]) * w / h), 0, n)
            count[hit, 0] = np.maximum(k_hi - k_lo + 1, 0).astype(np.int64)
            koff[hit, 0] = (k_lo - 1).astype(np.int64)
            step[hit, 0] = h
            base[hit, 0] = h
            view[hit] = h + koff[hit, 0] * h  # the first sample evaluated
        total = count.sum(axis=1)
        hit &= total > 0
        self.last_sample_count = int(total.sum())
        self.last_max_samples = int(total.max()) if n_pix else 0

        out = np.tile(self.background, (n_pix, 1))
        rays = np.nonzero(hit)[0]
        # Similar lengths together: less padding per chunk.
        rays = rays[np.argsort(total[rays], kind="stable")]
        crop_samples = placement == "mapper" and self.crop is not None
        for c0 in range(0, len(rays), chunk):
            idx = rays[c0:c0 + chunk]
            out[idx] = self._march(idx, a, d, t_entry, wpt, (base, koff, step, count), view,
                                   crop_samples, segment, termination)
        return 255.0 * out.reshape(self.height, self.width, 3)

    # ---------------------------------------------------------------------------------
    def render_segments(self, sample_distance, chunk=128, resolution=1024, termination=1e-7,
                        shade_at="centroid"):
        """Pre-integration's own integral, exactly (composite, one component, 1D functions,
        no clipping, cropping or mask): on the mapper's lattice (the entry, then samples k h,
        k = 1 .. n, then the exit), the value varying linearly along each segment between
        consecutive points, the segment's colour and opacity integrated in float64 at
        `resolution` sub-steps per data range crossed (at least 16; the midpoint rule on a
        piecewise-linear function that fine: exact to well below a grey level), then
        weighted by gradient opacity and shaded with the gradient at its centroid (the mean
        position of its sub-steps weighted by their share of its opacity), as
        vtkVDLSVolumeMapper with PreIntegration does; shade_at="ends": with the mean of its
        ends' gradients at its middle instead (what the mapper did before). At fine
        distances (1/8 voxel) it is the converged integral: unlike point sampling it does
        not miss the thin spikes of opacity a sample passes between. The image as
        render()."""
        if (self.blend != 0 or self.components > 1 or self.table_2d is not None or
                self.crop is not None or self.mask_field is not None or self.clip_planes):
            raise NotImplementedError("render_segments: composite, one component, 1D "
                                      "functions, no clipping, cropping or mask")
        a, d, t_entry, t_exit, wpt = self.rays()
        h = float(sample_distance)
        hit = t_exit >= t_entry
        out = np.tile(self.background, (len(a), 1))
        length = np.where(hit, (t_exit - t_entry) * wpt, 0.0)
        n = np.where(hit, np.maximum(np.floor(length / h), 1), 0).astype(np.int64)
        rays = np.nonzero(hit)[0]
        rays = rays[np.argsort(n[rays], kind="stable")]
        span = self.hi - self.lo
        for c0 in range(0, len(rays), chunk):
            idx = rays[c0:c0 + chunk]
            m = len(idx)
            k = int(n[idx].max())
            entry = a[idx] + t_entry[idx, None] * d[idx]
            dir_index = d[idx] / wpt[idx, None]
            # Points 0 (entry) .. n (last sample), then the tail's end (the exit, where it
            # lies past the last sample); segment j from point j to point j + 1.
            dist = np.arange(k + 2, dtype=float)[None, :] * h
            last = n[idx, None]
            tail = np.maximum(length[idx] - n[idx] * h, 0.0)
            dist = np.where(np.arange(k + 2)[None, :] == last + 1,
                            (n[idx] * h + tail)[:, None], dist)
            seg_len = np.diff(dist, axis=1)  # [m, k + 1]
            seg_ok = (np.arange(k + 1)[None, :] < last) | \
                ((np.arange(k + 1)[None, :] == last) & (tail[:, None] > 0))
            seg_len = np.where(seg_ok, seg_len, 0.0)
            pts = entry[:, None, :] + dist[:, :, None] * dir_index[:, None, :]
            field = self.field(pts.reshape(-1, 3))
            v = field[:, 0].reshape(m, k + 2)
            grad = field[:, 1:4].reshape(m, k + 2, 3) if field.shape[1] > 1 else None
            v0, v1 = v[:, :-1], v[:, 1:]
            ok = seg_ok & np.isfinite(v0) & np.isfinite(v1)
            steps = int(np.clip(np.ceil(np.nanmax(np.where(ok, np.abs(v1 - v0), 0.0)) / span *
                                        resolution), 16, 4096))
            frac = (np.arange(steps) + 0.5) / steps
            vs = v0[:, :, None] + (v1 - v0)[:, :, None] * frac  # [m, k + 1, steps]
            vs = np.where(ok[:, :, None], vs, self.lo)
            rgb = self.color(vs.ravel()).reshape(m, k + 1, steps, 3)
            al = np.clip(self.opacity(vs.ravel())[:, 0], 0.0, 1.0).reshape(m, k + 1, steps)
            al = self._correct(al, (seg_len / steps)[:, :, None], self.unit)
            al = np.where(ok[:, :, None], al, 0.0)
            t_before = np.cumprod(np.concatenate([np.ones(al.shape[:2] + (1,)),
                                                  1.0 - al[:, :, :-1]], axis=2), axis=2)
            seg_c = np.sum((t_before * al)[..., None] * rgb, axis=2)  # premultiplied
            seg_a = 1.0 - t_before[:, :, -1] * (1.0 - al[:, :, -1])
            if shade_at == "centroid" and grad is not None:
                w = t_before * al
                wsum = np.sum(w, axis=2)
                tc = np.where(wsum > 0, np.sum(w * frac, axis=2) / np.where(wsum > 0, wsum, 1.0),
                              0.5)
                mid = pts[:, :-1] + tc[:, :, None] * (pts[:, 1:] - pts[:, :-1])
                g = self.field(mid.reshape(-1, 3))[:, 1:4].reshape(m, k + 1, 3)
            else:
                mid = 0.5 * (pts[:, :-1] + pts[:, 1:])
                g = 0.5 * (grad[:, :-1] + grad[:, 1:]) if grad is not None else None
            flat = lambda x: x.reshape((m * (k + 1),) + x.shape[2:])
            if self.gradient_opacity is not None:
                gw = np.clip(self._gradient_weight(flat(g)), *self.gradient_range)
                go = self.gradient_opacity(gw)[:, 0].reshape(m, k + 1)
                seg_c, seg_a = seg_c * go[:, :, None], seg_a * go
            colour = np.where(seg_a[:, :, None] > 0, seg_c / np.where(seg_a > 0, seg_a, 1.0)
                              [:, :, None], 0.0)
            if self.shade:
                p0 = entry + h * dir_index  # the view direction from the first sample
                p0_view = p0 @ self.index_to_view_affine[:3, :3].T + \
                    self.index_to_view_affine[:3, 3]
                view_dir = -p0_view / np.linalg.norm(p0_view, axis=1)[:, None]
                p_view = flat(mid) @ self.index_to_view_affine[:3, :3].T + \
                    self.index_to_view_affine[:3, 3]
                colour = self._shade(flat(colour), flat(g),
                                     np.repeat(view_dir, k + 1, axis=0), p_view).reshape(
                                         m, k + 1, 3)
            trans = np.cumprod(np.concatenate([np.ones((m, 1)), 1.0 - seg_a[:, :-1]], axis=1),
                               axis=1)
            trans = np.where(trans > termination, trans, 0.0)
            acc = np.sum((trans * seg_a)[:, :, None] * colour, axis=1)
            alpha = 1.0 - trans[:, -1] * (1.0 - seg_a[:, -1])
            rgb_out = acc / self.final_window + (0.5 - self.final_level / self.final_window) * \
                alpha[:, None]
            out[idx] = np.clip(np.clip(rgb_out, 0.0, 1.0) + (1.0 - alpha[:, None]) *
                               self.background, 0.0, 1.0)
        return 255.0 * out.reshape(self.height, self.width, 3)

    def _slice(self, a, d, t_entry, t_exit):
        """Slice blend mode: the classified (and shaded) sample where each ray meets the
        plane, if that point is in the volume (and kept by clipping and cropping): opacity
        uncorrected, no gradient opacity (VTK's)."""
        origin, normal = self.slice_plane
        m = self.index_to_world[:3, :3].T @ normal  # the plane in index space: m.q + c = 0
        c = float(normal @ (self.index_to_world[:3, 3] - origin))
        with np.errstate(divide="ignore", invalid="ignore"):
            t = -(a @ m + c) / (d @ m)
        c_lo, c_hi = self.clip_interval(a, d)
        ok = np.isfinite(t) & (t >= np.maximum(t_entry, c_lo)) & (t <= np.minimum(t_exit, c_hi))
        ok &= not self.crop_nothing
        q = a + np.where(ok, t, 0.0)[:, None] * d
        if self.crop is not None:
            ok &= self.crop_keep(q)
        out = np.tile(self.background, (len(a), 1))
        idx = np.nonzero(ok)[0]
        s = self.field(q[idx])
        entry_view = (a[idx] + t_entry[idx, None] * d[idx]) @ self.index_to_view_affine[:3, :3].T \
            + self.index_to_view_affine[:3, 3]
        along = d[idx] @ self.index_to_view.T
        norm = np.linalg.norm(entry_view, axis=1)
        view_dir = np.where((norm > 0)[:, None], -entry_view / np.where(norm > 0, norm, 1.0)[:, None],
                            -along / np.linalg.norm(along, axis=1)[:, None])
        p_view = q[idx] @ self.index_to_view_affine[:3, :3].T + self.index_to_view_affine[:3, 3]
        rgb, alpha = self._classify(s[:, 0], None, view_dir, s[:, 1:4] if s.shape[1] > 1 else None,
                                    p_view)
        rgb = rgb * alpha[:, None] / self.final_window + \
            (0.5 - self.final_level / self.final_window) * alpha[:, None]
        out[idx] = np.clip(np.clip(rgb, 0.0, 1.0) + (1.0 - alpha[:, None]) * self.background,
                           0.0, 1.0)
        return 255.0 * out.reshape(self.height, self.width, 3)

    def _march(self, idx, a, d, t_entry, wpt, pieces, view, crop_samples, segment,
               termination):
        m = len(idx)
        entry = a[idx] + t_entry[idx, None] * d[idx]
        dir_index = d[idx] / wpt[idx, None]  # index displacement per world unit
        base, koff, pstep, pcount = (x[idx] for x in pieces)
        n_pieces = pcount.shape[1]
        n = pcount.sum(axis=1)
        cum = np.cumsum(pcount, axis=1)
        # Direction to the eye from the first sample (VTK's convention, also for parallel
        # projection), or against the ray where the sample is at the eye.
        p0 = entry + view[idx, None] * dir_index
        p0_view = p0 @ self.index_to_view_affine[:3, :3].T + self.index_to_view_affine[:3, 3]
        along = dir_index @ self.index_to_view.T
        norm = np.linalg.norm(p0_view, axis=1)
        view_dir = np.where((norm > 0)[:, None], -p0_view / np.where(norm > 0, norm, 1.0)[:, None],
                            -along / np.linalg.norm(along, axis=1)[:, None])
        acc = np.zeros((m, 3))
        trans = np.ones(m)
        nc = self.components
        extreme = np.full(m, np.nan) if nc == 1 else np.full((m, nc), np.nan)
        total = np.zeros(m)
        number = np.zeros(m)
        weighted = np.zeros(m)  # average over pieces of unequal steps: weighted by the step
        weight = np.zeros(m)
        active = np.arange(m)
        k0 = 0
        nmax = int(n.max())
        while k0 < nmax and len(active):
            ks = np.arange(k0, min(k0 + segment, nmax))
            ra = active
            kk = np.broadcast_to(ks, (len(ra), len(ks)))
            valid = kk < n[ra, None]
            if n_pieces == 1:
                st = np.broadcast_to(pstep[ra, :1], kk.shape)
                dist = base[ra, :1] + (koff[ra, :1] + kk) * pstep[ra, :1]  # from the entry
            else:
                j = np.minimum(np.sum(kk[:, :, None] >= cum[ra][:, None, :], axis=2),
                               n_pieces - 1)

                def take(x):
                    return np.take_along_axis(x[ra], j, axis=1)
                st = take(pstep)
                dist = take(base) + (take(koff) + kk - (take(cum) - take(pcount))) * st
            rr = np.broadcast_to(ra[:, None], kk.shape)[valid]
            p = entry[rr] + dist[valid][:, None] * dir_index[rr]
            if crop_samples:
                keep = self.crop_keep(p)
                valid[valid] = keep
                p, rr = p[keep], rr[keep]
            s = self.field(p)
            nc = self.components
            v = s[:, 0] if nc == 1 else s[:, :nc]
            grad = None
            if s.shape[1] > nc:
                grad = s[:, 1:4] if nc == 1 else s[:, nc:].reshape(-1, nc, 3)
            extra = {}
            if self.mask_field is not None:
                m = self.mask_field(p)[:, 0]
                if self.mask_label:
                    extra["labels"] = np.rint(m)
                else:
                    v = v.copy()
                    v[m <= 0.0] = np.nan  # a binary mask skips the sample
            if self.y_field is not None:
                extra["y"] = self.y_field(p)[:, 0]
            if self.blend == 0:
                p_view = p @ self.index_to_view_affine[:3, :3].T + self.index_to_view_affine[:3, 3]
                rgb, alpha = self._classify(v, st[valid], view_dir[rr], grad, p_view, **extra)
                a_mat = np.zeros(kk.shape)
                a_mat[valid] = alpha
                c_mat = np.zeros(kk.shape + (3,))
                c_mat[valid] = rgb * alpha[:, None]
                one_minus = 1.0 - a_mat
                t_before = np.cumprod(np.concatenate([np.ones((len(ra), 1)), one_minus[:, :-1]],
                                                     axis=1), axis=1)
                t_before *= trans[ra, None]
                acc[ra] += np.sum(t_before[:, :, None] * c_mat, axis=1)
                trans[ra] = t_before[:, -1] * one_minus[:, -1]
                active = ra[(trans[ra] > termination) & (n[ra] > ks[-1] + 1)]
            elif nc > 1:
                self._accumulate_components(ra, kk, valid, v, st, extreme, total, number)
                active = ra[n[ra] > ks[-1] + 1]
            else:
                vm = np.full(kk.shape, np.nan)
                vm[valid] = v
                if self.blend in (1, 2):
                    extreme[ra] = self._fold_extremes(extreme[ra], vm)
                else:
                    ok = np.isfinite(vm)
                    vv = np.where(ok, vm, self.lo)
                    sn = (vv - self.lo) / (self.hi - self.lo)
                    alpha = np.clip(self.opacity(vv.ravel())[:, 0], 0, 1).reshape(vv.shape)
                    if self.blend == 3:
                        ok &= (vv >= self.average_range[0]) & (vv <= self.average_range[1])
                        w = sn if self.plain_mean else alpha * sn
                        if n_pieces > 1:
                            weighted[ra] += np.sum(np.where(ok, w * st, 0.0), axis=1)
                            weight[ra] += np.sum(np.where(ok, st, 0.0), axis=1)
                    else:
                        w = np.minimum(1.0, alpha * (st / self.unit)) * sn
                    total[ra] += np.sum(np.where(ok, w, 0.0), axis=1)
                    number[ra] += np.sum(ok, axis=1)
                active = ra[n[ra] > ks[-1] + 1]
            k0 += segment
        bg = self.background

        def over(rgb, alpha):
            # FinalColorWindow/Level on the premultiplied colour, clamped as the window
            # clamps a fragment, then blended over the background.
            rgb = rgb / self.final_window + (0.5 - self.final_level / self.final_window) * \
                alpha[:, None]
            return np.clip(np.clip(rgb, 0.0, 1.0) + (1.0 - alpha[:, None]) * bg, 0.0, 1.0)

        if self.blend == 0:
            return over(acc, 1.0 - trans)
        out = np.tile(bg, (m, 1))
        if self.blend in (1, 2) and nc > 1:
            # Each component's extreme through its own functions, premultiplied, weighted
            # and summed (VTK's combination; the opacity at most 1).
            got = np.any(np.isfinite(extreme), axis=1)
            premultiplied, alpha = np.zeros((m, 3)), np.zeros(m)
            for c, e in enumerate(self.per_component):
                ok = np.isfinite(extreme[:, c])
                x = np.where(ok, extreme[:, c], self.ranges[c][0])
                a = np.where(ok, np.clip(e["opacity"](x)[:, 0], 0, 1), 0.0) * e["weight"]
                premultiplied += e["color"](x) * a[:, None]
                alpha += a
            out[got] = over(premultiplied[got], np.minimum(alpha[got], 1.0))
            return out
        if self.blend in (1, 2):
            got = np.isfinite(extreme)
            e = extreme[got]
            al = np.clip(self.opacity(e)[:, 0], 0, 1)
            out[got] = over(self.color(e) * al[:, None], al)
            return out
        got = number > 0
        if self.blend == 3:
            mean = total[got] / number[got]
            if n_pieces > 1:
                wt = weight[got]
                mean = np.where(wt > 0, weighted[got] / np.where(wt > 0, wt, 1.0), mean)
            grey = np.clip(mean, 0.0, 1.0)
        else:
            grey = np.clip(total[got], 0.0, 1.0)
        out[got] = over(np.repeat(grey[:, None], 3, axis=1), np.ones(len(grey)))
        return out


def render(renderer, volume, sample_distance=None, placement="midpoint", size=None,
           interpolation=None, vtk_integer_scaling=False, **kw):
    """Reference image of `volume` in `renderer` (render the window first). The sample
    distance is in world units; by default the mapper's (the distance of its last render
    where it reports one, else SampleDistance, or the smallest world spacing when
    AutoAdjustSampleDistances is on). Returns float64 RGB in [0, 255],
    [rows, cols, 3], row 0 at the bottom."""
    scene = Scene(renderer, volume, size, interpolation, vtk_integer_scaling)
    if sample_distance is None:
        mapper = volume.GetMapper()
        last = getattr(mapper, "GetSampleDistanceLastRender", lambda: 0.0)()
        if last > 0:
            sample_distance = last
        elif mapper.GetAutoAdjustSampleDistances():
            m = scene.index_to_world[:3, :3]
            sample_distance = min(np.linalg.norm(m[:, i]) for i in range(3))
        else:
            sample_distance = mapper.GetSampleDistance()
    return scene.render(sample_distance, placement, **kw)


def render_segments(renderer, volume, sample_distance, size=None, **kw):
    """Pre-integration's own integral at world sample distance `sample_distance`, exactly
    (Scene.render_segments); the image as render()."""
    return Scene(renderer, volume, size, None, False).render_segments(sample_distance, **kw)


def convergence(renderer, volume, distances, **kw):
    """Renders at each sample distance (world units, decreasing) and returns (images,
    PSNRs between successive refinements, seconds per image)."""
    images, seconds = [], []
    for h in distances:
        t0 = time.time()
        images.append(render(renderer, volume, sample_distance=h, **kw))
        seconds.append(time.time() - t0)
    steps = [psnr(images[i], images[i + 1]) for i in range(len(images) - 1)]
    return images, steps, seconds


def _demo():
    import vdls
    from vdls import phantoms, scenes
    head = phantoms.ct_head_array((64, 64, 64)).astype(np.float32)
    win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), phantoms.to_image(head),
                                      size=128)
    win.Render()
    _, steps, seconds = convergence(ren, vol, [1.0, 0.5, 0.25, 0.125, 0.0625])
    print("successive-refinement PSNR (h = 1 -> 1/16 voxel):",
          " ".join("%.2f" % s for s in steps))
    print("seconds per image:", " ".join("%.1f" % s for s in seconds))


if __name__ == "__main__":
    _demo()
