# SPDX-License-Identifier: BSD-3-Clause
"""vdls-render on damaged files (issue #17): a seeded corpus of mutations of every format it
reads, each run through the launcher in a subprocess with a timeout. Every run ends either
in a picture (exit 0 and a PNG) or in exit status 2 with exactly one line
"vdls-render: error: ..." on stderr: never a signal, a traceback, a hang, or a picture from
a file that was cut short.

    python3 TestVDLSBadFiles.py <build>/bin/vdls-render

The volumes are generated here (a 20x18x16 phantom, uint8 and int16): .vti (inline binary
and VTK's default appended, zlib-compressed), .mha, .mhd + .raw, .nii, .nii.gz, legacy .vtk
(binary and ASCII), .nrrd (raw and gzip), .nhdr + .raw, and .slc (raw and run-length
encoded slices, written by this test). The mutations: cut at 10, 50 and 99% (a detached
header's data file is cut), empty, 1% of the bytes flipped (three seeds for SLC), the header
scrambled, the data zeroed, and hand-written headers with huge, negative, zero and
non-numeric sizes, unknown types and short data. Runs go four at a time.
"""

import gzip
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from vtkmodules.vtkIOImage import vtkMetaImageWriter, vtkNIFTIImageWriter
from vtkmodules.vtkIOLegacy import vtkStructuredPointsWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

import vdls_testing as t
from vdls import phantoms

SEED = 17
TIMEOUT = 30.0          # seconds per run: a run that takes longer is a hang
CUTS = (0.1, 0.5, 0.99)

if len(sys.argv) < 2:
    t.fail("usage: TestVDLSBadFiles.py <path of vdls-render>")
LAUNCHER = os.path.abspath(sys.argv[1])
WORK = os.path.join(t.OUTPUT_DIR, "TestVDLSBadFiles")
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)

rng = random.Random(SEED)
SHAPE = (16, 18, 20)                           # z, y, x
voxels = phantoms.ct_head_array(SHAPE)
NZ, NY, NX = SHAPE


def path(name):
    return os.path.join(WORK, name)


def write_bytes(name, data):
    with open(path(name), "wb") as f:
        f.write(data)
    return name


def read_bytes(name):
    with open(path(name), "rb") as f:
        return f.read()


# --- The base files ---------------------------------------------------------------------
# Each: (name, [files it consists of], the file to mutate, where its header ends).
BASES = []


def vtk_write(writer, name, image, **settings):
    writer.SetFileName(path(name))
    writer.SetInputData(image)
    for method, value in settings.items():
        getattr(writer, method)(*value)
    writer.Write()


def header_end(data, marker):
    at = data.find(marker)
    return len(data) // 10 if at < 0 else at + len(marker)


u8 = phantoms.to_image(voxels)
i16 = phantoms.to_image((voxels.astype(np.int16) * 7 - 300))
vtk_write(vtkXMLImageDataWriter(), "inline.vti", u8, SetDataModeToBinary=())
vtk_write(vtkXMLImageDataWriter(), "appended.vti", i16)
vtk_write(vtkMetaImageWriter(), "local.mha", i16, SetCompression=(False,))
vtk_write(vtkMetaImageWriter(), "detached.mhd", u8, SetCompression=(False,))
vtk_write(vtkNIFTIImageWriter(), "plain.nii", i16)
vtk_write(vtkNIFTIImageWriter(), "packed.nii.gz", u8)
vtk_write(vtkStructuredPointsWriter(), "binary.vtk", i16, SetFileTypeToBinary=())
vtk_write(vtkStructuredPointsWriter(), "ascii.vtk", u8)
nrrd_head = ("NRRD0004\ntype: %s\ndimension: 3\nsizes: %d %d %d\nspacings: 1 1 1\n"
             "encoding: %s\n%s\n")
write_bytes("raw.nrrd", (nrrd_head % ("uint8", NX, NY, NZ, "raw", "")).encode()
            + voxels.tobytes())
write_bytes("packed.nrrd", (nrrd_head % ("short", NX, NY, NZ, "gzip", "")).encode()
            + gzip.compress((voxels.astype("<i2") * 3).tobytes()))
write_bytes("detached.nhdr", (nrrd_head % ("uint8", NX, NY, NZ, "raw",
                                           "data file: detached-nhdr.raw\n")).encode())
write_bytes("detached-nhdr.raw", voxels.tobytes())
slc_head = "11111\n%d %d %d 8\n1.0 1.0 1.0\n1 6 0 %d\n2 2 X"


def rle(plane):
    """SLC run-length encoding of one slice: literal runs of up to 127 bytes, 0 at the end
    (with a few repeated runs, so that both kinds are read)."""
    out, pos, data = bytearray(), 0, plane.tobytes()
    while pos < len(data):
        run = 1
        while pos + run < len(data) and run < 127 and data[pos + run] == data[pos]:
            run += 1
        if run >= 3:
            out += bytes((run, data[pos]))
            pos += run
            continue
        n = min(127, len(data) - pos)
        out += bytes((0x80 | n,)) + data[pos:pos + n]
        pos += n
    return bytes(out) + b"\0"


write_bytes("raw.slc", (slc_head % (NX, NY, NZ, 0)).encode() + b"\1" * 12 + voxels.tobytes())
packed = b"".join(b"%d X" % len(rle(voxels[z])) + rle(voxels[z]) for z in range(NZ))
write_bytes("packed.slc", (slc_head % (NX, NY, NZ, 1)).encode() + b"\1" * 12 + packed)

for name, files, target, marker in (
        ("inline.vti", ["inline.vti"], "inline.vti", b"<PointData"),
        ("appended.vti", ["appended.vti"], "appended.vti", b"_"),
        ("local.mha", ["local.mha"], "local.mha", b"ElementDataFile = LOCAL\n"),
        ("detached.mhd", ["detached.mhd", "detached.raw"], "detached.raw", None),
        ("plain.nii", ["plain.nii"], "plain.nii", None),
        ("packed.nii.gz", ["packed.nii.gz"], "packed.nii.gz", None),
        ("binary.vtk", ["binary.vtk"], "binary.vtk", b"LOOKUP_TABLE default\n"),
        ("ascii.vtk", ["ascii.vtk"], "ascii.vtk", b"LOOKUP_TABLE default\n"),
        ("raw.nrrd", ["raw.nrrd"], "raw.nrrd", b"\n\n"),
        ("packed.nrrd", ["packed.nrrd"], "packed.nrrd", b"\n\n"),
        ("detached.nhdr", ["detached.nhdr", "detached-nhdr.raw"], "detached-nhdr.raw", None),
        ("raw.slc", ["raw.slc"], "raw.slc", b"X"),
        ("packed.slc", ["packed.slc"], "packed.slc", b"X")):
    data = read_bytes(target)
    if marker is None:
        end = 352 if target.endswith(".nii") else 0
    else:
        end = header_end(data, marker)
    BASES.append((name, files, target, end))

# --- The corpus: (case name, file to render, whether it must fail: cut short or wrong) ---
CORPUS = []


def variant(base, tag, data, cut=False):
    """A copy of `base`'s files with its target file's bytes replaced by `data`."""
    name, files, target, _ = base
    folder = "%s-%s" % (name.replace(".", "_"), tag)
    os.makedirs(path(folder))
    for f in files:
        body = data if f == target else read_bytes(f)
        write_bytes(os.path.join(folder, f), body)
    CORPUS.append(("%s %s" % (name, tag), os.path.join(folder, name), cut))


for base in BASES:
    name, files, target, end = base
    data = read_bytes(target)
    variant(base, "intact", data)
    for fraction in CUTS:
        variant(base, "cut%02d" % round(100 * fraction), data[:int(fraction * len(data))], True)
    if name in ("inline.vti", "detached.mhd", "packed.slc"):   # one code path for all
        variant(base, "empty", b"", True)
    # vtkSLCReader's crashes were on flipped bytes: three seeds for SLC, one elsewhere.
    for seed in ((1, 2, 3) if name.endswith(".slc") else (1,)):
        flipped = bytearray(data)
        for i in random.Random(SEED * 100 + seed).sample(range(len(data)), len(data) // 100 + 1):
            flipped[i] ^= 1 << rng.randrange(8)
        variant(base, "flip%d" % seed, bytes(flipped))
    if end > 0 and name in ("inline.vti", "local.mha", "binary.vtk", "raw.nrrd", "raw.slc",
                            "packed.slc"):
        head = bytearray(data[:end])
        rng.shuffle(head)
        variant(base, "scrambled", bytes(head) + data[end:])
    if name in ("local.mha", "plain.nii", "binary.vtk", "raw.slc", "packed.slc"):
        zeroed = data[:end] + bytes(len(data) - end - 1) + data[-1:]
        variant(base, "zeroed", zeroed)


def hand_written(name, text, data_name=None, data=b""):
    folder = "hand-%d" % len(CORPUS)
    os.makedirs(path(folder))
    if data_name:
        write_bytes(os.path.join(folder, data_name), data)
    body = text if isinstance(text, bytes) else text.encode("latin-1")
    write_bytes(os.path.join(folder, name), body)
    CORPUS.append(("hand-written %s %r" % (name, body[:70]), os.path.join(folder, name),
                   True))  # each one is wrong: an error, never a picture


MHD = "NDims = 3\nDimSize = %s\nElementType = %s\nElementDataFile = data.raw\n"
for sizes, etype, nbytes in (("100000 100000 100000", "MET_UCHAR", 4096),
                             ("-64 64 64", "MET_UCHAR", 4096),
                             ("64 abc 64", "MET_UCHAR", 4096), ("64 64", "MET_UCHAR", 4096),
                             ("16 16 16", "MET_QUATERNION", 4096),
                             ("64 64 64", "MET_UCHAR", 1000),
                             ("4294967297 1 1", "MET_UCHAR", 4096),
                             ("16 16 16", "MET_FLOAT", 4096)):
    hand_written("h.mhd", MHD % (sizes, etype), "data.raw",
                 bytes(rng.randrange(256) for _ in range(nbytes)))
hand_written("h.mha", "NDims = 3\nDimSize = 16 16 16\nElementType = MET_UCHAR\n"
             "ElementDataFile = LOCAL\n" + "x" * 100)
hand_written("h.mha", "NDims = 99999999999\nDimSize = 16 16 16\nElementDataFile = LOCAL\n")
hand_written("h.mhd", "NDims = 3\nDimSize = 16 16 16\nElementType = MET_UCHAR\n"
             "ElementDataFile = nowhere.raw\n")
for sizes in ("100000 100000 100000", "-16 16 16", "16 x 16", "0 16 16"):
    hand_written("h.nrrd", (nrrd_head % ("uint8", 0, 0, 0, "raw", "")).replace(
        "0 0 0", sizes) + "\0" * 4096)
hand_written("h.nrrd", nrrd_head % ("quaternion", 16, 16, 16, "raw", "") + "\0" * 4096)
hand_written("h.nrrd", nrrd_head % ("uint8", 16, 16, 16, "bzip2", "") + "\0" * 4096)
VTK_HEAD = ("# vtk DataFile Version 3.0\nhand\nBINARY\nDATASET STRUCTURED_POINTS\n"
            "DIMENSIONS %s\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA %s\n"
            "SCALARS s %s\nLOOKUP_TABLE default\n")
for dims, points, vtype in (("100000 100000 100000", "1000000000000000", "unsigned_char"),
                            ("-16 16 16", "4096", "unsigned_char"),
                            ("16 16 16", "4097", "unsigned_char"),
                            ("16 16 x", "4096", "unsigned_char"),
                            ("16 16 16", "4096", "quaternion")):
    hand_written("h.vtk", VTK_HEAD % (dims, points, vtype) + "\0" * 4096)
# A damaged header whose bytes are not UTF-8 (VTK's message about it came back as bytes).
hand_written("h.vtk", (VTK_HEAD % ("16 16 16", "4096", "unsigned_char")).encode().replace(
    b"STRUCTURED_POINTS", b"STRUC\xe9\xffTURED_POINTS") + bytes(4096))
hand_written("h.vtk", (VTK_HEAD % ("16 16 16", "4096", "unsigned_char")).encode().replace(
    b"SCALARS s", b"SCA\xe9\xffLARS s") + bytes(4096))
for sizes in ("100000 100000 100000", "-16 16 16", "16 16 x"):
    hand_written("h.slc", (slc_head % (0, 0, 0, 0)).replace("0 0 0 8", sizes + " 8")
                 + "\1" * 12 + "\0" * 4096)
nifti = bytearray(read_bytes("plain.nii"))
# NIfTI-1 dims are int16: 32767 is the largest (numpy 2 refuses 100000; numpy 1 wrapped it).
for dim in ((3, 32767, 32767, 32767), (3, -20, 18, 16), (3, 20, 18, 0), (9, 20, 18, 16)):
    patched = bytearray(nifti)
    patched[40:48] = np.array(dim, "<i2").tobytes()
    hand_written("h.nii", bytes(patched))
patched = bytearray(nifti)
patched[70:72] = np.array([1234], "<i2").tobytes()
hand_written("h.nii", bytes(patched))
hand_written("h.vti", read_bytes("inline.vti").replace(b'WholeExtent="0 19', b'WholeExtent="0 99999'))
hand_written("h.vti", read_bytes("inline.vti").replace(b'WholeExtent="0 19', b'WholeExtent="0 -19'))


# --- Run them ---------------------------------------------------------------------------
def run(case):
    label, file, must_fail = case
    png = path(file + ".png")
    t0 = time.perf_counter()
    try:
        proc = subprocess.run([LAUNCHER, path(file), "--size", "24", "24", "-q", "-o", png],
                              capture_output=True, text=True, errors="replace",
                              timeout=TIMEOUT, cwd=WORK)
    except subprocess.TimeoutExpired:
        return label, "hung (no end after %g s)" % TIMEOUT, None, 0.0
    seconds = time.perf_counter() - t0
    err = proc.stderr
    lines = [line for line in err.splitlines() if line.strip()]
    rc = proc.returncode
    if rc < 0:
        return label, "killed by %s" % signal.Signals(-rc).name, err, seconds
    if "Traceback" in err:
        return label, "a traceback", err, seconds
    if rc == 0:
        if not os.path.exists(png):
            return label, "exit 0 without a picture", err, seconds
        if must_fail:
            return label, "a picture from a file that was cut short or wrong", err, seconds
        return label, None, "picture", seconds
    if rc != 2:
        return label, "exit status %d" % rc, err, seconds
    errors = [line for line in lines if line.startswith("vdls-render: error: ")]
    if len(errors) != 1 or len(lines) != 1:
        return label, "%d lines on stderr, not one error line" % len(lines), err, seconds
    if os.path.exists(png):
        return label, "exit 2 but a picture was written", err, seconds
    return label, None, errors[0], seconds


print("corpus: %d files from %d base files (seed %d)" % (len(CORPUS), len(BASES), SEED))
t_start = time.perf_counter()
with ThreadPoolExecutor(max_workers=4) as pool:
    results = list(pool.map(run, CORPUS))
elapsed = time.perf_counter() - t_start

failures, pictures = [], 0
for label, problem, detail, seconds in results:
    if problem:
        failures.append((label, problem, detail))
        print("FAIL %-44s %s\n%s" % (label, problem, detail or ""))
        continue
    pictures += detail == "picture"
    print("  %-44s [%4.1f s] %s" % (label, seconds, detail[:150]))
for label in ("intact",):
    for base in BASES:
        case = [r for r in results if r[0] == "%s %s" % (base[0], label)][0]
        if case[2] != "picture":
            failures.append((case[0], "the intact file did not render", case[2]))
            print("FAIL %s: the intact file did not render: %s" % (case[0], case[2]))
errors = sum(1 for r in results if r[1] is None and r[2] != "picture")
print("%d runs in %.1f s: %d pictures, %d errors, %d failures"
      % (len(results), elapsed, pictures, errors, len(failures)))
if failures:
    t.fail("%d of %d damaged files misbehaved, first: %s: %s"
           % (len(failures), len(results), failures[0][0], failures[0][1]))
print("TestVDLSBadFiles passed")
sys.exit(0)
