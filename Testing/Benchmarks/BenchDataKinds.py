# SPDX-License-Identifier: BSD-3-Clause
"""Speed and memory of every kind of data besides one scalar component, VDLS beside VTK's
GPU ray caster in one run: several components (independent 2-4, in composite and the other
blend modes; LA; RGBA), cell data, a binary mask, a label map, 2D transfer functions (over
gradient magnitude, over a second array). One scene each (vdls_datakinds, generated
volumes of N^3 voxels, default 128), a WxW window (default 512), an orbit of F frames.

    python3 BenchDataKinds.py [--size 512] [--n 128] [--frames 8] [--kinds PREFIX,...]

Prints a table: first-frame seconds and fps of both, the fps ratio VDLS / VTK, the PSNR
between their pictures, the samples VDLS evaluates per frame, and the texture bytes per
voxel (VDLS: GetVolumeTextureBytes(), the volume, its mask or second array and the brick
occupancy; VTK: its documented formats, one texel of 1, 2 or 4 bytes per component, the
mask and the second array likewise, no gradient texture). Results also go to
results/datakinds.json. Progress on stderr. Ratios, not absolute times: the machine is
shared.
"""

import argparse
import json
import os
import sys
import time

import numpy as np
import vtk

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "Python"))

import vdls  # noqa: E402
import vdls_datakinds as D  # noqa: E402
from BenchMappers import gl_renderer_string, timed_render  # noqa: E402
from vdls import pictures  # noqa: E402
from vdls.progress import Progress  # noqa: E402


def vtk_bytes_per_voxel(img, mask, mapper):
    """vtkGPUVolumeRayCastMapper's volume textures per voxel: each component as R8/R16 for
    8-/16-bit types, R32F otherwise; the mask (R8 for 8-bit); the 2D function's second
    array; no gradient texture (gradients on the fly)."""
    def texel(array):
        t = array.GetDataType()
        if t in (vtk.VTK_UNSIGNED_CHAR, vtk.VTK_SIGNED_CHAR, vtk.VTK_CHAR):
            return 1
        if t in (vtk.VTK_SHORT, vtk.VTK_UNSIGNED_SHORT):
            return 2
        return 4
    data = img.GetCellData().GetScalars() or img.GetPointData().GetScalars()
    total = texel(data) * data.GetNumberOfComponents() * data.GetNumberOfTuples()
    if mask is not None:
        m = mask.GetPointData().GetScalars()
        total += texel(m) * m.GetNumberOfTuples()
    name = mapper.GetTransfer2DYAxisArray()
    if name:
        y = img.GetPointData().GetArray(name)
        total += texel(y) * y.GetNumberOfTuples()
    return total / float(img.GetNumberOfPoints())


def run(kind, cls, args, progress):
    mapper = cls()
    window, renderer, volume = D.window_for(mapper, kind, args.n, args.size)
    img = mapper.GetInput()
    mask = mapper.GetMaskInput()
    base = vtk.vtkCamera()
    base.DeepCopy(renderer.GetActiveCamera())
    base.Azimuth(30)
    base.Elevation(20)
    name = "VDLS" if cls is vdls.vtkVDLSVolumeMapper else "VTK"
    progress.show("%s: %s first frame" % (kind, name))
    first = timed_render(window, renderer, base)
    picture = pictures.grab(window)
    times, samples = [], []
    for f in range(args.frames):
        progress.show("%s: %s frame %d/%d" % (kind, name, f + 1, args.frames))
        camera = vtk.vtkCamera()
        camera.DeepCopy(base)
        camera.Azimuth(360.0 * (f + 1) / args.frames)
        times.append(timed_render(window, renderer, camera))
        if name == "VDLS":
            samples.append(mapper.GetNumberOfSamplesLastRender())
    row = dict(first_s=first, fps=len(times) / sum(times), picture=picture)
    if name == "VDLS":
        row["bytes_per_voxel"] = mapper.GetVolumeTextureBytes() / float(img.GetNumberOfPoints())
        row["samples_per_frame"] = float(np.mean(samples))
    else:
        row["bytes_per_voxel"] = vtk_bytes_per_voxel(img, mask, mapper)
    window.Finalize()
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=512, help="window edge (pixels)")
    parser.add_argument("--n", type=int, default=128, help="volume edge (voxels)")
    parser.add_argument("--frames", type=int, default=8, help="frames of the orbit")
    parser.add_argument("--kinds", help="comma-separated prefixes of the kinds to run")
    parser.add_argument("--output-dir", default=os.path.join(HERE, "results"))
    args = parser.parse_args()
    kinds = D.KINDS
    if args.kinds:
        wanted = [k.strip() for k in args.kinds.split(",")]
        kinds = [k for k in kinds if any(k.startswith(w) for w in wanted)]
    progress = Progress()
    results = []
    started = time.time()
    for kind in kinds:
        ours = run(kind, vdls.vtkVDLSVolumeMapper, args, progress)
        theirs = run(kind, vtk.vtkGPUVolumeRayCastMapper, args, progress)
        results.append(dict(kind=kind, vdls=ours, vtk=theirs,
                            psnr=pictures.psnr(ours.pop("picture"), theirs.pop("picture"))))
    progress.done("%d kinds in %.0f s" % (len(kinds), time.time() - started))
    print("BenchDataKinds: %d^3 voxels, %dx%d window, %d frames, %s" % (
        args.n, args.size, args.size, args.frames, gl_renderer_string()))
    print()
    print("| data | first frame s VDLS / VTK | fps VDLS / VTK | fps ratio | PSNR VDLS-VTK dB "
          "| VDLS samples/frame | texture B/voxel VDLS / VTK |")
    print("|---|---|---|---|---|---|---|")
    for r in results:
        v, k = r["vdls"], r["vtk"]
        print("| %s | %.2f / %.2f | %.2f / %.2f | %.2f | %.1f | %.3g M | %.2f / %.2f |" % (
            r["kind"], v["first_s"], k["first_s"], v["fps"], k["fps"], v["fps"] / k["fps"],
            r["psnr"], v["samples_per_frame"] / 1e6, v["bytes_per_voxel"],
            k["bytes_per_voxel"]))
    ratios = [r["vdls"]["fps"] / r["vtk"]["fps"] for r in results]
    if ratios:
        print()
        print("geometric mean fps ratio VDLS / VTK: %.2f (lowest %.2f)" % (
            float(np.exp(np.mean(np.log(ratios)))), min(ratios)))
    os.makedirs(args.output_dir, exist_ok=True)
    with open(os.path.join(args.output_dir, "datakinds.json"), "w") as f:
        json.dump(dict(n=args.n, size=args.size, frames=args.frames, results=results), f,
                  indent=1)


if __name__ == "__main__":
    main()
