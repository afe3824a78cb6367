# SPDX-License-Identifier: BSD-3-Clause
"""Checks volume files before VTK's readers see them, and reads SLC files itself.

VTK's readers trust their headers: a MetaImage header that declares 100000^3 voxels makes
vtkMetaImageReader allocate them (and abort), a legacy .vtk file cut short is read into an
image whose missing part is garbage, and vtkSLCReader decodes a damaged run-length slice
past the end of its buffer (heap corruption, "double free or corruption"). So, for every
format vdls-render reads, `check_file` parses the header the way the reader will and
raises `BadFile` (a message that names the file and what is wrong) unless

* the dimensions are positive integers, each at most MAX_DIMENSION, and the image fits in
  memory (`memory_limit`);
* the element type is one the reader knows;
* the file (or the detached data file) holds at least the bytes the header declares
  (compressed data is decompressed to count them).

`check_image` compares an image read with what the header declared (a short read is an
error, not a picture). `read_slc` is a decoder of SLC files of our own, used instead of
vtkSLCReader: a damaged slice is an error, never a write past a buffer.
"""

import gzip
import os
import re
import struct
import zlib

import numpy as np

# Samples along one axis at most (the GPU's 3D textures hold 2048 or 16384).
MAX_DIMENSION = 1 << 16


class BadFile(Exception):
    """A file whose header or data is damaged: the message names the file and the fault."""


def memory_limit():
    """Bytes one volume may take: half of the machine's physical memory (8 GiB if unknown)."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // 2
    except (ValueError, OSError, AttributeError):
        return 8 << 30


class Declared:
    """What a header declares: dimensions (x, y, z), bytes per value, components."""

    def __init__(self, dims, itemsize, components=1, what="voxels"):
        self.dims = tuple(int(d) for d in dims) + (1,) * (3 - len(dims))
        self.itemsize = itemsize
        self.components = components
        self.what = what

    @property
    def points(self):
        return self.dims[0] * self.dims[1] * self.dims[2]

    @property
    def nbytes(self):
        return self.points * self.components * self.itemsize


def _fail(path, text):
    raise BadFile("%s: %s" % (path, text))


def check_dims(path, dims, itemsize, components=1, field="size"):
    """`Declared` for `dims` after checking them: positive, each at most MAX_DIMENSION, the
    volume within memory_limit()."""
    text = " ".join(str(d) for d in dims)
    if not dims or any(not isinstance(d, int) or d <= 0 for d in dims):
        _fail(path, "the header declares the %s %s: every size must be a positive integer"
              % (field, text))
    if any(d > MAX_DIMENSION for d in dims):
        _fail(path, "the header declares the %s %s: at most %d samples along an axis are "
              "supported" % (field, text, MAX_DIMENSION))
    if not 1 <= components <= 1024:
        _fail(path, "the header declares %d components per voxel" % components)
    declared = Declared(dims, itemsize, components)
    if declared.nbytes > memory_limit():
        _fail(path, "the header declares the %s %s (%.3g GB of data), more than the memory "
              "allows (%.3g GB)" % (field, text, declared.nbytes / 1e9, memory_limit() / 1e9))
    return declared


def _ints(path, field, text, count=None):
    """The integers of a header field, or BadFile."""
    words = text.split()
    try:
        values = [int(w) for w in words]
    except ValueError:
        _fail(path, "the header's %s %r is not a list of integers" % (field, text.strip()[:60]))
    if count is not None and len(values) != count:
        _fail(path, "the header's %s %r has %d values, not %d"
              % (field, text.strip()[:60], len(values), count))
    return values


def _file_size(path, name, what="data file"):
    if not os.path.isfile(name):
        _fail(path, "the %s %s does not exist" % (what, name))
    return os.path.getsize(name)


def _need(path, have, need, where="the file"):
    if have < need:
        _fail(path, "%s holds %d bytes of data, but the header declares %d (the file was cut "
              "short?)" % (where, max(have, 0), need))


def _decompressed_size(path, name, offset, compressed, limit, kind):
    """Bytes that the zlib or gzip stream in `name` from `offset` decompresses to (at most
    `limit` + 1), or BadFile for a damaged or cut stream."""
    wbits = 16 + zlib.MAX_WBITS if kind == "gzip" else zlib.MAX_WBITS
    if kind == "auto":
        wbits = 32 + zlib.MAX_WBITS
    stream = zlib.decompressobj(wbits)
    total = 0
    with open(name, "rb") as f:
        f.seek(offset)
        left = compressed if compressed is not None else -1
        while total <= limit:
            chunk = f.read(1 << 20 if left < 0 else min(left, 1 << 20))
            if not chunk:
                break
            if left >= 0:
                left -= len(chunk)
            try:
                total += len(stream.decompress(chunk, limit + 1 - total))
                while stream.unconsumed_tail and total <= limit:
                    total += len(stream.decompress(stream.unconsumed_tail, limit + 1 - total))
            except zlib.error as error:
                _fail(path, "the compressed data is damaged (%s)" % error)
            if stream.eof:
                break
    if total <= limit and not stream.eof:
        _fail(path, "the compressed data ends before its end (the file was cut short?)")
    return total


# --- MetaImage (.mha, .mhd) ------------------------------------------------------------
MET_TYPES = {"MET_CHAR": 1, "MET_UCHAR": 1, "MET_SHORT": 2, "MET_USHORT": 2, "MET_INT": 4,
             "MET_UINT": 4, "MET_LONG": 4, "MET_ULONG": 4, "MET_LONG_LONG": 8,
             "MET_ULONG_LONG": 8, "MET_FLOAT": 4, "MET_DOUBLE": 8}


def check_metaimage(path):
    fields, offset = {}, None
    with open(path, "rb") as f:
        head = f.read(1 << 16)
    pos = 0
    while pos < len(head):
        end = head.find(b"\n", pos)
        end = len(head) if end < 0 else end + 1
        line = head[pos:end].decode("latin-1").strip()
        pos = end
        if not line:
            continue
        key, eq, value = line.partition("=")
        if not eq:
            _fail(path, "the MetaImage header line %r is not 'Key = Value'" % line[:60])
        key = key.strip()
        fields[key] = value.strip()
        if key == "ElementDataFile":
            offset = pos
            break
    if offset is None:
        _fail(path, "the MetaImage header has no ElementDataFile line")
    ndims = _ints(path, "NDims", fields.get("NDims", ""), 1)[0] if "NDims" in fields else None
    if ndims is None or not 1 <= ndims <= 3:
        _fail(path, "the MetaImage header's NDims is %s; 1 to 3 are read"
              % (fields.get("NDims", "missing")))
    if "DimSize" not in fields:
        _fail(path, "the MetaImage header has no DimSize")
    dims = _ints(path, "DimSize", fields["DimSize"], ndims)
    etype = fields.get("ElementType", "")
    itemsize = MET_TYPES.get(etype.replace("_ARRAY", ""))
    if itemsize is None:
        _fail(path, "the MetaImage header's ElementType %r is not a known type (%s)"
              % (etype[:40], ", ".join(sorted(MET_TYPES))))
    channels = _ints(path, "ElementNumberOfChannels",
                     fields.get("ElementNumberOfChannels", "1"), 1)[0]
    declared = check_dims(path, dims, itemsize, channels, "DimSize")
    if fields.get("BinaryData", "True").lower() in ("false", "0"):
        return declared                       # ASCII values: counted after reading
    data = fields["ElementDataFile"]
    if data.upper() == "LOCAL":
        name, start = path, offset
    elif data.upper().startswith("LIST") or "%" in data:
        _fail(path, "ElementDataFile %r (a list of files or a pattern) is not read by "
              "vdls-render" % data[:60])
    else:
        name = data if os.path.isabs(data) else os.path.join(os.path.dirname(path), data)
        start = 0
    size = _file_size(path, name)
    header_size = _ints(path, "HeaderSize", fields.get("HeaderSize", "0"), 1)[0]
    compressed = fields.get("CompressedData", "False").lower() in ("true", "1")
    if compressed:
        csize = fields.get("CompressedDataSize")
        csize = _ints(path, "CompressedDataSize", csize, 1)[0] if csize else None
        if csize is not None and (csize <= 0 or csize > size - start):
            _fail(path, "the header declares %d compressed bytes, the file holds %d"
                  % (csize, size - start))
        got = _decompressed_size(path, name, start, csize, declared.nbytes, "auto")
        _need(path, got, declared.nbytes, "the compressed data")
        return declared
    if header_size > 0:
        start += header_size
    elif header_size == -1:
        start = size - declared.nbytes
    elif header_size < -1:
        _fail(path, "the MetaImage header's HeaderSize is %d" % header_size)
    where = "the data file %s" % os.path.basename(name) if name != path else "the file"
    _need(path, size - start, declared.nbytes, where)
    return declared


# --- NRRD (.nrrd, .nhdr) ---------------------------------------------------------------
NRRD_TYPES = {}
for _names, _size in (
        (("signed char", "int8", "int8_t"), 1),
        (("uchar", "unsigned char", "uint8", "uint8_t"), 1),
        (("short", "short int", "signed short", "signed short int", "int16", "int16_t"), 2),
        (("ushort", "unsigned short", "unsigned short int", "uint16", "uint16_t"), 2),
        (("int", "signed int", "int32", "int32_t"), 4),
        (("uint", "unsigned int", "uint32", "uint32_t"), 4),
        (("longlong", "long long", "long long int", "signed long long",
          "signed long long int", "int64", "int64_t"), 8),
        (("ulonglong", "unsigned long long", "unsigned long long int", "uint64",
          "uint64_t"), 8),
        (("float",), 4), (("double",), 8)):
    for _name in _names:
        NRRD_TYPES[_name] = _size


def check_nrrd(path):
    with open(path, "rb") as f:
        head = f.read(1 << 16)
    if not head.startswith(b"NRRD"):
        _fail(path, "not a NRRD file (no NRRD magic)")
    end = head.find(b"\n\n")
    if end < 0 and path.lower().endswith(".nrrd"):
        _fail(path, "the NRRD header does not end (no empty line before the data)")
    offset = len(head) if end < 0 else end + 2
    fields = {}
    for line in head[:offset].decode("latin-1").splitlines()[1:]:
        if not line.strip() or line.startswith("#"):
            continue
        key, sep, value = line.partition(":")
        if not sep:
            _fail(path, "the NRRD header line %r is not 'field: value'" % line[:60])
        fields[key.strip().lower()] = value.lstrip("=").strip()
    for key in ("type", "dimension", "sizes"):
        if key not in fields:
            _fail(path, "the NRRD header has no %s field" % key)
    itemsize = NRRD_TYPES.get(fields["type"].lower())
    if itemsize is None:
        _fail(path, "the NRRD type %r is not a known type" % fields["type"][:40])
    ndim = _ints(path, "dimension", fields["dimension"], 1)[0]
    if not 1 <= ndim <= 4:
        _fail(path, "the NRRD dimension is %d; 1 to 4 are read" % ndim)
    sizes = _ints(path, "sizes", fields["sizes"], ndim)
    if ndim == 4:     # the first axis: components
        declared = check_dims(path, sizes[1:], itemsize, sizes[0], "sizes")
    else:
        declared = check_dims(path, sizes, itemsize, 1, "sizes")
    encoding = fields.get("encoding", "raw").lower()
    data = fields.get("data file", fields.get("datafile"))
    if data is not None:
        if data.upper().startswith("LIST") or len(data.split()) > 1:
            _fail(path, "the NRRD data file %r (a list or a pattern) is not read by "
                  "vdls-render" % data[:60])
        name = data if os.path.isabs(data) else os.path.join(os.path.dirname(path), data)
        start = 0
    else:
        if end < 0:
            _fail(path, "the NRRD header does not end (no empty line before the data)")
        name, start = path, offset
    size = _file_size(path, name)
    skip = _ints(path, "byte skip", fields.get("byte skip", "0"), 1)[0]
    where = "the data file %s" % os.path.basename(name) if name != path else "the file"
    if encoding == "raw":
        if skip == -1:
            start = size - declared.nbytes
        elif skip > 0:
            start += skip
        _need(path, size - start, declared.nbytes, where)
    elif encoding in ("gzip", "gz"):
        got = _decompressed_size(path, name, start + max(skip, 0), None, declared.nbytes,
                                 "gzip")
        _need(path, got, declared.nbytes, "the compressed data")
    elif encoding not in ("ascii", "text", "txt"):
        _fail(path, "the NRRD encoding %r is not read by vdls-render (raw, gzip, ascii)"
              % encoding[:40])
    return declared


# --- NIfTI (.nii, .nii.gz) -------------------------------------------------------------
NIFTI_TYPES = {2: (1, 1), 4: (2, 1), 8: (4, 1), 16: (4, 1), 64: (8, 1), 128: (1, 3),
               256: (1, 1), 512: (2, 1), 768: (4, 1), 1024: (8, 1), 1280: (8, 1),
               2304: (1, 4), 32: (4, 2), 1792: (8, 2)}


def check_nifti(path):
    compressed = path.lower().endswith(".gz")
    try:
        opener = gzip.open if compressed else open
        with opener(path, "rb") as f:
            head = f.read(540)
    except (OSError, EOFError, zlib.error) as error:
        _fail(path, "cannot read the NIfTI header (%s)" % error)
    if len(head) < 348:
        _fail(path, "the NIfTI header is cut short (%d of 348 bytes)" % len(head))
    order = None
    for o in "<>":
        n = struct.unpack(o + "i", head[:4])[0]
        if n in (348, 540):
            order, version = o, (1 if n == 348 else 2)
    if order is None:
        _fail(path, "not a NIfTI file (sizeof_hdr is not 348 or 540)")
    if version == 1:
        dim = struct.unpack(order + "8h", head[40:56])
        datatype, bitpix = struct.unpack(order + "2h", head[70:74])
        vox_offset = struct.unpack(order + "f", head[108:112])[0]
        magic = head[344:348]
    else:
        if len(head) < 540:
            _fail(path, "the NIfTI-2 header is cut short (%d of 540 bytes)" % len(head))
        datatype, bitpix = struct.unpack(order + "2h", head[12:16])
        dim = struct.unpack(order + "8q", head[16:80])
        vox_offset = struct.unpack(order + "q", head[168:176])[0]
        magic = head[4:8]
    if not magic.startswith((b"n+1", b"n+2", b"ni1", b"ni2")):
        _fail(path, "not a NIfTI file (magic %r)" % magic)
    if not magic.startswith((b"n+1", b"n+2")):
        _fail(path, "a NIfTI header with a separate .img file is not read by vdls-render")
    if not 1 <= dim[0] <= 7:
        _fail(path, "the NIfTI header declares %d dimensions (dim[0]); 1 to 7 are possible"
              % dim[0])
    if datatype not in NIFTI_TYPES:
        _fail(path, "the NIfTI datatype %d is not a known type" % datatype)
    itemsize, components = NIFTI_TYPES[datatype]
    dims = list(dim[1:1 + dim[0]])
    if any(d <= 0 for d in dims):
        check_dims(path, dims, itemsize, components, "dim")
    extra = 1
    for d in dims[3:]:
        extra *= d
    declared = check_dims(path, dims[:3], itemsize, components * extra, "dim")
    if not (vox_offset == vox_offset and 0 <= vox_offset < 1 << 40):
        _fail(path, "the NIfTI vox_offset %r is not a valid offset" % vox_offset)
    need = int(vox_offset) + declared.nbytes
    if compressed:
        got = _decompressed_size(path, path, 0, None, need, "gzip")
        _need(path, got - int(vox_offset), declared.nbytes, "the compressed data")
    else:
        _need(path, os.path.getsize(path) - int(vox_offset), declared.nbytes)
    return declared


# --- SLC (.slc): our own decoder --------------------------------------------------------
_SLC_NUMBER = re.compile(rb"\s*([-+]?[0-9.eE+-]+)")


class _SLCParser:
    def __init__(self, path, data):
        self.path, self.data, self.pos = path, data, 0

    def number(self, field, kind=int):
        match = _SLC_NUMBER.match(self.data, self.pos)
        if not match:
            _fail(self.path, "the SLC header ends or is damaged before the %s" % field)
        try:
            value = kind(match.group(1).decode("ascii"))
        except ValueError:
            _fail(self.path, "the SLC header's %s %r is not a number"
                  % (field, match.group(1)[:20].decode("latin-1")))
        self.pos = match.end()
        return value

    def literal_x(self, field):
        while self.pos < len(self.data) and self.data[self.pos:self.pos + 1].isspace():
            self.pos += 1
        if self.data[self.pos:self.pos + 1] != b"X":
            _fail(self.path, "the SLC file is damaged: no 'X' after the %s" % field)
        self.pos += 1


def parse_slc(path, data):
    """(Declared, spacing, compression, position of the first slice) of SLC bytes `data`."""
    p = _SLCParser(path, data)
    if p.number("magic number") != 11111:
        _fail(path, "not an SLC file (magic number is not 11111)")
    dims = [p.number("size")for _ in range(3)]
    bits = p.number("bits per voxel")
    spacing = [p.number("spacing", float) for _ in range(3)]
    for field in ("unit type", "data origin", "data modification"):
        p.number(field)
    compression = p.number("data compression")
    declared = check_dims(path, dims, 1, 1, "size")
    if bits != 8:
        _fail(path, "the SLC header declares %d bits per voxel; SLC files hold 8" % bits)
    if not all(np.isfinite(s) and s > 0 for s in spacing):
        _fail(path, "the SLC spacing %s is not positive" % " ".join("%g" % s for s in spacing))
    if compression not in (0, 1):
        _fail(path, "unknown SLC compression type %d (0: none, 1: run-length)" % compression)
    icon = [p.number("icon size") for _ in range(2)]
    if icon[0] < 0 or icon[1] < 0 or icon[0] * icon[1] > 1 << 26:
        _fail(path, "the SLC icon size %d %d is not valid" % tuple(icon))
    p.literal_x("icon size")
    p.pos += 3 * icon[0] * icon[1]
    if p.pos > len(data):
        _fail(path, "the file ends inside the SLC icon (the file was cut short?)")
    return declared, spacing, compression, p


def _decode_rle(path, packed, size, z):
    """One run-length encoded SLC slice of `size` bytes, or BadFile."""
    out = bytearray()
    pos, n = 0, len(packed)
    while True:
        if pos >= n:
            _fail(path, "SLC slice %d is damaged: its runs end without an end marker" % z)
        head = packed[pos]
        pos += 1
        count = head & 0x7F
        if not count:
            break
        if head & 0x80:
            if pos + count > n:
                _fail(path, "SLC slice %d is damaged: a run reads past the slice" % z)
            out += packed[pos:pos + count]
            pos += count
        else:
            if pos >= n:
                _fail(path, "SLC slice %d is damaged: a run reads past the slice" % z)
            out += bytes((packed[pos],)) * count
            pos += 1
        if len(out) > size:
            _fail(path, "SLC slice %d is damaged: it decodes to more than its %d bytes"
                  % (z, size))
    if len(out) != size:
        _fail(path, "SLC slice %d is damaged: it decodes to %d of its %d bytes"
              % (z, len(out), size))
    return bytes(out)


def read_slc(path, progress=None):
    """The SLC file at `path` as a vtkImageData of unsigned char (point scalars "SLCImage",
    spacing from the header, origin 0), or BadFile. The slices are checked as they are
    decoded: a cut or damaged file is an error."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    with open(path, "rb") as f:
        data = f.read()
    declared, spacing, compression, p = parse_slc(path, data)
    nx, ny, nz = declared.dims
    plane = nx * ny
    if compression == 0:
        _need(path, len(data) - p.pos, plane * nz)
        voxels = np.frombuffer(data, np.uint8, plane * nz, p.pos)
    else:
        slices = []
        for z in range(nz):
            size = p.number("compressed size of slice %d" % z)
            p.literal_x("compressed size of slice %d" % z)
            if size <= 0 or p.pos + size > len(data):
                _fail(path, "the file ends inside SLC slice %d (the file was cut short?)" % z)
            slices.append(_decode_rle(path, data[p.pos:p.pos + size], plane, z))
            p.pos += size
            if progress is not None and z % 8 == 0:
                progress(z / nz)
        voxels = np.frombuffer(b"".join(slices), np.uint8)
    image = vtkImageData()
    image.SetDimensions(nx, ny, nz)
    image.SetSpacing(*spacing)
    array = numpy_support.numpy_to_vtk(voxels.copy(), deep=1)
    array.SetName("SLCImage")
    image.GetPointData().SetScalars(array)
    return image


def check_slc(path):
    with open(path, "rb") as f:
        head = f.read(1 << 16)
    return parse_slc(path, head + b" ")[0] if head else _fail(path, "the file is empty")


# --- Legacy VTK (.vtk) -----------------------------------------------------------------
VTK_TYPES = {"bit": 0, "unsigned_char": 1, "char": 1, "signed_char": 1, "short": 2,
             "unsigned_short": 2, "int": 4, "unsigned_int": 4, "long": 8,
             "unsigned_long": 8, "vtktypeint64": 8, "vtktypeuint64": 8, "float": 4,
             "double": 8, "vtkidtype": None}


class _LegacyWalker:
    """Walks a legacy VTK file's sections as vtkDataReader does, counting each array's data
    (bytes in a BINARY file, values in an ASCII one) against what its line declares."""

    def __init__(self, path, data, binary):
        self.path, self.data, self.binary, self.pos = path, data, binary, 0

    def line(self):
        """The next non-empty line (as text), or None at the end."""
        while self.pos < len(self.data):
            end = self.data.find(b"\n", self.pos)
            end = len(self.data) if end < 0 else end + 1
            text = self.data[self.pos:end].decode("latin-1").strip()
            self.pos = end
            if text:
                return text
        return None

    def skip_values(self, count, vtype, what):
        """Skips `count` values of type `vtype` after the current line, or BadFile."""
        if vtype not in VTK_TYPES:
            _fail(self.path, "the %s has the unknown type %r" % (what, vtype[:40]))
        if self.binary:
            size = VTK_TYPES[vtype]
            if size is None:
                size = 8
            nbytes = (count + 7) // 8 if size == 0 else count * size
            if self.pos + nbytes > len(self.data):
                _fail(self.path, "the file ends inside the %s: it declares %d values (%d "
                      "bytes), the file holds %d (the file was cut short?)"
                      % (what, count, nbytes, max(0, len(self.data) - self.pos)))
            self.pos += nbytes
        else:
            pattern = re.compile(rb"\s*\S+")
            for i in range(count):
                match = pattern.match(self.data, self.pos)
                if not match:
                    _fail(self.path, "the file ends inside the %s: it declares %d values, "
                          "the file holds %d (the file was cut short?)" % (what, count, i))
                self.pos = match.end()


def check_legacy_vtk(path):
    with open(path, "rb") as f:
        data = f.read()
    if not data:
        _fail(path, "the file is empty")
    w = _LegacyWalker(path, data, False)
    first = w.line()
    if first is None or not first.lower().startswith("# vtk datafile version"):
        _fail(path, "not a legacy VTK file (no '# vtk DataFile Version' line)")
    end = data.find(b"\n", data.find(b"\n") + 1)     # the title: any text
    if end < 0:
        _fail(path, "the legacy VTK header is cut short")
    w.pos = end + 1
    mode = (w.line() or "").upper()
    if mode not in ("ASCII", "BINARY"):
        _fail(path, "the legacy VTK header says %r where ASCII or BINARY belongs" % mode[:40])
    w.binary = mode == "BINARY"
    dataset = (w.line() or "").split()
    if len(dataset) != 2 or dataset[0].upper() != "DATASET":
        _fail(path, "the legacy VTK header has no DATASET line")
    if dataset[1].upper() != "STRUCTURED_POINTS":
        _fail(path, "the legacy VTK file holds %s, not image data (STRUCTURED_POINTS)"
              % dataset[1][:40])
    dims, declared, points = None, None, None
    while True:
        text = w.line()
        if text is None:
            break
        words = text.split()
        key = words[0].upper()
        if key == "DIMENSIONS":
            dims = _ints(path, "DIMENSIONS", " ".join(words[1:]), 3)
            declared = check_dims(path, dims, 1, 1, "DIMENSIONS")
        elif key in ("SPACING", "ASPECT_RATIO", "ORIGIN", "METADATA", "INFORMATION",
                     "NAME", "DATA"):
            continue
        elif key in ("POINT_DATA", "CELL_DATA"):
            if declared is None:
                _fail(path, "%s comes before DIMENSIONS" % key)
            count = _ints(path, key, " ".join(words[1:2]), 1)[0]
            expected = declared.points if key == "POINT_DATA" else \
                max(1, (dims[0] - 1 or 1) * (dims[1] - 1 or 1) * (dims[2] - 1 or 1))
            if key == "POINT_DATA" and count != expected:
                _fail(path, "POINT_DATA %d does not match DIMENSIONS %d %d %d (%d points)"
                      % ((count,) + tuple(dims) + (expected,)))
            points = count
            section = key
        elif key == "SCALARS":
            if points is None or len(words) < 3:
                _fail(path, "the SCALARS line %r is damaged" % text[:60])
            ncomp = _ints(path, "SCALARS components", words[3], 1)[0] if len(words) > 3 else 1
            if not 1 <= ncomp <= 4:
                _fail(path, "the SCALARS line declares %d components (1 to 4)" % ncomp)
            table = w.line()
            if table is None or not table.upper().startswith("LOOKUP_TABLE"):
                _fail(path, "the file ends or is damaged after the SCALARS line")
            w.skip_values(points * ncomp, words[2].lower(), "%s SCALARS %s" % (section, words[1]))
        elif key == "COLOR_SCALARS":
            ncomp = _ints(path, "COLOR_SCALARS", " ".join(words[2:3]), 1)[0]
            w.skip_values(points * ncomp, "unsigned_char" if w.binary else "float",
                          "%s COLOR_SCALARS" % section)
        elif key in ("VECTORS", "NORMALS", "TENSORS"):
            if points is None or len(words) < 3:
                _fail(path, "the %s line %r is damaged" % (key, text[:60]))
            w.skip_values(points * (9 if key == "TENSORS" else 3), words[2].lower(),
                          "%s %s" % (section, key))
        elif key == "TEXTURE_COORDINATES":
            ncomp = _ints(path, key, " ".join(words[2:3]), 1)[0]
            w.skip_values(points * ncomp, words[3].lower() if len(words) > 3 else "?", key)
        elif key == "LOOKUP_TABLE":
            size = _ints(path, key, " ".join(words[2:3]), 1)[0]
            w.skip_values(size * 4, "unsigned_char" if w.binary else "float", key)
        elif key == "FIELD":
            narrays = _ints(path, "FIELD", " ".join(words[2:3]), 1)[0]
            for _ in range(narrays):
                text = w.line()
                parts = (text or "").split()
                if len(parts) != 4:
                    _fail(path, "the FIELD array line %r is damaged" % (text or "")[:60])
                ncomp, ntup = _ints(path, "FIELD array", " ".join(parts[1:3]), 2)
                if ncomp <= 0 or ntup < 0:
                    _fail(path, "the FIELD array line %r is damaged" % text[:60])
                w.skip_values(ncomp * ntup, parts[3].lower(), "FIELD array %s" % parts[0])
        else:
            _fail(path, "the legacy VTK file has the unknown keyword %r (damaged?)"
                  % words[0][:40])
    if declared is None:
        _fail(path, "the legacy VTK file has no DIMENSIONS")
    return declared


# --- VTK XML image data (.vti) ---------------------------------------------------------
def check_vti(path):
    with open(path, "rb") as f:
        head = f.read(1 << 20)
    match = re.search(rb"<ImageData\b[^>]*?WholeExtent\s*=\s*\"([^\"]*)\"", head)
    if not match:
        return None                                  # VTK's parser gives its own error
    extent = _ints(path, "WholeExtent", match.group(1).decode("latin-1"), 6)
    dims = [extent[2 * i + 1] - extent[2 * i] + 1 for i in range(3)]
    return check_dims(path, dims, 1, 1, "WholeExtent (%s) with the sizes"
                      % " ".join(map(str, extent)))


CHECKS = {".mha": check_metaimage, ".mhd": check_metaimage, ".nrrd": check_nrrd,
          ".nhdr": check_nrrd, ".nii": check_nifti, ".nii.gz": check_nifti,
          ".slc": check_slc, ".vtk": check_legacy_vtk, ".vti": check_vti}


def check_file(path):
    """What the header of `path` declares (`Declared`, or None where the reader checks it
    itself), after checking it against the file; BadFile where they disagree."""
    name = path.lower()
    if os.path.getsize(path) == 0:
        _fail(path, "the file is empty")
    for ending in sorted(CHECKS, key=len, reverse=True):
        if name.endswith(ending):
            try:
                return CHECKS[ending](path)
            except (OSError, EOFError) as error:
                _fail(path, "cannot read it (%s)" % error)
    return None


def check_image(path, image, declared):
    """BadFile unless `image` (what a reader produced) has the declared dimensions and
    every point array has a tuple for each point."""
    if declared is not None and image is not None:
        dims = tuple(image.GetDimensions())
        if image.GetNumberOfPoints() > 0 and dims != declared.dims:
            _fail(path, "the reader produced a %dx%dx%d image; the header declares %dx%dx%d"
                  % (dims + declared.dims))
    if image is None:
        return
    n = image.GetNumberOfPoints()
    point_data = image.GetPointData()
    for i in range(point_data.GetNumberOfArrays()):
        array = point_data.GetAbstractArray(i)
        if array is not None and array.GetNumberOfTuples() != n:
            _fail(path, "the point array %r holds %d values for %d points (the file was cut "
                  "short?)" % (array.GetName() or "", array.GetNumberOfTuples(), n))
