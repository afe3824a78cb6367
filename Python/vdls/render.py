# SPDX-License-Identifier: BSD-3-Clause
"""vdls-render: render a volume file offscreen into a PNG with the VDLS mapper.

    vdls-render head.vti                          # composite, ct-head preset, head.png
    vdls-render head.nii.gz --blend maximum --size 800 600 -o mip.png
    vdls-render scan.mha --preset ct-bone --azimuth 90 --mapper gpu
    vdls-render scan.nrrd --window 40 400 --frames 8  # time 8 rotating frames

Reads any volume VTK reads, by extension: .vti (vtkXMLImageDataReader), .mha/.mhd
(vtkMetaImageReader), .nii/.nii.gz (vtkNIFTIImageReader), .nrrd/.nhdr (vtkNrrdReader),
.slc (vdls.volumefiles' own decoder, not vtkSLCReader) and legacy .vtk
(vtkStructuredPointsReader; the file must hold structured points / image data).

Damaged files: before a reader sees a file, `vdls.volumefiles.check_file` checks what its
header declares (positive sizes within limits and memory, a known element type, at least
the declared bytes of data); VTK's readers run in a child process, so that a crash inside
one is reported as an error; the errors and warnings VTK emits while reading, the reader's
error code and the image read against the header are checked afterwards. A file that does
not pass is an error that names the file and the fault, never a picture. The volume needs one point-scalar component (``--array`` picks a
point array by name, ``--component`` one component of a multi-component array).

Transfer-function presets (``--preset``):

* ``ct-head``: the project's CT-like table (skin, soft tissue, lesions, bone), placed at
  fixed fractions of the data's scalar range (relative; the default for composite and
  iso-surface, and what ``vdls.demo`` and the examples use).
* ``ct-bone``, ``ct-soft-tissue``: absolute Hounsfield units, for CT data stored in HU
  (bone from about 150 HU; soft tissue from -160 to 240 HU).
* ``mr``: relative to the scalar range (an opacity ramp from 10 % of the range, warm
  grey colours).
* ``grey-ramp``: relative, the paper's semi-transparent filter R = G = B = alpha = D over
  the whole range (the default for maximum, minimum, average and additive).

``--window LO HI`` is a grey ramp over [LO, HI] in data units instead of a preset.

Exit status: 0 on success, 2 for a usage or input error or any other failure (one line
"vdls-render: error: ..." on stderr; ``--debug`` adds the traceback).
"""

import argparse
import base64
import lzma
import os
import pickle
import re
import signal
import sys
import time
import traceback
import xml.etree.ElementTree as ElementTree
import zlib

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkImagingCore import vtkImageExtractComponents
from vtkmodules.vtkIOImage import (vtkJPEGWriter, vtkMetaImageReader, vtkNIFTIImageReader,
                                   vtkNrrdReader, vtkPNGWriter, vtkSLCReader)
from vtkmodules.vtkIOLegacy import vtkDataSetReader, vtkStructuredPointsReader
from vtkmodules.vtkIOXML import vtkXMLImageDataReader
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import (vtkFixedPointVolumeRayCastMapper,
                                           vtkGPUVolumeRayCastMapper)
# The OpenGL implementations behind the abstract render window and GPU mapper.
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

from vdls import volumefiles

PROG = "vdls-render"

# Readers by file-name ending (lower case); longest endings are tried first.
READERS = {
    ".vti": vtkXMLImageDataReader,
    ".mha": vtkMetaImageReader,
    ".mhd": vtkMetaImageReader,
    ".nii": vtkNIFTIImageReader,
    ".nii.gz": vtkNIFTIImageReader,
    ".nrrd": vtkNrrdReader,
    ".nhdr": vtkNrrdReader,
    ".slc": vtkSLCReader,   # by name only: read by volumefiles.read_slc
    ".vtk": vtkStructuredPointsReader,
}

BLEND_SETTERS = {
    "composite": "SetBlendModeToComposite",
    "maximum": "SetBlendModeToMaximumIntensity",
    "minimum": "SetBlendModeToMinimumIntensity",
    "average": "SetBlendModeToAverageIntensity",
    "additive": "SetBlendModeToAdditive",
    "isosurface": "SetBlendModeToIsoSurface",
}

# Blend modes vtkFixedPointVolumeRayCastMapper implements.
FIXED_BLENDS = ("composite", "maximum", "minimum", "additive")

PRESETS = ("ct-head", "ct-bone", "ct-soft-tissue", "mr", "grey-ramp")


class RenderError(Exception):
    """A usage or input problem: reported as one line on stderr, exit status 2."""


class Progress:
    """Progress on stderr. On a terminal one line rewritten in place ("\\r"), ended by
    `done`; elsewhere (a pipe, a log file) one line with a newline each time the step
    changes (the text without its percentage or count) and the line given to `done`."""

    def __init__(self, stream=None, quiet=False, tty=None):
        self.stream = stream or sys.stderr
        self.quiet = quiet
        if tty is None:
            isatty = getattr(self.stream, "isatty", None)
            try:
                tty = bool(isatty and isatty())
            except (ValueError, OSError):
                tty = False
        self.tty = tty
        self.width = 0
        self.last = None
        self.step = None

    @staticmethod
    def step_of(text):
        """`reading head.vti:` for `reading head.vti:  37%`: the text without numbers."""
        return re.sub(r"\s*[\d./%]+", " #", text)

    def show(self, text):
        if self.quiet or text == self.last:
            return
        self.last = text
        if not self.tty:
            step = self.step_of(text)
            if step != self.step:
                self.step = step
                self.stream.write(text + "\n")
                self.stream.flush()
            return
        pad = max(0, self.width - len(text))
        self.stream.write("\r" + text + " " * pad)
        self.stream.flush()
        self.width = len(text)

    def clear(self):
        """Erases an unfinished progress line."""
        if self.width and not self.quiet and self.tty:
            self.stream.write("\r" + " " * self.width + "\r")
            self.stream.flush()
        self.width = 0
        self.last = None
        self.step = None

    def done(self, text):
        if self.quiet:
            return
        if self.tty:
            self.show(text)
            self.stream.write("\n")
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
        self.width = 0
        self.last = None
        self.step = None


def reader_for(path):
    """The reader class for `path` by its ending, or RenderError."""
    name = path.lower()
    for ending in sorted(READERS, key=len, reverse=True):
        if name.endswith(ending):
            return READERS[ending]
    raise RenderError("%s: unknown file type (readable: %s)"
                      % (path, " ".join(sorted(READERS))))


def output_stem(path):
    """`head` for head.nii.gz, head.vti, ...: the default output is `<stem>.png`."""
    base = os.path.basename(path)
    name = base.lower()
    for ending in sorted(READERS, key=len, reverse=True):
        if name.endswith(ending):
            return base[:len(base) - len(ending)] or base
    return os.path.splitext(base)[0]


def read_volume(path, progress, array=None, component=None):
    """Reads `path` into a vtkImageData with one point-scalar component.

    Reader progress events are shown as a percentage. Raises RenderError for a missing
    file, an unknown ending, a file whose header or data is damaged or cut short (checked
    before reading, `vdls.volumefiles`, and after: VTK's errors and warnings, the reader's
    error code, the image against the header), a reader that crashed or produced no image,
    an image without point scalars, and multi-component scalars without `component`.
    """
    check_input(path)
    try:
        declared = volumefiles.check_file(path)
    except volumefiles.BadFile as error:
        raise RenderError(str(error))
    label = "reading %s" % os.path.basename(path)
    progress.show("%s: %3d%%" % (label, 0))
    note = ""
    if path.lower().endswith(".slc"):
        # vtkSLCReader writes past its buffers on a damaged run-length slice: our decoder.
        try:
            image = volumefiles.read_slc(
                path, lambda f: progress.show("%s: %3d%%" % (label, int(100 * f))))
        except volumefiles.BadFile as error:
            raise RenderError(str(error))
        reader_name, detail, failed = "vdls.volumefiles.read_slc", "", False
    else:
        result = read_isolated(path, progress, label)
        reader_name = result["reader"]
        detail = first_error(result["log"])
        failed = result["failed"]
        image = result["image"]
        if (result["reader"] == "vtkXMLImageDataReader" and image is not None
                and image.GetNumberOfPoints() == 0 and has_appended_data(path)):
            # This platform's expat (2.5.0 with 2.6's reparse deferral backported) makes
            # VTK 9.2's XML parser fail on appended data, VTK's default layout (VTK issue
            # 19258).
            note = " (appended data: read by vdls.render's decoder)"
            progress.show("%s: %3d%%%s" % (label, 0, note))
            try:
                image = read_appended_vti(path)
            except (ValueError, KeyError, IndexError, TypeError, OSError, zlib.error,
                    lzma.LZMAError, ElementTree.ParseError) as error:
                raise RenderError("%s: cannot decode the appended XML data: %s%s"
                                  % (path, error, detail))
            failed = False
    progress.done("%s: %3d%%%s" % (label, 100, note))
    if failed and image is not None and image.GetNumberOfPoints() > 0:
        raise RenderError("%s: %s failed%s" % (path, reader_name, detail or
                                                " (error code %s)" % result.get("code")))
    try:
        volumefiles.check_image(path, image, declared)
    except volumefiles.BadFile as error:
        raise RenderError(str(error) + detail)

    if not isinstance(image, vtkImageData):
        kind = image.GetClassName() if image is not None else "nothing"
        raise RenderError("%s: %s produced %s, not image data%s"
                          % (path, reader_name, kind, detail))
    if image.GetNumberOfPoints() == 0:
        raise RenderError("%s: %s produced no image%s" % (path, reader_name, detail))
    dims = image.GetDimensions()
    if min(dims) < 2:
        raise RenderError("%s: %s produced a %dx%dx%d image; a volume needs at least 2 "
                          "samples along each axis%s"
                          % (path, reader_name, dims[0], dims[1], dims[2], detail))

    point_data = image.GetPointData()
    if array is not None:
        data = point_data.GetArray(array)
        if data is None:
            raise RenderError("%s: no point array named %r (point arrays: %s)"
                              % (path, array, array_names(point_data) or "none"))
        point_data.SetActiveScalars(array)
    scalars = point_data.GetScalars()
    if scalars is None:
        names = array_names(point_data)
        if names:
            raise RenderError("%s: the image has no active point scalars; pick one of the "
                              "point arrays with --array NAME: %s" % (path, names))
        cell = image.GetCellData().GetNumberOfArrays()
        raise RenderError("%s: the image has no point scalars%s" % (
            path, " (only cell data; the mappers need point data)" if cell else ""))

    ncomp = scalars.GetNumberOfComponents()
    if component is not None:
        if not 0 <= component < ncomp:
            raise RenderError("%s: --component %d is out of range: the scalars have %d "
                              "component%s" % (path, component, ncomp, "s" * (ncomp > 1)))
        if ncomp > 1:
            extract = vtkImageExtractComponents()
            extract.SetInputData(image)
            extract.SetComponents(component)
            extract.Update()
            image = extract.GetOutput()
    elif ncomp > 1:
        raise RenderError("%s: the scalars %r have %d components; render one of them with "
                          "--component K (0..%d)"
                          % (path, scalars.GetName() or "", ncomp, ncomp - 1))
    return image


def run_reader(path, progress, label):
    """Runs VTK's reader for `path` in this process; returns a dict: the reader's class
    name, the image (or None), its log (errors and warnings VTK printed or the reader sent
    as events), whether it failed (an error event or message, or a non-zero error code)
    and its error code."""
    reader = reader_for(path)()
    reader.SetFileName(path)
    if isinstance(reader, vtkDataSetReader) or hasattr(reader, "ReadAllScalarsOn"):
        reader.ReadAllScalarsOn()
    events, kinds = [], set()

    def report(obj, _event):
        progress.show("%s: %3d%%" % (label, int(100 * obj.GetProgress())))

    @calldata_type(VTK_STRING)
    def message(_obj, event, text=None):
        kinds.add(event)
        events.append(as_text(text))

    reader.AddObserver("ProgressEvent", report)
    reader.AddObserver("ErrorEvent", message)
    reader.AddObserver("WarningEvent", message)

    # VTK's readers print their errors on the output window; collect them instead, so that
    # a broken file gives one clear line.
    previous = vtkOutputWindow.GetInstance()
    verbosity = vtkLogger.GetCurrentVerbosityCutoff()
    messages = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(messages)
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    try:
        reader.Update()
    finally:
        vtkOutputWindow.SetInstance(previous)
        vtkLogger.SetStderrVerbosity(verbosity)
    log = "\n".join(events + [as_text(messages.GetOutput())])
    code = getattr(reader, "GetErrorCode", lambda: 0)()
    # A warning while reading is a failure too: the readers warn of short reads.
    failed = bool(kinds) or "ERROR" in log or "Warning" in log or code != 0
    return {"reader": reader.GetClassName(), "image": reader.GetOutputDataObject(0),
            "log": log, "failed": failed, "code": code}


def as_text(text):
    """VTK's Python wrapping gives a string that is not UTF-8 (a damaged file's bytes in a
    message) as bytes: text either way."""
    if text is None:
        return ""
    if isinstance(text, bytes):
        return text.decode("utf-8", "replace")
    return str(text)


def image_to_payload(image):
    """A picklable copy of a vtkImageData's geometry and numeric point and cell arrays."""
    if not isinstance(image, vtkImageData):
        return {"class": image.GetClassName() if image is not None else None}
    payload = {"class": "vtkImageData", "extent": image.GetExtent(),
               "origin": image.GetOrigin(), "spacing": image.GetSpacing(),
               "direction": [image.GetDirectionMatrix().GetElement(i, j)
                             for i in range(3) for j in range(3)]}
    for key, data in (("point", image.GetPointData()), ("cell", image.GetCellData())):
        arrays = []
        for i in range(data.GetNumberOfArrays()):
            array = data.GetArray(i)       # numeric arrays only (None for others)
            if array is None or array.GetDataType() == 1:  # VTK_BIT
                continue
            arrays.append((array.GetName(), array.GetNumberOfComponents(),
                           array.GetDataType(), numpy_support.vtk_to_numpy(array).copy()))
        scalars = data.GetScalars()
        payload[key] = (arrays, scalars.GetName() if scalars is not None else None)
    return payload


def payload_to_image(payload):
    """The vtkImageData of `image_to_payload`, or None where the reader made none."""
    if payload.get("class") != "vtkImageData":
        return None
    image = vtkImageData()
    image.SetExtent(*payload["extent"])
    image.SetOrigin(*payload["origin"])
    image.SetSpacing(*payload["spacing"])
    image.SetDirectionMatrix(*payload["direction"])
    for key, data in (("point", image.GetPointData()), ("cell", image.GetCellData())):
        arrays, active = payload[key]
        for name, ncomp, vtype, values in arrays:
            array = numpy_support.numpy_to_vtk(values, deep=1, array_type=vtype)
            array.SetNumberOfComponents(ncomp)
            array.SetNumberOfTuples(len(values) // ncomp if values.ndim == 1 else len(values))
            array.SetName(name)
            if name is not None and name == active:
                data.SetScalars(array)
            else:
                data.AddArray(array)
    return image


def read_isolated(path, progress, label):
    """`run_reader` in a child process (fork): a reader that crashes (a signal: an abort on
    a heap corruption, a segmentation fault, out of memory) takes the child down, not this
    process, and is a RenderError. The image comes back through a pipe."""
    if not hasattr(os, "fork"):
        return run_reader(path, progress, label)
    sys.stderr.flush()
    rfd, wfd = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: read, send, exit without Python's clean-up
        status = 0
        try:
            os.close(rfd)
            # Some readers (MetaIO) print on std::cout and std::cerr themselves: catch those
            # in a file, so that the parent's error stays one line; progress keeps stderr.
            progress.stream = os.fdopen(os.dup(2), "w")
            captured = os.open(os.devnull, os.O_WRONLY)
            capture_file = None
            try:
                import tempfile
                capture_file = tempfile.TemporaryFile()
                captured = capture_file.fileno()
            except OSError:
                pass
            os.dup2(captured, 1)
            os.dup2(captured, 2)
            try:
                result = run_reader(path, progress, label)
                result["image"] = image_to_payload(result["image"])
            except BaseException as error:  # noqa: B902 (reported by the parent)
                result = {"exception": "%s: %s" % (type(error).__name__, error)}
            if capture_file is not None and "log" in result:
                capture_file.seek(0)
                printed = as_text(capture_file.read(1 << 16)).strip()
                if printed:
                    result["log"] += "\n" + printed
                    result["failed"] = True
            data = pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL)
            with os.fdopen(wfd, "wb") as pipe:
                pipe.write(data)
            progress.stream.flush()
        except BaseException:  # noqa: B902
            status = 3
        os._exit(status)
    os.close(wfd)
    with os.fdopen(rfd, "rb") as pipe:
        data = pipe.read()
    _, status = os.waitpid(pid, 0)
    reader = reader_for(path).__name__
    if os.WIFSIGNALED(status):
        number = os.WTERMSIG(status)
        try:
            name = signal.Signals(number).name
        except ValueError:
            name = "signal %d" % number
        raise RenderError("%s: %s crashed reading it (%s); the file is damaged or not a "
                          "valid %s file" % (path, reader, name, reader_for_label(path)))
    try:
        result = pickle.loads(data)
    except Exception:  # noqa: B902 (a child that died half way)
        raise RenderError("%s: %s failed reading it (its process ended with status %d)"
                          % (path, reader, os.WEXITSTATUS(status) if os.WIFEXITED(status)
                             else -1))
    if "exception" in result:
        raise RenderError("%s: %s failed reading it (%s)" % (path, reader, result["exception"]))
    result["image"] = payload_to_image(result["image"])
    return result


def reader_for_label(path):
    """The file type of `path` by its ending: `.nii.gz`, `.mhd`, ..."""
    name = path.lower()
    for ending in sorted(READERS, key=len, reverse=True):
        if name.endswith(ending):
            return ending
    return os.path.splitext(path)[1]


# VTK XML data types as numpy types (byte order added when reading).
XML_TYPES = {
    "Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4",
    "UInt32": "u4", "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8",
}


def has_appended_data(path):
    """Whether the XML file at `path` keeps its arrays in an <AppendedData> section."""
    with open(path, "rb") as f:
        return b"<AppendedData" in f.read()


def read_appended_vti(path):
    """Reads a VTK XML image file (.vti) with appended, inline binary or ASCII arrays,
    raw or base64, uncompressed or zlib/LZMA-compressed, into vtkImageData.

    VTK's own reader does this, except on platforms where its expat parser fails on
    appended data; then this decoder stands in.
    """
    with open(path, "rb") as f:
        raw = f.read()
    start = raw.find(b"<AppendedData")
    if start < 0:
        head, blob, encoding = raw, b"", "raw"
    else:
        tag_end = raw.index(b">", start)
        tag = raw[start:tag_end].decode("ascii", "replace")
        match = re.search(r'encoding\s*=\s*"(\w+)"', tag)
        encoding = match.group(1) if match else "raw"
        blob = raw[raw.index(b"_", tag_end) + 1:]
        head = raw[:start] + b"</VTKFile>"
    root = ElementTree.fromstring(head)
    if root.get("type") != "ImageData":
        raise ValueError("not an ImageData file (type %r)" % root.get("type"))
    order = ">" if root.get("byte_order") == "BigEndian" else "<"
    header = np.dtype(order + ("u8" if root.get("header_type") == "UInt64" else "u4"))
    compressor = root.get("compressor")
    decompress = None
    if compressor == "vtkZLibDataCompressor":
        decompress = zlib.decompress
    elif compressor == "vtkLZMADataCompressor":
        decompress = lzma.decompress
    elif compressor:
        raise ValueError("compressor %s is not supported here" % compressor)

    grid = root.find("ImageData")
    whole = [int(v) for v in grid.get("WholeExtent").split()]
    image = vtkImageData()
    image.SetExtent(*whole)
    image.SetOrigin(*[float(v) for v in grid.get("Origin", "0 0 0").split()])
    image.SetSpacing(*[float(v) for v in grid.get("Spacing", "1 1 1").split()])
    if grid.get("Direction"):
        image.SetDirectionMatrix(*[float(v) for v in grid.get("Direction").split()])
    dims = [whole[2 * i + 1] - whole[2 * i] + 1 for i in range(3)]

    for section, attributes, cells in (("PointData", image.GetPointData(), 0),
                                       ("CellData", image.GetCellData(), 1)):
        shape = [max(d - cells, 1) for d in dims][::-1]  # z, y, x
        collected = {}
        for piece in grid.findall("Piece"):
            extent = [int(v) for v in piece.get("Extent").split()]
            node = piece.find(section)
            if node is None:
                continue
            for element in node.findall("DataArray"):
                name = element.get("Name") or "array%d" % len(collected)
                ncomp = int(element.get("NumberOfComponents", "1"))
                dtype = np.dtype(order + XML_TYPES[element.get("type")])
                values = decode_array(element, blob, encoding, header, decompress, dtype)
                size = [max(extent[2 * i + 1] - extent[2 * i] + 1 - cells, 1)
                        for i in range(3)][::-1]
                values = values[:int(np.prod(size)) * ncomp].reshape(size + [ncomp])
                if name not in collected:
                    collected[name] = np.zeros(shape + [ncomp], dtype=dtype.newbyteorder("="))
                lo = [extent[2 * i] - whole[2 * i] for i in range(3)][::-1]
                collected[name][lo[0]:lo[0] + size[0], lo[1]:lo[1] + size[1],
                                lo[2]:lo[2] + size[2]] = values
        for name, values in collected.items():
            flat = values.reshape(-1, values.shape[-1])
            kind = 15 if flat.dtype == np.int8 else None  # VTK_SIGNED_CHAR
            array = numpy_support.numpy_to_vtk(np.ascontiguousarray(flat), deep=True,
                                               array_type=kind)
            array.SetName(name)
            attributes.AddArray(array)
        first = grid.find("Piece/" + section)
        if first is not None and first.get("Scalars") in collected:
            attributes.SetActiveScalars(first.get("Scalars"))
    return image


def decode_array(element, blob, encoding, header, decompress, dtype):
    """The values of one XML DataArray element as a flat numpy array."""
    form = element.get("format", "ascii")
    if form == "ascii":
        return np.array((element.text or "").split(), dtype=dtype.newbyteorder("="))
    if form == "appended":
        offset = int(element.get("offset", "0"))
        data = blob[offset:]
        text = encoding == "base64"
    else:  # inline binary: base64 text
        data = re.sub(r"\s+", "", element.text or "").encode("ascii")
        text = True
    hs = header.itemsize
    if not text:
        if decompress is None:
            n = int(np.frombuffer(data[:hs], header)[0])
            payload = data[hs:hs + n]
        else:
            nb = int(np.frombuffer(data[:hs], header)[0])
            sizes = np.frombuffer(data[3 * hs:(3 + nb) * hs], header).astype(np.int64)
            pos = (3 + nb) * hs
            blocks = []
            for size in sizes:
                blocks.append(decompress(data[pos:pos + size]))
                pos += size
            payload = b"".join(blocks)
    else:
        def b64(pos, nbytes):
            chars = 4 * ((nbytes + 2) // 3)
            return base64.b64decode(data[pos:pos + chars]), pos + chars
        if decompress is None:
            first, _ = b64(0, hs)
            n = int(np.frombuffer(first[:hs], header)[0])
            payload = b64(0, hs + n)[0][hs:hs + n]
        else:
            first, _ = b64(0, 3 * hs)
            nb = int(np.frombuffer(first[:hs], header)[0])
            head, pos = b64(0, (3 + nb) * hs)
            sizes = np.frombuffer(head[3 * hs:(3 + nb) * hs], header).astype(np.int64)
            packed, _ = b64(pos, int(sizes.sum()))
            blocks, at = [], 0
            for size in sizes:
                blocks.append(decompress(packed[at:at + size]))
                at += size
            payload = b"".join(blocks)
    return np.frombuffer(payload, dtype).astype(dtype.newbyteorder("="), copy=False)


def check_input(path):
    """RenderError unless `path` is an existing file with a readable ending."""
    if not os.path.exists(path):
        raise RenderError("%s: no such file" % path)
    if os.path.isdir(path):
        raise RenderError("%s: is a directory, not a volume file" % path)
    reader_for(path)


def first_error(text):
    """The first message of VTK's error output, as ` (message)`, or ''."""
    for line in (text or "").splitlines():
        line = line.strip()
        if not line or line.startswith(("ERROR:", "Warning:", "Generic Warning:", "In ")):
            continue
        # "vtkXMLImageDataReader (0x5581...): Error opening ..." -> "Error opening ..."
        line = re.sub(r"^\w+ \(0x[0-9a-fA-F]+\): ", "", line)
        return " (%s)" % line[:200]
    return ""


def array_names(point_data):
    names = [point_data.GetArrayName(i) for i in range(point_data.GetNumberOfArrays())]
    return ", ".join(n for n in names if n)


def preset_functions(name, lo, hi):
    """Colour and opacity transfer functions of preset `name` for data range [lo, hi].

    Returns (color, opacity, absolute): `absolute` is the [a, b] interval in data units
    where the preset is opaque when it is defined in absolute units, else None.
    """
    color = vtkColorTransferFunction()
    opacity = vtkPiecewiseFunction()

    def at(f):
        return lo + f * (hi - lo)

    if name == "ct-head":
        from vdls import scenes
        color, opacity = scenes.ct_transfer_functions(lo, hi)
        return color, opacity, None
    if name == "grey-ramp":
        return grey_ramp(lo, hi) + (None,)
    if name == "mr":
        for f, r, g, b in ((0.0, 0, 0, 0), (0.1, 0.25, 0.2, 0.18), (0.4, 0.75, 0.65, 0.55),
                           (1.0, 1.0, 0.97, 0.92)):
            color.AddRGBPoint(at(f), r, g, b)
        for f, a in ((0.0, 0.0), (0.1, 0.0), (0.5, 0.25), (1.0, 0.6)):
            opacity.AddPoint(at(f), a)
        return color, opacity, None
    if name == "ct-bone":
        # Hounsfield units: air and fat transparent, bone from about 150 HU.
        for v, r, g, b in ((-1024, 0, 0, 0), (-16, 0.73, 0.25, 0.30), (150, 0.85, 0.6, 0.45),
                           (641, 0.91, 0.82, 0.55), (3071, 1, 1, 1)):
            color.AddRGBPoint(v, r, g, b)
        for v, a in ((-1024, 0.0), (150, 0.0), (641, 0.72), (3071, 0.71)):
            opacity.AddPoint(v, a)
        return color, opacity, (150.0, 3071.0)
    if name == "ct-soft-tissue":
        # Hounsfield units: fat, muscle and organs between -160 and 240 HU.
        for v, r, g, b in ((-1024, 0, 0, 0), (-160, 0.55, 0.25, 0.15), (40, 0.88, 0.6, 0.5),
                           (240, 1.0, 0.94, 0.85), (3071, 1, 1, 1)):
            color.AddRGBPoint(v, r, g, b)
        for v, a in ((-1024, 0.0), (-160, 0.0), (-100, 0.05), (40, 0.25), (240, 0.6),
                     (3071, 0.6)):
            opacity.AddPoint(v, a)
        return color, opacity, (-160.0, 3071.0)
    raise RenderError("unknown preset %r (presets: %s)" % (name, ", ".join(PRESETS)))


def grey_ramp(lo, hi):
    """R = G = B = alpha, from 0 at `lo` to 1 at `hi` (the paper's semi-transparent filter)."""
    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0, 0, 0)
    color.AddRGBPoint(hi, 1, 1, 1)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 1.0)
    return color, opacity


def make_mapper(kind, blend, sample_distance):
    """The mapper `kind` (vdls, gpu, fixed) set to `blend`."""
    if kind == "vdls":
        import vdls
        mapper = vdls.vtkVDLSVolumeMapper()
    elif kind == "gpu":
        mapper = vtkGPUVolumeRayCastMapper()
    else:
        mapper = vtkFixedPointVolumeRayCastMapper()
    getattr(mapper, BLEND_SETTERS[blend])()
    if sample_distance is not None:
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetSampleDistance(sample_distance)
        if kind == "fixed":
            mapper.SetInteractiveSampleDistance(sample_distance)
    return mapper


def make_property(image, args):
    """The volume property for the options: preset or window, shading, iso value."""
    lo, hi = image.GetPointData().GetScalars().GetRange()
    if hi <= lo:
        hi = lo + 1.0
    if args.window is not None:
        wlo, whi = args.window
        if whi <= wlo:
            raise RenderError("--window LO HI needs LO < HI (got %g %g)" % (wlo, whi))
        color, opacity = grey_ramp(wlo, whi)
        absolute = None
    else:
        preset = args.preset
        if preset is None:
            preset = "ct-head" if args.blend in ("composite", "isosurface") else "grey-ramp"
        color, opacity, absolute = preset_functions(preset, lo, hi)
        if args.blend == "isosurface" and args.preset is None:
            # The surface takes its colour from the table, and is opaque.
            opacity = vtkPiecewiseFunction()
            opacity.AddPoint(lo, 1.0)
            opacity.AddPoint(hi, 1.0)
        if absolute is not None and (hi < absolute[0] or lo > absolute[1]):
            sys.stderr.write("%s: warning: preset %s is in Hounsfield units [%g, %g] but "
                             "the data range is [%g, %g]; the picture may be empty\n"
                             % (PROG, preset, absolute[0], absolute[1], lo, hi))
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.SetShade(1 if args.shade else 0)
    if args.blend == "isosurface":
        iso = args.iso if args.iso is not None else lo + 0.6 * (hi - lo)
        prop.GetIsoSurfaceValues().SetValue(0, iso)
    return prop, (lo, hi)


def check_display(window):
    """RenderError where `window` is an X window and no X display can be opened: VTK 9.2's
    vtkXOpenGLRenderWindow aborts the process then (an EGL or OSMesa build needs none)."""
    if window.GetClassName() != "vtkXOpenGLRenderWindow":
        return
    display = os.environ.get("DISPLAY")
    if not display:
        raise RenderError("no X display to render with (DISPLAY is not set; run under "
                          "xvfb-run, or set DISPLAY)")
    try:
        import ctypes
        xlib = ctypes.CDLL("libX11.so.6")
    except OSError:
        return                    # VTK opens it its own way
    xlib.XOpenDisplay.restype = ctypes.c_void_p
    xlib.XOpenDisplay.argtypes = [ctypes.c_char_p]
    xlib.XCloseDisplay.argtypes = [ctypes.c_void_p]
    connection = xlib.XOpenDisplay(display.encode())
    if not connection:
        raise RenderError("cannot open the X display %s to render with" % display)
    xlib.XCloseDisplay(connection)


def grab(window):
    """The window's colour buffer as an RGB vtkImageData (a copy)."""
    capture = vtkWindowToImageFilter()
    capture.SetInput(window)
    capture.SetInputBufferTypeToRGB()
    capture.ReadFrontBufferOff()
    capture.Update()
    image = vtkImageData()
    image.DeepCopy(capture.GetOutput())
    return image


def write_image(image, path):
    lower = path.lower()
    if lower.endswith(".png"):
        writer = vtkPNGWriter()
    elif lower.endswith((".jpg", ".jpeg")):
        writer = vtkJPEGWriter()
    else:
        raise RenderError("%s: the output must be a .png (or .jpg) file" % path)
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise RenderError("%s: the directory %s does not exist" % (path, directory))
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()
    if writer.GetErrorCode() != 0 or not os.path.exists(path):
        raise RenderError("%s: could not write the image" % path)


def positive_int(text):
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError("must be a positive integer, got %s" % text)
    return value


def positive_float(text):
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError("must be positive, got %s" % text)
    return value


def build_parser():
    doc = __doc__.split("\n\n")
    parser = argparse.ArgumentParser(
        prog=PROG, description=doc[0].split(": ", 1)[1],
        epilog="Presets: ct-head (relative to the scalar range; default for composite and "
               "isosurface), ct-bone and ct-soft-tissue (Hounsfield units), mr and grey-ramp "
               "(relative; grey-ramp is the default for the other blends).")
    parser.add_argument("input", help="volume file: " + " ".join(sorted(READERS)))
    parser.add_argument("-o", "--output", help="image file to write (.png; default "
                        "<input stem>.png in the current directory)")
    parser.add_argument("--blend", choices=sorted(BLEND_SETTERS),
                        help="blend mode (default composite; isosurface with --iso)")
    tf = parser.add_mutually_exclusive_group()
    tf.add_argument("--preset", choices=PRESETS, help="transfer-function preset")
    tf.add_argument("--window", nargs=2, type=float, metavar=("LO", "HI"),
                    help="grey ramp (colour and opacity) over [LO, HI] in data units")
    parser.add_argument("--iso", type=float, metavar="VALUE",
                        help="iso value (implies --blend isosurface; default 60%% of the "
                             "scalar range)")
    parser.add_argument("--size", nargs=2, type=positive_int, default=(512, 512),
                        metavar=("W", "H"), help="image size in pixels (default 512 512)")
    parser.add_argument("--azimuth", type=float, default=35.0,
                        help="camera azimuth in degrees about the view up (default 35)")
    parser.add_argument("--elevation", type=float, default=25.0,
                        help="camera elevation in degrees (default 25)")
    parser.add_argument("--zoom", type=positive_float, default=1.0,
                        help="camera zoom factor (default 1)")
    parser.add_argument("--parallel", action="store_true", help="parallel projection")
    parser.add_argument("--shade", action=argparse.BooleanOptionalAction, default=True,
                        help="shading for composite and isosurface (default on)")
    parser.add_argument("--sample-distance", type=positive_float, metavar="D",
                        help="ray sample distance in world units (default: automatic, "
                             "the smallest spacing)")
    parser.add_argument("--mapper", choices=("vdls", "gpu", "fixed"), default="vdls",
                        help="vtkVDLSVolumeMapper (default), vtkGPUVolumeRayCastMapper or "
                             "vtkFixedPointVolumeRayCastMapper")
    parser.add_argument("--array", metavar="NAME", help="point array to render (default: "
                        "the active scalars)")
    parser.add_argument("--component", type=int, metavar="K",
                        help="component of multi-component scalars to render")
    parser.add_argument("--background", nargs=3, type=float, default=(0.1, 0.1, 0.15),
                        metavar=("R", "G", "B"), help="background colour (0..1)")
    parser.add_argument("--frames", type=positive_int, metavar="N",
                        help="also time N frames rotating about the view up; prints fps")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress or result line")
    parser.add_argument("--debug", action="store_true",
                        help="on an error, also print the Python traceback")
    return parser


def render(args, progress):
    """Reads, renders and writes as `args` says; returns the result line."""
    check_input(args.input)  # before anything else is set up
    output = args.output or output_stem(args.input) + ".png"
    if not output.lower().endswith((".png", ".jpg", ".jpeg")):
        raise RenderError("%s: the output must be a .png (or .jpg) file" % output)
    if args.blend is None:
        args.blend = "isosurface" if args.iso is not None else "composite"
    if args.iso is not None and args.blend != "isosurface":
        raise RenderError("--iso is for --blend isosurface, not %s" % args.blend)
    if args.mapper == "fixed" and args.blend not in FIXED_BLENDS:
        raise RenderError("--mapper fixed has no %s blend (it has: %s)"
                          % (args.blend, ", ".join(FIXED_BLENDS)))
    image = read_volume(args.input, progress, args.array, args.component)
    mapper = make_mapper(args.mapper, args.blend, args.sample_distance)
    prop, (lo, hi) = make_property(image, args)
    mapper.SetInputData(image)

    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(*args.background)
    window = vtkRenderWindow()
    check_display(window)
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(*args.size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    camera = renderer.GetActiveCamera()
    camera.Azimuth(args.azimuth)
    camera.Elevation(args.elevation)
    camera.OrthogonalizeViewUp()
    if args.parallel:
        camera.ParallelProjectionOn()
    camera.Zoom(args.zoom)
    renderer.ResetCameraClippingRange()

    progress.show("rendering...")
    t0 = time.perf_counter()
    window.Render()
    seconds = time.perf_counter() - t0
    picture = grab(window)
    samples = mapper.GetNumberOfSamplesLastRender() if args.mapper == "vdls" else None

    fps = None
    if args.frames:
        t1 = time.perf_counter()
        for i in range(args.frames):
            progress.show("rendering... frame %d/%d" % (i + 1, args.frames))
            camera.Azimuth(360.0 / args.frames)
            window.Render()
        fps = args.frames / (time.perf_counter() - t1)
        if args.mapper == "vdls":
            samples = mapper.GetNumberOfSamplesLastRender()

    write_image(picture, output)
    dims = image.GetDimensions()
    line = "%dx%d %s, %s mapper, %dx%dx%d volume [%g, %g], %.3f s" % (
        args.size[0], args.size[1], args.blend, args.mapper, dims[0], dims[1], dims[2],
        lo, hi, seconds)
    if samples is not None:
        line += ", %.3g M samples" % (samples / 1e6)
    if fps is not None:
        line += ", %d frames at %.2f fps" % (args.frames, fps)
        if samples is not None:
            line += " (%.3g M samples/s)" % (samples * fps / 1e6)
    return line + " -> " + output


def main(argv=None):
    """Command-line entry point; returns the exit status (0, or 2 for errors).

    Every failure, expected (RenderError) or not (any other exception), ends in one line
    "vdls-render: error: ..." on stderr and status 2; with --debug the traceback follows.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    progress = Progress(quiet=args.quiet)
    try:
        line = render(args, progress)
    except Exception as error:  # noqa: B902: every failure is one line
        progress.clear()
        if isinstance(error, RenderError):
            text = str(error)
        else:
            text = "%s: %s" % (type(error).__name__, as_text(str(error)) or "(no message)")
            text += "" if args.debug else " (--debug shows where)"
        text = " ".join(text.split())   # one line, whatever the message holds
        sys.stderr.write("%s: error: %s\n" % (PROG, text))
        if args.debug:
            traceback.print_exc(file=sys.stderr)
        sys.stderr.flush()
        return 2
    progress.done(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
