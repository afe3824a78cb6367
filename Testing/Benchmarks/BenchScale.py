#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Benchmark: how VDLS and VTK's volume mappers scale with the volume (64^3 .. 1024^3).

A benchmark command, not a test. For every size and scalar type (8-bit: uint8; 16-bit: int16
with CT-like values; also ``--types uint16`` (12-bit counts) and ``float32`` (densities))
and every mapper, one worker process (this script with ``--worker``)
measures, as a new user would see it (each mapper with its defaults, a 512x512 offscreen
window, shaded composite, the CT transfer functions of ``vdls.scenes``):

* ``first frame``: seconds from ``mapper.SetInputData(image)`` to the first picture
  (``Render()`` + ``WaitForCompletion()``); the window and its GL context exist already;
* ``fps``: frames per second over a camera orbit (``--frames`` frames, fewer when they take
  longer than ``--fps-budget`` seconds, at least 2);
* ``tf edit``: seconds of the next frame after an edit of the opacity function;
* ``time step``: seconds of the next frame after the image's scalars are replaced by a new
  array of the same dimensions (the next time step of the phantom) and ``Modified()``;
* ``peak RSS``: the worker's peak RSS (``VmHWM``; ``getrusage``'s ``ru_maxrss`` is inherited
  from the parent across fork and exec on Linux), and the part above the RSS before the mapper
  saw the data (the input and the next time step), per voxel;
* ``texture B/voxel``: VDLS: ``GetVolumeTextureBytes()`` (measured, the volume's own textures:
  scalars, bricks, gradient atlas; with shading the atlas only within VTK's bytes per voxel +
  1, ``--tradeoff`` adds VDLS without that bound) and ``GetTextureBytes()`` (all textures);
  vtkGPUVolumeRayCastMapper: *estimated* from VTK 9.2's vtkVolumeTexture formats, the scalar
  texture only (R8 for 8-bit, R16 for 16-bit scalars; gradients are computed in the shader, no
  texture); vtkFixedPointVolumeRayCastMapper: no texture (a CPU ray caster), its shading
  normals and gradient magnitudes take 3 bytes per voxel of CPU memory (estimated: part of RSS).

VDLS workers also time ``vdls.vtkHomoRegionFilter`` alone on the same volume (single-threaded
and threaded, after the other measurements) and, with ``--breakdown``, extra VDLS workers
measure the first frame with space leaping off (no homo-region pass) and with precomputed
gradients off (no gradient atlas): where the first frame's time goes.

Volumes: the CT-like head of ``vdls.phantoms.ct_head_array`` generated slab by slab (same
anatomy, float32, at any size without a full-size float64 grid), cached as raw files in
``--cache``; the time step moves the lesions and redraws the noise. int16 maps the uint8
values to Hounsfield-like units (8 v - 1024) plus Gaussian noise (sigma 6).

Every worker runs under a timeout (``--timeout``, seconds; 1024^3 gets ``--timeout-large``)
and a memory watchdog (killed above ``--max-rss`` GB, default 70% of the memory available at the
start): the table then says ``timeout`` or ``out of memory`` for that run instead of stopping.

Output: a table (stdout and ``scale.md``), ``scale.json`` (every number) and ``scale.csv`` in
``--output-dir`` (default ``Testing/Benchmarks/results/``), and a log-log plot of each
quantity against the number of voxels, with the fitted exponents (first frame ~ N^x), in
``--plot`` (default ``Documents/images/scale.png``). One progress line per run on stderr.

Usage::

    PYTHONPATH=<build>/lib/python3/dist-packages:Testing/Python \\
        scripts/xvfb.sh /usr/bin/python3 Testing/Benchmarks/BenchScale.py \\
        [--sizes 64,128,256,512,1024] [--types uint8,int16] [--quick] [--breakdown]

``--quick``: 64^3 and 128^3, 3 frames (about a minute on 2 cores with llvmpipe).
By default 1024^3 runs uint8 only (``--large-types`` adds int16).
"""

import argparse
import csv
import datetime
import json
import math
import os
import platform
import resource
import signal
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.append(os.path.join(HERE, "..", "Python"))

MAPPERS = ("vdls", "vtk-gpu", "vtk-fixed")
VARIANTS = ("vdls-noleap", "vdls-nograd")  # --breakdown
TRADEOFF = ("vdls-atlas",)  # --tradeoff
LABELS = {"vdls": "VDLS", "vtk-gpu": "vtkGPU", "vtk-fixed": "vtkFixedPoint",
          "vdls-noleap": "VDLS, SpaceLeaping off", "vdls-nograd": "VDLS, PrecomputedGradients off",
          "vdls-atlas": "VDLS, atlas unbounded"}
SIZE = 512
# Scalar types (--types): 8-bit, 16-bit CT (Hounsfield), 12-bit counts, float densities.
TYPES = {"uint8": np.uint8, "int16": np.int16, "uint16": np.uint16, "float32": np.float32}
GB = 1024.0 ** 3


def log(message):
    print(message, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# Volumes


def phantom_array(n, dtype, step=0, seed=1, chunk=16):
    """The CT-like head of vdls.phantoms.ct_head_array at n^3, built slab by slab in float32
    (array indexed [k, j, i]); `step` moves the lesions and redraws the noise (a time step)."""
    out = np.empty((n, n, n), dtype=dtype)
    lin = np.linspace(-1.0, 1.0, n, dtype=np.float32)
    y, x = np.meshgrid(lin, lin, indexing="ij")
    y, x = y[None], x[None]
    rng = np.random.default_rng(seed + 7919 * step)
    shift = 0.03 * step
    for k0 in range(0, n, chunk):
        z = lin[k0:k0 + chunk][:, None, None]
        shape = (z.shape[0], n, n)
        r = np.sqrt((x / 0.82) ** 2 + (y / 0.92) ** 2 + (z / 0.86) ** 2)
        v = np.zeros(shape, dtype=np.float32)
        v[np.broadcast_to(r < 1.0, shape)] = 55.0
        v[np.broadcast_to(r < 0.93, shape)] = 210.0
        brain = np.broadcast_to(r < 0.84, shape)
        tissue = 95.0 + 8.0 * np.sin(9 * x) * np.cos(7 * y) * np.sin(5 * z)
        v = np.where(brain, tissue, v)
        vent = ((x / 0.12) ** 2 + ((y - 0.05) / 0.35) ** 2 + (z / 0.2) ** 2) < 1.0
        v[vent & brain] = 60.0
        for cx, cy, cz, rad in ((0.35 + shift, -0.3, 0.2, 0.13), (-0.4, 0.25 - shift, -0.25, 0.09)):
            lesion = ((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) < rad ** 2
            v[np.broadcast_to(lesion, shape)] = 165.0
        for cx, cy in ((0.15, 0.4), (-0.2, -0.45)):
            tube = np.broadcast_to(((x - cx) ** 2 + (y - cy) ** 2) < 0.03 ** 2, shape)
            v[tube & brain] = 180.0
        v += rng.normal(0.0, 4.0, shape).astype(np.float32) * (v > 0)
        v = np.clip(v, 0, 255)
        if np.dtype(dtype) == np.uint8:
            out[k0:k0 + chunk] = v.astype(np.uint8)
        elif np.dtype(dtype) == np.float32:
            # Float: densities in g/cm^3-like units, a smooth (unquantised) field.
            out[k0:k0 + chunk] = (v / 255.0 * 1.9).astype(np.float32)
        else:
            hu = np.floor(v) * 8.0 - 1024.0 + rng.normal(0.0, 6.0, shape).astype(np.float32)
            if np.dtype(dtype) == np.uint16:  # 12-bit scanner counts, 0..4095
                out[k0:k0 + chunk] = np.clip(hu + 1024.0, 0, 4095).astype(np.uint16)
            else:
                out[k0:k0 + chunk] = np.clip(hu, -1024, 3071).astype(np.int16)
    return out


def cached_volume(cache, n, dtype, step):
    os.makedirs(cache, exist_ok=True)
    path = os.path.join(cache, f"scale_phantom_{n}_{np.dtype(dtype).name}_{step}.raw")
    if not os.path.exists(path):
        t0 = time.perf_counter()
        a = phantom_array(n, dtype, step)
        tmp = path + ".part"
        a.tofile(tmp)
        os.replace(tmp, path)
        del a
        log(f"  generated {os.path.basename(path)} in {time.perf_counter() - t0:.1f} s")
    return path


def load_volume(path, n, dtype):
    return np.fromfile(path, dtype=dtype).reshape(n, n, n)


# --------------------------------------------------------------------------------------------
# Worker


def rss_now(field="VmRSS"):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    return 0


def peak_rss():
    """This process's peak RSS: VmHWM, not resource.getrusage's ru_maxrss, which Linux carries
    over from the parent at fork and keeps across exec (a worker would report the parent's peak
    after the parent generated a large volume)."""
    return rss_now("VmHWM") or resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def make_mapper(kind, vtk, vdls):
    if kind.startswith("vdls"):
        m = vdls.vtkVDLSVolumeMapper()
        if kind == "vdls-noleap":
            m.SpaceLeapingOff()
        elif kind == "vdls-nograd":
            m.PrecomputedGradientsOff()
        elif kind == "vdls-atlas":
            m.SetMaximumExtraVolumeBytesPerVoxel(1e30)  # memory for speed: always the atlas
        return m
    if kind == "vtk-gpu":
        return vtk.vtkGPUVolumeRayCastMapper()
    if kind == "vtk-fixed":
        return vtk.vtkFixedPointVolumeRayCastMapper()
    raise ValueError(kind)


def offscreen_window():
    """A renderer in a SIZE x SIZE offscreen window (single-sampled), rendered once so that
    its GL context exists before anything is timed."""
    from vdls import scenes
    window, renderer = scenes.render_window(SIZE)
    window.Render()
    return window, renderer


def first_frame(window, renderer, mapper, volume, image, zoom=1.2):
    """Seconds from mapper.SetInputData(image) to the first picture, at the benchmarks'
    camera (azimuth 35, elevation 25, `zoom`); the camera is left in the renderer."""
    t0 = time.perf_counter()
    mapper.SetInputData(image)
    volume.SetMapper(mapper)
    renderer.AddVolume(volume)
    renderer.ResetCamera()
    cam = renderer.GetActiveCamera()
    cam.Azimuth(35)
    cam.Elevation(25)
    cam.OrthogonalizeViewUp()
    cam.Zoom(zoom)
    renderer.ResetCameraClippingRange()
    window.Render()
    window.WaitForCompletion()
    return time.perf_counter() - t0


def orbit_fps(vtk, window, renderer, base, frames, budget):
    """(fps, frames drawn) over `frames` frames of an orbit around `base`, fewer (at least 2)
    once they have taken `budget` seconds."""
    from BenchMappers import timed_render
    times = []
    t_start = time.perf_counter()
    for f in range(1, frames + 1):
        c = vtk.vtkCamera()
        c.DeepCopy(base)
        c.Azimuth(360.0 * f / (frames + 1))
        c.OrthogonalizeViewUp()
        times.append(timed_render(window, renderer, c))
        if len(times) >= 2 and time.perf_counter() - t_start > budget:
            break
    return len(times) / sum(times), len(times)


def worker(args):
    import vtk
    import vdls
    from vdls import phantoms, scenes
    from vtkmodules.util import numpy_support
    from BenchMappers import timed_render

    kind, n, tname = args.worker.split(",")
    if n == "long":
        return long_worker(kind, args)
    n = int(n)
    dtype = TYPES[tname]
    voxels = n ** 3
    result = dict(mapper=kind, size=n, type=tname, voxels=voxels)

    def emit():
        with open(args.json_out, "w") as f:
            json.dump(result, f)

    array = load_volume(cached_volume(args.cache, n, dtype, 0), n, dtype)
    image = phantoms.to_image(array)
    del array
    nxt = load_volume(cached_volume(args.cache, n, dtype, 1), n, dtype)
    next_scalars = numpy_support.numpy_to_vtk(nxt.ravel(), deep=True)
    next_scalars.SetName("scalars")
    del nxt
    lo, hi = image.GetPointData().GetScalars().GetRange()

    # The window and its context first (not part of the first frame).
    prop = scenes.make_property(image, "composite", shade=True)
    window, renderer = offscreen_window()
    rss_before = rss_now()
    result["rss_before_bytes"] = rss_before
    result["peak_rss_source"] = "VmHWM"

    mapper = make_mapper(kind, vtk, vdls)
    volume = vtk.vtkVolume()
    volume.SetProperty(prop)
    result["first_frame_s"] = first_frame(window, renderer, mapper, volume, image)
    cam = renderer.GetActiveCamera()
    base = vtk.vtkCamera()
    base.DeepCopy(cam)
    if hasattr(mapper, "GetVolumeTextureBytes"):
        result["volume_texture_bytes"] = float(mapper.GetVolumeTextureBytes())
        result["texture_bytes"] = float(mapper.GetTextureBytes())
        result["gradient_atlas_used"] = bool(mapper.GetGradientAtlasUsedLastRender())
    result["peak_rss_bytes"] = peak_rss()
    emit()
    if args.first_only:
        return 0

    # Orbit.
    result["fps"], result["fps_frames"] = orbit_fps(
        vtk, window, renderer, base, args.frames, args.fps_budget)
    emit()

    # Transfer-function edit: the soft-tissue peak of the opacity doubles.
    opacity = prop.GetScalarOpacity()
    opacity.AddPoint(lo + 0.22 * (hi - lo), 0.1)
    result["tf_edit_s"] = timed_render(window, renderer, base)
    emit()

    # Time step: new scalars, same dimensions.
    image.GetPointData().SetScalars(next_scalars)
    image.Modified()
    result["time_step_s"] = timed_render(window, renderer, base)
    result["peak_rss_bytes"] = peak_rss()
    if hasattr(mapper, "GetVolumeTextureBytes"):
        result["volume_texture_bytes"] = float(mapper.GetVolumeTextureBytes())
        result["texture_bytes"] = float(mapper.GetTextureBytes())
        result["gradient_atlas_used"] = bool(mapper.GetGradientAtlasUsedLastRender())
    emit()

    # The homo-region pass alone (after the peak RSS was taken).
    if kind == "vdls" and not args.no_homo:
        for threads, key in ((1, "homo_serial_s"), (0, "homo_threaded_s")):
            filt = vdls.vtkHomoRegionFilter()
            filt.SetInputData(image)
            filt.GenerateGeometryOff()
            filt.GenerateFieldDataOff()
            filt.SetNumberOfThreads(threads)
            t = time.perf_counter()
            filt.Update()
            result[key] = time.perf_counter() - t
            result["regions"] = filt.GetNumberOfRegions()
            del filt
        emit()
    window.Finalize()
    return 0


LONG_DIMS = (2200, 40, 40)  # over llvmpipe's 3D texture size (2048) along x
LONG_VOXELS = LONG_DIMS[0] * LONG_DIMS[1] * LONG_DIMS[2]


def long_worker(kind, args):
    """The long volume (phantoms.helix, 2200 x 40 x 40 uint8, shaded composite) with one
    mapper: first frame, fps, partitions, errors; its picture at the first camera saved for
    the parent's comparisons, and for VDLS the float64 reference at VDLS's samples."""
    import vtk
    import vdls
    import vdls_reference as R
    from vdls import phantoms, pictures, scenes

    result = dict(mapper=kind, size="long", type="uint8", voxels=LONG_VOXELS)

    def emit():
        with open(args.json_out, "w") as f:
            json.dump(result, f)

    image = phantoms.helix(*LONG_DIMS[:2])
    window, renderer = offscreen_window()
    mapper = make_mapper(kind, vtk, vdls)
    errors = []
    mapper.AddObserver("ErrorEvent", lambda o, e: errors.append(e))
    volume = vtk.vtkVolume()
    volume.SetProperty(scenes.make_property(image, "composite", shade=True))
    result["first_frame_s"] = first_frame(window, renderer, mapper, volume, image, zoom=1.0)
    cam = renderer.GetActiveCamera()
    picture = np.asarray(pictures.grab(window, render=False), dtype=np.float64)
    background = np.array([0.1, 0.1, 0.15]) * 255.0
    drawn = float(np.abs(picture - background).max()) > 8.0
    result["drawn"] = drawn
    result["errors"] = len(errors)
    if hasattr(mapper, "GetNumberOfPartitionsLastRender"):
        result["partitions"] = mapper.GetNumberOfPartitionsLastRender()
        result["gradient_atlas_used"] = bool(mapper.GetGradientAtlasUsedLastRender())
    np.save(os.path.join(args.cache, f"long_{kind}.npy"), picture)
    emit()
    if kind == "vdls":
        reference = R.render(renderer, volume, placement="mapper")
        np.save(os.path.join(args.cache, "long_reference.npy"), reference)
        result["psnr_reference"] = float(R.psnr(picture, reference))
        emit()
    if not drawn:
        return 0
    base = vtk.vtkCamera()
    base.DeepCopy(cam)
    result["fps"] = orbit_fps(vtk, window, renderer, base, args.frames, args.fps_budget)[0]
    emit()
    window.Finalize()
    return 0


# --------------------------------------------------------------------------------------------
# Parent: one worker per run, timeout and memory watchdog


def rss_of(pid):
    """RSS of a process and its children (bytes)."""
    total = 0
    try:
        out = subprocess.run(["ps", "-o", "rss=", "--ppid", str(pid)], capture_output=True,
                             text=True).stdout.split()
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1]) * 1024
        total += sum(int(x) * 1024 for x in out)
    except (OSError, ValueError):
        pass
    return total


def mem_available():
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    return 0


def run_worker(kind, n, tname, args, step, steps):
    long = n == "long"
    tag = f"[{step}/{steps}] {LABELS[kind]} " + ("2200x40x40" if long else f"{n}^3") + f" {tname}"
    out = os.path.join(args.cache, f"scale_result_{kind}_{n}_{tname}.json")
    if os.path.exists(out):
        os.remove(out)
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", f"{kind},{n},{tname}",
           "--json-out", out, "--cache", args.cache, "--frames", str(args.frames),
           "--fps-budget", str(args.fps_budget)]
    if kind in VARIANTS:
        cmd.append("--first-only")
    if args.no_homo:
        cmd.append("--no-homo")
    timeout = args.timeout_large if not long and n >= 1024 else args.timeout
    log(f"{tag}: running (timeout {timeout:.0f} s) ...")
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    status, peak = "ok", 0
    while proc.poll() is None:
        time.sleep(0.5)
        rss = rss_of(proc.pid)
        peak = max(peak, rss)
        if rss > args.max_rss * GB:
            status = f"out of memory (RSS > {args.max_rss:.0f} GB)"
        elif time.perf_counter() - t0 > timeout:
            status = f"timeout ({timeout:.0f} s)"
        else:
            continue
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        break
    err = proc.stderr.read() if proc.stderr else ""
    if status == "ok" and proc.returncode != 0:
        if proc.returncode == -signal.SIGKILL or "MemoryError" in err or "bad_alloc" in err:
            status = "out of memory"
        elif proc.returncode == -signal.SIGABRT:
            status = "aborted (SIGABRT)"
            log(err[-2000:])
        else:
            status = f"failed (exit {proc.returncode})"
            log(err[-2000:])
    result = dict(mapper=kind, size=n, type=tname, voxels=LONG_VOXELS if long else n ** 3)
    if os.path.exists(out):
        with open(out) as f:
            result.update(json.load(f))
    result["status"] = status
    result["wall_s"] = time.perf_counter() - t0
    result["watchdog_peak_rss_bytes"] = peak
    summary = ", ".join(f"{k} {result[k]:.3g}" for k in ("first_frame_s", "fps", "tf_edit_s",
                                                          "time_step_s") if k in result)
    log(f"{tag}: {status} in {result['wall_s']:.0f} s; {summary}")
    return result


# --------------------------------------------------------------------------------------------
# Report


def fmt(v, digits=3):
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    if v == 0:
        return "0"
    return f"{v:.{digits}g}"


def texture_per_voxel(r):
    n = r["voxels"]
    if r["mapper"].startswith("vdls"):
        v = r.get("volume_texture_bytes")
        return (v / n, r.get("texture_bytes", 0) / n) if v is not None else (None, None)
    if r["mapper"] == "vtk-gpu":
        return float(np.dtype(TYPES[r["type"]]).itemsize), None
    return 0.0, None


def peak_bytes(r):
    """The worker's peak RSS; for runs of an earlier version of this script that read
    ru_maxrss (inherited from the parent), the parent's watchdog samples (every 0.5 s)."""
    if r.get("peak_rss_source") == "VmHWM":
        return r.get("peak_rss_bytes")
    return r.get("watchdog_peak_rss_bytes") or None


def value_of(r, key):
    if r.get("status", "ok") != "ok":
        return None  # a killed run's numbers are bounds, not measurements
    if key == "peak_rss_gb":
        v = peak_bytes(r)
        return v / GB if v is not None else None
    if key == "rss_above_b_per_voxel":
        v, b = peak_bytes(r), r.get("rss_before_bytes")
        return (v - b) / r["voxels"] if v is not None and b is not None else None
    if key == "texture_b_per_voxel":
        return texture_per_voxel(r)[0]
    return r.get(key)


QUANTITIES = (
    ("first_frame_s", "first frame (s)", "lower"),
    ("fps", "fps", "higher"),
    ("tf_edit_s", "TF-edit frame (s)", "lower"),
    ("time_step_s", "time-step frame (s)", "lower"),
    ("peak_rss_gb", "peak RSS (GB)", "lower"),
    ("rss_above_b_per_voxel", "RSS above input (B/voxel)", "lower"),
    ("texture_b_per_voxel", "volume texture (B/voxel)", "lower"),
)


def fit_exponent(points):
    """Least-squares slope of log(value) against log(voxels), over the positive points from
    128^3 on (64^3 is dominated by fixed costs); None with fewer than 2 points."""
    pts = [(v, y) for v, y in points if y is not None and y > 0 and v >= 128 ** 3]
    if len(pts) < 2:
        return None
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def long_partitions(r):
    """The long volume's partitions column: VDLS's count, or the gradient atlas (which holds
    the visible bricks and replaces the volume texture)."""
    if "partitions" not in r:
        return "-"
    if r["partitions"] == 0 and r.get("gradient_atlas_used"):
        return "none: gradient atlas"
    return str(r["partitions"])


def make_report(results, args, wall, renderer):
    by = {(r["mapper"], r["size"], r["type"]): r for r in results}
    sizes = sorted({r["size"] for r in results})
    types = [t for t in TYPES if any(r["type"] == t for r in results)]
    mappers = [m for m in MAPPERS if any(r["mapper"] == m for r in results)]
    lines = ["## Scale: VDLS beside vtkGPUVolumeRayCastMapper and vtkFixedPointVolumeRayCastMapper",
             "",
             f"{SIZE}x{SIZE} offscreen window, shaded composite (the CT transfer functions), every "
             "mapper with its defaults, one process per run. Ratios: VDLS / vtkGPU "
             "(for fps > 1 is better, for times < 1 is better).", ""]
    head = ("| volume | mapper | status | first frame s | fps | TF-edit frame s | "
            "time-step frame s | peak RSS GB | RSS above input B/voxel | volume texture B/voxel |")
    lines += [head, "|---|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for n in sizes:
        for t in types:
            rows = [by.get((m, n, t)) for m in mappers]
            if not any(rows):
                continue
            for m, r in zip(mappers, rows):
                if r is None:
                    continue
                tex, tex_all = texture_per_voxel(r)
                tex_s = fmt(tex) + ("" if not r["mapper"].startswith("vdls") or tex_all is None
                                    else f" ({fmt(tex_all)} all)")
                if r["mapper"] == "vtk-gpu":
                    tex_s += " (est.)"
                elif r["mapper"] == "vtk-fixed":
                    tex_s = "CPU (+3 est., in RSS)"
                lines.append(
                    f"| {n}^3 {t} | {LABELS[m]} | {r['status']} "
                    f"| {fmt(r.get('first_frame_s'))} | {fmt(r.get('fps'))} "
                    f"| {fmt(r.get('tf_edit_s'))} | {fmt(r.get('time_step_s'))} "
                    f"| {fmt(value_of(r, 'peak_rss_gb'))} "
                    f"| {fmt(value_of(r, 'rss_above_b_per_voxel'))} | {tex_s} |")
            v, g = by.get(("vdls", n, t)), by.get(("vtk-gpu", n, t))
            if v and g:
                def ratio(key):
                    a, b = value_of(v, key), value_of(g, key)
                    return f"{a / b:.2f}x" if a and b else "-"
                lines.append(f"| {n}^3 {t} | **ratio VDLS / vtkGPU** | | {ratio('first_frame_s')} "
                             f"| {ratio('fps')} | {ratio('tf_edit_s')} | {ratio('time_step_s')} "
                             f"| {ratio('peak_rss_gb')} | | {ratio('texture_b_per_voxel')} |")
    lines.append("")
    lines.append("Fitted exponents x of quantity ~ N^x (N voxels; least squares in log-log over "
                 "the sizes from 128^3 on that completed):")
    lines.append("")
    lines.append("| quantity | " + " | ".join(f"{LABELS[m]} {t}" for m in mappers for t in types)
                 + " |")
    lines.append("|---|" + "---:|" * (len(mappers) * len(types)))
    exponents = {}
    for key, label, _ in QUANTITIES:
        cells = []
        for m in mappers:
            for t in types:
                pts = [(r["voxels"], value_of(r, key)) for r in results
                       if r["mapper"] == m and r["type"] == t]
                x = fit_exponent(pts)
                exponents[f"{key}/{m}/{t}"] = x
                cells.append("-" if x is None else f"{x:.2f}")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    variants = [r for r in results if r["mapper"] in VARIANTS or "homo_serial_s" in r]
    if variants:
        lines += ["", "Where VDLS's first frame goes (first-frame seconds of VDLS with one "
                  "preprocessing step switched off, and vtkHomoRegionFilter alone on the same "
                  "volume):", "",
                  "| volume | VDLS first frame | SpaceLeaping off | PrecomputedGradients off | "
                  "homo-regions 1 thread | homo-regions threaded | speed-up | regions |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|"]
        for n in sizes:
            for t in types:
                v = by.get(("vdls", n, t))
                if not v:
                    continue
                a = by.get(("vdls-noleap", n, t), {})
                b = by.get(("vdls-nograd", n, t), {})
                hs, ht = v.get("homo_serial_s"), v.get("homo_threaded_s")
                sp = f"{hs / ht:.2f}x" if hs and ht else "-"
                lines.append(f"| {n}^3 {t} | {fmt(v.get('first_frame_s'))} "
                             f"| {fmt(a.get('first_frame_s'))} | {fmt(b.get('first_frame_s'))} "
                             f"| {fmt(hs)} | {fmt(ht)} | {sp} | {v.get('regions', '-')} |")
    tradeoff = [r for r in results if r["mapper"] in TRADEOFF]
    if tradeoff:
        lines += ["", "Memory against speed: VDLS with its defaults (the gradient atlas only "
                  "within VTK's bytes per voxel + 1, else gradients on the fly) beside VDLS with "
                  "MaximumExtraVolumeBytesPerVoxel unbounded (the atlas always):", "",
                  "| volume | default: gradients | fps | volume texture B/voxel | peak RSS GB "
                  "| unbounded: fps | volume texture B/voxel | peak RSS GB | fps cost of the bound |",
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
        for n in sizes:
            for t in types:
                v, a = by.get(("vdls", n, t)), by.get(("vdls-atlas", n, t))
                if not v or not a:
                    continue
                used = "atlas" if v.get("gradient_atlas_used") else "on the fly"
                fv, fa = value_of(v, "fps"), value_of(a, "fps")
                cost = f"{fv / fa:.2f}x" if fv and fa else "-"
                lines.append(f"| {n}^3 {t} | {used} | {fmt(fv)} "
                             f"| {fmt(value_of(v, 'texture_b_per_voxel'))} "
                             f"| {fmt(value_of(v, 'peak_rss_gb'))} | {fmt(fa)} "
                             f"| {fmt(value_of(a, 'texture_b_per_voxel'))} "
                             f"| {fmt(value_of(a, 'peak_rss_gb'))} | {cost} |")
    long_results = getattr(args, "long_results", [])
    if long_results:
        lines += ["", "A volume over the 3D texture size: 2200 x 40 x 40 uint8 (phantoms.helix, "
                  "spacing 0.1 x 1 x 1; llvmpipe's limit is 2048 texels per axis), shaded "
                  "composite, the same window and camera. PSNR against the float64 reference "
                  "at VDLS's samples, and against VDLS's picture:", "",
                  "| mapper | status | drawn | partitions | first frame s | fps | errors "
                  "| PSNR vs reference | PSNR vs VDLS |",
                  "|---|---|---|---:|---:|---:|---:|---:|---:|"]
        for r in long_results:
            lines.append(
                f"| {LABELS[r['mapper']]} | {r['status']} | {'yes' if r.get('drawn') else 'no'} "
                f"| {long_partitions(r)} | {fmt(r.get('first_frame_s'))} "
                f"| {fmt(r.get('fps'))} | {r.get('errors', '-')} "
                f"| {fmt(r.get('psnr_reference'), 4)} | {fmt(r.get('psnr_vdls'), 4)} |")
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name"))
    except (OSError, StopIteration):
        pass
    lines += ["", "Notes:", "",
              "- vtkGPU texture: estimated (VTK 9.2 vtkVolumeTexture: R8 / R16 scalars, gradients "
              "in the shader); vtkFixedPoint: CPU ray caster, no texture; its normals and gradient "
              "magnitudes (3 B/voxel, estimated) are part of its RSS. VDLS: GetVolumeTextureBytes() "
              "(and GetTextureBytes(), all textures, in parentheses), measured.",
              "- Peak RSS: the worker's VmHWM (ru_maxrss is inherited from the parent across "
              "fork and exec on Linux); rows measured before that fix use the parent's samples "
              "of the worker's RSS every 0.5 s. RSS above input: (peak RSS - RSS before "
              "SetInputData) / voxels; the RSS before holds the volume and the next time step's "
              "array (2 copies of the input).",
              f"- fps: mean over up to {args.frames} orbit frames (fewer where they passed "
              f"{args.fps_budget:g} s, at least 2). TF edit: the frame after an opacity point was "
              "added; time step: the frame after new scalars of the same dimensions.",
              f"- Machine: {cpu}, {os.cpu_count()} cores (shared; load average at the end "
              f"{' / '.join(f'{x:.1f}' for x in os.getloadavg())}), OpenGL renderer: {renderer}; "
              f"wall time {wall:.0f} s; {datetime.date.today().isoformat()}."]
    return "\n".join(lines) + "\n", exponents


def make_plot(results, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("matplotlib missing: no plot")
        return None
    keys = [q for q in QUANTITIES if q[0] != "rss_above_b_per_voxel"]
    fig, axes = plt.subplots(2, 3, figsize=(15, 9))
    styles = {"vdls": ("tab:red", "o"), "vtk-gpu": ("tab:blue", "s"),
              "vtk-fixed": ("tab:green", "^")}
    for ax, (key, label, better) in zip(axes.ravel(), keys):
        for m in MAPPERS:
            for t, ls in (("uint8", "-"), ("int16", "--"), ("uint16", "-."), ("float32", ":")):
                pts = sorted((r["voxels"], value_of(r, key)) for r in results
                             if r["mapper"] == m and r["type"] == t)
                pts = [(v, y) for v, y in pts if y is not None and y > 0]
                if not pts:
                    continue
                x = fit_exponent(pts)
                color, marker = styles[m]
                name = f"{LABELS[m]} {t}" + ("" if x is None else f" (N^{x:.2f})")
                ax.plot([p[0] for p in pts], [p[1] for p in pts], ls, color=color,
                        marker=marker, label=name)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("voxels N")
        ax.set_title(f"{label} ({better} is better)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"VDLS vs VTK volume mappers against volume size ({SIZE}x{SIZE}, shaded "
                 "composite, llvmpipe, 2 cores); fitted exponents from 128^3 on")
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="64,128,256,512,1024")
    parser.add_argument("--types", default="uint8,int16")
    parser.add_argument("--large-types", default="uint8",
                        help="types at 1024^3 and above (default %(default)s)")
    parser.add_argument("--mappers", default=",".join(MAPPERS))
    parser.add_argument("--quick", action="store_true", help="64^3 and 128^3, 3 frames")
    parser.add_argument("--breakdown", action="store_true",
                        help="also VDLS with SpaceLeaping off and PrecomputedGradients off")
    parser.add_argument("--breakdown-sizes", default="256,512",
                        help="sizes of the --breakdown runs (default %(default)s)")
    parser.add_argument("--tradeoff", action="store_true",
                        help="also VDLS with MaximumExtraVolumeBytesPerVoxel unbounded (the "
                             "gradient atlas always: memory for speed)")
    parser.add_argument("--tradeoff-sizes", default="64,128,256,512",
                        help="sizes of the --tradeoff runs (default %(default)s)")
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--fps-budget", type=float, default=45.0)
    parser.add_argument("--timeout", type=float, default=420.0)
    parser.add_argument("--timeout-large", type=float, default=900.0)
    parser.add_argument("--max-rss", type=float, default=None, help="GB per worker")
    parser.add_argument("--no-homo", action="store_true", help="skip the homo-region timing")
    parser.add_argument("--no-long", action="store_true",
                        help="skip the 2200x40x40 volume (over a 2048 texture limit)")
    parser.add_argument("--report-only", action="store_true",
                        help="rewrite the table, CSV and plot from the existing scale.json")
    parser.add_argument("--update", action="store_true",
                        help="keep the runs of the existing scale.json that this run does not "
                             "redo")
    parser.add_argument("--cache", default=os.path.join("/tmp", "vdls-bench-scale"))
    parser.add_argument("--output-dir", default=os.path.join(HERE, "results"))
    parser.add_argument("--plot", default=os.path.join(ROOT, "Documents", "images", "scale.png"))
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--json-out", help=argparse.SUPPRESS)
    parser.add_argument("--first-only", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        return worker(args)

    if args.quick:
        args.sizes = "64,128"
        args.frames = 3
    sizes = [int(s) for s in args.sizes.split(",") if s]
    types = [t for t in args.types.split(",") if t]
    unknown = [t for t in types if t not in TYPES]
    if unknown:
        parser.error(f"unknown --types {','.join(unknown)}: {', '.join(TYPES)}")
    large = [t for t in args.large_types.split(",") if t]
    mappers = [m for m in args.mappers.split(",") if m]
    if args.report_only:
        with open(os.path.join(args.output_dir, f"scale{'_quick' if args.quick else ''}.json")) as f:
            data = json.load(f)
        args.long_results = data.get("long", [])
        sys.stdout.write(write_outputs(data["results"], args, data.get("wall_s", 0.0),
                                       data.get("renderer", "?"), final=True))
        return 0
    if args.max_rss is None:
        args.max_rss = 0.7 * mem_available() / GB
    plan = []
    for n in sizes:
        for t in types:
            if n >= 1024 and t not in large:
                continue
            extra = list(VARIANTS) if args.breakdown and str(n) in args.breakdown_sizes.split(
                ",") else []
            if args.tradeoff and str(n) in args.tradeoff_sizes.split(","):
                extra += list(TRADEOFF)
            for m in mappers + extra:
                plan.append((m, n, t))
    t_start = time.perf_counter()
    log(f"BenchScale: {len(plan)} runs; worker memory limit {args.max_rss:.1f} GB")
    for n in sizes:
        for t in types:
            if n >= 1024 and t not in large:
                continue
            dtype = TYPES[t]
            need = 2 * n ** 3 * np.dtype(dtype).itemsize / GB
            if need > 0.5 * args.max_rss:
                log(f"{n}^3 {t}: the input alone needs {need:.1f} GB; its runs will likely "
                    "end out of memory")
            for step in (0, 1):
                cached_volume(args.cache, n, dtype, step)
    from BenchMappers import gl_renderer_string
    renderer = gl_renderer_string()
    results = []
    kept = []
    previous = os.path.join(args.output_dir, "scale_quick.json" if args.quick else "scale.json")
    if args.update and os.path.exists(previous):
        with open(previous) as f:
            redo = set(plan)
            kept = [r for r in json.load(f)["results"]
                    if (r["mapper"], r["size"], r["type"]) not in redo]
    # (VDLS with PrecomputedGradients off too: without the gradient atlas it draws from the
    # volume texture, by partitions.)
    long_plan = [] if args.no_long or args.quick else \
        [m for m in mappers if m in MAPPERS] + (["vdls-nograd"] if "vdls" in mappers else [])
    args.long_results = []
    if args.update and os.path.exists(previous) and not long_plan:
        with open(previous) as f:
            args.long_results = json.load(f).get("long", [])
    steps = len(plan) + len(long_plan)
    # The long volume first (a few minutes): its pictures compared with the reference and VDLS.
    for i, m in enumerate(long_plan, 1):
        args.long_results.append(run_worker(m, "long", "uint8", args, i, steps))
    pictures_of = {}
    for name in long_plan + ["reference"]:
        path = os.path.join(args.cache, f"long_{name}.npy")
        if os.path.exists(path):
            pictures_of[name] = np.load(path)
    from vdls.pictures import psnr
    for r in args.long_results:
        p = pictures_of.get(r["mapper"])
        if p is not None and "reference" in pictures_of and r["mapper"] != "vdls":
            r["psnr_reference"] = float(psnr(p, pictures_of["reference"]))
        if p is not None and "vdls" in pictures_of and r["mapper"] != "vdls":
            r["psnr_vdls"] = float(psnr(p, pictures_of["vdls"]))
    for i, (m, n, t) in enumerate(plan, len(long_plan) + 1):
        results.append(run_worker(m, n, t, args, i, steps))
        # The files after every run: a long run stopped early still leaves its results.
        order = {k: j for j, k in enumerate(
            (m2, n2, t2) for n2 in sorted({r["size"] for r in results + kept})
            for t2 in TYPES for m2 in MAPPERS + VARIANTS + TRADEOFF)}
        merged = sorted(results + kept, key=lambda r: order[(r["mapper"], r["size"], r["type"])])
        report = write_outputs(merged, args, time.perf_counter() - t_start, renderer,
                               final=i == steps)
    sys.stdout.write(report)
    return 0


def write_outputs(results, args, wall, renderer, final):
    report, exponents = make_report(results, args, wall, renderer)
    os.makedirs(args.output_dir, exist_ok=True)
    suffix = "_quick" if args.quick else ""
    with open(os.path.join(args.output_dir, f"scale{suffix}.md"), "w") as f:
        f.write(report)
    with open(os.path.join(args.output_dir, f"scale{suffix}.json"), "w") as f:
        json.dump(dict(results=results, exponents=exponents, renderer=renderer,
                       window=SIZE, wall_s=wall, long=getattr(args, "long_results", [])), f,
                  indent=1)
    keys = ["mapper", "size", "type", "voxels", "status", "first_frame_s", "fps", "fps_frames",
            "tf_edit_s", "time_step_s", "peak_rss_bytes", "rss_before_bytes",
            "volume_texture_bytes", "texture_bytes", "homo_serial_s", "homo_threaded_s",
            "regions", "wall_s"]
    with open(os.path.join(args.output_dir, f"scale{suffix}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in results:
            w.writerow(r)
    plot = args.plot if not args.quick else os.path.join(args.output_dir, "scale_quick.png")
    written = make_plot(results, plot)
    if final:
        log(f"wrote {args.output_dir}/scale{suffix}.{{md,json,csv}}" +
            (f" and {written}" if written else ""))
    return report


if __name__ == "__main__":
    sys.exit(main())
