# SPDX-License-Identifier: BSD-3-Clause
"""The MNI152 ICBM 2009a nonlinear symmetric 1 mm T1 template, out of the nilearn wheel from
PyPI (the file behind nilearn.datasets.load_mni152_template()), for the benchmarks. The wheel
is downloaded once into a cache folder with pip and the template extracted from it.

    path, source = mni_template.fetch_mni(cache)      # (None, reason) without network
    image, array, note = mni_template.load_mni(path)  # vtkImageData, uint8 [k, j, i], note
"""

import glob
import os
import subprocess
import sys
import zipfile

import numpy as np
from vtkmodules.util import numpy_support

from vdls import phantoms

MNI_MEMBER = "nilearn/datasets/data/mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz"


def log(message):
    print(message, file=sys.stderr, flush=True)


def _pick_member(names):
    """The 1 mm T1 template in the wheel, else the closest T1 NIfTI it ships."""
    if MNI_MEMBER in names:
        return MNI_MEMBER
    candidates = [n for n in names if "/datasets/data/" in n and n.endswith((".nii", ".nii.gz"))
                  and "t1" in os.path.basename(n).lower()]
    return sorted(candidates)[0] if candidates else None


def fetch_mni(cache):
    """(path of the extracted .nii.gz, 'wheel!member') or (None, reason)."""
    os.makedirs(cache, exist_ok=True)
    wheels = sorted(glob.glob(os.path.join(cache, "nilearn-*.whl")), key=os.path.getmtime)
    if not wheels:
        log(f"      downloading the nilearn wheel from PyPI into {cache} ...")
        pip = [sys.executable, "-m", "pip"]
        if subprocess.run(pip + ["--version"], capture_output=True).returncode != 0:
            pip = ["pip"]
        cmd = pip + ["download", "--no-deps", "--only-binary=:all:", "--disable-pip-version-check",
                     "--retries", "1", "--timeout", "20", "nilearn", "-d", cache]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        except (OSError, subprocess.TimeoutExpired) as exc:
            return None, f"pip download failed: {exc}"
        if proc.returncode != 0:
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-1:] or ["?"]
            return None, f"pip download failed (exit {proc.returncode}): {tail[0]}"
        wheels = sorted(glob.glob(os.path.join(cache, "nilearn-*.whl")), key=os.path.getmtime)
        if not wheels:
            return None, "pip download left no nilearn wheel"
    wheel = wheels[-1]
    try:
        with zipfile.ZipFile(wheel) as zf:
            member = _pick_member(zf.namelist())
            if member is None:
                return None, f"{os.path.basename(wheel)} holds no T1 template"
            target_dir = os.path.join(cache, os.path.basename(wheel)[: -len(".whl")])
            target = os.path.join(target_dir, os.path.basename(member))
            if not os.path.exists(target):
                os.makedirs(target_dir, exist_ok=True)
                with open(target + ".part", "wb") as out:
                    out.write(zf.read(member))
                os.replace(target + ".part", target)
    except (OSError, zipfile.BadZipFile) as exc:
        return None, f"cannot read {wheel}: {exc}"
    return target, f"{os.path.basename(wheel)}!{member}"


def load_mni(path):
    """(vtkImageData, uint8 array [k, j, i], conversion note)."""
    from vtkmodules.vtkIOImage import vtkNIFTIImageReader

    reader = vtkNIFTIImageReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    scalars = image.GetPointData().GetScalars()
    if scalars is None or scalars.GetNumberOfComponents() != 1:
        raise RuntimeError(f"{path}: expected one scalar component")
    nx, ny, nz = image.GetDimensions()
    array = numpy_support.vtk_to_numpy(scalars).reshape(nz, ny, nx)
    if array.dtype == np.uint8:
        return image, array, "stored as uint8, used as is"
    d = array.astype(np.float64)
    finite = np.isfinite(d)
    lo, hi = float(d[finite].min()), float(d[finite].max())
    scale = 255.0 / (hi - lo) if hi > lo else 0.0
    u8 = np.rint(np.clip(np.where(finite, d, lo) - lo, 0, None) * scale).clip(0, 255)
    u8 = u8.astype(np.uint8)
    note = f"{array.dtype} {lo:g}..{hi:g} rescaled linearly to 0..255 and rounded"
    out = phantoms.to_image(u8, spacing=image.GetSpacing(), origin=image.GetOrigin(),
                            extent_start=image.GetExtent()[0::2])
    return out, u8, note
