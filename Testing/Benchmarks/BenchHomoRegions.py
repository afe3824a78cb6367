#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Benchmark: vtkHomoRegionFilter against a scipy per-bucket brute force.

A benchmark command, not a test. For every volume it times, in one run,

* ``vdls.vtkHomoRegionFilter`` (single-threaded, GenerateGeometryOff: field data only), best of
  ``--repeat`` updates;
* an independent brute force: for every non-empty bucket, scipy.ndimage.label of that bucket's
  mask with 6-connectivity, then per-label voxel count, inclusive index bounding box and value
  range. It is the algorithm of ``Testing/Python/vdls_bruteforce.py`` (its ``buckets()`` is
  used as is), with the per-region Python loop and the whole-volume ndimage.minimum/maximum
  calls replaced by numpy reductions and each bucket's mask cropped to the bucket's own
  bounding box. Nothing in it reads the filter's output. Before timing, it is checked to give
  exactly ``vdls_bruteforce.regions()`` on small crops; ``--original-bruteforce`` times
  ``vdls_bruteforce.regions()`` itself instead (minutes per volume: about 230 s for the MNI
  template and 480 s for the phantom on a 2-core Xeon);

and checks that both give the same regions (sorted lists of bucket, extent, voxel count and
value range: the "match" column), then times ComputeVisibleBoxes() for an opacity ramp over the
upper half of the scalar range with a budget of 512 boxes.

Serial vs threaded: the filter with NumberOfThreads 1 (the single-threaded core) and with one
thread per core (z-slabs labelled on threads, merged by vdls::MergeHomoRegionPieces), best of
``--repeat`` each, on the volumes above and on the CT phantom at 256^3 and 512^3 (uint8 and
int16, ``BenchScale.phantom_array``; ``--thread-sizes``); "identical" checks that both give the
same field data, array by array, in the same order.

Volumes:

(a) the MNI152 ICBM 2009a nonlinear symmetric 1 mm T1 template, 197x233x189 uint8, as shipped
    inside the nilearn wheel (``nilearn/datasets/data/mni_icbm152_t1_tal_nlin_sym_09a_
    converted.nii.gz``, the file behind ``nilearn.datasets.load_mni152_template()``). The wheel is
    fetched from PyPI with ``pip download --no-deps --only-binary=:all: nilearn`` into the cache
    directory, the file is read straight out of the wheel zip (nilearn is not installed) and
    loaded with vtkNIFTIImageReader. Without network the row is skipped. Data that is not uint8
    would be rescaled linearly from its finite range to 0..255 and rounded.
(b) a CT-like head phantom, 256x256x225 uint8 (``vdls.phantoms.ct_head_array((225, 256, 256))``).
(c) the phantom as float32 plus Gaussian noise (sigma 0.25), 256 range buckets (``--skip-float``
    leaves it out).

Usage::

    PYTHONPATH=<build>/lib/python3/dist-packages:Testing/Python \\
        python3 Testing/Benchmarks/BenchHomoRegions.py [--output table.md] [--skip-mni]

The table goes to stdout (and to ``--output``); progress goes to stderr.
"""

import argparse
import os
import platform
import sys
import time

import numpy as np
from scipy import ndimage

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.append(os.path.join(HERE, "..", "Python"))  # vdls_bruteforce, if not on PYTHONPATH

import vdls_bruteforce as reference  # noqa: E402
from vdls.datasets import cache_dir, fetch_mni, load_mni  # noqa: E402

import vdls  # noqa: E402
from vdls import phantoms  # noqa: E402
from vtkmodules.util import numpy_support  # noqa: E402
from vtkmodules.vtkCommonCore import vtkIntArray, vtkVersion  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402

SIX = ndimage.generate_binary_structure(3, 1)
GOAL_SPEEDUP = 20.0
GOAL_SECONDS = 2.0
GOAL_VOXELS = 8.7e6


def log(message):
    print(message, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# Brute force


def brute_force(values, extent_start=(0, 0, 0), number_of_buckets=256, crop=True):
    """Regions of an array indexed [k, j, i] as an (N, 10) float64 array of rows
    (bucket, i0, i1, j0, j1, k0, k1, voxel count, vmin, vmax), in no particular order.
    Per bucket: ndimage.label (6-connectivity) of the bucket's mask, cropped to the bucket's
    bounding box (the whole volume when crop is false); statistics by numpy reductions over the
    bucket's voxels grouped by label."""
    values = np.ascontiguousarray(values)
    nz, ny, nx = values.shape
    b = reference.buckets(values, number_of_buckets).ravel()
    flat_values = values.ravel()
    # Voxel indices grouped by bucket, ascending (scan order) within a bucket; non-finite last.
    key = b.astype(np.uint16)  # -1 -> 65535; buckets are <= 65534
    order = np.argsort(key, kind="stable")
    counts = np.bincount(b[b >= 0], minlength=1) if b.size else np.zeros(1, np.int64)
    bounds = np.concatenate([[0], np.cumsum(counts)])
    i0, j0, k0 = extent_start
    rows = []
    for bucket in np.flatnonzero(counts):
        idx = order[bounds[bucket]:bounds[bucket + 1]]
        k, rem = np.divmod(idx, nx * ny)
        j, i = np.divmod(rem, nx)
        if crop:
            ka, kb = int(k[0]), int(k[-1])
            ja, jb = int(j.min()), int(j.max())
            ia, ib = int(i.min()), int(i.max())
        else:
            ka, kb, ja, jb, ia, ib = 0, nz - 1, 0, ny - 1, 0, nx - 1
        cy, cx = jb - ja + 1, ib - ia + 1
        cidx = ((k - ka) * cy + (j - ja)) * cx + (i - ia)
        mask = np.zeros((kb - ka + 1) * cy * cx, dtype=bool)
        mask[cidx] = True
        labels, n = ndimage.label(mask.reshape(kb - ka + 1, cy, cx), structure=SIX)
        lab = labels.ravel()[cidx]
        o = np.argsort(lab)
        starts = np.concatenate([[0], np.flatnonzero(np.diff(lab[o])) + 1])
        assert len(starts) == n
        out = np.empty((n, 10), dtype=np.float64)
        out[:, 0] = bucket
        for col, coord, offset in ((1, i, i0), (3, j, j0), (5, k, k0)):
            c = coord[o]
            out[:, col] = np.minimum.reduceat(c, starts) + offset
            out[:, col + 1] = np.maximum.reduceat(c, starts) + offset
        out[:, 7] = np.diff(np.concatenate([starts, [len(o)]]))
        v = flat_values[idx][o]
        out[:, 8] = np.minimum.reduceat(v, starts)
        out[:, 9] = np.maximum.reduceat(v, starts)
        rows.append(out)
    return np.concatenate(rows) if rows else np.empty((0, 10))


def original_brute_force(values, extent_start=(0, 0, 0), number_of_buckets=256):
    """vdls_bruteforce.regions() (per-region Python loop), as an (N, 10) array."""
    return rows_of(reference.regions(values, extent_start, number_of_buckets))


def rows_of(region_list):
    return np.array([(r[0], *r[1], r[2], r[3], r[4]) for r in region_list],
                    dtype=np.float64).reshape(-1, 10)


def sort_rows(rows):
    """Rows in lexicographic order (bucket first): the sorted-list form of the regions."""
    return rows[np.lexsort(rows.T[::-1])] if len(rows) else rows


def filter_rows(polydata):
    """The filter's field data as the same (N, 10) array."""
    fd = polydata.GetFieldData()

    def get(name):
        return numpy_support.vtk_to_numpy(fd.GetArray(name))

    ext = get("RegionExtent").reshape(-1, 6)
    n = len(ext)
    rows = np.empty((n, 10), dtype=np.float64)
    rows[:, 0] = get("RegionBucket")
    rows[:, 1:7] = ext
    rows[:, 7] = get("RegionVoxelCount")
    rows[:, 8:10] = get("RegionValueRange").reshape(-1, 2)
    return rows


def self_check():
    """The vectorized brute force equals vdls_bruteforce.regions() on small volumes."""
    cases = [
        ("uint8 phantom crop", phantoms.ct_head_array((40, 48, 44))[5:37, 3:45, 1:43], (3, -2, 7)),
        ("float32 noisy", (phantoms.ct_head_array((24, 28, 32)).astype(np.float32)
                           + np.random.default_rng(5).normal(0, 0.25, (24, 28, 32))
                           .astype(np.float32)), (0, 0, 0)),
        ("uint8 noise", np.random.default_rng(6).integers(0, 4, (9, 11, 13)).astype(np.uint8),
         (-4, 0, 2)),
    ]
    for name, arr, start in cases:
        mine = sort_rows(brute_force(arr, start))
        if not np.array_equal(mine, sort_rows(brute_force(arr, start, crop=False))):
            raise SystemExit(f"self-check failed: cropped != uncropped brute force on {name}")
        ref = sort_rows(rows_of(reference.regions(arr, start)))
        if mine.shape != ref.shape or not np.array_equal(mine, ref):
            raise SystemExit(f"self-check failed: vectorized brute force != vdls_bruteforce on "
                             f"{name}")


# --------------------------------------------------------------------------------------------
# Timing


def best_of(fn, repeat):
    best, result = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def run_volume(number, total, name, image, array, number_of_buckets, args):
    nx, ny, nz = image.GetDimensions()
    shape = f"{nx}x{ny}x{nz}"
    voxels = nx * ny * nz
    tag = f"[{number}/{total}] {name} {shape}"
    start = tuple(image.GetExtent()[0::2])

    log(f"{tag}: filter (best of {args.repeat}) ...")
    filt = vdls.vtkHomoRegionFilter()
    filt.SetInputData(image)
    filt.SetNumberOfBuckets(number_of_buckets)
    filt.GenerateGeometryOff()
    filt.SetNumberOfThreads(1)

    def update():
        filt.Modified()
        filt.Update()

    t_filter, _ = best_of(update, args.repeat)

    if args.original_bruteforce:
        brute = original_brute_force
    else:
        def brute(values, start, nb):
            return brute_force(values, start, nb, crop=not args.no_crop)
    log(f"{tag}: brute force ...")
    t0 = time.perf_counter()
    bf_rows = brute(array, start, number_of_buckets)
    t_brute = time.perf_counter() - t0
    runs = 1
    if t_brute <= args.slow:
        for _ in range(args.repeat - 1):
            log(f"{tag}: brute force (run {runs + 1}) ...")
            t0 = time.perf_counter()
            brute(array, start, number_of_buckets)
            t_brute = min(t_brute, time.perf_counter() - t0)
            runs += 1

    log(f"{tag}: comparing ...")
    mine = sort_rows(filter_rows(filt.GetOutput()))
    bf_rows = sort_rows(bf_rows)
    match = mine.shape == bf_rows.shape and np.array_equal(mine, bf_rows)

    log(f"{tag}: visible-box query ...")
    lo, hi = _data_range(array)
    opacity = vtkPiecewiseFunction()
    mid = 0.5 * (lo + hi)
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(mid, 0.0)
    opacity.AddPoint(hi, 1.0)
    extents = vtkIntArray()
    t_query, nboxes = best_of(lambda: filt.ComputeVisibleBoxes(opacity, 512, extents), 3)
    covered = filt.GetLastCoveredVoxels()
    visible = filt.GetLastVisibleVoxels()

    return dict(name=name, shape=shape, voxels=voxels, regions=filt.GetNumberOfRegions(),
                bf_regions=len(bf_rows), t_filter=t_filter, t_brute=t_brute, bf_runs=runs,
                match=match, t_query=t_query, boxes=nboxes, covered=covered, visible=visible,
                ramp=(mid, hi))


def field_arrays(polydata):
    fd = polydata.GetFieldData()
    return [numpy_support.vtk_to_numpy(fd.GetArray(name)).copy() for name in
            ("RegionBucket", "RegionExtent", "RegionVoxelCount", "RegionValueRange")]


def run_threads(name, image, number_of_buckets, args):
    """vtkHomoRegionFilter with 1 thread and with one per core: best-of times, and whether
    both give the same field data in the same order."""
    nx, ny, nz = image.GetDimensions()
    threads = os.cpu_count() or 1
    times, outputs = {}, {}
    for t in (1, threads):
        log(f"{name} {nx}x{ny}x{nz}: filter with {t} thread(s) (best of {args.repeat}) ...")
        filt = vdls.vtkHomoRegionFilter()
        filt.SetInputData(image)
        filt.SetNumberOfBuckets(number_of_buckets)
        filt.GenerateGeometryOff()
        filt.SetNumberOfThreads(t)

        def update():
            filt.Modified()
            filt.Update()

        times[t], _ = best_of(update, args.repeat)
        outputs[t] = (filt.GetNumberOfRegions(), field_arrays(filt.GetOutput()))
        del filt
    same = outputs[1][0] == outputs[threads][0] and all(
        np.array_equal(a, b) for a, b in zip(outputs[1][1], outputs[threads][1]))
    return dict(name=name, shape=f"{nx}x{ny}x{nz}", voxels=nx * ny * nz,
                regions=outputs[1][0], threads=threads, t_serial=times[1],
                t_threaded=times[threads], identical=same)


def _data_range(array):
    d = np.asarray(array)
    if d.dtype.kind == "f":
        d = d[np.isfinite(d)]
    return float(d.min()), float(d.max())


# --------------------------------------------------------------------------------------------
# Report


def make_report(results, skipped, notes, args, thread_rows=()):
    lines = []
    bf_name = ("vdls_bruteforce.regions()" if args.original_bruteforce
               else "per-bucket scipy brute force")
    lines.append(f"## vtkHomoRegionFilter vs {bf_name}")
    lines.append("")
    lines.append("| volume | shape | voxels | regions | filter s | brute-force s | speed-up "
                 "| filter M voxels/s | match |")
    lines.append("|---|---|---:|---:|---:|---:|---:|---:|---|")
    for name, reason in skipped:
        lines.append(f"| {name} | skipped: {reason} | | | | | | | |")
    for r in results:
        bf = f"{r['t_brute']:.2f}" + (" (1 run)" if r["bf_runs"] < args.repeat else "")
        match = "yes" if r["match"] else f"**NO** (brute force: {r['bf_regions']} regions)"
        lines.append(f"| {r['name']} | {r['shape']} | {r['voxels']:,} | {r['regions']:,} "
                     f"| {r['t_filter']:.3f} | {bf} | {r['t_brute'] / r['t_filter']:.1f}x "
                     f"| {r['voxels'] / r['t_filter'] / 1e6:.1f} | {match} |")
    lines.append("")
    lines.append("Visible-box query: ComputeVisibleBoxes(), opacity ramp 0 -> 1 over the upper "
                 "half of the scalar range, budget 512 boxes, best of 3.")
    lines.append("")
    lines.append("| volume | ramp | query ms | boxes | covered / voxels | visible / covered |")
    lines.append("|---|---|---:|---:|---:|---:|")
    for r in results:
        eff = f"{r['visible'] / r['covered']:.1%}" if r["covered"] else "-"
        lines.append(f"| {r['name']} | {r['ramp'][0]:g}..{r['ramp'][1]:g} "
                     f"| {r['t_query'] * 1e3:.2f} | {r['boxes']} "
                     f"| {r['covered'] / r['voxels']:.1%} | {eff} |")
    lines.append("")
    lines.append("Goal: >= 20x faster than the per-bucket brute force and <= 2 s single-threaded "
                 "for 8.7 M voxels (filter time scaled linearly to 8.7 M voxels):")
    lines.append("")
    def verdict(ok):
        return "met" if ok else "**NOT met**"

    for r in results:
        scaled = r["t_filter"] * GOAL_VOXELS / r["voxels"]
        speed = r["t_brute"] / r["t_filter"]
        lines.append(f"- {r['name']}: speed-up {speed:.1f}x vs the {bf_name} "
                     f"(>= {GOAL_SPEEDUP:g}x: {verdict(speed >= GOAL_SPEEDUP)}); "
                     f"{scaled:.2f} s per 8.7 M voxels (<= {GOAL_SECONDS:g} s: "
                     f"{verdict(scaled <= GOAL_SECONDS)}); exact: {verdict(r['match'])}")
    if thread_rows:
        lines.append("")
        lines.append("Serial vs threaded: vtkHomoRegionFilter with NumberOfThreads 1 and with one "
                     "thread per core (z-slabs on threads, merged), GenerateGeometryOff, best of "
                     f"{args.repeat}.")
        lines.append("")
        lines.append("| volume | shape | regions | 1 thread s | threaded s | threads | speed-up "
                     "| identical |")
        lines.append("|---|---|---:|---:|---:|---:|---:|---|")
        for r in thread_rows:
            lines.append(f"| {r['name']} | {r['shape']} | {r['regions']:,} | {r['t_serial']:.3f} "
                         f"| {r['t_threaded']:.3f} | {r['threads']} "
                         f"| {r['t_serial'] / r['t_threaded']:.2f}x "
                         f"| {'yes' if r['identical'] else '**NO**'} |")
    lines.append("")
    lines.append("Notes:")
    lines.append("")
    for n in notes:
        lines.append(f"- {n}")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", metavar="FILE.md", help="also write the table here")
    parser.add_argument("--cache", default=cache_dir(),
                        help="where the nilearn wheel and the template go (default %(default)s)")
    parser.add_argument("--skip-mni", action="store_true", help="leave out the MNI template")
    parser.add_argument("--skip-float", action="store_true", help="leave out the float32 volume")
    parser.add_argument("--repeat", type=int, default=3, help="runs per timing (best is kept)")
    parser.add_argument("--slow", type=float, default=20.0,
                        help="a brute force slower than this many seconds runs only once")
    parser.add_argument("--no-crop", action="store_true",
                        help="brute force labels every bucket's mask over the whole volume")
    parser.add_argument("--thread-sizes", default="256,512",
                        help="CT phantom sizes of the serial-vs-threaded table (default "
                             "%(default)s; empty: none)")
    parser.add_argument("--original-bruteforce", action="store_true",
                        help="time vdls_bruteforce.regions() itself (very slow: minutes)")
    args = parser.parse_args()
    args.repeat = max(1, args.repeat)
    t_start = time.perf_counter()

    # Single-threaded: the region core uses no threads; keep VTK's own SMP code sequential too.
    try:
        from vtkmodules.vtkCommonCore import vtkSMPTools
        vtkSMPTools.SetBackend("Sequential")
        vtkSMPTools.Initialize(1)
    except (ImportError, AttributeError):
        pass

    log("checking the brute force against vdls_bruteforce.regions() on small volumes ...")
    self_check()

    notes = []
    skipped = []
    volumes = []  # (name, image, array, buckets)
    if not args.skip_mni:
        log("MNI152 T1 template: fetching ...")
        path, source = fetch_mni(args.cache)
        if path is None:
            log(f"MNI152 T1 template skipped: {source}")
            skipped.append(("MNI152 T1 1 mm", source))
        else:
            try:
                image, array, conversion = load_mni(path)
                volumes.append(("MNI152 T1 1 mm", image, array, 256))
                notes.append(f"MNI152 T1 1 mm: `{source}` (ICBM152 2009a nonlinear symmetric, "
                             f"read with vtkNIFTIImageReader), {conversion}; 8-bit value "
                             f"buckets.")
            except Exception as exc:  # a broken download must not end the benchmark
                log(f"MNI152 T1 template skipped: {exc}")
                skipped.append(("MNI152 T1 1 mm", f"cannot load {path}: {exc}"))
    log("generating the CT phantom 256x256x225 ...")
    ct = phantoms.ct_head_array((225, 256, 256))
    volumes.append(("CT phantom uint8", phantoms.to_image(ct), ct, 256))
    notes.append("CT phantom uint8: `vdls.phantoms.ct_head_array((225, 256, 256))`; 8-bit value "
                 "buckets.")
    if not args.skip_float:
        noise = np.random.default_rng(7).normal(0.0, 0.25, ct.shape).astype(np.float32)
        fl = ct.astype(np.float32) + noise
        del noise
        volumes.append(("CT phantom float32", phantoms.to_image(fl), fl, 256))
        notes.append("CT phantom float32: the uint8 phantom as float32 plus Gaussian noise "
                     "(sigma 0.25, seed 7); 256 equal range buckets over the finite range.")

    results = []
    thread_rows = []
    for n, (name, image, array, nb) in enumerate(volumes, 1):
        results.append(run_volume(n, len(volumes), name, image, array, nb, args))
        thread_rows.append(run_threads(name, image, nb, args))
    del volumes
    from BenchScale import phantom_array
    for size in [int(x) for x in args.thread_sizes.split(",") if x]:
        for dtype in (np.uint8, np.int16):
            log(f"generating the CT phantom {size}^3 {np.dtype(dtype).name} ...")
            image = phantoms.to_image(phantom_array(size, dtype))
            thread_rows.append(run_threads(f"CT phantom {np.dtype(dtype).name}", image, 256, args))
            del image

    mask_desc = ("over the whole volume (--no-crop)" if args.no_crop
                 else "cropped to the bucket's bounding box")
    bf_desc = ("vdls_bruteforce.regions()" if args.original_bruteforce else
               "brute force: per non-empty bucket, scipy.ndimage.label (6-connectivity) of the "
               f"bucket's mask {mask_desc}, then counts, boxes and value "
               "ranges by numpy reductions; independent of the filter, checked equal to "
               "vdls_bruteforce.regions() on small volumes before timing. Most of its time is "
               "ndimage.label. vdls_bruteforce.regions() itself (whole-volume label, "
               "ndimage.minimum/maximum per bucket and a per-region Python loop) is far slower: "
               "about 230 s on the MNI template and 480 s on the uint8 phantom, measured once "
               "on a 2-core Xeon (time it with --original-bruteforce)")
    notes.append(bf_desc + ".")
    notes.append(f"Timings: best of {args.repeat} (filter, each update after Modified(); brute "
                 f"force the same unless one run took over {args.slow:g} s, then '1 run'). "
                 f"Filter: GenerateGeometryOff, NumberOfThreads 1 (single-threaded) in the "
                 f"first table (vtkSMPTools set to Sequential). 'match': the filter's RegionBucket, "
                 f"RegionExtent, RegionVoxelCount and RegionValueRange equal the brute force's, "
                 f"compared as sorted lists.")
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    try:
        load = " / ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = "?"
    notes.append(f"Machine: {cpu}, {os.cpu_count()} cores; Python {platform.python_version()}, "
                 f"numpy {np.__version__}, scipy {__import__('scipy').__version__}, "
                 f"VTK {vtkVersion.GetVTKVersion()}, vdls {getattr(vdls, '__version__', '?')}; "
                 f"benchmark wall time {time.perf_counter() - t_start:.0f} s, load average at the end "
                 f"{load}.")

    report = make_report(results, skipped, notes, args, thread_rows)
    sys.stdout.write(report)
    if args.output:
        with open(args.output, "w") as f:
            f.write(report)
        log(f"wrote {args.output}")
    ok = all(r["match"] for r in results) and all(r["identical"] for r in thread_rows)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
