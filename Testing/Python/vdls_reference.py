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
range and plain-mean flag. Conventions are those of the VDLS shaders
(Rendering/shaders/vdlsRaySetupFS.glsl, vdlsLayerPassFS.glsl, vdlsResolveFS.glsl):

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
  Phong with ambient ka c, diffuse kd max(n.l, 0) c Ld, specular ks max(r.v, 0)^p Ls,
  r = 2 (n.l) n - l; v is the direction from the ray's first sample to the eye position,
  as VTK takes it (so also in parallel projection), and a headlight shines along v (midpoint
  placement: from the entry; the mapper with space leaping takes its first sample after the
  skipped part, which moves v a little in parallel projection only); other lights are
  directional; two-sided lighting flips n.l; result clamped to [0, 1]. A zero or
  non-finite gradient gives the ambient term only;
* gradient opacity: multiplies a by G(min(|g| * mean |spacing|, (hi - lo) / 4)), |g| the
  gradient magnitude in the image's physical space (index -> physical: direction and
  spacing, not the vtkVolume's matrix), as VTK's GPU mapper: a gradient per mean voxel, so
  that neither the vtkVolume matrix nor the sign of a spacing changes the image.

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

Not covered: iso-surface blending, opaque geometry in the scene, cropping, clipping planes,
ImageSampleDistance other than 1, multiple components, cell data. Speed settings are not
imitated: the reference has no jittering, and no early ray termination (it stops a ray when
its transmittance falls below 1e-7), so a mapper's termination threshold (vtkVDLSVolumeMapper
0.99 by default, VTK's 1 - 1/255) shows as error against it.

Also a command line check of convergence:

    python3 vdls_reference.py   (under Xvfb)   prints the successive-refinement PSNRs.
"""

import math
import time

import numpy as np
from vtkmodules.util import numpy_support

_INT_SCALING = {
    "uint8": 256.0 / 255.0,
    "int8": 128.0 / 127.0,
    "uint16": 65536.0 / 65535.0,
    "int16": 32768.0 / 32767.0,
}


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


def piecewise(f, lo, hi):
    """vtkPiecewiseFunction -> Function1D with one component."""
    n = f.GetSize()
    if n == 0:
        return Function1D([], np.zeros((0, 1)))
    nodes = np.array([[0.0] * 4 for _ in range(n)])
    for i in range(n):
        node = [0.0] * 4
        f.GetNodeValue(i, node)
        nodes[i] = node
    clamp = bool(f.GetClamping())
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

    def __init__(self, values, gradients, linear):
        self.dims = np.array(values.shape[::-1])  # nx, ny, nz
        chans = [values]
        if gradients:
            nz, ny, nx = values.shape
            for axis, n in ((2, nx), (1, ny), (0, nz)):
                up = np.take(values, np.minimum(np.arange(n) + 1, n - 1), axis=axis)
                down = np.take(values, np.maximum(np.arange(n) - 1, 0), axis=axis)
                # 0.5 (f(p + e) - f(p - e)) of the interpolated field equals the interpolated
                # difference of the edge-clamped shifted volumes: it is linear in the voxels.
                with np.errstate(invalid="ignore"):
                    chans.append(0.5 * (up - down))
        self.data = np.stack([c.ravel() for c in chans], axis=1)
        self.linear = linear

    def __call__(self, p):
        """p: (M, 3) index coordinates -> (M, C)."""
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
        if self.blend not in (0, 1, 2, 3, 4):
            raise NotImplementedError("blend mode %d" % self.blend)
        if hasattr(mapper, "GetImageSampleDistance") and mapper.GetImageSampleDistance() != 1:
            raise NotImplementedError("ImageSampleDistance != 1")
        self.plain_mean = bool(getattr(mapper, "GetPlainMean", lambda: False)())
        window = float(getattr(mapper, "GetFinalColorWindow", lambda: 1.0)())
        self.final_window = window if window != 0.0 else 1.0
        self.final_level = float(getattr(mapper, "GetFinalColorLevel", lambda: 0.5)())
        self.average_range = tuple(mapper.GetAverageIPScalarRange())

        # Scalars, in data units, indexed [k, j, i].
        dims = image.GetDimensions()
        scalars = image.GetPointData().GetScalars()
        raw = numpy_support.vtk_to_numpy(scalars)
        values = raw.astype(np.float64).reshape(dims[2], dims[1], dims[0])
        if vtk_integer_scaling and raw.dtype.name in _INT_SCALING:
            values = values * _INT_SCALING[raw.dtype.name]
        values[~np.isfinite(values)] = np.nan
        finite = values[np.isfinite(values)]
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
        if not hi > lo:
            hi = lo + 1e-6
        self.lo, self.hi = lo, hi

        # Transfer functions.
        if prop.GetColorChannels(0) == 1:
            g = piecewise(prop.GetGrayTransferFunction(0), lo, hi)
            self.color = Function1D(g.xs, np.repeat(np.clip(g.ys, 0, 1), 3, axis=1))
        else:
            self.color = color(prop.GetRGBTransferFunction(0), lo, hi)
        self.opacity = piecewise(prop.GetScalarOpacity(0), lo, hi)
        self.unit = prop.GetScalarOpacityUnitDistance(0)
        composite = self.blend == 0
        self.gradient_opacity = None
        if composite and prop.HasGradientOpacity(0):
            self.gradient_opacity = piecewise(prop.GetGradientOpacity(0), 0.0, 0.25 * (hi - lo))
        self.shade = composite and bool(prop.GetShade(0))
        self.ka, self.kd = prop.GetAmbient(0), prop.GetDiffuse(0)
        self.ks, self.power = prop.GetSpecular(0), prop.GetSpecularPower(0)
        if interpolation is None:
            interpolation = "linear" if prop.GetInterpolationType() == 1 else "nearest"
        need_gradient = self.shade or self.gradient_opacity is not None
        self.field = _Field(values, need_gradient, interpolation == "linear")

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

        # Lights, as the mapper reads them: at most six switched-on lights; headlights
        # shine along the ray (marked by a zero direction).
        self.lights = []
        lights = renderer.GetLights()
        lights.InitTraversal()
        for _ in range(lights.GetNumberOfItems()):
            light = lights.GetNextItem()
            if not light.GetSwitch() or len(self.lights) >= 6:
                continue
            direction = np.zeros(3)
            if not light.LightTypeIsHeadlight():
                p = np.array(light.GetTransformedPosition())
                f = np.array(light.GetTransformedFocalPoint())
                direction = world_to_view[:3, :3] @ (p - f)
                norm = np.linalg.norm(direction)
                direction = direction / norm if norm > 0 else np.array([0.0, 0.0, 1.0])
            k = light.GetIntensity()
            self.lights.append((direction, k * np.array(light.GetDiffuseColor()),
                                k * np.array(light.GetSpecularColor())))
        if not self.lights and renderer.GetAutomaticLightCreation():
            self.lights.append((np.zeros(3), np.ones(3), np.ones(3)))  # VTK's default
        self.two_sided = bool(renderer.GetTwoSidedLighting())
        self.background = np.array(renderer.GetBackground(), dtype=np.float64)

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
    def _classify(self, v, step, ray_dir_view, grad):
        """Colour and opacity (corrected for the per-sample world step `step`) of samples."""
        ok = np.isfinite(v)
        vv = np.where(ok, v, self.lo)
        rgb = self.color(vv)
        a = np.clip(self.opacity(vv)[:, 0], 0.0, 1.0)
        if self.gradient_opacity is not None:
            with np.errstate(invalid="ignore"):
                gw = np.linalg.norm(grad @ self.gradient_to_physical.T, axis=1) * \
                    self.mean_spacing
            gw = np.minimum(np.where(np.isfinite(gw), gw, 0.0), 0.25 * (self.hi - self.lo))
            a = a * self.gradient_opacity(gw)[:, 0]
        if self.blend == 0:
            with np.errstate(divide="ignore", invalid="ignore"):
                a = np.where(a >= 1.0, 1.0, -np.expm1(np.log1p(-a) * (step / self.unit)))
        a = np.where(ok, a, 0.0)
        if self.shade:
            rgb = self._shade(rgb, grad, ray_dir_view)
        rgb = np.where(ok[:, None], rgb, 0.0)
        return rgb, a

    def _shade(self, rgb, grad, view_dir):
        with np.errstate(invalid="ignore", divide="ignore"):
            g = grad @ self.gradient_to_view.T
            length = np.linalg.norm(g, axis=1)
            valid = length > 0  # False for NaN too: ambient only, as the shader
            normal = np.where(valid[:, None], -g / np.where(valid, length, 1.0)[:, None], 0.0)
        result = self.ka * rgb
        for direction, diffuse, specular in self.lights:
            ldir = view_dir if not np.any(direction) else np.broadcast_to(direction, rgb.shape)
            ndotl = np.sum(normal * ldir, axis=1)
            lit_ndotl = np.abs(ndotl) if self.two_sided else ndotl
            lit = valid & (lit_ndotl > 0)
            result = result + np.where(lit, self.kd * lit_ndotl, 0.0)[:, None] * diffuse * rgb
            r = 2.0 * ndotl[:, None] * normal - ldir
            rdotv = np.sum(r * view_dir, axis=1)
            spec = lit & (rdotv > 0)
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                term = np.where(spec, self.ks * np.power(np.where(spec, rdotv, 1.0), self.power),
                                0.0)
            result = result + term[:, None] * specular
        return np.clip(result, 0.0, 1.0)

    # ---------------------------------------------------------------------------------
    def render(self, sample_distance, placement="midpoint", chunk=1024, segment=64,
               termination=1e-7):
        """The image as float64 RGB in [0, 255], shape [height, width, 3], row 0 at the
        bottom (the layout of vdls_testing.to_numpy)."""
        a, d, t_entry, t_exit, wpt = self.rays()
        n_pix = len(a)
        length = np.where(t_exit >= t_entry, (t_exit - t_entry) * wpt, -1.0)
        hit = length >= 0
        h = float(sample_distance)
        count = np.zeros(n_pix, dtype=np.int64)
        step = np.zeros(n_pix)
        first = np.zeros(n_pix)  # world distance of sample 0 from the entry
        if placement == "midpoint":
            count[hit] = np.maximum(np.ceil(length[hit] / h - 1e-9), 1).astype(np.int64)
            step[hit] = length[hit] / count[hit]
            first = 0.5 * step
        elif placement == "mapper":
            count[hit] = np.maximum(np.floor(length[hit] / h), 1).astype(np.int64)
            step[hit] = h
            first = step.copy()
        else:
            raise ValueError(placement)
        self.first_sample_view = placement == "mapper"
        self.last_sample_count = int(count.sum())
        self.last_max_samples = int(count.max()) if n_pix else 0

        out = np.tile(self.background, (n_pix, 1))
        rays = np.nonzero(hit)[0]
        # Similar lengths together: less padding per chunk.
        rays = rays[np.argsort(count[rays], kind="stable")]
        for c0 in range(0, len(rays), chunk):
            idx = rays[c0:c0 + chunk]
            out[idx] = self._march(idx, a, d, t_entry, wpt, count, step, first, segment,
                                   termination)
        return 255.0 * out.reshape(self.height, self.width, 3)

    def _march(self, idx, a, d, t_entry, wpt, count, step, first, segment, termination):
        m = len(idx)
        entry = a[idx] + t_entry[idx, None] * d[idx]
        dir_index = d[idx] / wpt[idx, None]  # index displacement per world unit
        n = count[idx]
        st = step[idx]
        f0 = first[idx]
        # Direction to the eye from the first sample (VTK's convention, also for parallel
        # projection), or against the ray where the sample is at the eye.
        offset = f0 if self.first_sample_view else np.zeros_like(f0)
        p0 = entry + offset[:, None] * dir_index
        p0_view = p0 @ self.index_to_view_affine[:3, :3].T + self.index_to_view_affine[:3, 3]
        along = dir_index @ self.index_to_view.T
        norm = np.linalg.norm(p0_view, axis=1)
        view_dir = np.where((norm > 0)[:, None], -p0_view / np.where(norm > 0, norm, 1.0)[:, None],
                            -along / np.linalg.norm(along, axis=1)[:, None])
        acc = np.zeros((m, 3))
        trans = np.ones(m)
        extreme = np.full(m, np.nan)
        total = np.zeros(m)
        number = np.zeros(m)
        active = np.arange(m)
        k0 = 0
        nmax = int(n.max())
        while k0 < nmax and len(active):
            ks = np.arange(k0, min(k0 + segment, nmax))
            ra = active
            kk = np.broadcast_to(ks, (len(ra), len(ks)))
            valid = kk < n[ra, None]
            dist = f0[ra, None] + kk * st[ra, None]          # world distance from entry
            rr = np.broadcast_to(ra[:, None], kk.shape)[valid]
            p = entry[rr] + dist[valid][:, None] * dir_index[rr]
            s = self.field(p)
            v = s[:, 0]
            grad = s[:, 1:4] if s.shape[1] > 1 else None
            if self.blend == 0:
                rgb, alpha = self._classify(v, st[rr], view_dir[rr], grad)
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
            else:
                vm = np.full(kk.shape, np.nan)
                vm[valid] = v
                if self.blend in (1, 2):
                    with np.errstate(all="ignore"):
                        seg = np.nanmax(vm, axis=1) if self.blend == 1 else np.nanmin(vm, axis=1)
                    old = extreme[ra]
                    if self.blend == 1:
                        extreme[ra] = np.where(np.isnan(old), seg, np.fmax(old, seg))
                    else:
                        extreme[ra] = np.where(np.isnan(old), seg, np.fmin(old, seg))
                else:
                    ok = np.isfinite(vm)
                    vv = np.where(ok, vm, self.lo)
                    sn = (vv - self.lo) / (self.hi - self.lo)
                    alpha = np.clip(self.opacity(vv.ravel())[:, 0], 0, 1).reshape(vv.shape)
                    if self.blend == 3:
                        ok &= (vv >= self.average_range[0]) & (vv <= self.average_range[1])
                        w = sn if self.plain_mean else alpha * sn
                    else:
                        w = np.minimum(1.0, alpha * (st[ra, None] / self.unit)) * sn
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
        if self.blend in (1, 2):
            got = np.isfinite(extreme)
            e = extreme[got]
            al = np.clip(self.opacity(e)[:, 0], 0, 1)
            out[got] = over(self.color(e) * al[:, None], al)
            return out
        got = number > 0
        if self.blend == 3:
            grey = np.clip(total[got] / number[got], 0.0, 1.0)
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


def psnr(a, b, peak=255.0):
    mse = np.mean((np.asarray(a, np.float64) - np.asarray(b, np.float64)) ** 2)
    return float("inf") if mse == 0 else 10.0 * math.log10(peak * peak / mse)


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
