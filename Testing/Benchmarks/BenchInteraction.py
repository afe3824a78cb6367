#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Interaction benchmark: frame time and error at rest and while interacting at 10 fps, VDLS
beside vtkOpenGLGPUVolumeRayCastMapper (issue #12).

A benchmark command, not a test. One generated volume (the CT-like phantom,
vdls.phantoms.ct_head_array, uint8; no data files, no network), one window per mapper
(512x512 by default), the same camera, transfer functions (vdls.scenes), shaded composite,
linear interpolation, AutoAdjustSampleDistances on (VTK's default) and image sample
distance 1 for both mappers:

* at rest: the render window's DesiredUpdateRate 0.0001 (VTK's StillUpdateRate), a few
  frames; median frame time, the picture. Checked against the same mapper with
  AutoAdjustSampleDistances off at the full setting (sample distance one voxel, as the auto
  mode's full quality; image sample distance 1): the still picture must be that picture.
* interacting: DesiredUpdateRate 10 (the renderer gives the volume 0.1 s), the camera turned
  by --step degrees of azimuth a frame, --warmup frames to let the reduction settle, then
  --frames timed frames, the two mappers interleaved frame by frame. Median frame time,
  achieved fps (1 / median), what each mapper drew with (VDLS: GetImageSampleDistanceLastRender
  and GetSampleDistanceLastRender; VTK: its sample distance read back from the shader's
  in_sampleDistance uniform, "-" when it cannot be read), and the error (PSNR) of three of
  the interacting frames (first, middle, last timed) against the still picture of the same
  camera, rendered after the interaction. With --reference (default with --quick) also the
  PSNR of the still frame and of the last checked interacting frame against the float64 CPU
  reference (Testing/Python/vdls_reference.py at a quarter voxel).

The frame time is Render() plus WaitForCompletion() (glFinish) of the mapper's window, the
wall-clock time an interactive user waits. The machine is shared and noisy: read the
VDLS / VTK ratios, and compare numbers within one run only.

Output: a markdown table on stdout and in ``interaction.md``, every number in
``interaction.json``, and ``interaction_frames.png`` (per mapper: still, interacting frame,
4x difference), in ``--output-dir`` (default ``Testing/Benchmarks/results/``).

Usage::

    PYTHONPATH=build/lib/python3/dist-packages:Testing/Python:Testing/Benchmarks \\
        scripts/xvfb.sh /usr/bin/python3 Testing/Benchmarks/BenchInteraction.py [--quick]

``--quick``: 128^3, 256x256, 10 timed frames, with the reference (under 2 minutes on a
2-core machine with Mesa llvmpipe). The default is the issue's 512^3 at 512x512.
"""

import argparse
import ctypes
import ctypes.util
import json
import os
import platform
import statistics
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.append(os.path.join(HERE, "..", "Python"))  # vdls_testing, if not on PYTHONPATH

import vtk  # noqa: E402
from vtkmodules.util.misc import calldata_type  # noqa: E402
from vtkmodules.util.vtkConstants import VTK_OBJECT  # noqa: E402

import vdls  # noqa: E402
from vdls import phantoms, pictures, scenes  # noqa: E402
from vdls.pictures import psnr  # noqa: E402
import vdls_testing  # noqa: E402
from BenchMappers import gl_renderer_string, timed_render  # noqa: E402 (beside this script)

STILL_RATE = 0.0001  # VTK's vtkRenderWindowInteractor StillUpdateRate
MAPPERS = ("vdls", "vtk-gpu")
LABELS = {"vdls": "VDLS", "vtk-gpu": "vtkOpenGLGPUVolumeRayCastMapper"}
BACKGROUND = (0.1, 0.1, 0.15)


def log(message):
    sys.stderr.write(message + "\n")
    sys.stderr.flush()


# --------------------------------------------------------------------------------------------
# VTK's sample distance, read back from its shader (the mapper has no getter for it)


class UniformReader:
    """Remembers the shader program VTK's mapper last drew with (UpdateShaderEvent) and reads
    a float uniform of it with glGetUniformfv (libGL through ctypes), in the window's context."""

    def __init__(self, mapper, window):
        self.window = window
        self.program = None
        self.gl = None
        try:
            lib = ctypes.util.find_library("GL")
            gl = ctypes.CDLL(lib or "libGL.so.1")
            gl.glGetUniformLocation.restype = ctypes.c_int
            gl.glGetUniformLocation.argtypes = [ctypes.c_uint, ctypes.c_char_p]
            gl.glGetUniformfv.restype = None
            gl.glGetUniformfv.argtypes = [ctypes.c_uint, ctypes.c_int,
                                          ctypes.POINTER(ctypes.c_float)]
            self.gl = gl
        except (OSError, AttributeError):
            return

        @calldata_type(VTK_OBJECT)
        def on_shader(caller, event, program):
            if program is not None and hasattr(program, "GetHandle"):
                self.program = program.GetHandle()

        self._observer = on_shader
        mapper.AddObserver(vtk.vtkCommand.UpdateShaderEvent, on_shader)

    def read(self, name="in_sampleDistance"):
        if self.gl is None or not self.program:
            return None
        self.window.MakeCurrent()
        loc = self.gl.glGetUniformLocation(self.program, name.encode())
        if loc < 0:
            return None
        value = ctypes.c_float(0.0)
        self.gl.glGetUniformfv(self.program, loc, ctypes.byref(value))
        return float(value.value)


# --------------------------------------------------------------------------------------------
# Mappers and windows


def make_mapper(kind, auto=True):
    if kind == "vdls":
        m = vdls.vtkVDLSVolumeMapper()
    else:
        m = vtk.vtkOpenGLGPUVolumeRayCastMapper()
        m.UseJitteringOff()
    m.SetImageSampleDistance(1.0)
    m.SetAutoAdjustSampleDistances(1 if auto else 0)
    if not auto:
        # The auto mode's full quality: the smallest voxel spacing (1 here).
        m.LockSampleDistanceToInputSpacingOff()
        m.SetSampleDistance(1.0)
    return m


class View:
    def __init__(self, kind, image, size):
        self.kind = kind
        self.mapper = make_mapper(kind)
        self.window, self.renderer, self.volume = scenes.make_scene(
            self.mapper, image, "composite", size=size, background=BACKGROUND)
        self.reader = UniformReader(self.mapper, self.window) if kind == "vtk-gpu" else None

    def render(self, camera, rate):
        self.window.SetDesiredUpdateRate(rate)
        return timed_render(self.window, self.renderer, camera)

    def drawn_with(self):
        """(image sample distance, sample distance, mapper's own time) of the last frame."""
        m = self.mapper
        if self.kind == "vdls":
            return (m.GetImageSampleDistanceLastRender(), m.GetSampleDistanceLastRender(),
                    m.GetTimeToDraw())
        sd = self.reader.read() if self.reader else None
        return (None, sd, m.GetTimeToDraw())

    def grab(self):
        """The colour buffer of the last render, without rendering again."""
        return pictures.grab(self.window)

    def fixed_picture(self, camera):
        """The still picture of the same mapper kind with AutoAdjustSampleDistances off at the
        full setting, drawn in this window in place of the auto mapper."""
        fresh = make_mapper(self.kind, auto=False)
        fresh.SetInputData(self.mapper.GetInput())
        fresh.SetBlendMode(self.mapper.GetBlendMode())
        self.volume.SetMapper(fresh)
        try:
            self.render(camera, STILL_RATE)
            picture = self.grab()
        finally:
            self.volume.SetMapper(self.mapper)
            fresh.ReleaseGraphicsResources(self.window)
        return picture

    def close(self):
        self.window.MakeCurrent()
        self.window.Finalize()


def base_camera(view, zoom):
    cam = vtk.vtkCamera()
    cam.DeepCopy(view.renderer.GetActiveCamera())
    cam.Zoom(zoom)
    return cam


def turned(base, degrees):
    cam = vtk.vtkCamera()
    cam.DeepCopy(base)
    cam.Azimuth(degrees)
    cam.OrthogonalizeViewUp()
    return cam


def fmt(v, spec="%.3f"):
    if v is None:
        return "-"
    if isinstance(v, float) and np.isinf(v):
        return "inf"
    return spec % v


# --------------------------------------------------------------------------------------------


def run(args):
    t_start = time.perf_counter()
    n = args.size
    log("volume: CT phantom %d^3 uint8 ..." % n)
    t0 = time.perf_counter()
    image = phantoms.to_image(phantoms.ct_head_array((n, n, n)))
    log("  generated in %.1f s" % (time.perf_counter() - t0))
    views = {k: View(k, image, args.window) for k in MAPPERS}
    base = base_camera(views["vdls"], args.zoom)
    res = {k: dict(setup_s=None, still_s=[], inter=[], checks=[]) for k in MAPPERS}

    # First render (uploads, region and gradient set-up) and the at-rest frames.
    for k, v in views.items():
        t = v.render(base, STILL_RATE)
        res[k]["setup_s"] = t
        log("%s: first (still) frame %.2f s" % (k, t))
    for i in range(args.still_frames):
        for k, v in views.items():
            res[k]["still_s"].append(v.render(base, STILL_RATE))
    for k, v in views.items():
        res[k]["still_drawn"] = v.drawn_with()
        res[k]["still_allocated_s"] = v.volume.GetAllocatedRenderTime()
        res[k]["still_picture"] = v.grab()
        log("%s: at rest %.3f s (median of %d), drawn with %s" % (
            k, statistics.median(res[k]["still_s"]), args.still_frames, res[k]["still_drawn"]))

    # Interaction: warm-up, then timed frames, interleaved, turning.
    total = args.warmup + args.frames
    timed_cams = {}
    check_at = sorted({0, args.frames // 2, args.frames - 1})
    for i in range(total):
        cam = turned(base, args.step * (i + 1))
        order = MAPPERS if i % 2 == 0 else MAPPERS[::-1]
        for k in order:
            v = views[k]
            t = v.render(cam, args.rate)
            isd, sd, ttd = v.drawn_with()
            row = dict(frame=i, warmup=i < args.warmup, seconds=t, isd=isd, sd=sd,
                       time_to_draw=ttd, allocated_s=v.volume.GetAllocatedRenderTime())
            res[k]["inter"].append(row)
            j = i - args.warmup
            if j in check_at:
                timed_cams[j] = cam
                res[k]["checks"].append(dict(frame=i, picture=v.grab()))
        a = res["vdls"]["inter"][-1]
        b = res["vtk-gpu"]["inter"][-1]
        log("  frame %2d%s: vdls %.3f s (ISD %s, SD %s) | vtk %.3f s (SD %s)" % (
            i, " (warm-up)" if i < args.warmup else "", a["seconds"], fmt(a["isd"], "%g"),
            fmt(a["sd"], "%g"), b["seconds"], fmt(b["sd"], "%g")))

    # The still pictures at the checked interaction cameras, after the interaction.
    for k, v in views.items():
        for c in res[k]["checks"]:
            cam = turned(base, args.step * (c["frame"] + 1))
            v.render(cam, STILL_RATE)
            c["still"] = v.grab()
            c["psnr"] = psnr(c["picture"], c["still"])
        # At rest against the fixed full-quality mapper.
        fixed = v.fixed_picture(base)
        res[k]["still_vs_fixed_psnr"] = psnr(res[k]["still_picture"], fixed)
        log("%s: PSNR interacting vs still %s; still vs fixed full quality %s" % (
            k, ", ".join(fmt(c["psnr"], "%.2f") for c in res[k]["checks"]),
            fmt(res[k]["still_vs_fixed_psnr"], "%.2f")))

    # The float64 reference (affordable at the quick size).
    if args.reference:
        import vdls_reference
        v = views["vdls"]
        # The still camera and the last checked interacting one (each ~30 s at 128^3, 256^2).
        for label, frame in (("still", None), ("check", res["vdls"]["checks"][-1]["frame"])):
            cam = base if frame is None else turned(base, args.step * (frame + 1))
            v.render(cam, STILL_RATE)  # the VDLS mapper at ISD 1 (the reference needs it)
            t0 = time.perf_counter()
            ref = vdls_reference.render(v.renderer, v.volume,
                                        sample_distance=args.reference_distance)
            log("reference (%s) in %.1f s" % (label, time.perf_counter() - t0))
            for k in MAPPERS:
                if frame is None:
                    res[k]["still_vs_ref_psnr"] = psnr(res[k]["still_picture"], ref)
                else:
                    c = [c for c in res[k]["checks"] if c["frame"] == frame][0]
                    c["ref_psnr"] = psnr(c["picture"], ref)

    strip = []
    for k in MAPPERS:
        c = res[k]["checks"][-1]
        diff = np.clip(4.0 * np.abs(c["picture"] - c["still"]), 0, 255)
        strip.append(np.concatenate([c["still"], c["picture"], diff], axis=1))
    strip = np.concatenate(strip[::-1], axis=0)  # row 0 at the bottom: VDLS on top
    import vdls_testing
    vdls_testing.write_png(vdls_testing.array_to_image(strip.astype(np.uint8)),
                           os.path.join(args.output_dir, args.name + "_frames.png"))
    for k in MAPPERS:
        res[k].pop("still_picture")
        for c in res[k]["checks"]:
            c.pop("picture")
            c.pop("still")
    for v in views.values():
        v.close()
    return res, time.perf_counter() - t_start


def summarise(res, args):
    out = {}
    for k in MAPPERS:
        r = res[k]
        timed = [x for x in r["inter"] if not x["warmup"]]
        med = statistics.median(x["seconds"] for x in timed)
        isds = sorted({x["isd"] for x in timed if x["isd"] is not None})
        sds = sorted({round(x["sd"], 4) for x in timed if x["sd"] is not None})
        out[k] = dict(
            still_s=statistics.median(r["still_s"]), inter_s=med, fps=1.0 / med,
            inter_min_s=min(x["seconds"] for x in timed),
            inter_max_s=max(x["seconds"] for x in timed),
            over_budget=sum(1 for x in timed if x["seconds"] > 1.0 / args.rate),
            isds=isds, sds=sds,
            still_isd=r["still_drawn"][0], still_sd=r["still_drawn"][1],
            allocated_s=statistics.median(x["allocated_s"] for x in timed),
            still_allocated_s=r["still_allocated_s"],
            psnr_vs_still=[c["psnr"] for c in r["checks"]],
            psnr_vs_ref=[c["ref_psnr"] for c in r["checks"] if "ref_psnr" in c],
            still_vs_ref=r.get("still_vs_ref_psnr"),
            still_vs_fixed=r["still_vs_fixed_psnr"],
            mapper_time_s=statistics.median(x["time_to_draw"] for x in timed))
    return out


def span(values, spec="%g"):
    if not values:
        return "-"
    return ", ".join(spec % v for v in values)


def report(res, summ, args, wall, renderer):
    a, b = summ["vdls"], summ["vtk-gpu"]
    budget = 1.0 / args.rate
    lines = [
        "# Interaction benchmark: at rest and at %g fps" % args.rate, "",
        "CT-like phantom %d^3 uint8 (vdls.phantoms.ct_head_array), %dx%d window, shaded "
        "composite, linear interpolation, vdls.scenes CT transfer functions, "
        "AutoAdjustSampleDistances on, ImageSampleDistance 1 (both mappers). At rest: "
        "DesiredUpdateRate %g, median of %d frames. Interacting: DesiredUpdateRate %g "
        "(budget %.3f s), azimuth +%g deg a frame, %d warm-up frames, then %d timed frames, "
        "the two mappers interleaved. Frame time = Render() + WaitForCompletion(). "
        "PSNR interacting vs still: frames %s of the timed ones against the still picture of "
        "the same camera (rendered after the interaction)."
        % (args.size, args.window, args.window, STILL_RATE, args.still_frames, args.rate,
           budget, args.step, args.warmup, args.frames,
           ", ".join(str(c["frame"] - args.warmup + 1) for c in res["vdls"]["checks"])),
        "",
        "| | VDLS | vtkOpenGLGPUVolumeRayCastMapper | VDLS / VTK |",
        "|---|---:|---:|---:|",
        "| at rest: frame time (s) | %.3f | %.3f | **%.2f** |" % (
            a["still_s"], b["still_s"], a["still_s"] / b["still_s"]),
        "| at rest: image / sample distance (voxels) | %s / %s | %s / %s | |" % (
            fmt(a["still_isd"], "%g"), fmt(a["still_sd"], "%g"), "1", fmt(b["still_sd"], "%g")),
        "| at rest: PSNR vs AutoAdjust off at full quality (dB) | %s | %s | |" % (
            fmt(a["still_vs_fixed"], "%.2f"), fmt(b["still_vs_fixed"], "%.2f")),
    ]
    if a["still_vs_ref"] is not None:
        lines.append("| at rest: PSNR vs float64 reference (dB) | %.2f | %.2f | |" % (
            a["still_vs_ref"], b["still_vs_ref"]))
    lines += [
        "| interacting: median frame time (s) | %.3f | %.3f | **%.2f** |" % (
            a["inter_s"], b["inter_s"], a["inter_s"] / b["inter_s"]),
        "| interacting: min - max frame time (s) | %.3f - %.3f | %.3f - %.3f | |" % (
            a["inter_min_s"], a["inter_max_s"], b["inter_min_s"], b["inter_max_s"]),
        "| interacting: achieved fps (1 / median) | %.2f | %.2f | %.2f |" % (
            a["fps"], b["fps"], a["fps"] / b["fps"]),
        "| interacting: frames over the %.2f s budget | %d / %d | %d / %d | |" % (
            budget, a["over_budget"], args.frames, b["over_budget"], args.frames),
        "| interacting: mapper's own time, GetTimeToDraw (s, median) | %.3f | %.3f | %.2f |" % (
            a["mapper_time_s"], b["mapper_time_s"], a["mapper_time_s"] / b["mapper_time_s"]),
        "| interacting: volume's allocated time (s) | %.3f | %.3f | |" % (
            a["allocated_s"], b["allocated_s"]),
        "| interacting: image sample distance (pixels) | %s | 1 (fixed) | |" % span(a["isds"]),
        "| interacting: sample distance (voxels) | %s | %s | |" % (
            span(a["sds"]), span(b["sds"]) if b["sds"] else "- (not readable)"),
        "| interacting: PSNR vs still, same camera (dB) | %s | %s | |" % (
            span(a["psnr_vs_still"], "%.2f"), span(b["psnr_vs_still"], "%.2f")),
        "| time saved while interacting (still / interacting) | %.1fx | %.1fx | |" % (
            a["still_s"] / a["inter_s"], b["still_s"] / b["inter_s"]),
    ]
    if a["psnr_vs_ref"]:
        lines.insert(-1, "| interacting: PSNR vs float64 reference, last checked frame (dB) "
                     "| %s | %s | |" % (
            span(a["psnr_vs_ref"], "%.2f"), span(b["psnr_vs_ref"], "%.2f")))
    lines += [
        "",
        "VTK's sample distance is read back from its shader's `in_sampleDistance` uniform "
        "(the mapper has no getter); VTK keeps image sample distance 1 while interacting. "
        "Per-frame numbers (including the warm-up, where the reduction settles) are in "
        "%s.json; `%s_frames.png`: per mapper (VDLS on top) the still "
        "picture, the last checked interacting frame and their difference x4." % (
            args.name, args.name),
        "",
        "Machine: %s, %d CPU cores, %s; wall time %.1f min. The machine is shared: read the "
        "ratios, not the absolute times." % (platform.platform(), os.cpu_count() or 0,
                                             renderer, wall / 60.0),
    ]
    if args.note:
        lines += ["", args.note]
    return "\n".join(lines) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--size", type=int, default=None,
                   help="volume edge in voxels (default 512; 128 with --quick)")
    p.add_argument("--window", type=int, default=None,
                   help="window edge in pixels (default 512; 256 with --quick)")
    p.add_argument("--rate", type=float, default=10.0,
                   help="DesiredUpdateRate while interacting (default 10 fps)")
    p.add_argument("--frames", type=int, default=None,
                   help="timed interacting frames (default 20; 10 with --quick)")
    p.add_argument("--warmup", type=int, default=5, help="interacting warm-up frames")
    p.add_argument("--still-frames", type=int, default=3, help="timed frames at rest")
    p.add_argument("--step", type=float, default=5.0, help="azimuth degrees a frame")
    p.add_argument("--zoom", type=float, default=1.2)
    p.add_argument("--reference", dest="reference", action="store_true", default=None,
                   help="PSNR against the float64 CPU reference (default with --quick only)")
    p.add_argument("--no-reference", dest="reference", action="store_false")
    p.add_argument("--reference-distance", type=float, default=0.25,
                   help="the reference's sample distance in voxels")
    p.add_argument("--quick", action="store_true", help="128^3, 256x256, 10 frames (< 2 min)")
    p.add_argument("--output-dir", default=os.path.join(HERE, "results"))
    p.add_argument("--name", default=None,
                   help="output base name (default interaction, interaction_quick with --quick)")
    p.add_argument("--note", default="", help="a line added to the markdown")
    args = p.parse_args(argv)
    if args.size is None:
        args.size = 128 if args.quick else 512
    if args.window is None:
        args.window = 256 if args.quick else 512
    if args.frames is None:
        args.frames = 10 if args.quick else 20
    if args.reference is None:
        args.reference = args.quick
    if args.name is None:
        args.name = "interaction_quick" if args.quick else "interaction"
    args.frames = max(1, args.frames)
    os.makedirs(args.output_dir, exist_ok=True)

    renderer = gl_renderer_string()
    res, wall = run(args)
    summ = summarise(res, args)
    text = report(res, summ, args, wall, renderer)
    print(text)
    with open(os.path.join(args.output_dir, args.name + ".md"), "w") as f:
        f.write(text)
    with open(os.path.join(args.output_dir, args.name + ".json"), "w") as f:
        json.dump(dict(args=vars(args), renderer=renderer, wall_s=wall, summary=summ,
                       per_mapper=res), f, indent=1, default=str)
    log("wrote %s.md/.json in %s (%.1f min)" % (args.name, args.output_dir, wall / 60))
    return 0


if __name__ == "__main__":
    sys.exit(main())
