#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Benchmark: playing a time series, VDLS against VTK's GPU mapper.

A benchmark command, not a test. For every scalar type (uint8; int16 with CT-like values) and
every mapper, one worker process (this script with ``--worker``) plays a series of
``--steps`` time steps of the CT-like head of BenchScale.py (same dimensions; each step moves
its lesions and redraws its noise), one frame a step, as a player does: the step's scalars
replace the image's (``SetScalars`` and ``Modified()``) and the window renders, 512x512
offscreen, shaded composite, the CT transfer functions of ``vdls.scenes``, each mapper with
its defaults. Every step's array is in memory before the clock starts (loading is not timed).

* ``first frame``: seconds from ``SetInputData`` to the first picture of step 0;
* ``playback fps``: steps 1 .. steps-1, one frame each, frames per second;
* ``step frame``: the median of those frames' seconds;
* ``steady frame``: the median of the last 3 of ``--still`` frames of the last step after the
  playback (VDLS: the step settles, its regions are computed in the background and their hull
  comes in);
* ``single step``: then one more new step (step 0's scalars again), the frame of a single edit
  of still data (BenchScale.py's "time-step frame"; VDLS draws it with every acceleration).

Mappers: ``vdls`` (defaults: TimeSeriesAdaptive on), ``vdls-fixed`` (TimeSeriesAdaptive off:
every step drawn as new data, its homo-regions computed in the background and dropped at the
next step) and ``vtk-gpu`` (vtkGPUVolumeRayCastMapper). VDLS workers also report their
region passes and the frames drawn light. ``--baseline DIR`` adds ``vdls-base``: VDLS with its
defaults from another build's Python package (DIR: its ``lib/python3/dist-packages``), e.g.
the commit before a change. One process per run, run one after the other;
``--repeat`` rounds (default 2) of every mapper in turn, and the table shows each mapper's round
with the highest playback fps (this machine is shared: other work slows single runs by up to
2x), every round in the JSON file.

Output: a table (stdout and ``timeseries.md``) and ``timeseries.json`` in ``--output-dir``
(default ``Testing/Benchmarks/results/``; ``--quick`` writes ``timeseries_quick.*``).

Usage::

    PYTHONPATH=<build>/lib/python3/dist-packages:Testing/Python \\
        scripts/xvfb.sh /usr/bin/python3 Testing/Benchmarks/BenchTimeSeries.py \\
        [--size 256] [--steps 20] [--types uint8,int16] [--quick]

``--quick``: 128^3, 10 steps (about 3 minutes on 2 cores with llvmpipe); the default, 256^3
and 20 steps, takes about 25 minutes.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.append(os.path.join(HERE, "..", "Python"))
sys.path.append(HERE)

from BenchScale import (SIZE, cached_volume, first_frame, load_volume,  # noqa: E402
                        log, offscreen_window)  # the same phantom, window and first frame

MAPPERS = ("vdls", "vdls-fixed", "vdls-base", "vtk-gpu")
LABELS = {"vdls": "VDLS", "vdls-fixed": "VDLS, TimeSeriesAdaptive off",
          "vdls-base": "VDLS, --baseline build", "vtk-gpu": "vtkGPU"}


def worker(args):
    import vtk
    import vdls
    from vdls import phantoms, scenes
    from vtkmodules.util import numpy_support

    kind, n, tname = args.worker.split(",")
    n = int(n)
    dtype = np.uint8 if tname == "uint8" else np.int16
    result = dict(mapper=kind, size=n, type=tname, steps=args.steps)
    arrays = []
    for s in range(args.steps):
        a = numpy_support.numpy_to_vtk(
            load_volume(cached_volume(args.cache, n, dtype, s), n, dtype).ravel(), deep=True)
        a.SetName("scalars")
        arrays.append(a)
    image = phantoms.to_image(load_volume(cached_volume(args.cache, n, dtype, 0), n, dtype))
    image.GetPointData().SetScalars(arrays[0])

    prop = scenes.make_property(image, "composite", shade=True)
    window, renderer = offscreen_window()
    if kind.startswith("vdls"):
        mapper = vdls.vtkVDLSVolumeMapper()
        if kind == "vdls-fixed":
            mapper.SetTimeSeriesAdaptive(False)
    else:
        mapper = vtk.vtkGPUVolumeRayCastMapper()
    adaptive = kind.startswith("vdls") and hasattr(mapper, "GetTimeSeriesPlaybackLastRender")
    volume = vtk.vtkVolume()
    volume.SetProperty(prop)

    def frame():
        t = time.perf_counter()
        window.Render()
        window.WaitForCompletion()
        return time.perf_counter() - t

    result["first_frame_s"] = first_frame(window, renderer, mapper, volume, image)

    times, light = [], 0
    for s in range(1, args.steps):
        image.GetPointData().SetScalars(arrays[s])
        image.Modified()
        times.append(frame())
        if adaptive:
            light += mapper.GetTimeSeriesPlaybackLastRender()
        log(f"  {kind} {n}^3 {tname} step {s}: {times[-1]:.3f} s")
    result["step_times_s"] = times
    result["playback_fps"] = len(times) / sum(times)
    result["step_frame_s"] = statistics.median(times)
    if adaptive:
        result["light_frames"] = light
    if kind.startswith("vdls"):
        result["region_scans_playback"] = mapper.GetNumberOfRegionScans()
    still = [frame() for _ in range(args.still)]
    result["still_times_s"] = still
    result["steady_frame_s"] = statistics.median(still[-3:])
    if kind.startswith("vdls"):
        result["region_scans"] = mapper.GetNumberOfRegionScans()
        result["boxes_steady"] = mapper.GetNumberOfProxyBoxesLastRender()
    image.GetPointData().SetScalars(arrays[0])
    image.Modified()
    result["single_step_s"] = frame()
    with open(args.json_out, "w") as f:
        json.dump(result, f)
    window.Finalize()
    return 0


def run_worker(kind, n, tname, args):
    out = os.path.join(args.cache, f"timeseries_result_{kind}_{n}_{tname}.json")
    if os.path.exists(out):
        os.remove(out)
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", f"{kind},{n},{tname}",
           "--json-out", out, "--cache", args.cache, "--steps", str(args.steps),
           "--still", str(args.still)]
    env = dict(os.environ)
    if kind == "vdls-base":
        env["PYTHONPATH"] = os.pathsep.join([args.baseline, os.path.join(HERE, "..", "Python")])
    log(f"{LABELS[kind]} {n}^3 {tname}: {args.steps} steps ...")
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, timeout=args.timeout, env=env)
        status = "ok" if proc.returncode == 0 else f"failed (exit {proc.returncode})"
    except subprocess.TimeoutExpired:
        status = f"timeout ({args.timeout:.0f} s)"
    result = dict(mapper=kind, size=n, type=tname)
    if os.path.exists(out):
        with open(out) as f:
            result.update(json.load(f))
    result["status"] = status
    result["wall_s"] = time.perf_counter() - t0
    log(f"{LABELS[kind]} {n}^3 {tname}: {status} in {result['wall_s']:.0f} s; playback "
        f"{result.get('playback_fps', float('nan')):.3f} fps")
    return result


def fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}g}"


def make_report(results, args, wall, renderer):
    lines = [f"# Time series: {args.steps} steps, one frame a step\n",
             f"{SIZE}x{SIZE} offscreen window, shaded composite, CT transfer functions, each "
             f"mapper with its defaults, one process per run; renderer: {renderer}; wall time "
             f"{wall / 60:.1f} min.\n",
             "| volume | mapper | playback fps | step frame s | first frame s | steady frame s | "
             "single step s | frames drawn light | region passes (playback / all) |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    by = {(r["mapper"], r["size"], r["type"]): r for r in results}
    for n in sorted({r["size"] for r in results}):
        for t in ("uint8", "int16"):
            rows = [by[(m, n, t)] for m in MAPPERS if (m, n, t) in by]
            if not rows:
                continue
            for r in rows:
                ok = r["status"] == "ok"
                scans = (f"{r['region_scans_playback']} / {r['region_scans']}"
                         if "region_scans" in r else "-")
                lines.append(
                    f"| {n}^3 {t} | {LABELS[r['mapper']]} | "
                    f"{fmt(r.get('playback_fps')) if ok else r['status']} | "
                    f"{fmt(r.get('step_frame_s'))} | {fmt(r.get('first_frame_s'))} | "
                    f"{fmt(r.get('steady_frame_s'))} | {fmt(r.get('single_step_s'))} | "
                    f"{r.get('light_frames', '-')} | {scans} |")
            vd, vt = by.get(("vdls", n, t)), by.get(("vtk-gpu", n, t))
            if vd and vt and vd["status"] == vt["status"] == "ok":
                lines.append(
                    f"| {n}^3 {t} | **ratio VDLS / vtkGPU** | "
                    f"**{vd['playback_fps'] / vt['playback_fps']:.2f}x** | "
                    f"{vd['step_frame_s'] / vt['step_frame_s']:.2f}x | "
                    f"{vd['first_frame_s'] / vt['first_frame_s']:.2f}x | "
                    f"{vd['steady_frame_s'] / vt['steady_frame_s']:.2f}x | "
                    f"{vd['single_step_s'] / vt['single_step_s']:.2f}x | | |")
            vb = by.get(("vdls-base", n, t))
            if vd and vb and vd["status"] == vb["status"] == "ok":
                lines.append(
                    f"| {n}^3 {t} | **ratio VDLS / baseline build** | "
                    f"**{vd['playback_fps'] / vb['playback_fps']:.2f}x** | "
                    f"{vd['step_frame_s'] / vb['step_frame_s']:.2f}x | "
                    f"{vd['first_frame_s'] / vb['first_frame_s']:.2f}x | "
                    f"{vd['steady_frame_s'] / vb['steady_frame_s']:.2f}x | "
                    f"{vd['single_step_s'] / vb['single_step_s']:.2f}x | | |")
    lines.append("")
    lines.append("Playback fps: steps 1 .. %d, one frame each (step 0 is the first frame). "
                 "Steady frame: the median of the last 3 of %d frames of the last step after the "
                 "playback; single step: then one new step, a single edit of still data. "
                 "Frame times in seconds; ratios of fps (higher is better for VDLS) "
                 "and of seconds (lower is better). Each mapper's best of %d rounds (by "
                 "playback fps)." % (args.steps - 1, args.still, max(1, args.repeat)))
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--still", type=int, default=6, help="frames after the playback")
    parser.add_argument("--types", default="uint8,int16")
    parser.add_argument("--mappers", default="vdls,vdls-fixed,vtk-gpu")
    parser.add_argument("--baseline", help="another build's lib/python3/dist-packages: adds "
                        "vdls-base, VDLS with its defaults from that build")
    parser.add_argument("--repeat", type=int, default=2, help="rounds (the best is shown)")
    parser.add_argument("--quick", action="store_true", help="128^3, 10 steps")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per worker")
    parser.add_argument("--cache", default=os.path.join("/tmp", "vdls-bench-scale"))
    parser.add_argument("--output-dir", default=os.path.join(HERE, "results"))
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--json-out", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        return worker(args)
    if args.quick:
        args.size, args.steps = 128, 10
    args.steps = max(2, args.steps)
    types = [t for t in args.types.split(",") if t]
    mappers = [m for m in args.mappers.split(",") if m]
    if args.baseline and "vdls-base" not in mappers:
        mappers.insert(mappers.index("vtk-gpu") if "vtk-gpu" in mappers else len(mappers),
                       "vdls-base")
    for t in types:
        for s in range(args.steps):
            cached_volume(args.cache, args.size, np.uint8 if t == "uint8" else np.int16, s)
    from BenchMappers import gl_renderer_string
    renderer = gl_renderer_string()
    t_start = time.perf_counter()
    rounds = [run_worker(m, args.size, t, args)
              for t in types for _ in range(max(1, args.repeat)) for m in mappers]
    results = []
    for t in types:
        for m in mappers:
            runs = [r for r in rounds if r["mapper"] == m and r["type"] == t]
            ok = [r for r in runs if r["status"] == "ok"]
            best = max(ok, key=lambda r: r["playback_fps"]) if ok else runs[-1]
            results.append(dict(best, rounds=len(runs)))
    report = make_report(results, args, time.perf_counter() - t_start, renderer)
    os.makedirs(args.output_dir, exist_ok=True)
    suffix = "_quick" if args.quick else ""
    with open(os.path.join(args.output_dir, f"timeseries{suffix}.md"), "w") as f:
        f.write(report)
    with open(os.path.join(args.output_dir, f"timeseries{suffix}.json"), "w") as f:
        json.dump(dict(results=results, rounds=rounds, renderer=renderer, window=SIZE,
                       steps=args.steps,
                       wall_s=time.perf_counter() - t_start), f, indent=1)
    sys.stdout.write(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
