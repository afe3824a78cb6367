"""Speed against accuracy: sweeps every knob of vtkVDLSVolumeMapper that buys speed and
records, for each setting, the frame time and the error against a converged CPU reference
(Testing/Python/vdls_reference.py, float64), beside vtkGPUVolumeRayCastMapper's
sample-distance curve. Writes a markdown table and a Pareto plot (time vs error).

    PYTHONPATH=build/lib/python3/dist-packages:Testing/Python \\
      scripts/xvfb.sh /usr/bin/python3 Testing/Benchmarks/TradeOffStudy.py [--quick]

Times are medians of a few frames on a shared machine: compare them within one run.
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
from vdls import phantoms, scenes


def progress(msg):
    sys.stderr.write("\r\x1b[K" + msg)
    sys.stderr.flush()


def defaults_text(mapper, sweeps):
    """The swept knobs' default values, as the mapper reports them."""
    return ", ".join("%s %s" % (knob, getattr(mapper, "Get" + knob)())
                     for knob, _ in sweeps if knob != "SampleDistance")


def frame_time(window, frames):
    window.Render()  # warm-up: uploads, shaders, regions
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


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--shape", type=int, default=64)
    p.add_argument("--size", type=int, default=160)
    p.add_argument("--frames", type=int, default=3)
    p.add_argument("--reference-distance", type=float, default=0.0625,
                   help="reference sample distance in voxels")
    p.add_argument("--output-dir", default=os.path.join(os.path.dirname(__file__), "results"))
    p.add_argument("--quick", action="store_true")
    args = p.parse_args(argv)
    if args.quick:
        args.shape, args.size, args.frames = 48, 128, 2
    os.makedirs(args.output_dir, exist_ok=True)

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
    total = sum(len(v) for _, v in sweeps) + 6 + 1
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
    progress("done\n")

    base = [r for r in rows if r[0] == "VDLS" and r[1] == "SampleDistance" and r[2] == 0.5][0]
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
    text = "\n".join(lines) + "\n"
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
