# SPDX-License-Identifier: BSD-3-Clause
"""Speed against accuracy: sweeps every knob of vtkVDLSVolumeMapper that buys speed and
records, for each setting, the frame time and the error against a converged CPU reference
(Testing/Python/vdls_reference.py, float64), beside vtkGPUVolumeRayCastMapper's
sample-distance curve. Writes a markdown table and a Pareto plot (time vs error).

    PYTHONPATH=build/lib/python3/dist-packages:Testing/Python \\
      scripts/xvfb.sh /usr/bin/python3 Testing/Benchmarks/TradeOffStudy.py [--quick]

Times are medians of a few frames on a shared machine: compare them within one run.

It also shows what the interactive reduction (AutoAdjustSampleDistances on, the default)
picks when the render window's DesiredUpdateRate gives the volume half and a fifth of its
full-quality frame time (the auto mode's full quality: the volume's spacing, 1 voxel, and
image sample distance 1), for VDLS and for vtkGPUVolumeRayCastMapper, at the study's camera:
the chosen image sample distance and sample distance, the settled frame time and the PSNR
against the same reference ("AutoAdjust" rows; stars on the plot). ``--interactive-only``
runs just that part (and the default row the times are relative to) and writes
``tradeoff_interactive.md``, leaving tradeoff.md and tradeoff.png alone.

``--preintegration`` runs the pre-integration study instead (PreIntegration off and on,
beside vtkGPUVolumeRayCastMapper, over the sample distance): three transfer functions
(a smooth ramp, a sharp opacity spike, a narrow band of colour) on three volumes (the CT
phantom, Marschner-Lobb, Gaussian blobs), shaded, each against the float64 reference: the
exact integral of piecewise-linear segments an eighth of a voxel long (``--reference
points``: fine point sampling, which misses the sharp spike between samples; the
convergence column says how far either is from itself at twice the distance). Writes
``tradeoff_preintegration.md``/``.png``/``.json``.

``--target`` runs the accuracy-target study instead: SetTargetError at 25-40 dB on the
pre-integration study's scenes (the model's calibration) and on scenes that did not
calibrate it (Testing/Python/vdls_target_scenes.py), the model's estimate against the
measured PSNR, and the chosen setting's time. Writes ``tradeoff_target.md``/``.png``/``.json``.
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np
import vtk

import vdls
import vdls_reference
import vdls_testing as t
from vdls import phantoms, pictures, scenes


def progress(msg):
    sys.stderr.write("\r\x1b[K" + msg)
    sys.stderr.flush()


def defaults_text(mapper, sweeps):
    """The swept knobs' default values, as the mapper reports them."""
    return ", ".join("%s %s" % (knob, getattr(mapper, "Get" + knob)())
                     for knob, _ in sweeps if knob != "SampleDistance")


def frame_time(window, frames):
    window.Render()  # warm-up: uploads, shaders, regions
    # VDLS builds its space-leaping regions on a worker thread: drawn until it uses them (at
    # most 2 s), so that the worker does not share the cores with the timed frames.
    mapper = window.GetRenderers().GetFirstRenderer().GetVolumes().GetLastProp().GetMapper()
    if hasattr(mapper, "GetHullLastRender") and mapper.GetSpaceLeaping():
        deadline = time.perf_counter() + 2.0
        while (mapper.GetHullLastRender() != mapper.HULL_REGIONS and
               time.perf_counter() < deadline):
            window.Modified()
            window.Render()
    times = []
    for _ in range(frames):
        t0 = time.perf_counter()
        window.Modified()
        window.Render()
        window.WaitForCompletion()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def measure(mapper, image, reference, size, frames, **scene_kw):
    window, renderer, volume = scenes.make_scene(mapper, image, size=size, **scene_kw)
    seconds = frame_time(window, frames)
    picture = t.to_numpy(t.capture(window))
    err = np.abs(picture - reference)
    return seconds, vdls_reference.psnr(picture, reference), err.reshape(-1, 3).max(axis=0)


STILL_RATE = 0.0001  # VTK's StillUpdateRate
BUDGETS = (0.5, 0.2)  # fractions of the auto mapper's full-quality frame time
SETTLE_FRAMES = 8     # frames at the budget before the timed ones


def auto_reduction(mapper, image, reference, size, frames, fraction):
    """What AutoAdjustSampleDistances picks for a budget of `fraction` of the mapper's own
    full-quality (still) frame time, at the study's camera. Returns (full seconds, budget
    seconds, settled seconds, PSNR, worst error, chosen ISD, chosen SD, picks over the
    settled frames)."""
    import BenchInteraction  # beside this script: VTK's sample distance from its shader
    mapper.SetAutoAdjustSampleDistances(1)
    window, renderer, volume = scenes.make_scene(mapper, image, size=size)
    reader = None if hasattr(mapper, "GetSampleDistanceLastRender") else \
        BenchInteraction.UniformReader(mapper, window)

    def timed():
        t0 = time.perf_counter()
        window.Modified()
        window.Render()
        window.WaitForCompletion()
        return time.perf_counter() - t0

    def picked():
        if reader is None:
            return (mapper.GetImageSampleDistanceLastRender(),
                    mapper.GetSampleDistanceLastRender())
        return (1.0, reader.read())

    window.SetDesiredUpdateRate(STILL_RATE)
    window.Render()  # warm-up
    full = statistics.median(timed() for _ in range(max(frames, 3)))
    budget = fraction * full
    window.SetDesiredUpdateRate(1.0 / budget)  # one prop: it gets all of it
    for _ in range(SETTLE_FRAMES):
        timed()
    times, picks = [], []
    for _ in range(max(frames, 3)):
        times.append(timed())
        picks.append(picked())
    # The last timed frame's picture, without rendering again, and what it was drawn with.
    picture = pictures.grab(window)
    isd, sd = picks[-1]
    err = np.abs(picture - reference)
    return (full, budget, statistics.median(times), vdls_reference.psnr(picture, reference),
            err.reshape(-1, 3).max(axis=0), isd, sd, sorted(set(picks)))


def auto_rows(image, reference, size, frames, base_seconds):
    """The "AutoAdjust" rows: (mapper, knob, value text, seconds, PSNR, worst) plus a list
    of details for the section under the table."""
    rows, details = [], []
    for name, make in (("VDLS", vdls.vtkVDLSVolumeMapper),
                       ("VTK GPU", vtk.vtkGPUVolumeRayCastMapper)):
        for fraction in BUDGETS:
            progress("%s AutoAdjust budget %g x full" % (name, fraction))
            m = make()
            if name == "VTK GPU":
                m.UseJitteringOff()
            full, budget, s, q, worst, isd, sd, picks = auto_reduction(
                m, image, reference, size, frames, fraction)
            rows.append((name, "AutoAdjust", "%g x full: ISD %g, SD %g (last frame)" % (
                fraction, isd, sd),
                         s, q, worst))
            details.append("| %s | %g | %.4f | %.4f | %s | %.2f | %.2f | %.2f |" % (
                name, fraction, full, budget,
                ", ".join("%g / %g" % p for p in picks), s / full, s / base_seconds, q))
    return rows, details


def auto_section(details, in_study=True):
    return "\n".join([
        "## What the interactive reduction picks",
        "",
        "AutoAdjustSampleDistances on (the default), the study's camera and reference: the "
        "render window's DesiredUpdateRate set to give the volume %s of the mapper's own "
        "full-quality frame time (DesiredUpdateRate %g; the auto mode's full quality is "
        "the volume spacing, 1 voxel, at image sample distance 1), %d frames to settle, "
        "then the median of the timed frames; PSNR of the last timed frame. ISD / SD: "
        "image sample distance (pixels) / sample distance (voxels) of the timed frames (VTK's read back from its shader; "
        "it keeps ISD 1).%s"
        % (" and ".join("%g" % f for f in BUDGETS), STILL_RATE, SETTLE_FRAMES,
           " Also in the table above as the AutoAdjust rows and as stars on tradeoff.png."
           if in_study else " Time / full is the robust column (each mapper against its "
           "own still frame of the same run)."),
        "",
        "| mapper | budget (x full) | full frame s | budget s | ISD / SD picked | "
        "time / full | time (rel. to default VDLS) | PSNR dB |",
        "|---|---:|---:|---:|---|---:|---:|---:|"] + details) + "\n"


def interactive_only(args, image, reference):
    def base_mapper():
        m = vdls.vtkVDLSVolumeMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(0.5)
        return m
    base_s, base_q, _ = measure(base_mapper(), image, reference, args.size, args.frames)
    _, details = auto_rows(image, reference, args.size, args.frames, base_s)
    progress("done\n")
    text = "\n".join([
        "# Speed against accuracy: the interactive reduction only", "",
        "CT-like phantom %d^3, %dx%d, shaded composite; reference: CPU float64 at %.4g voxel. "
        "Default VDLS frame (SampleDistance 0.5, AutoAdjustSampleDistances off): %.4f s, "
        "%.2f dB." % (args.shape, args.size, args.size, args.reference_distance, base_s,
                      base_q), ""]) + "\n" + auto_section(details, in_study=False)
    print(text)
    with open(os.path.join(args.output_dir, "tradeoff_interactive.md"), "w") as f:
        f.write(text)
    return 0


PRE_TFS = ("smooth ramp", "sharp spike", "narrow band")
PRE_VOLUMES = ("CT phantom", "Marschner-Lobb", "blobs")


def sharp_reference(renderer, volume, args):
    """The pre-integration and target studies' reference: their sharp functions (a spike 2 %
    of the range wide) are missed by point sampling between samples even at 1/16 voxel (the
    CT phantom's spike: 37 dB against itself at 1/32), so the reference there is the exact
    integral of piecewise-linear segments 1/8 voxel long (vdls_reference.render_segments;
    62.7 dB against itself at 1/16 on that scene). Returns (image, PSNR against itself at
    twice the distance, seconds)."""
    t0 = time.perf_counter()
    if args.reference == "points":
        image = vdls_reference.render(renderer, volume, sample_distance=args.reference_distance)
        seconds = time.perf_counter() - t0
        coarse = vdls_reference.render(renderer, volume,
                                       sample_distance=2 * args.reference_distance)
    else:
        image = vdls_reference.render_segments(renderer, volume, args.segment_distance)
        seconds = time.perf_counter() - t0
        coarse = vdls_reference.render_segments(renderer, volume, 2 * args.segment_distance)
    return image, vdls_reference.psnr(coarse, image), seconds


def reference_text(args):
    if args.reference == "points":
        return "point sampling at %.4g voxel" % args.reference_distance
    return ("the exact integral of piecewise-linear segments %.4g voxel long"
            % args.segment_distance)


def pre_volume(kind, n):
    if kind == "CT phantom":
        return phantoms.ct_head((n,) * 3)
    if kind == "Marschner-Lobb":
        return phantoms.to_image(phantoms.marschner_lobb_array(n))
    return phantoms.to_image(phantoms.blobs_array(n))


def set_transfer_function(volume, image, kind):
    """The study's functions, over the normalised value of the data range."""
    lo, hi = image.GetPointData().GetScalars().GetRange()
    at = lambda u: lo + u * (hi - lo)
    color = vtk.vtkColorTransferFunction()
    opacity = vtk.vtkPiecewiseFunction()
    if kind == "smooth ramp":
        opacity.AddPoint(at(0.0), 0.0)
        opacity.AddPoint(at(0.25), 0.0)
        opacity.AddPoint(at(1.0), 0.35)
        color.AddRGBPoint(at(0.0), 0.9, 0.5, 0.3)
        color.AddRGBPoint(at(1.0), 1.0, 1.0, 0.9)
    elif kind == "sharp spike":
        opacity.AddPoint(at(0.0), 0.0)
        opacity.AddPoint(at(0.49), 0.0)
        opacity.AddPoint(at(0.50), 0.95)
        opacity.AddPoint(at(0.51), 0.0)
        opacity.AddPoint(at(1.0), 0.0)
        color.AddRGBPoint(at(0.0), 1.0, 0.95, 0.85)
        color.AddRGBPoint(at(1.0), 1.0, 0.95, 0.85)
    else:  # a narrow band of colour: red, green, blue over 4% of the range
        opacity.AddPoint(at(0.0), 0.0)
        opacity.AddPoint(at(0.47), 0.0)
        opacity.AddPoint(at(0.48), 0.5)
        opacity.AddPoint(at(0.52), 0.5)
        opacity.AddPoint(at(0.53), 0.0)
        opacity.AddPoint(at(1.0), 0.0)
        color.AddRGBPoint(at(0.0), 1.0, 0.1, 0.1)
        color.AddRGBPoint(at(0.48), 1.0, 0.1, 0.1)
        color.AddRGBPoint(at(0.50), 0.1, 1.0, 0.1)
        color.AddRGBPoint(at(0.52), 0.1, 0.2, 1.0)
        color.AddRGBPoint(at(1.0), 0.1, 0.2, 1.0)
    prop = volume.GetProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)


def pre_measure(mapper, image, tf, reference, size, frames):
    window, renderer, volume = scenes.make_scene(mapper, image, size=size)
    set_transfer_function(volume, image, tf)
    seconds = frame_time(window, frames)
    return seconds, vdls_reference.psnr(pictures.grab(window), reference)


def preintegration_study(args):
    vdls_distances = [0.5, 1.0, 2.0, 4.0] if args.quick else [0.25, 0.5, 1.0, 2.0, 4.0]
    vtk_distances = [0.5, 1.0] if args.quick else [0.25, 0.5, 1.0, 2.0]
    rows = []  # (volume, tf, mapper, sample distance, seconds, PSNR)
    segments = {}  # (volume, tf, sample distance): pre-integrated VDLS vs exact segments, dB
    notes = []
    total = len(PRE_VOLUMES) * len(PRE_TFS)
    done = 0
    for vol_kind in PRE_VOLUMES:
        image = pre_volume(vol_kind, args.shape)
        for tf in PRE_TFS:
            done += 1
            progress("[%d/%d] %s, %s: reference" % (done, total, vol_kind, tf))
            win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), image, size=args.size)
            set_transfer_function(vol, image, tf)
            win.Render()
            reference, conv, ref_seconds = sharp_reference(ren, vol, args)
            notes.append((vol_kind, tf, ref_seconds, conv))
            for pre in (0, 1):
                for d in vdls_distances:
                    progress("[%d/%d] %s, %s: VDLS PreIntegration %d, %g" % (
                        done, total, vol_kind, tf, pre, d))
                    m = vdls.vtkVDLSVolumeMapper()
                    m.SetAutoAdjustSampleDistances(0)
                    m.SetSampleDistance(d)
                    m.SetPreIntegration(pre)
                    s, q = pre_measure(m, image, tf, reference, args.size, args.frames)
                    rows.append((vol_kind, tf, "VDLS pre-integrated" if pre else "VDLS", d, s, q))
                    if pre:
                        # The implementation against its own model: the reference's exact
                        # integral of the piecewise-linear segments at this distance.
                        w2, r2, v2 = scenes.make_scene(m, image, size=args.size)
                        set_transfer_function(v2, image, tf)
                        w2.Render()
                        segments[(vol_kind, tf, d)] = vdls_reference.psnr(
                            pictures.grab(w2), vdls_reference.render_segments(r2, v2, d))
            for d in vtk_distances:
                progress("[%d/%d] %s, %s: VTK GPU %g" % (done, total, vol_kind, tf, d))
                m = vtk.vtkGPUVolumeRayCastMapper()
                m.SetAutoAdjustSampleDistances(0)
                m.SetSampleDistance(d)
                s, q = pre_measure(m, image, tf, reference, args.size, args.frames)
                rows.append((vol_kind, tf, "VTK GPU", d, s, q))
    # The table build: a transfer-function edit, PreIntegration off and on.
    image = pre_volume("CT phantom", args.shape)
    edit = {}
    for pre in (0, 1):
        m = vdls.vtkVDLSVolumeMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(0.5)
        m.SetPreIntegration(pre)
        window, renderer, volume = scenes.make_scene(m, image, size=args.size)
        set_transfer_function(volume, image, "sharp spike")
        window.Render()
        times = []
        for k in range(3):
            volume.GetProperty().GetScalarOpacity().AddPoint(1e9 + k, 0.0)  # outside the data
            t0 = time.perf_counter()
            window.Render()
            window.WaitForCompletion()
            times.append(time.perf_counter() - t0)
        edit[pre] = statistics.median(times)
    progress("done\n")

    def find(vol_kind, tf, mapper, d):
        for r in rows:
            if r[:4] == (vol_kind, tf, mapper, d):
                return r
        return None

    base_d = 0.5
    lines = ["# Speed against accuracy: pre-integrated classification", "",
             "%d^3 volumes, %dx%d, shaded composite, the transfer functions over the data "
             "range (TradeOffStudy.py --preintegration%s). Reference: the CPU float64 "
             "renderer, %s (\"ref. conv.\": its PSNR against itself at twice that "
             "distance). Time "
             "relative to VDLS without pre-integration at %g voxel on the same scene. A "
             "transfer-function edit (which rebuilds the tables) takes %.3f s without "
             "pre-integration and %.3f s with it (the 256 x 256 segment table)."
             % (args.shape, args.size, args.size, " --quick" if args.quick else "",
                reference_text(args), base_d, edit[0], edit[1]), "",
             "| volume | transfer function | ref. conv. dB | mapper | sample distance | "
             "time (rel.) | PSNR dB | pre-integrated: PSNR vs exact segments dB |",
             "|---|---|---:|---|---:|---:|---:|---:|"]
    conv = {(n[0], n[1]): n[3] for n in notes}
    for r in rows:
        base = find(r[0], r[1], "VDLS", base_d)
        seg = segments.get((r[0], r[1], r[3])) if r[2] == "VDLS pre-integrated" else None
        lines.append("| %s | %s | %.1f | %s | %g | %.2f | %.2f | %s |" % (
            r[0], r[1], conv[(r[0], r[1])], r[2], r[3], r[4] / base[4], r[5],
            "%.1f" % seg if seg is not None else ""))
    # The checks.
    lines += ["", "## Checks", "",
              "| volume | transfer function | check | value |", "|---|---|---|---|"]
    for vol_kind in PRE_VOLUMES:
        for tf in PRE_TFS:
            for d in (0.5, 1.0):
                pre4 = find(vol_kind, tf, "VDLS pre-integrated", 4 * d)
                vtk1 = find(vol_kind, tf, "VTK GPU", d)
                if pre4 and vtk1:
                    lines.append("| %s | %s | pre-integrated at %g vs VTK at %g: PSNR | "
                                 "%.2f vs %.2f dB (%+.2f) |" % (
                                     vol_kind, tf, 4 * d, d, pre4[5], vtk1[5],
                                     pre4[5] - vtk1[5]))
            for d in vdls_distances:
                on = find(vol_kind, tf, "VDLS pre-integrated", d)
                off = find(vol_kind, tf, "VDLS", d)
                lines.append("| %s | %s | on vs off at %g: PSNR, time | %+.2f dB, %.2fx |" % (
                    vol_kind, tf, d, on[5] - off[5], on[4] / off[4]))
    # Every error level VTK's mapper reaches: the fastest VDLS setting (either mode, any
    # sample distance) at least as accurate, and its time over VTK's.
    lines += ["", "## VTK's error levels: VDLS's fastest setting that reaches each", "",
              "| volume | transfer function | VTK GPU at | VTK PSNR dB | VDLS setting | VDLS PSNR dB "
              "| time VDLS / VTK |", "|---|---|---:|---:|---|---:|---:|"]
    for r in rows:
        if r[2] != "VTK GPU":
            continue
        reach = [q for q in rows if q[0] == r[0] and q[1] == r[1] and q[2] != "VTK GPU" and
                 q[5] >= r[5]]
        if not reach:
            lines.append("| %s | %s | %g | %.2f | none reaches it | | |" % (r[0], r[1], r[3], r[5]))
            continue
        best = min(reach, key=lambda q: q[4])
        lines.append("| %s | %s | %g | %.2f | %s at %g | %.2f | %.3f |" % (
            r[0], r[1], r[3], r[5], best[2], best[3], best[5], best[4] / r[4]))
    text = "\n".join(lines) + "\n"
    print(text)
    with open(os.path.join(args.output_dir, "tradeoff_preintegration.md"), "w") as f:
        f.write(text)
    import json
    with open(os.path.join(args.output_dir, "tradeoff_preintegration.json"), "w") as f:
        json.dump({"rows": rows, "reference": notes, "edit_seconds": edit,
                   "segments": [list(k) + [v] for k, v in segments.items()],
                   "shape": args.shape, "size": args.size}, f, indent=1)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(PRE_VOLUMES), len(PRE_TFS), figsize=(12, 10), squeeze=False)
    styles = {"VDLS": "b-o", "VDLS pre-integrated": "r-s", "VTK GPU": "k--o"}
    for i, vol_kind in enumerate(PRE_VOLUMES):
        for j, tf in enumerate(PRE_TFS):
            ax = axes[i][j]
            base = find(vol_kind, tf, "VDLS", base_d)
            for mapper, style in styles.items():
                pts = [(r[4] / base[4], r[5], r[3]) for r in rows
                       if r[0] == vol_kind and r[1] == tf and r[2] == mapper]
                ax.plot([x for x, _, _ in pts], [y for _, y, _ in pts], style, label=mapper,
                        alpha=0.85)
                for x, y, v in pts:
                    ax.annotate("%g" % v, (x, y), fontsize=6, xytext=(3, 3),
                                textcoords="offset points")
            ax.set_xscale("log")
            ax.set_title("%s, %s" % (vol_kind, tf), fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            if i == len(PRE_VOLUMES) - 1:
                ax.set_xlabel("time rel. to VDLS at %g voxel (log)" % base_d, fontsize=8)
            if j == 0:
                ax.set_ylabel("PSNR vs float64 reference (dB)", fontsize=8)
            if i == 0 and j == 0:
                ax.legend(fontsize=7, loc="lower right")
    fig.suptitle("Pre-integrated classification: speed against accuracy "
                 "(labels: sample distance, voxels)")
    fig.tight_layout()
    path = os.path.join(args.output_dir, "tradeoff_preintegration.png")
    fig.savefig(path, dpi=100)
    print("wrote", path)
    return 0


TARGETS = (25.0, 30.0, 35.0, 40.0)


def target_study(args):
    """SetTargetError: the model's estimate and the measured PSNR of what it chose, for each
    target, on the pre-integration study's scenes (which calibrated the model: its error
    floor) and on scenes that did not (vdls_target_scenes); the chosen setting's time
    relative to VDLS at 1 voxel without pre-integration."""
    import vdls_target_scenes
    cases = []  # (set, name, image, colour, opacity, view)
    for vol_kind in PRE_VOLUMES:
        image = pre_volume(vol_kind, args.shape)
        for tf in PRE_TFS:
            cases.append(("calibration", "%s, %s" % (vol_kind, tf), image, tf, None, {}))
    for name, make in vdls_target_scenes.SCENES:
        image, color, opacity, view = make()
        cases.append(("validation", name, image, color, opacity, view))

    def scene(case, mapper):
        _, _, image, tf, opacity, view = case
        window, renderer, volume = scenes.make_scene(mapper, image, size=args.size, **view)
        if opacity is None:
            set_transfer_function(volume, image, tf)
        else:
            volume.GetProperty().SetColor(tf)
            volume.GetProperty().SetScalarOpacity(opacity)
        return window, renderer, volume

    rows = []
    for i, case in enumerate(cases):
        progress("[%d/%d] %s: reference" % (i + 1, len(cases), case[1]))
        win, ren, vol = scene(case, vdls.vtkVDLSVolumeMapper())
        win.Render()
        reference = sharp_reference(ren, vol, args)[0]
        m = vdls.vtkVDLSVolumeMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(1.0)
        window, _, _ = scene(case, m)
        base = frame_time(window, args.frames)
        for target in TARGETS:
            progress("[%d/%d] %s: target %g dB" % (i + 1, len(cases), case[1], target))
            m = vdls.vtkVDLSVolumeMapper()
            m.SetAutoAdjustSampleDistances(0)
            m.SetTargetError(target)
            window, _, _ = scene(case, m)
            t0 = time.perf_counter()
            window.Render()
            choose = time.perf_counter() - t0
            seconds = frame_time(window, args.frames)
            measured = vdls_reference.psnr(pictures.grab(window), reference)
            rows.append(dict(set=case[0], scene=case[1], target=target,
                             estimate=m.GetEstimatedErrorLastRender(), measured=measured,
                             distance=m.GetSampleDistanceLastRender(),
                             pre=bool(m.GetPreIntegrationLastRender()),
                             time=seconds / base, first=choose))
    progress("done\n")

    def summary(which):
        sel = [r for r in rows if r["set"] == which]
        err = [r["estimate"] - r["measured"] for r in sel]
        # Within 3 dB of the target, where a coarser setting was possible (the model's
        # coarsest, 64 voxels, can still be above a low target).
        free = [r for r in sel if r["distance"] < 63.9]
        hit = sum(abs(r["measured"] - r["target"]) <= 3.0 for r in free)
        return (len(sel), float(np.mean(err)), float(np.sqrt(np.mean(np.square(err)))),
                float(np.max(np.abs(err))), hit, len(free))

    lines = ["# Speed against accuracy: the accuracy target", "",
             "`SetTargetError(dB)`, %dx%d, shaded composite (TradeOffStudy.py --target%s). "
             "Measured: PSNR against the float64 reference, %s. Time: the chosen "
             "setting's frame relative to VDLS at 1 voxel without pre-integration; first "
             "frame: the render that chooses (the model's CPU rays included). Calibration: "
             "the pre-integration study's scenes (%d^3), which set the model's one constant "
             "(its error floor, 46 dB); validation: scenes that did not (wavelet, shell, CT "
             "preset; vdls_target_scenes.py)." % (
                 args.size, args.size, " --quick" if args.quick else "",
                 reference_text(args), args.shape), "",
             "| set | estimate - measured: mean dB | RMS dB | worst dB | measured within 3 dB "
             "of the target |", "|---|---:|---:|---:|---:|"]
    for which in ("calibration", "validation"):
        n, mean, rms, worst, hit, free = summary(which)
        lines.append("| %s (%d runs) | %+.2f | %.2f | %.2f | %d of %d (%d more at the coarsest "
                     "setting, above the target) |" % (which, n, mean, rms, worst, hit, free,
                                                      n - free))
    lines += ["", "| set | scene | target dB | estimate dB | measured dB | sample distance | "
              "pre-integration | time (rel.) | first frame s |",
              "|---|---|---:|---:|---:|---:|---|---:|---:|"]
    for r in rows:
        lines.append("| %s | %s | %g | %.1f | %.1f | %.3g | %s | %.2f | %.2f |" % (
            r["set"], r["scene"], r["target"], r["estimate"], r["measured"], r["distance"],
            "on" if r["pre"] else "off", r["time"], r["first"]))
    text = "\n".join(lines) + "\n"
    print(text)
    with open(os.path.join(args.output_dir, "tradeoff_target.md"), "w") as f:
        f.write(text)
    import json
    with open(os.path.join(args.output_dir, "tradeoff_target.json"), "w") as f:
        json.dump(rows, f, indent=1)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for which, marker in (("calibration", "o"), ("validation", "s")):
        sel = [r for r in rows if r["set"] == which]
        axes[0].scatter([r["estimate"] for r in sel], [r["measured"] for r in sel],
                        marker=marker, label=which, alpha=0.8)
        axes[1].scatter([r["target"] + (0.3 if which == "validation" else -0.3) for r in sel],
                        [r["measured"] for r in sel], marker=marker, label=which, alpha=0.8)
    for ax, xlabel in ((axes[0], "estimated PSNR (GetEstimatedErrorLastRender), dB"),
                       (axes[1], "target (SetTargetError), dB")):
        lo, hi = 20, 50
        ax.plot([lo, hi], [lo, hi], "k-", lw=1)
        ax.fill_between([lo, hi], [lo - 3, hi - 3], [lo + 3, hi + 3], color="0.85", zorder=0,
                        label="within 3 dB")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("measured PSNR vs float64 reference, dB")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    axes[0].set_title("the model against the measurement")
    axes[1].set_title("what the target gives")
    fig.tight_layout()
    path = os.path.join(args.output_dir, "tradeoff_target.png")
    fig.savefig(path, dpi=100)
    print("wrote", path)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--shape", type=int, default=64)
    p.add_argument("--size", type=int, default=160)
    p.add_argument("--frames", type=int, default=3)
    p.add_argument("--reference-distance", type=float, default=0.0625,
                   help="reference sample distance in voxels (point sampling)")
    p.add_argument("--reference", choices=("segments", "points"), default="segments",
                   help="the --preintegration and --target studies' reference: exact "
                        "piecewise-linear segments (default) or point sampling")
    p.add_argument("--segment-distance", type=float, default=0.125,
                   help="the segment reference's segment length in voxels")
    p.add_argument("--output-dir", default=os.path.join(os.path.dirname(__file__), "results"))
    p.add_argument("--quick", action="store_true")
    p.add_argument("--interactive-only", action="store_true",
                   help="only what AutoAdjustSampleDistances picks for two budgets "
                        "(writes tradeoff_interactive.md)")
    p.add_argument("--preintegration", action="store_true",
                   help="the pre-integration study instead (writes tradeoff_preintegration.*)")
    p.add_argument("--target", action="store_true",
                   help="the accuracy-target study instead (writes tradeoff_target.*)")
    args = p.parse_args(argv)
    if args.quick:
        args.shape, args.size, args.frames = 48, 128, 2
    os.makedirs(args.output_dir, exist_ok=True)
    if args.preintegration:
        return preintegration_study(args)
    if args.target:
        return target_study(args)

    image = phantoms.ct_head((args.shape,) * 3)
    # The reference: same scene, the CPU renderer at a small sample distance.
    progress("reference...")
    win, ren, vol = scenes.make_scene(vdls.vtkVDLSVolumeMapper(), image, size=args.size)
    win.Render()
    t0 = time.perf_counter()
    reference = vdls_reference.render(ren, vol, sample_distance=args.reference_distance)
    ref_seconds = time.perf_counter() - t0
    coarse = vdls_reference.render(ren, vol, sample_distance=2 * args.reference_distance)
    ref_convergence = vdls_reference.psnr(coarse, reference)
    if args.interactive_only:
        return interactive_only(args, image, reference)

    def vdls_mapper(**settings):
        m = vdls.vtkVDLSVolumeMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(0.5)
        for k, v in settings.items():
            getattr(m, "Set" + k)(v)
        return m

    rows = []
    sweeps = [("SampleDistance", [0.125, 0.25, 0.5, 1.0, 2.0, 4.0]),
              ("LayersPerPass", [1, 8, 32, 128, 512]),
              ("BrickSize", [4, 8, 16, 32]),
              ("PrecomputedGradients", [0, 1]),
              ("CompactGradients", [0, 1]),
              ("QuadtreeLeafSize", [4, 8, 16, 32, 64]),
              ("QuadtreeMergeThreshold", [0, 4, 16, 64, 100000]),
              ("SpaceLeapingBoxBudget", [1, 8, 64, 512]),
              ("HalfFloatAccumulation", [0, 1]),
              ("ImageSampleDistance", [1.0, 1.5, 2.0, 4.0])]
    total = sum(len(v) for _, v in sweeps) + 6 + 1 + 2 * len(BUDGETS)
    done = 0
    for knob, values in sweeps:
        for value in values:
            done += 1
            progress("[%d/%d] VDLS %s = %s" % (done, total, knob, value))
            s, q, worst = measure(vdls_mapper(**{knob: value}), image, reference, args.size,
                                  args.frames)
            rows.append(("VDLS", knob, value, s, q, worst))
    done += 1
    progress("[%d/%d] VDLS without space leaping" % (done, total))
    s, q, worst = measure(vdls_mapper(SpaceLeaping=0), image, reference, args.size, args.frames)
    rows.append(("VDLS", "SpaceLeaping", 0, s, q, worst))
    for value in [0.125, 0.25, 0.5, 1.0, 2.0, 4.0]:
        done += 1
        progress("[%d/%d] VTK GPU SampleDistance = %s" % (done, total, value))
        m = vtk.vtkGPUVolumeRayCastMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(value)
        s, q, worst = measure(m, image, reference, args.size, args.frames)
        rows.append(("VTK GPU", "SampleDistance", value, s, q, worst))
    base = [r for r in rows if r[0] == "VDLS" and r[1] == "SampleDistance" and r[2] == 0.5][0]
    progress("[%d/%d] AutoAdjust budgets" % (done + 1, total))
    more, details = auto_rows(image, reference, args.size, args.frames, base[3])
    rows += more
    progress("done\n")
    lines = ["# Speed against accuracy", "",
             "CT-like phantom %d^3, %dx%d, shaded composite; reference: CPU float64 at %.4g "
             "voxel (%.1f s; it differs from the reference at twice that distance by %.1f dB "
             "PSNR, i.e. converged). Each knob is varied alone from the defaults "
             "(SampleDistance 0.5 voxel, %s). Time relative to that default VDLS frame "
             "(%.3f s here)."
             % (args.shape, args.size, args.size, args.reference_distance, ref_seconds,
                ref_convergence, defaults_text(vdls_mapper(), sweeps), base[3]), "",
             "| mapper | knob | value | time (rel.) | PSNR dB | max abs err R,G,B |",
             "|---|---|---|---|---|---|"]
    for m, knob, value, s, q, worst in rows:
        lines.append("| %s | %s | %s | %.2f | %.2f | %d, %d, %d |" % (
            m, knob, value, s / base[3], q, worst[0], worst[1], worst[2]))
    text = "\n".join(lines) + "\n\n" + auto_section(details)
    print(text)
    with open(os.path.join(args.output_dir, "tradeoff.md"), "w") as f:
        f.write(text)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 5.5))
    markers = {"SampleDistance": "o", "LayersPerPass": "s", "QuadtreeLeafSize": "^",
               "BrickSize": "h", "PrecomputedGradients": "p", "CompactGradients": "<",
               "QuadtreeMergeThreshold": "v", "SpaceLeapingBoxBudget": "D",
               "HalfFloatAccumulation": "P", "ImageSampleDistance": "X", "SpaceLeaping": "*"}
    for knob in markers:
        pts = [(r[3] / base[3], r[4], r[2]) for r in rows if r[0] == "VDLS" and r[1] == knob]
        if not pts:
            continue
        ax.plot([x for x, _, _ in pts], [y for _, y, _ in pts], markers[knob] + "-",
                label="VDLS " + knob, alpha=0.8)
    vtk_pts = [(r[3] / base[3], r[4], r[2]) for r in rows if r[0] == "VTK GPU"]
    ax.plot([x for x, _, _ in vtk_pts], [y for _, y, _ in vtk_pts], "k--o",
            label="vtkGPUVolumeRayCastMapper SampleDistance")
    for x, y, v in vtk_pts + [(r[3] / base[3], r[4], r[2]) for r in rows
                              if r[0] == "VDLS" and r[1] == "SampleDistance"]:
        ax.annotate(str(v), (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
    for name, style in (("VDLS", "r*"), ("VTK GPU", "k*")):
        pts = [(r[3] / base[3], r[4], r[2].split(":")[0]) for r in rows
               if r[0] == name and r[1] == "AutoAdjust"]
        ax.plot([x for x, _, _ in pts], [y for _, y, _ in pts], style, markersize=13,
                linestyle="none", label="%s AutoAdjust picks (budget x full)" % name)
        for x, y, v in pts:
            ax.annotate(v, (x, y), fontsize=7, xytext=(5, -9), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("frame time relative to default VDLS (log)")
    ax.set_ylabel("PSNR against the CPU reference (dB, higher is better)")
    ax.set_title("Speed against accuracy (%d^3 CT phantom, %dx%d)" % (
        args.shape, args.size, args.size))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    path = os.path.join(args.output_dir, "tradeoff.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
