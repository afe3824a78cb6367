# SPDX-License-Identifier: BSD-3-Clause
"""Reading volume files into vtkImageData with one point-scalar component, safely.

    image = readers.read_volume("head.nii.gz", Progress())

Reads any volume VTK reads, by extension: .vti (vtkXMLImageDataReader; appended data that
VTK 9.2's parser fails on here through `vdls.vtidecoder`), .mha/.mhd (vtkMetaImageReader),
.nii/.nii.gz (vtkNIFTIImageReader), .nrrd/.nhdr (vtkNrrdReader), .slc
(`vdls.volumefiles.read_slc`, not vtkSLCReader) and legacy .vtk
(vtkStructuredPointsReader; the file must hold structured points / image data).

Damaged files: before a reader sees a file, `vdls.volumefiles.check_file` checks what its
header declares; VTK's readers run in a child process, so that a crash inside one is
reported as an error; the errors and warnings VTK emits while reading, the reader's error
code and the image read against the header are checked afterwards. A file that does not
pass raises `vdls.errors.InputError` with a message that names the file and the fault.
"""

import os
import pickle
import re
import signal
import sys

from vtkmodules.util import numpy_support
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import (vtkMetaImageReader, vtkNIFTIImageReader, vtkNrrdReader,
                                   vtkSLCReader)
from vtkmodules.vtkIOLegacy import vtkDataSetReader, vtkStructuredPointsReader
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

from vdls import volumefiles
from vdls.errors import InputError
from vdls.vtidecoder import DECODE_ERRORS, has_appended_data, read_appended_vti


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


def reader_for(path):
    """The reader class for `path` by its ending, or InputError."""
    name = path.lower()
    for ending in sorted(READERS, key=len, reverse=True):
        if name.endswith(ending):
            return READERS[ending]
    raise InputError("%s: unknown file type (readable: %s)"
                     % (path, " ".join(sorted(READERS))))


def reader_for_label(path):
    """The file type of `path` by its ending: `.nii.gz`, `.mhd`, ..."""
    name = path.lower()
    for ending in sorted(READERS, key=len, reverse=True):
        if name.endswith(ending):
            return ending
    return os.path.splitext(path)[1]


def output_stem(path):
    """`head` for head.nii.gz, head.vti, ...: the default output is `<stem>.png`."""
    base = os.path.basename(path)
    name = base.lower()
    for ending in sorted(READERS, key=len, reverse=True):
        if name.endswith(ending):
            return base[:len(base) - len(ending)] or base
    return os.path.splitext(base)[0]


def check_input(path):
    """InputError unless `path` is an existing file with a readable ending."""
    if not os.path.exists(path):
        raise InputError("%s: no such file" % path)
    if os.path.isdir(path):
        raise InputError("%s: is a directory, not a volume file" % path)
    reader_for(path)


def read_volume(path, progress, array=None, component=None, cells=False, components=False):
    """Reads `path` into a vtkImageData with one point-scalar component (with `cells`: the
    active cell scalars, or cell array `array`, made the active cell scalars; with
    `components`: 1 to 4 components kept as they are unless `component` picks one).

    Reader progress events are shown as a percentage. Raises InputError for a missing
    file, an unknown ending, a file whose header or data is damaged or cut short (checked
    before reading, `vdls.volumefiles`, and after: VTK's errors and warnings, the reader's
    error code, the image against the header), a reader that crashed or produced no image,
    an image without point scalars, and multi-component scalars without `component` (unless
    `components`).
    """
    check_input(path)
    try:
        declared = volumefiles.check_file(path)
    except volumefiles.BadFile as error:
        raise InputError(str(error))
    label = "reading %s" % os.path.basename(path)
    progress.show("%s: %3d%%" % (label, 0))
    note = ""
    if path.lower().endswith(".slc"):
        # vtkSLCReader writes past its buffers on a damaged run-length slice: our decoder.
        try:
            image = volumefiles.read_slc(
                path, lambda f: progress.show("%s: %3d%%" % (label, int(100 * f))))
        except volumefiles.BadFile as error:
            raise InputError(str(error))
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
            note = " (appended data: read by the decoder vdls.vtidecoder)"
            progress.show("%s: %3d%%%s" % (label, 0, note))
            try:
                image = read_appended_vti(path)
            except DECODE_ERRORS as error:
                raise InputError("%s: cannot decode the appended XML data: %s%s"
                                 % (path, error, detail))
            failed = False
    progress.done("%s: %3d%%%s" % (label, 100, note))
    if failed and image is not None and image.GetNumberOfPoints() > 0:
        raise InputError("%s: %s failed%s" % (path, reader_name, detail or
                                                " (error code %s)" % result.get("code")))
    try:
        volumefiles.check_image(path, image, declared)
    except volumefiles.BadFile as error:
        raise InputError(str(error) + detail)

    if not isinstance(image, vtkImageData):
        kind = image.GetClassName() if image is not None else "nothing"
        raise InputError("%s: %s produced %s, not image data%s"
                         % (path, reader_name, kind, detail))
    if image.GetNumberOfPoints() == 0:
        raise InputError("%s: %s produced no image%s" % (path, reader_name, detail))
    dims = image.GetDimensions()
    if min(dims) < 2:
        raise InputError("%s: %s produced a %dx%dx%d image; a volume needs at least 2 "
                         "samples along each axis%s"
                         % (path, reader_name, dims[0], dims[1], dims[2], detail))

    where = "cell" if cells else "point"
    data = image.GetCellData() if cells else image.GetPointData()
    if array is not None:
        if data.GetArray(array) is None:
            raise InputError("%s: no %s array named %r (%s arrays: %s)"
                             % (path, where, array, where, array_names(data) or "none"))
        data.SetActiveScalars(array)
    scalars = data.GetScalars()
    if scalars is None:
        names = array_names(data)
        if names:
            raise InputError("%s: the image has no active %s scalars; pick one of the "
                             "%s arrays with --array NAME: %s" % (path, where, where, names))
        other = image.GetPointData() if cells else image.GetCellData()
        hint = ""
        if other.GetNumberOfArrays():
            hint = " (only point data: leave out --cell-data)" if cells else \
                " (only cell data: render it with --cell-data)"
        raise InputError("%s: the image has no %s scalars%s" % (path, where, hint))

    ncomp = scalars.GetNumberOfComponents()
    if component is not None:
        if not 0 <= component < ncomp:
            raise InputError("%s: --component %d is out of range: the scalars have %d "
                             "component%s" % (path, component, ncomp, "s" * (ncomp > 1)))
        if ncomp > 1:
            one = scalars.NewInstance()
            one.SetName(scalars.GetName())
            one.SetNumberOfComponents(1)
            one.SetNumberOfTuples(scalars.GetNumberOfTuples())
            one.CopyComponent(0, scalars, component)
            data.SetScalars(one)  # replaces the array of the same name
    elif ncomp > 1 and not (components and ncomp <= 4):
        raise InputError("%s: the scalars %r have %d components; render one of them with "
                         "--component K (0..%d)%s"
                         % (path, scalars.GetName() or "", ncomp, ncomp - 1,
                            "" if ncomp > 4 else ", or all of them (the default)"))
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


def read_isolated(path, progress, label):
    """`run_reader` in a child process (fork): a reader that crashes (a signal: an abort on
    a heap corruption, a segmentation fault, out of memory) takes the child down, not this
    process, and is a InputError. The image comes back through a pipe."""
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
        raise InputError("%s: %s crashed reading it (%s); the file is damaged or not a "
                         "valid %s file" % (path, reader, name, reader_for_label(path)))
    try:
        result = pickle.loads(data)
    except Exception:  # noqa: B902 (a child that died half way)
        raise InputError("%s: %s failed reading it (its process ended with status %d)"
                         % (path, reader, os.WEXITSTATUS(status) if os.WIFEXITED(status)
                             else -1))
    if "exception" in result:
        raise InputError("%s: %s failed reading it (%s)" % (path, reader, result["exception"]))
    result["image"] = payload_to_image(result["image"])
    return result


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


def as_text(text):
    """VTK's Python wrapping gives a string that is not UTF-8 (a damaged file's bytes in a
    message) as bytes: text either way."""
    if text is None:
        return ""
    if isinstance(text, bytes):
        return text.decode("utf-8", "replace")
    return str(text)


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

