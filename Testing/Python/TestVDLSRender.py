# SPDX-License-Identifier: BSD-3-Clause
"""The vdls-render launcher, end to end: one phantom written in every format VTK 9.2 reads
renders to the same picture; the progress and result lines; the default output name;
--frames; the GPU and fixed-point mappers; and the exit status and message of bad input.

    python3 TestVDLSRender.py <build>/bin/vdls-render

VTK 9.2 has no writers for NRRD and SLC; this test writes those two formats itself (a
NRRD header before raw bytes; an SLC header, a 1x1 icon and raw slices). It writes .vti
twice: inline binary, which VTK's XML reader reads, and VTK's default appended layout, which
that reader fails on with this platform's expat, so vdls-render's own decoder reads it.
"""

import os
import shutil
import subprocess
import sys
import time

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkIOImage import vtkMetaImageWriter, vtkNIFTIImageWriter
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter, vtkStructuredPointsWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

import vdls_testing as t
from vdls import phantoms

SIZE = (128, 112)          # not square: catches a swapped width and height
FORMAT_PSNR = 40.0         # dB, every format against the inline .vti
MAPPER_PSNR = 35.0         # dB, vtkGPUVolumeRayCastMapper against vtkVDLSVolumeMapper

if len(sys.argv) < 2:
    t.fail("usage: TestVDLSRender.py <path of vdls-render>")
LAUNCHER = sys.argv[1]
if not os.access(LAUNCHER, os.X_OK):
    t.fail("%s is not an executable launcher" % LAUNCHER)

WORK = os.path.join(t.OUTPUT_DIR, "TestVDLSRender")
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)


def path(name):
    return os.path.join(WORK, name)


def run(*args, cwd=WORK):
    """Runs the launcher; returns (exit status, stdout, stderr with "\\r" as new lines)."""
    t0 = time.perf_counter()
    proc = subprocess.run([LAUNCHER] + [str(a) for a in args], cwd=cwd,
                          capture_output=True, text=True, timeout=120)
    err = proc.stderr.replace("\r", "\n")
    lines = [line.strip() for line in err.splitlines() if line.strip()]
    print("  [%.1f s] vdls-render %s -> %d: %s" % (
        time.perf_counter() - t0, " ".join(str(a) for a in args), proc.returncode,
        lines[-1] if lines else ""))
    return proc.returncode, proc.stdout, err


def check_picture(png, size=SIZE):
    """The PNG exists, has `size` and is not blank; returns it as an array."""
    if not os.path.exists(png):
        t.fail("%s was not written" % png)
    image = t.read_png(png)
    dims = image.GetDimensions()
    if dims[:2] != tuple(size):
        t.fail("%s is %dx%d, not %dx%d" % (png, dims[0], dims[1], size[0], size[1]))
    arr = t.to_numpy(image)
    changed = np.mean(np.any(np.abs(arr - arr[0, 0]) > 10, axis=2))
    if changed < 0.05:
        t.fail("%s is nearly blank (%.1f%% of pixels differ from the corner)"
               % (png, 100 * changed))
    return arr


# --- The phantom in every format --------------------------------------------------------
image = phantoms.ct_head((32, 32, 32))
voxels = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
nx, ny, nz = image.GetDimensions()


def write_vtk(writer, name, **settings):
    writer.SetFileName(path(name))
    writer.SetInputData(image)
    for method, value in settings.items():
        getattr(writer, method)(*value)
    writer.Write()
    if not os.path.exists(path(name)):
        t.fail("%s did not write %s" % (writer.GetClassName(), name))


write_vtk(vtkXMLImageDataWriter(), "head.vti", SetDataModeToBinary=())
write_vtk(vtkXMLImageDataWriter(), "head-appended.vti")      # VTK's default: appended
write_vtk(vtkMetaImageWriter(), "head.mhd")
write_vtk(vtkNIFTIImageWriter(), "head.nii.gz")
write_vtk(vtkStructuredPointsWriter(), "head.vtk", SetFileTypeToBinary=())
with open(path("head.nrrd"), "wb") as f:
    f.write(("NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\nspacings: 1 1 1\n"
             "encoding: raw\n\n" % (nx, ny, nz)).encode("ascii"))
    f.write(voxels.tobytes())
with open(path("head.slc"), "wb") as f:
    # magic, size, bits per voxel; spacing, unit type, data origin, modification,
    # compression (0: none); a 1x1 icon (three 1-byte planes); the slices, x fastest.
    f.write(("11111\n%d %d %d 8\n1.0 1.0 1.0 0 0 0 0\n1 1 X" % (nx, ny, nz)).encode("ascii"))
    f.write(b"\0\0\0")
    f.write(voxels.tobytes())

FORMATS = ["head.vti", "head-appended.vti", "head.mhd", "head.nii.gz", "head.vtk",
           "head.nrrd", "head.slc"]
print("every format:")
pictures = {}
for name in FORMATS:
    out = path(name.replace(".", "_") + ".png")
    rc, _, err = run(name, "--size", SIZE[0], SIZE[1], "-o", out)
    if rc != 0:
        t.fail("vdls-render %s exited with %d:\n%s" % (name, rc, err))
    for expected in ("reading %s: 100%%" % name, "rendering...",
                     "%dx%d composite, vdls mapper, %dx%dx%d volume" % (SIZE + (nx, ny, nz)),
                     "M samples", "-> " + out):
        if expected not in err:
            t.fail("vdls-render %s: no %r on stderr:\n%s" % (name, expected, err))
    pictures[name] = check_picture(out)
    if "decoder" in err:
        print("  (%s: VTK's XML reader failed; read by vdls.vtidecoder)" % name)

reference = pictures["head.vti"]
worst = float("inf")
for name in FORMATS[1:]:
    p = t.psnr(reference, pictures[name])
    worst = min(worst, p)
    print("PSNR %-18s against head.vti: %s dB"
          % (name, "inf" if p == float("inf") else "%.2f" % p))
    if p < FORMAT_PSNR:
        t.fail("%s renders another picture than head.vti: %.2f dB < %.0f dB"
               % (name, p, FORMAT_PSNR))

# --- Default output name, another blend, --frames ---------------------------------------
print("options:")
rc, _, err = run("head.nii.gz", "--size", 96, 96, "--blend", "maximum", "--frames", 3)
if rc != 0 or "3 frames at" not in err or "fps" not in err:
    t.fail("--frames 3 printed no fps (exit %d):\n%s" % (rc, err))
check_picture(path("head.png"), (96, 96))   # <stem>.png in the current directory

rc, _, err = run("head.vti", "--size", 96, 96, "--iso", 130, "--parallel", "--zoom", 1.3,
                 "--azimuth", 90, "--elevation", -30, "--no-shade", "--sample-distance", 0.7,
                 "-o", "iso.png")
if rc != 0 or "isosurface" not in err:
    t.fail("--iso did not render an iso-surface (exit %d):\n%s" % (rc, err))
check_picture(path("iso.png"), (96, 96))

# --- Other mappers ----------------------------------------------------------------------
rc, _, err = run("head.vti", "--size", SIZE[0], SIZE[1], "--mapper", "gpu", "-o", "gpu.png")
if rc != 0 or "gpu mapper" not in err:
    t.fail("--mapper gpu failed (exit %d):\n%s" % (rc, err))
p_gpu = t.psnr(reference, check_picture(path("gpu.png")))
print("PSNR vtkGPUVolumeRayCastMapper against vtkVDLSVolumeMapper: %.2f dB" % p_gpu)
if p_gpu < MAPPER_PSNR:
    t.fail("--mapper gpu differs from vdls: %.2f dB < %.0f dB" % (p_gpu, MAPPER_PSNR))

rc, _, err = run("head.vti", "--size", SIZE[0], SIZE[1], "--mapper", "fixed", "-o", "fixed.png")
if rc != 0:
    t.fail("--mapper fixed failed (exit %d):\n%s" % (rc, err))
p_fixed = t.psnr(reference, check_picture(path("fixed.png")))
print("PSNR vtkFixedPointVolumeRayCastMapper against vtkVDLSVolumeMapper: %.2f dB "
      "(not checked: another sampling and shading)" % p_fixed)

# --- Bad input: exit status 2 and a message ---------------------------------------------
print("bad input:")
sphere = vtkSphereSource()
sphere.Update()
poly = vtkPolyDataWriter()
poly.SetFileName(path("sphere.vtk"))
poly.SetInputData(sphere.GetOutput())
poly.Write()

cells = vtkImageData()
cells.SetDimensions(image.GetDimensions())
cell_values = numpy_support.numpy_to_vtk(np.zeros(cells.GetNumberOfCells(), np.uint8))
cell_values.SetName("labels")
cells.GetCellData().SetScalars(cell_values)
w = vtkXMLImageDataWriter()
w.SetFileName(path("cells.vti"))
w.SetInputData(cells)
w.SetDataModeToBinary()
w.Write()

rgb = vtkImageData()
rgb.DeepCopy(image)
three = numpy_support.numpy_to_vtk(np.stack([voxels, 255 - voxels, voxels // 2], axis=1).copy())
three.SetName("rgb")
rgb.GetPointData().SetScalars(three)
w = vtkXMLImageDataWriter()
w.SetFileName(path("rgb.vti"))
w.SetInputData(rgb)
w.Write()



def write_vti(data, name):
    w = vtkXMLImageDataWriter()
    w.SetFileName(path(name))
    w.SetInputData(data)
    w.SetDataModeToBinary()
    w.Write()


def with_scalars(values, name, components=1, cell=False):
    out = vtkImageData()
    out.SetDimensions(image.GetDimensions())
    array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values).reshape(-1, components))
    array.SetName(name)
    (out.GetCellData() if cell else out.GetPointData()).SetScalars(array)
    return out


five = np.stack([voxels] * 5, axis=1)
write_vti(with_scalars(five, "five", 5), "five.vti")
rgba = np.stack([voxels, 255 - voxels, voxels // 2, voxels], axis=1).astype(np.uint8)
write_vti(with_scalars(rgba, "rgba", 4), "rgba.vti")
head_cells = numpy_support.vtk_to_numpy(
    phantoms.ct_head((31, 31, 31)).GetPointData().GetScalars())
write_vti(with_scalars(head_cells, "density", cell=True), "head-cells.vti")
half = np.zeros((nz, ny, nx), np.uint8)
half[:, :, : nx // 2] = 1
half[: nz // 2, :, nx // 2:] = 2
write_vti(with_scalars(half.ravel(), "mask"), "mask.vti")
small = vtkImageData()
small.SetDimensions(8, 8, 8)
small.AllocateScalars(3, 1)  # VTK_UNSIGNED_CHAR
write_vti(small, "small-mask.vti")

with open(path("broken.vti"), "w") as f:
    f.write("this is not XML\n")
with open(path("head.xyz"), "w") as f:
    f.write("unknown\n")

BAD = [
    (["missing.vti"], "no such file"),
    (["head.xyz"], "unknown file type"),
    (["broken.vti"], "produced no image"),
    (["sphere.vtk"], "POLYDATA, not image data"),
    (["cells.vti"], "no point scalars"),
    (["five.vti"], "have 5 components; render one of them with --component K"),
    (["head.vti", "--rgba"], "--rgba needs 4 components"),
    (["head.vti", "--mask", "small-mask.vti"], "same dimensions"),
    (["head.vti", "--cell-data"], "only point data"),
    (["rgb.vti", "--component", 3], "out of range"),
    (["head.vti", "--mapper", "fixed", "--blend", "average"], "has no average blend"),
    (["head.vti", "-o", "head.gif"], "must be a .png"),
]
for args, message in BAD:
    rc, _, err = run(*args, "--size", 32, 32)
    if rc != 2:
        t.fail("vdls-render %s: exit %d, not 2:\n%s" % (" ".join(map(str, args)), rc, err))
    if "vdls-render: error: " not in err or message not in err:
        t.fail("vdls-render %s: no %r in the message:\n%s"
               % (" ".join(map(str, args)), message, err))

rc, _, err = run("rgb.vti", "--component", 1, "--size", SIZE[0], SIZE[1], "-o", "rgb1.png")
if rc != 0:
    t.fail("--component 1 failed (exit %d):\n%s" % (rc, err))
one = check_picture(path("rgb1.png"))

# --- Several components, cell data, masks (issue #13) ------------------------------------
print("several components, cell data, masks:")
kinds = {}
for name, args in (("rgb-all", ["rgb.vti"]), ("rgba", ["rgba.vti", "--rgba"]),
                   ("cells", ["head-cells.vti", "--cell-data"]),
                   ("masked", ["head.vti", "--mask", "mask.vti"]),
                   ("labels", ["head.vti", "--mask", "mask.vti", "--labels", "--mask-blend", 0.5]),
                   ("gpu-labels", ["head.vti", "--mask", "mask.vti", "--labels", "--mask-blend",
                                   0.5, "--mapper", "gpu"])):
    rc, _, err = run(*args, "--size", SIZE[0], SIZE[1], "-o", name + ".png")
    if rc != 0:
        t.fail("vdls-render %s failed (exit %d):\n%s" % (" ".join(map(str, args)), rc, err))
    kinds[name] = check_picture(path(name + ".png"))
for a, b, other in (("rgb-all", "--component 1", one), ("masked", "the unmasked head", reference),
                    ("labels", "the binary mask", kinds["masked"])):
    p = t.psnr(kinds[a], other)
    if not p < 30.0:
        t.fail("%s is the same picture as %s (%.1f dB)" % (a, b, p))
p = t.psnr(kinds["labels"], kinds["gpu-labels"])
print("label map, VDLS against VTK's mapper: %.1f dB" % p)
if p < 35.0:
    t.fail("the label map differs from VTK's (%.1f dB < 35)" % p)

# --- Progress: "\r" updates on a terminal, one line per step elsewhere (issue #15) --------
import io  # noqa: E402
from vdls.progress import Progress  # noqa: E402

for tty, expected in ((True, "\rreading a:   0%\rreading a:  50%\rreading a: 100%\n"
                              "\rrendering...\rrendering... frame 1/2\rrendering... frame 2/2\n"),
                      (False, "reading a:   0%\nreading a: 100%\nrendering...\n"
                              "rendering... frame 1/2\nrendering... frame 2/2\n")):
    stream = io.StringIO()
    progress = Progress(stream, tty=tty)
    for i in range(0, 100, 50):
        progress.show("reading a: %3d%%" % i)
    progress.done("reading a: 100%")
    progress.show("rendering...")
    progress.show("rendering... frame 1/2")
    progress.done("rendering... frame 2/2")
    if stream.getvalue() != expected:
        t.fail("Progress(tty=%s) wrote %r, not %r" % (tty, stream.getvalue(), expected))
# vdls-render's stderr here is a pipe: no "\r", one line per step.
rc, _, _ = run("head.vti", "--size", 32, 32, "-o", "pipe.png")
proc = subprocess.run([LAUNCHER, "head.vti", "--size", "32", "32", "-o", "pipe.png"], cwd=WORK,
                      capture_output=True, text=True, timeout=120)
if "\r" in proc.stderr or len(proc.stderr.splitlines()) > 5:
    t.fail("progress on a pipe is not one line per step:\n%r" % proc.stderr)
print("progress on a pipe: %d lines" % len(proc.stderr.splitlines()))

# --- An unexpected exception: one error line and status 2; --debug adds the traceback -----
import contextlib  # noqa: E402
from vdls import render as render_module  # noqa: E402


def broken_read(*_args, **_kwargs):
    raise KeyError("injected")


saved_read = render_module.read_volume
render_module.read_volume = broken_read
try:
    for debug in (False, True):
        captured = io.StringIO()
        with contextlib.redirect_stderr(captured):
            status = render_module.main([path("head.vti"), "-q", "-o", path("never.png")]
                                        + ["--debug"] * debug)
        lines = captured.getvalue().splitlines()
        if status != 2 or not lines or not lines[0].startswith("vdls-render: error: KeyError"):
            t.fail("an unexpected exception gave status %d and %r" % (status, lines))
        if debug != ("Traceback (most recent call last):" in lines) or \
                (not debug and len(lines) != 1):
            t.fail("--debug %s: %r" % (debug, lines))
finally:
    render_module.read_volume = saved_read
print("an unexpected exception: one error line (and with --debug the traceback)")

print("TestVDLSRender passed: worst PSNR between formats %s dB, gpu %.2f dB, fixed %.2f dB"
      % ("inf" if worst == float("inf") else "%.2f" % worst, p_gpu, p_fixed))
sys.exit(0)
