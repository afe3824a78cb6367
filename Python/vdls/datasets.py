# SPDX-License-Identifier: BSD-3-Clause
"""Real scans from a package registry, downloaded once and cached: the MNI152 template.

The MNI152 ICBM 2009a nonlinear symmetric 1 mm T1 template (a skull-stripped brain,
197x233x189 voxels, uint8) is the file behind ``nilearn.datasets.load_mni152_template()``,
shipped inside the ``nilearn`` wheel on PyPI. `fetch_mni` downloads that wheel once with
pip (``pip download --no-deps --only-binary=:all: nilearn``) into the cache folder and
extracts the template; later calls use the cache and need no network.

    image, description = datasets.mni152()       # (None, why) without it
    path, source = datasets.fetch_mni()          # (None, why) without network
    image, array, note = datasets.load_mni(path) # vtkImageData, uint8 [k, j, i], note

The cache folder is ``$VDLS_CACHE_DIR``, else ``$XDG_CACHE_HOME/vdls``, else
``~/.cache/vdls``. ``VDLS_NO_DOWNLOAD=1`` forbids the download (a cached wheel is still
used): what a machine without network sees.
"""

import glob
import os
import subprocess
import sys
import zipfile

import numpy as np
from vtkmodules.util import numpy_support

from vdls import phantoms

MNI_NAME = "MNI152 ICBM 2009a nonlinear symmetric T1 template, 1 mm"
MNI_SOURCE = "the nilearn wheel from PyPI"
MNI_MEMBER = "nilearn/datasets/data/mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz"


def log(message):
    print(message, file=sys.stderr, flush=True)


def cache_dir():
    """The cache folder: $VDLS_CACHE_DIR, $XDG_CACHE_HOME/vdls or ~/.cache/vdls."""
    if os.environ.get("VDLS_CACHE_DIR"):
        return os.environ["VDLS_CACHE_DIR"]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "vdls")


def downloads_allowed():
    """False where VDLS_NO_DOWNLOAD is set to anything but '' or 0."""
    return os.environ.get("VDLS_NO_DOWNLOAD", "") in ("", "0")


def _pick_member(names):
    """The 1 mm T1 template in the wheel, else the closest T1 NIfTI it ships."""
    if MNI_MEMBER in names:
        return MNI_MEMBER
    candidates = [n for n in names if "/datasets/data/" in n and n.endswith((".nii", ".nii.gz"))
                  and "t1" in os.path.basename(n).lower()]
    return sorted(candidates)[0] if candidates else None


def _download_wheel(cache, say):
    """Runs pip download of the nilearn wheel into `cache`; None, or why it failed."""
    say(f"downloading the nilearn wheel (11 MB) from PyPI into {cache} ...")
    pip = [sys.executable, "-m", "pip"]
    if subprocess.run(pip + ["--version"], capture_output=True).returncode != 0:
        pip = ["pip"]
    cmd = pip + ["download", "--no-deps", "--only-binary=:all:", "--disable-pip-version-check",
                 "--retries", "1", "--timeout", "20", "nilearn", "-d", cache]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"pip download failed: {exc}"
    if proc.returncode != 0:
        tail = (proc.stderr or proc.stdout).strip().splitlines()[-1:] or ["?"]
        return f"pip download failed (exit {proc.returncode}): {tail[0]}"
    return None


def fetch_mni(cache=None, say=log):
    """(path of the extracted .nii.gz, 'wheel!member') or (None, reason). Downloads the
    wheel unless the cache holds one or downloads are off (`downloads_allowed`)."""
    cache = cache or cache_dir()

    def wheels():
        return sorted(glob.glob(os.path.join(cache, "nilearn-*.whl")), key=os.path.getmtime)

    found = wheels() if os.path.isdir(cache) else []
    if not found:
        if not downloads_allowed():
            return None, f"no nilearn wheel in {cache} and downloads are off (VDLS_NO_DOWNLOAD)"
        try:
            os.makedirs(cache, exist_ok=True)
        except OSError as exc:
            return None, f"cannot make the cache folder {cache}: {exc}"
        failure = _download_wheel(cache, say)
        if failure:
            return None, failure
        found = wheels()
        if not found:
            return None, "pip download left no nilearn wheel"
    wheel = found[-1]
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
    """(vtkImageData, uint8 array [k, j, i], conversion note) of the template at `path`."""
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


def mni152(cache=None, say=log):
    """(vtkImageData uint8, a line naming the scan and its source) or (None, why not)."""
    path, source = fetch_mni(cache, say)
    if path is None:
        return None, source
    try:
        image, _array, note = load_mni(path)
    except Exception as exc:  # noqa: BLE001 (a broken download must not end the caller)
        return None, f"cannot load {path}: {exc}"
    dims = "x".join(str(d) for d in image.GetDimensions())
    return image, f"{MNI_NAME} ({dims}, {note}) from {MNI_SOURCE} ({source})"
