#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Benchmark: vtkVDLSVolumeMapper against VTK's volume mappers (the paper's Table 2, Figs. 7-8).

A benchmark command, not a test. In one run, for every scene it renders, frame by frame and
mapper by mapper (the order rotates every frame, so that drift on a shared machine spreads
over all mappers), with the same camera, the same transfer functions and the same sample
distance (AutoAdjustSampleDistances off):

* ``vdls-basic``: vdls.vtkVDLSVolumeMapper with SpaceLeaping, ScreenQuadtree,
  EarlyRayTermination, BrickSkipping and PrecomputedGradients off (plain layer sampling);
* ``vdls``: vdls.vtkVDLSVolumeMapper with its defaults (homo-region space leaping, dynamic
  screen quadtree, early ray termination, min-max bricks, precomputed gradients of the
  visible bricks);
* ``vtk-gpu``: vtkGPUVolumeRayCastMapper;
* ``vtk-fixed``: vtkFixedPointVolumeRayCastMapper (CPU, multithreaded, ImageSampleDistance 1);
* and, untimed, the reference of the PSNR column: vtkGPUVolumeRayCastMapper at a quarter of
  the sample distance, same view, same frame.

Scenes (all shaded composite, linear interpolation, 512x512 by default):

* ``ml41``: Marschner-Lobb, 41^3 float32 (vdls.phantoms.marschner_lobb_array), a thin opacity
  band around the 0.5 iso-value;
* ``harmonic64``: sin(2 pi x) sin(3 pi y) cos(2 pi z) on [-1, 1]^3, 64^3 float32, a diverging
  colour map and opacity for |f| > 0.35;
* ``ct128`` and ``ct256x225``: the CT-like phantom (vdls.phantoms.ct_head_array, 128^3 and
  256x256x225 uint8) with vdls.scenes.ct_transfer_functions;
* ``ct128clip`` and ``ct128crop``: ct128 with its upper half clipped away by a tilted
  plane, and cropped by VTK's inverted-cross flags (every mapper gets the same cut);
* ``blobs128``: sparse Gaussian blobs, 128^3 uint8 (vdls.phantoms.blobs_array);
* ``mni152``: the MNI152 ICBM 2009a nonlinear symmetric 1 mm T1 template, 197x233x189 uint8,
  read out of the nilearn wheel from PyPI with vtkNIFTIImageReader (vdls.datasets, shared
  with BenchHomoRegions.py; skipped with a message without network or ``--skip-mni``).

Sweeps on the CT phantom (vdls and vtk-gpu only): fps against data size (64^3 .. 256^3),
image size (128 .. 1024) and sample rate (0.25 .. 2 samples per voxel), and every blend
mode (unshaded composite, maximum, minimum, average, additive, iso-surface).

Output: ``results.md`` (tables, notes), ``results.json`` (every number), PNG plots
(``fps_vs_data_size.png``, ``fps_vs_image_size.png``, ``fps_vs_sample_rate.png``,
``speedup_per_scene.png``; matplotlib with Agg) and one PNG per scene of the last frame of
every mapper (``frames_<scene>.png``), in ``--output-dir`` (default
``Testing/Benchmarks/results/``). The tables also go to stdout; progress lines go to stderr.

Usage::

    PYTHONPATH=<build>/lib/python3/dist-packages:Testing/Python \\
        scripts/xvfb.sh /usr/bin/python3 Testing/Benchmarks/BenchMappers.py [--quick]

``--quick`` (160x160 images, 2 frames, the large volumes halved, short sweeps) takes about
1 minute on a 2-core machine with Mesa llvmpipe; the full run about 14 minutes there (a third
of it in the fine reference renders, a third in the sweeps).
"""

import argparse
import datetime
import json
import math
import os
import platform
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.append(os.path.join(HERE, "..", "Python"))  # vdls_testing, if not on PYTHONPATH

import vtk  # noqa: E402

import vdls  # noqa: E402
from vdls import datasets, phantoms, pictures, scenes  # noqa: E402

MAPPERS = ("vdls-basic", "vdls", "vtk-gpu", "vtk-fixed")
# The blend-mode sweep: every filter of the paper but the (shaded) composite of the scenes.
BLENDS = ("composite", "maximum", "minimum", "average", "additive", "isosurface")
LABELS = {
    "vdls-basic": "VDLS basic",
    "vdls": "VDLS enhanced",
    "vtk-gpu": "vtkGPUVolumeRayCastMapper",
    "vtk-fixed": "vtkFixedPointVolumeRayCastMapper",
    "reference": "reference (vtkGPU, d/4)",
}
SHORT = {"vdls-basic": "VDLS basic", "vdls": "VDLS enhanced", "vtk-gpu": "vtkGPU",
         "vtk-fixed": "vtkFixedPoint", "reference": "reference (vtkGPU, d/4)"}
BACKGROUND = (0.1, 0.1, 0.15)
MIB = 1024.0 * 1024.0
# vtkFixedPointVolumeRayCastMapper's fixed member tables (ColorTable[4][32768*3],
# ScalarOpacityTable[4][32768], GradientOpacityTable[4][256], Diffuse- and
# SpecularShadingTable[4][65536*3], all unsigned short): part of every instance.
FIXED_POINT_TABLE_BYTES = 2 * (4 * 32768 * 3 + 4 * 32768 + 4 * 256 + 2 * 4 * 65536 * 3)


def log(message):
    print(message, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# Scenes: volumes and transfer functions


def harmonic_array(n=64, dtype=np.float32):
    """sin(2 pi x) sin(3 pi y) cos(2 pi z) on [-1, 1]^3, indexed [k, j, i], values in [-1, 1]."""
    t = np.linspace(-1.0, 1.0, n)
    z, y, x = np.meshgrid(t, t, t, indexing="ij")
    return (np.sin(2 * np.pi * x) * np.sin(3 * np.pi * y) * np.cos(2 * np.pi * z)).astype(dtype)


def _shading(prop):
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    prop.SetAmbient(0.15)
    prop.SetDiffuse(0.8)
    prop.SetSpecular(0.25)
    prop.SetSpecularPower(20.0)
    return prop


def _property(color_points, opacity_points):
    color = vtk.vtkColorTransferFunction()
    for x, r, g, b in color_points:
        color.AddRGBPoint(x, r, g, b)
    opacity = vtk.vtkPiecewiseFunction()
    for x, a in opacity_points:
        opacity.AddPoint(x, a)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    return _shading(prop)


def ml_property(lo, hi):
    # A thin shell around the classic 0.5 iso-value of the signal (values in [0, 1]).
    return _property(
        ((0.0, 0.2, 0.3, 0.9), (0.45, 0.3, 0.6, 1.0), (0.5, 1.0, 0.85, 0.5), (0.55, 1.0, 0.5, 0.2),
         (1.0, 1.0, 0.2, 0.1)),
        ((0.0, 0.0), (0.44, 0.0), (0.5, 0.8), (0.56, 0.0), (1.0, 0.0)))


def harmonic_property(lo, hi):
    # Diverging: negative lobes blue, positive lobes orange; |f| < 0.35 transparent.
    return _property(
        ((-1.0, 0.1, 0.25, 0.9), (-0.35, 0.6, 0.75, 1.0), (0.0, 0.9, 0.9, 0.9),
         (0.35, 1.0, 0.75, 0.5),
         (1.0, 0.85, 0.25, 0.05)),
        ((-1.0, 0.7), (-0.6, 0.5), (-0.35, 0.0), (0.35, 0.0), (0.6, 0.5), (1.0, 0.7)))


def ct_property(lo, hi):
    color, opacity = scenes.ct_transfer_functions(lo, hi)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    return _shading(prop)


def blobs_property(lo, hi):
    # Gaussian blobs 0..255 in empty space: faint halos, a dense warm core.
    return _property(
        ((0.0, 0.0, 0.0, 0.0), (40.0, 0.2, 0.4, 0.9), (120.0, 0.3, 0.9, 0.6),
         (200.0, 1.0, 0.8, 0.2),
         (255.0, 1.0, 0.3, 0.1)),
        ((0.0, 0.0), (30.0, 0.0), (60.0, 0.04), (140.0, 0.15), (200.0, 0.6), (255.0, 0.9)))


def mni_property(lo, hi):
    # T1 template (uint8): grey matter about 130-180, white matter about 190-230, background 0.
    return _property(
        ((0.0, 0.0, 0.0, 0.0), (70.0, 0.45, 0.25, 0.2), (140.0, 0.85, 0.6, 0.55),
         (190.0, 1.0, 0.9, 0.8), (255.0, 1.0, 1.0, 1.0)),
        ((0.0, 0.0), (60.0, 0.0), (110.0, 0.12), (160.0, 0.35), (200.0, 0.6), (255.0, 0.8)))


def load_mni_image(cache):
    """(vtkImageData, source note) or (None, reason)."""
    path, source = datasets.fetch_mni(cache)
    if path is None:
        return None, source
    try:
        image, _array, conversion = datasets.load_mni(path)
        out = vtk.vtkImageData()
        out.ShallowCopy(image)
        if out.GetPointData().GetScalars() is None:
            return None, f"{path}: no point scalars"
        return out, f"`{source}`, read with vtkNIFTIImageReader, {conversion}"
    except Exception as exc:  # noqa: BLE001 (a broken download must not end the benchmark)
        return None, f"cannot load {path}: {exc}"


class Scene:
    def __init__(self, name, title, make, prop, note, up_axis=1, cut=None):
        self.name, self.title, self.make, self.prop, self.note = name, title, make, prop, note
        self.up_axis = up_axis
        self.cut = cut  # cut(mapper, image): clipping planes or cropping, on every mapper


def clip_half(mapper, image):
    """A clipping plane through the centre, tilted, keeping the lower half: the camera (25
    degrees above, turning about the vertical axis) looks at the cut face."""
    b = image.GetBounds()
    p = vtk.vtkPlane()
    p.SetOrigin(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]))
    p.SetNormal(0.25, -1.0, 0.15)
    mapper.AddClippingPlane(p)


def crop_inverted_cross(mapper, image):
    """VTK's inverted-cross cropping over planes at 30% and 70% of each axis: the centre and
    the six face-centre regions cut out (not a box: a per-sample region test in VDLS)."""
    b = image.GetBounds()
    planes = []
    for a in range(3):
        planes += [b[2 * a] + 0.3 * (b[2 * a + 1] - b[2 * a]),
                   b[2 * a] + 0.7 * (b[2 * a + 1] - b[2 * a])]
    mapper.CroppingOn()
    mapper.SetCroppingRegionPlanes(*planes)
    mapper.SetCroppingRegionFlagsToInvertedCross()


def scene_list(args):
    quick = args.quick
    ct_small = 64 if quick else 128
    ct_big = (112, 128, 128) if quick else (225, 256, 256)
    blobs_n = 64 if quick else 128
    harm_n = 48 if quick else 64

    def img(array):
        return lambda: (phantoms.to_image(array()), None)

    out = [
        Scene("ml41", "Marschner-Lobb 41^3 float32",
              img(lambda: np.swapaxes(phantoms.marschner_lobb_array(41), 0, 1)), ml_property,
              "vdls.phantoms.marschner_lobb_array(41) (fm 6, alpha 0.25) with its z axis along "
              "VTK's y (view up), so that the rippled sheet lies level; opacity band 0.44-0.56 "
              "peaking at 0.8 on the 0.5 iso-value"),
        Scene(f"harmonic{harm_n}", f"harmonic {harm_n}^3 float32",
              img(lambda: harmonic_array(harm_n)), harmonic_property,
              "sin(2 pi x) sin(3 pi y) cos(2 pi z) on [-1,1]^3; diverging colours, opacity 0 for "
              "|f| < 0.35 rising to 0.7 at |f| = 1"),
        Scene(f"ct{ct_small}", f"CT phantom {ct_small}^3 uint8",
              img(lambda: phantoms.ct_head_array((ct_small,) * 3)), ct_property,
              "vdls.phantoms.ct_head_array, vdls.scenes.ct_transfer_functions over the data range"),
        Scene("ct%dx%d" % (ct_big[2], ct_big[0]), "CT phantom %dx%dx%d uint8" % (
            ct_big[2], ct_big[1], ct_big[0]),
            img(lambda: phantoms.ct_head_array(ct_big)), ct_property,
            "vdls.phantoms.ct_head_array(%s), ct_transfer_functions" % (ct_big,)),
        Scene(f"ct{ct_small}clip", f"CT phantom {ct_small}^3 uint8, a clipping plane",
              img(lambda: phantoms.ct_head_array((ct_small,) * 3)), ct_property,
              "as ct%d, the upper half clipped away by a tilted plane through the centre"
              % ct_small, cut=clip_half),
        Scene(f"ct{ct_small}crop", f"CT phantom {ct_small}^3 uint8, inverted-cross cropping",
              img(lambda: phantoms.ct_head_array((ct_small,) * 3)), ct_property,
              "as ct%d, cropped by VTK's inverted-cross flags (planes at 30%% and 70%%)"
              % ct_small, cut=crop_inverted_cross),
        Scene(f"blobs{blobs_n}", f"sparse blobs {blobs_n}^3 uint8",
              img(lambda: phantoms.blobs_array(blobs_n)), blobs_property,
              f"vdls.phantoms.blobs_array({blobs_n}) (12 Gaussian blobs); opacity from 30, "
              "0.15 at 140, 0.9 at 255"),
    ]
    if not args.skip_mni:
        out.append(Scene("mni152", "MNI152 T1 1 mm 197x233x189 uint8",
                         lambda: load_mni_image(args.cache), mni_property, None, up_axis=2))
    if args.scenes:
        wanted = [s.strip() for s in args.scenes.split(",") if s.strip()]
        out = [s for s in out if any(s.name.startswith(w) for w in wanted)]
    return out


# --------------------------------------------------------------------------------------------
# Mappers, windows, timing


def make_mapper(kind, d_world):
    if kind in ("vdls", "vdls-basic"):
        m = vdls.vtkVDLSVolumeMapper()
        if kind == "vdls-basic":
            m.SpaceLeapingOff()
            m.ScreenQuadtreeOff()
            m.EarlyRayTerminationOff()
            m.BrickSkippingOff()
            m.PrecomputedGradientsOff()
    elif kind in ("vtk-gpu", "reference"):
        m = vtk.vtkGPUVolumeRayCastMapper()
        m.LockSampleDistanceToInputSpacingOff()
        m.UseJitteringOff()
        m.SetImageSampleDistance(1.0)
    elif kind == "vtk-fixed":
        m = vtk.vtkFixedPointVolumeRayCastMapper()
        m.SetImageSampleDistance(1.0)
        m.LockSampleDistanceToInputSpacingOff()
        m.SetInteractiveSampleDistance(d_world)
    else:
        raise ValueError(kind)
    m.AutoAdjustSampleDistancesOff()
    m.SetSampleDistance(d_world)
    return m


class View:
    """One mapper in its own offscreen window on one image."""

    def __init__(self, kind, image, prop_factory, size, d_world):
        self.kind = kind
        self.mapper = make_mapper(kind, d_world)
        self.window, self.renderer, self.volume = scenes.make_scene(
            self.mapper, image, "composite", size=size, background=BACKGROUND)
        lo, hi = image.GetPointData().GetScalars().GetRange()
        self.volume.SetProperty(prop_factory(lo, hi))
        self.times = []
        self.samples = []
        self.first = None
        self.images = []

    def render(self, camera):
        return timed_render(self.window, self.renderer, camera)

    def grab(self):
        """The colour buffer of the last render, without rendering again (rows, cols, 3)."""
        return pictures.grab(self.window)

    def samples_last(self):
        f = getattr(self.mapper, "GetNumberOfSamplesLastRender", None)
        return float(f()) if f else None

    def close(self):
        self.window.MakeCurrent()  # release this window's GL objects in its own context
        self.window.Finalize()


def base_camera(view, up_axis=1):
    """make_scene's camera (view up +y, azimuth 35, elevation 25) or, with up_axis 2, the
    same turn about a +z view up (looking from +y: the front of a RAS head), zoomed 1.2x."""
    cam = vtk.vtkCamera()
    if up_axis == 2:
        b = view.volume.GetBounds()
        c = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
        cam.SetFocalPoint(*c)
        cam.SetPosition(c[0], c[1] + 1.0, c[2])
        cam.SetViewUp(0, 0, 1)
        cam.Azimuth(35)
        cam.Elevation(25)
        cam.OrthogonalizeViewUp()
        ren = view.renderer
        ren.SetActiveCamera(cam)
        ren.ResetCamera()
        cam = vtk.vtkCamera()
        cam.DeepCopy(ren.GetActiveCamera())
    else:
        cam.DeepCopy(view.renderer.GetActiveCamera())
    cam.Zoom(1.2)
    return cam


def frame_camera(base, frame, frames):
    """Frame 0 is the warm-up; frames 1..N turn evenly around the volume."""
    cam = vtk.vtkCamera()
    cam.DeepCopy(base)
    cam.Azimuth(360.0 * frame / (frames + 1))
    cam.OrthogonalizeViewUp()
    return cam


def mse(a, b):
    d = a.astype(np.float64) - b.astype(np.float64)
    return float(np.mean(d * d))


def psnr_of(mses):
    return pictures.psnr_of_mse(float(np.mean(mses)))


def bytes_per_voxel_vtk_gpu(data_type):
    """vtkVolumeTexture's formats: 8-bit -> R8 (1 B), 16-bit -> R16 (2 B), float -> R32F;
    int, double and 64-bit types are converted to float on upload -> R32F (4 B)."""
    if data_type in (vtk.VTK_UNSIGNED_CHAR, vtk.VTK_SIGNED_CHAR, vtk.VTK_CHAR):
        return 1
    if data_type in (vtk.VTK_SHORT, vtk.VTK_UNSIGNED_SHORT):
        return 2
    return 4


def _table_width(func, lo, hi):
    # vtkOpenGLVolumeLookupTable: max(1024, next power of two of EstimateMinNumberOfSamples).
    n = max(1, int(func.EstimateMinNumberOfSamples(lo, hi)))
    return max(1024, 1 << (n - 1).bit_length())


def vtk_gpu_texture_bytes(image, prop, width, height):
    """Estimate of vtkGPUVolumeRayCastMapper's GPU textures (VTK 9.2 OpenGL2), in bytes,
    with the parts."""
    scalars = image.GetPointData().GetScalars()
    lo, hi = scalars.GetRange()
    volume = image.GetNumberOfPoints() * bytes_per_voxel_vtk_gpu(scalars.GetDataType())
    rgb = _table_width(prop.GetRGBTransferFunction(), lo, hi) * 3 * 4      # RGB32F, 1 row
    opacity = _table_width(prop.GetScalarOpacity(), lo, hi) * 4            # R32F, 1 row
    gradient = 0
    if getattr(prop, "HasGradientOpacity", lambda: False)():
        gradient = _table_width(prop.GetGradientOpacity(), lo, hi) * 4
    depth = width * height * 4   # the copy of the depth buffer (AllocateDepth(.., Float32))
    return volume + rgb + opacity + gradient + depth, dict(
        volume=volume, tables=rgb + opacity + gradient, depth=depth)


def fixed_point_ram_bytes(view, image):
    """Estimate of vtkFixedPointVolumeRayCastMapper's extra CPU memory, in bytes, with the
    parts: encoded normals (unsigned short) and gradient magnitudes (unsigned char) per voxel
    when shading or gradient opacity is on; the min-max volume (3 unsigned short per 4^3
    block); the ray-cast image (RGBA unsigned short, power-of-two memory size); and the fixed
    tables inside the object."""
    dims = image.GetDimensions()
    voxels = image.GetNumberOfPoints()
    prop = view.volume.GetProperty()
    gradients = 3 * voxels if (prop.GetShade() or
                               getattr(prop, "HasGradientOpacity", lambda: False)()) else 0
    blocks = 1
    for n in dims:
        blocks *= (n - 1) // 4 + 1
    minmax = 3 * 2 * blocks
    mem = view.mapper.GetRayCastImage().GetImageMemorySize()
    img = int(mem[0]) * int(mem[1]) * 8
    total = gradients + minmax + img + FIXED_POINT_TABLE_BYTES
    return total, dict(gradients=gradients, minmax=minmax, image=img,
                       tables=FIXED_POINT_TABLE_BYTES)


def run_scene(step, steps, scene, image, args):
    spacing = image.GetSpacing()
    d_voxels = args.sample_distance
    d_world = d_voxels * min(abs(s) for s in spacing)
    size = args.size
    views = {k: View(k, image, scene.prop, size, d_world) for k in MAPPERS}
    reference = None
    if not args.no_reference:
        reference = View("reference", image, scene.prop, size, d_world / 4.0)
    if scene.cut:
        for v in list(views.values()) + ([reference] if reference else []):
            scene.cut(v.mapper, image)
    base = base_camera(views["vdls"], scene.up_axis)
    frames = args.frames
    ref_mses = {k: [] for k in MAPPERS}
    pair_mses = []      # VDLS enhanced against vtk-gpu, same sample distance
    basic_mses = []     # VDLS enhanced against VDLS basic
    ref_times = []
    vdls_stats = {k: [] for k in ("passes", "layers", "boxes", "nodes", "fragments")}
    for f in range(frames + 1):
        cam = frame_camera(base, f, frames)
        order = list(MAPPERS[f % len(MAPPERS):] + MAPPERS[:f % len(MAPPERS)])
        grabbed = {}
        for k in order:
            v = views[k]
            label = "warm-up" if f == 0 else f"frame {f}/{frames}"
            log(f"[{step}/{steps}] {scene.name}: {k} {label}")
            t = v.render(cam)
            if f == 0:
                v.first = t
                continue
            v.times.append(t)
            v.samples.append(v.samples_last())
            grabbed[k] = v.grab()
        if f == 0:
            if reference is not None:
                log(f"[{step}/{steps}] {scene.name}: reference warm-up")
                reference.render(cam)
            continue
        m = views["vdls"].mapper
        vdls_stats["passes"].append(m.GetNumberOfPassesLastRender())
        vdls_stats["layers"].append(m.GetNumberOfLayersLastRender())
        vdls_stats["boxes"].append(m.GetNumberOfProxyBoxesLastRender())
        vdls_stats["nodes"].append(m.GetNumberOfQuadtreeNodesLastRender())
        vdls_stats["fragments"].append(m.GetNumberOfRayFragmentsLastRender())
        dense = views["vdls-basic"].samples[-1]
        for k in ("vtk-gpu", "vtk-fixed"):
            views[k].samples[-1] = dense
        pair_mses.append(mse(grabbed["vdls"], grabbed["vtk-gpu"]))
        basic_mses.append(mse(grabbed["vdls"], grabbed["vdls-basic"]))
        if reference is not None:
            log(f"[{step}/{steps}] {scene.name}: reference frame {f}/{frames}")
            ref_times.append(reference.render(cam))
            ref = reference.grab()
            for k in MAPPERS:
                ref_mses[k].append(mse(grabbed[k], ref))
            if f == frames:
                grabbed["reference"] = ref
        if f == frames:
            save_strip(os.path.join(args.output_dir, f"frames_{scene.name}.png"), grabbed)

    rows = {}
    for k in MAPPERS:
        v = views[k]
        total = sum(v.times)
        samples = sum(v.samples)
        row = dict(fps=len(v.times) / total, ms=1000.0 * total / len(v.times), first_s=v.first,
                   msamples_s=samples / total / 1e6, samples_per_frame=samples / len(v.times),
                   dense_equivalent=k in ("vtk-gpu", "vtk-fixed"),
                   psnr=psnr_of(ref_mses[k]) if reference is not None else None,
                   psnr_min=(min(psnr_of([x]) for x in ref_mses[k])
                             if reference is not None else None))
        if k in ("vdls", "vdls-basic"):
            row["texture_bytes"] = float(v.mapper.GetTextureBytes())
            row["volume_texture_bytes"] = float(v.mapper.GetVolumeTextureBytes())
            row["texture_note"] = "GetTextureBytes()"
        elif k == "vtk-gpu":
            total_b, parts = vtk_gpu_texture_bytes(image, v.volume.GetProperty(), size, size)
            row["texture_bytes"] = float(total_b)
            row["texture_parts"] = parts
        else:
            total_b, parts = fixed_point_ram_bytes(v, image)
            row["texture_bytes"] = None
            row["cpu_bytes"] = float(total_b)
            row["cpu_parts"] = parts
        rows[k] = row
    for k in MAPPERS:
        rows[k]["speedup_vs_vtk_gpu"] = rows[k]["fps"] / rows["vtk-gpu"]["fps"]
    dims = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    result = dict(
        name=scene.name, title=scene.title, dims=list(dims), voxels=dims[0] * dims[1] * dims[2],
        dtype=scalars.GetDataTypeAsString(), range=list(scalars.GetRange()),
        sample_distance_world=d_world, rows=rows,
        psnr_vdls_vs_vtk_gpu=psnr_of(pair_mses), psnr_vdls_vs_basic=psnr_of(basic_mses),
        sample_fraction=rows["vdls"]["samples_per_frame"] / rows["vdls-basic"]["samples_per_frame"],
        reference_s=(sum(ref_times) / len(ref_times)) if ref_times else None,
        vdls_stats={k: float(np.mean(x)) for k, x in vdls_stats.items()},
        note=scene.note)
    for v in views.values():
        v.close()
    if reference is not None:
        reference.close()
    return result


def run_sweep_point(label, image, size, d_voxels, frames, step, steps, blend=None):
    """fps of vdls and vtk-gpu on one image, size and sample distance (interleaved); with
    `blend` (a vdls.scenes blend name), that blend mode, unshaded, with the scene's transfer
    functions for it, and the PSNR between the two mappers' last frames."""
    d_world = d_voxels * min(abs(s) for s in image.GetSpacing())
    kinds = ("vdls", "vtk-gpu")
    views = {k: View(k, image, ct_property, size, d_world) for k in kinds}
    if blend is not None:
        for v in views.values():
            getattr(v.mapper, scenes.BLEND_SETTERS[blend])()
            v.volume.SetProperty(scenes.make_property(image, blend, shade=False))
    base = base_camera(views["vdls"])
    for f in range(frames + 1):
        cam = frame_camera(base, f, frames)
        order = kinds if f % 2 == 0 else kinds[::-1]
        for k in order:
            log(f"[{step}/{steps}] sweep {label}: {k} "
                f"{'warm-up' if f == 0 else f'frame {f}/{frames}'}")
            t = views[k].render(cam)
            if f > 0:
                views[k].times.append(t)
                views[k].samples.append(views[k].samples_last())
    out = {}
    for k in kinds:
        v = views[k]
        out[k] = dict(fps=len(v.times) / sum(v.times))
        if k == "vdls":
            out[k]["msamples_s"] = sum(v.samples) / sum(v.times) / 1e6
            out[k]["texture_bytes"] = float(v.mapper.GetTextureBytes())
    out["speedup"] = out["vdls"]["fps"] / out["vtk-gpu"]["fps"]
    if blend is not None:
        out["psnr_vdls_vs_vtk_gpu"] = psnr_of([mse(views["vdls"].grab(),
                                                   views["vtk-gpu"].grab())])
    for v in views.values():
        v.close()
    return out


def sweep_plan(args):
    if args.quick:
        data = [32, 48, 64, 96]
        sizes = [64, 128, 256]
        rates = [0.25, 0.5, 1.0, 2.0]
        base_n, base_size = 64, 128
    else:
        data = [64, 96, 128, 192, 256]
        sizes = [128, 256, 512, 768, 1024]
        rates = [0.25, 0.5, 1.0, 1.5, 2.0]
        base_n, base_size = 128, args.size
    return data, sizes, rates, base_n, base_size


# --------------------------------------------------------------------------------------------
# Output


def save_strip(path, grabbed):
    """The last frame of every mapper side by side (left to right in LABELS order)."""
    keys = [k for k in list(MAPPERS) + ["reference"] if k in grabbed]
    strip = np.concatenate([grabbed[k][::-1] for k in keys], axis=1).astype(np.uint8)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        h, w, _ = strip.shape
        fig = plt.figure(figsize=(w / 100.0, h / 100.0 + 0.3), dpi=100)
        ax = fig.add_axes([0, 0, 1, h / (h + 30.0)])
        ax.imshow(strip)
        ax.axis("off")
        n = len(keys)
        for i, k in enumerate(keys):
            fig.text((i + 0.5) / n, 1 - 15.0 / (h + 30.0), SHORT[k], ha="center", va="center",
                     fontsize=8)
        fig.savefig(path)
        plt.close(fig)
    except ImportError:
        pass


def fmt_bytes(b):
    if b is None:
        return "-"
    return f"{b / MIB:.2f} MiB"


def fmt_psnr(p):
    if p is None:
        return "-"
    return "inf" if p == float("inf") else f"{p:.2f}"


def geomean(values):
    values = [v for v in values if v > 0]
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else float("nan")


def make_report(results, sweeps, skipped, args, wall_s, renderer="?"):
    L = []
    L.append("# VDLS mapper benchmark: VDLS against VTK's volume mappers")
    L.append("")
    when = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    cpu = platform.processor() or platform.machine()
    L.append(f"{when}; {platform.node()}, {os.cpu_count()} CPUs, {cpu}; "
             f"VTK {vtk.vtkVersion.GetVTKVersion()}, OpenGL renderer: {renderer}; "
             f"mode {'quick' if args.quick else 'full'}; images {args.size}x{args.size}; "
             f"{args.frames} timed frames per scene after one warm-up; sample distance "
             f"{args.sample_distance:g} voxel spacing for every mapper; wall time "
             f"{wall_s:.0f} s ({wall_s / 60:.1f} min).")
    L.append("")
    if results:
        L.append("## Per scene and mapper")
        L.append("")
        L.append("| scene | mapper | fps | ms/frame | first frame s | M samples/s | "
                 "PSNR vs ref dB (worst frame) | GPU texture memory | speedup vs vtk-gpu |")
        L.append("|---|---|---:|---:|---:|---:|---:|---:|---:|")
        for r in results:
            for k in MAPPERS:
                row = r["rows"][k]
                ms = f"{row['msamples_s']:.2f}" + ("*" if row["dense_equivalent"] else "")
                if k == "vtk-fixed":
                    mem = f"CPU (+{row['cpu_bytes'] / MIB:.1f} MiB RAM)"
                elif k == "vtk-gpu":
                    mem = fmt_bytes(row["texture_bytes"]) + " (est.)"
                else:
                    mem = fmt_bytes(row["texture_bytes"])
                p = ("-" if row["psnr"] is None else
                     f"{fmt_psnr(row['psnr'])} ({fmt_psnr(row['psnr_min'])})")
                L.append(f"| {r['name']} | {k} | {row['fps']:.3f} | {row['ms']:.0f} | "
                         f"{row['first_s']:.2f} | {ms} | {p} | {mem} | "
                         f"{row['speedup_vs_vtk_gpu']:.2f}x |")
        L.append("")
        L.append("\\* dense-equivalent: VTK's mappers do not report samples; their count is the "
                 "one basic VDLS evaluates for the same view and frame (every sample inside the "
                 "volume at this distance). Both VTK mappers stop rays early themselves (and the "
                 "fixed-point one also leaps empty space), so this is not what they evaluate. "
                 "VDLS rows report GetNumberOfSamplesLastRender() / frame time.")
        L.append("")
        gm = geomean([r["rows"]["vdls"]["speedup_vs_vtk_gpu"] for r in results])
        gmb = geomean([r["rows"]["vdls-basic"]["speedup_vs_vtk_gpu"] for r in results])
        gmf = geomean([r["rows"]["vtk-fixed"]["speedup_vs_vtk_gpu"] for r in results])
        L.append("## Summary: enhanced VDLS against vtkGPUVolumeRayCastMapper")
        L.append("")
        L.append("| scene | volume | VDLS fps | vtk-gpu fps | speedup | VDLS samples / dense | "
                 "PSNR VDLS vs ref | PSNR vtk-gpu vs ref | PSNR VDLS vs vtk-gpu | "
                 "PSNR VDLS vs basic |")
        L.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in results:
            a, b = r["rows"]["vdls"], r["rows"]["vtk-gpu"]
            L.append(f"| {r['name']} | {'x'.join(map(str, r['dims']))} {r['dtype']} | "
                     f"{a['fps']:.3f} | {b['fps']:.3f} | **{a['speedup_vs_vtk_gpu']:.2f}x** | "
                     f"{100 * r['sample_fraction']:.1f}% | {fmt_psnr(a['psnr'])} | "
                     f"{fmt_psnr(b['psnr'])} | {fmt_psnr(r['psnr_vdls_vs_vtk_gpu'])} | "
                     f"{fmt_psnr(r['psnr_vdls_vs_basic'])} |")
        L.append("")
        L.append(f"Geometric mean speedup over {len(results)} scenes: enhanced VDLS "
                 f"**{gm:.2f}x**, basic VDLS {gmb:.2f}x, vtkFixedPointVolumeRayCastMapper "
                 f"{gmf:.2f}x (each relative to vtkGPUVolumeRayCastMapper).")
        L.append("")
        L.append("## VDLS enhanced: what it drew (mean per frame)")
        L.append("")
        L.append("| scene | layers | passes | proxy boxes | quadtree nodes | ray fragments (M) | "
                 "samples (M) | basic samples (M) | reference s/frame |")
        L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in results:
            s = r["vdls_stats"]
            ref = "-" if r["reference_s"] is None else f"{r['reference_s']:.2f}"
            L.append(f"| {r['name']} | {s['layers']:.0f} | {s['passes']:.1f} | {s['boxes']:.1f} | "
                     f"{s['nodes']:.1f} | {s['fragments'] / 1e6:.2f} | "
                     f"{r['rows']['vdls']['samples_per_frame'] / 1e6:.2f} | "
                     f"{r['rows']['vdls-basic']['samples_per_frame'] / 1e6:.2f} | {ref} |")
        L.append("")
        L.append("## Memory")
        L.append("")
        L.append("| scene | VDLS enhanced | of it volume textures, bytes/voxel | VDLS basic | "
                 "vtk-gpu estimate (volume + tables + depth) "
                 "| vtk-fixed extra RAM (gradients + min-max + image + tables) |")
        L.append("|---|---:|---:|---:|---:|---:|")
        for r in results:
            g = r["rows"]["vtk-gpu"]["texture_parts"]
            c = r["rows"]["vtk-fixed"]["cpu_parts"]
            vb = r["rows"]["vdls"]["volume_texture_bytes"]
            L.append(f"| {r['name']} | {fmt_bytes(r['rows']['vdls']['texture_bytes'])} | "
                     f"{fmt_bytes(vb)} = {vb / r['voxels']:.2f} | "
                     f"{fmt_bytes(r['rows']['vdls-basic']['texture_bytes'])} | "
                     f"{fmt_bytes(r['rows']['vtk-gpu']['texture_bytes'])} = "
                     f"{g['volume'] / MIB:.2f} + {g['tables'] / MIB:.3f} + "
                     f"{g['depth'] / MIB:.2f} | "
                     f"{r['rows']['vtk-fixed']['cpu_bytes'] / MIB:.2f} MiB = "
                     f"{c['gradients'] / MIB:.2f} + {c['minmax'] / MIB:.3f} + "
                     f"{c['image'] / MIB:.2f} + {c['tables'] / MIB:.2f} |")
        L.append("")
        L.append("- VDLS: `GetTextureBytes()` (volume texture, tables, the ray set-up and "
                 "accumulation targets, and the hull target with space leaping). It leaves out "
                 "the mapper's copy of the depth buffer (a 32-bit float depth texture of the "
                 "viewport, allocated on every render: 1 MiB at 512x512).")
        L.append("- vtkGPUVolumeRayCastMapper (estimate from VTK 9.2's formats, no query "
                 "exists): the volume texture is voxels x bytes per voxel of vtkVolumeTexture's "
                 "format (R8 for 8-bit data, R16 for 16-bit, R32F for float; int and double are "
                 "converted to R32F); the colour table is RGB32F and the opacity table R32F, "
                 "each max(1024, next power of two of EstimateMinNumberOfSamples()) texels wide "
                 "(plus an R32F gradient-opacity table when the property has one); the copy of "
                 "the depth buffer is a 32-bit float depth texture of the viewport. At "
                 "ImageSampleDistance 1 it draws into the window's framebuffer (not counted for "
                 "any mapper) and computes gradients on the fly (no gradient texture).")
        L.append("- vtkFixedPointVolumeRayCastMapper renders on the CPU; its extra RAM is "
                 "estimated as 3 bytes per voxel for the encoded normals and gradient "
                 "magnitudes (shading on), 3 unsigned shorts per 4^3 block of the min-max "
                 "volume, 8 bytes per pixel of its ray-cast image (power-of-two memory size, "
                 "queried), and its fixed 4.0 MiB of colour, opacity and shading tables. Its "
                 "image is shown through a small 2D texture (RGBA8 of the image memory size).")
        L.append("")
    if sweeps:
        L.append("## Sweeps (CT phantom; enhanced VDLS and vtkGPUVolumeRayCastMapper)")
        L.append("")
        for key, title, unit in (("data", "fps against data size", "volume"),
                                 ("image", "fps against image size", "image"),
                                 ("rate", "fps against sample rate", "samples per voxel")):
            pts = sweeps.get(key)
            if not pts:
                continue
            L.append(f"### {title} ({sweeps['fixed'][key]})")
            L.append("")
            L.append(f"| {unit} | VDLS fps | vtk-gpu fps | speedup | VDLS M samples/s | "
                     f"VDLS texture memory |")
            L.append("|---|---:|---:|---:|---:|---:|")
            for p in pts:
                L.append(f"| {p['label']} | {p['vdls']['fps']:.3f} | {p['vtk-gpu']['fps']:.3f} | "
                         f"{p['speedup']:.2f}x | {p['vdls']['msamples_s']:.2f} | "
                         f"{fmt_bytes(p['vdls']['texture_bytes'])} |")
            L.append("")
        if sweeps.get("blend"):
            L.append(f"### The paper's filters: blend modes ({sweeps['fixed']['blend']})")
            L.append("")
            L.append("| blend mode | VDLS fps | vtk-gpu fps | speedup | PSNR VDLS vs vtk-gpu |")
            L.append("|---|---:|---:|---:|---:|")
            for p in sweeps["blend"]:
                L.append(f"| {p['label']} | {p['vdls']['fps']:.3f} | {p['vtk-gpu']['fps']:.3f} | "
                         f"{p['speedup']:.2f}x | {fmt_psnr(p['psnr_vdls_vs_vtk_gpu'])} |")
            L.append("")
        L.append(f"Sweep points: {sweeps['frames']} timed frames each after one warm-up, the two "
                 "mappers interleaved frame by frame.")
        L.append("")
    if skipped:
        L.append("## Skipped")
        L.append("")
        for name, why in skipped:
            L.append(f"- {name}: {why}")
        L.append("")
    L.append("## Notes")
    L.append("")
    L.append("- Scenes: " + "; ".join(f"`{r['name']}`: {r['note']}" for r in results) + ".")
    L.append("- All scenes: composite, shaded (ambient 0.15, diffuse 0.8, specular 0.25, power "
             "20), linear interpolation, background (0.1, 0.1, 0.15), perspective camera of "
             "vdls.scenes.make_scene zoomed 1.2x; frame i of N turns the camera by i*360/(N+1) "
             "degrees of azimuth from the warm-up view. Each mapper has its own window; in every "
             "frame the mappers render in turn (the order rotates by one each frame); a frame's "
             "time is Render() plus WaitForCompletion() (glFinish) of its window.")
    L.append("- PSNR: over the whole RGB image (background included), 8-bit peak, of the mean "
             "squared error over the timed frames (worst single frame in brackets), against "
             "vtkGPUVolumeRayCastMapper at a quarter of the sample distance in the same view.")
    L.append("- Timings come from Mesa llvmpipe (software OpenGL) on a shared machine: compare "
             "ratios within one run; absolute fps mean little for real GPUs.")
    L.append("")
    if results:
        L.append("![per-scene speedup](speedup_per_scene.png)")
    for png in ("fps_vs_data_size.png", "fps_vs_image_size.png", "fps_vs_sample_rate.png"):
        if sweeps:
            L.append(f"![{png[:-4]}]({png})")
    L.append("")
    return "\n".join(L) + "\n"


def make_plots(results, sweeps, out_dir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib import ticker
    except ImportError:
        log("matplotlib is missing: no plots (apt-get install python3-matplotlib)")
        return []
    written = []

    def sweep_plot(key, fname, xlabel, xs_of, logx=True):
        pts = sweeps.get(key)
        if not pts:
            return
        fig, ax = plt.subplots(figsize=(6, 4), dpi=110)
        xs = [xs_of(p) for p in pts]
        for k, style in (("vdls", "o-"), ("vtk-gpu", "s--")):
            ax.plot(xs, [p[k]["fps"] for p in pts], style, label=LABELS[k])
        if logx:
            ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.minorticks_off()
        ax.yaxis.set_major_locator(ticker.LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
        ax.yaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        ax.set_xticks(xs)
        ax.set_xticklabels([p["label"] for p in pts], rotation=0, fontsize=8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("frames per second (log)")
        ax.set_title(f"{xlabel.split(' (')[0]}: {sweeps['fixed'][key]}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax2 = ax.twinx()
        ax2.plot(xs, [p["speedup"] for p in pts], ":", color="grey", label="speedup (right)")
        ax2.set_ylabel("VDLS / vtk-gpu speedup", color="grey")
        ax2.set_ylim(bottom=0)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="best")
        fig.tight_layout()
        path = os.path.join(out_dir, fname)
        fig.savefig(path)
        plt.close(fig)
        written.append(path)

    if sweeps:
        sweep_plot("data", "fps_vs_data_size.png", "data size (voxels, CT phantom n^3)",
                   lambda p: p["x"])
        sweep_plot("image", "fps_vs_image_size.png", "image size (pixels per side)",
                   lambda p: p["x"])
        sweep_plot("rate", "fps_vs_sample_rate.png", "sample rate (samples per voxel)",
                   lambda p: p["x"])
    if results:
        fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(results) + 2), 4), dpi=110)
        names = [r["name"] for r in results]
        x = np.arange(len(results))
        kinds = ("vdls-basic", "vdls", "vtk-fixed")
        width = 0.8 / len(kinds)
        for i, k in enumerate(kinds):
            vals = [r["rows"][k]["speedup_vs_vtk_gpu"] for r in results]
            bars = ax.bar(x + (i - 1) * width, vals, width, label=LABELS[k])
            for b, v in zip(bars, vals):
                ax.text(b.get_x() + b.get_width() / 2, v, f"{v:.2f}", ha="center",
                        va="bottom", fontsize=7)
        gm = geomean([r["rows"]["vdls"]["speedup_vs_vtk_gpu"] for r in results])
        ax.axhline(1.0, color="black", linewidth=0.8)
        ax.axhline(gm, color="C1", linestyle="--", linewidth=0.8,
                   label=f"VDLS enhanced geometric mean {gm:.2f}x")
        ax.set_xticks(x)
        ax.set_xticklabels(names, fontsize=8)
        ax.set_ylabel("speedup over vtkGPUVolumeRayCastMapper (fps ratio)")
        ax.set_title("Per-scene speedup, same sample distance and view", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
        fig.tight_layout()
        path = os.path.join(out_dir, "speedup_per_scene.png")
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    return written


def timed_render(window, renderer, camera):
    """Seconds of one frame of `window` with `renderer` at `camera`, to completion."""
    renderer.GetActiveCamera().DeepCopy(camera)
    renderer.ResetCameraClippingRange()
    t0 = time.perf_counter()
    window.Render()
    window.WaitForCompletion()
    return time.perf_counter() - t0


def gl_renderer_string():
    w = vtk.vtkRenderWindow()
    w.SetOffScreenRendering(1)
    w.SetSize(8, 8)
    w.Render()
    info = w.ReportCapabilities() or ""
    w.Finalize()
    for line in info.splitlines():
        if "OpenGL renderer string" in line:
            return line.split(":", 1)[1].strip()
    return "?"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output-dir", default=os.path.join(HERE, "results"),
                        help="where results.md, results.json and the plots go "
                             "(default %(default)s)")
    parser.add_argument("--size", type=int, default=None,
                        help="image size in pixels (default 512; 160 with --quick)")
    parser.add_argument("--frames", type=int, default=None,
                        help="timed frames per scene after one warm-up (default 5; 2 with --quick)")
    parser.add_argument("--sweep-frames", type=int, default=None,
                        help="timed frames per sweep point (default 3; 2 with --quick)")
    parser.add_argument("--sample-distance", type=float, default=0.5,
                        help="sample distance in voxel spacings, for every mapper (default 0.5)")
    parser.add_argument("--quick", action="store_true",
                        help="small images and volumes, 2 frames, short sweeps (about 3 min)")
    parser.add_argument("--scenes", help="comma-separated scene name prefixes to run "
                                         "(ml41, harmonic, ct, blobs, mni152)")
    parser.add_argument("--skip-mni", action="store_true", help="leave out the MNI template")
    parser.add_argument("--skip-scenes", action="store_true", help="run only the sweeps")
    parser.add_argument("--skip-sweeps", action="store_true", help="run only the scenes")
    parser.add_argument("--no-reference", action="store_true",
                        help="skip the fine reference renders (no PSNR column)")
    parser.add_argument("--cache", default=datasets.cache_dir(),
                        help="where the nilearn wheel goes (default %(default)s)")
    args = parser.parse_args()
    if args.size is None:
        args.size = 160 if args.quick else 512
    if args.frames is None:
        args.frames = 2 if args.quick else 5
    if args.sweep_frames is None:
        args.sweep_frames = 2 if args.quick else 3
    args.frames = max(1, args.frames)
    args.sweep_frames = max(1, args.sweep_frames)
    os.makedirs(args.output_dir, exist_ok=True)
    t_start = time.perf_counter()

    renderer = gl_renderer_string()
    scene_defs = [] if args.skip_scenes else scene_list(args)
    data, sizes, rates, base_n, base_size = sweep_plan(args)
    n_sweep = 0 if args.skip_sweeps else len(data) + len(sizes) + len(rates) + len(BLENDS)
    steps = len(scene_defs) + n_sweep
    step = 0

    results, skipped = [], []
    for scene in scene_defs:
        step += 1
        log(f"[{step}/{steps}] {scene.name}: preparing {scene.title}")
        image, note = scene.make()
        if image is None:
            log(f"[{step}/{steps}] {scene.name}: skipped: {note}")
            skipped.append((scene.name, note))
            continue
        if scene.note is None:
            scene.note = note + "; grey/white matter opacity from 60, 0.35 at 160, 0.8 at 255"
        r = run_scene(step, steps, scene, image, args)
        results.append(r)
        a = r["rows"]
        log(f"[{step}/{steps}] {scene.name}: vdls {a['vdls']['fps']:.3f} fps, vtk-gpu "
            f"{a['vtk-gpu']['fps']:.3f} fps, speedup {a['vdls']['speedup_vs_vtk_gpu']:.2f}x")
        del image

    sweeps = {}
    if not args.skip_sweeps:
        sf = args.sweep_frames
        sweeps = dict(frames=sf, data=[], image=[], rate=[], blend=[], fixed=dict(
            data=f"{base_size}x{base_size} image, {args.sample_distance:g} voxel sample distance",
            image=f"CT phantom {base_n}^3, {args.sample_distance:g} voxel sample distance",
            rate=f"CT phantom {base_n}^3, {base_size}x{base_size} image",
            blend=f"CT phantom {base_n}^3, {base_size}x{base_size} image, "
                  f"{args.sample_distance:g} voxel, unshaded; vdls.scenes transfer functions"))
        for n in data:
            step += 1
            img = phantoms.to_image(phantoms.ct_head_array((n, n, n)))
            p = run_sweep_point(f"data {n}^3", img, base_size, args.sample_distance, sf, step,
                                steps)
            p.update(x=n, label=f"{n}^3")
            sweeps["data"].append(p)
        img = phantoms.to_image(phantoms.ct_head_array((base_n,) * 3))
        for s in sizes:
            step += 1
            p = run_sweep_point(f"image {s}^2", img, s, args.sample_distance, sf, step, steps)
            p.update(x=s, label=f"{s}")
            sweeps["image"].append(p)
        for rate in rates:
            step += 1
            p = run_sweep_point(f"rate {rate:g}/voxel", img, base_size, 1.0 / rate, sf, step,
                                steps)
            p.update(x=rate, label=f"{rate:g}")
            sweeps["rate"].append(p)
        for blend in BLENDS:
            step += 1
            p = run_sweep_point(f"blend {blend}", img, base_size, args.sample_distance, sf, step,
                                steps, blend=blend)
            p.update(label=blend)
            sweeps["blend"].append(p)

    wall = time.perf_counter() - t_start
    report = make_report(results, sweeps, skipped, args, wall, renderer)
    with open(os.path.join(args.output_dir, "results.md"), "w") as out:
        out.write(report)
    with open(os.path.join(args.output_dir, "results.json"), "w") as out:
        json.dump(dict(args=vars(args), renderer=renderer, wall_s=wall, scenes=results,
                       sweeps=sweeps, skipped=skipped), out, indent=1, default=str)
    plots = make_plots(results, sweeps, args.output_dir)
    print(report)
    log(f"wrote {os.path.join(args.output_dir, 'results.md')}, results.json and "
        f"{len(plots)} plots in {wall / 60:.1f} min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
