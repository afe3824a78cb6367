# SPDX-License-Identifier: BSD-3-Clause
"""A decoder of VTK XML image files (.vti) of our own, for appended data.

VTK 9.2's XML parser fails on appended data (VTK's default layout) with this platform's
expat (2.5.0 with 2.6's reparse deferral backported, VTK issue 19258): the reader gives an
empty image. `read_appended_vti` reads such a file instead: appended, inline binary or ASCII
arrays, raw or base64, uncompressed or zlib/LZMA-compressed. `vdls.readers.read_volume`
calls it when VTK's reader gave nothing for a file with appended data.

    if has_appended_data(path):
        image = read_appended_vti(path)
"""

import base64
import lzma
import re
import xml.etree.ElementTree as ElementTree
import zlib

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData

# What a damaged file can raise while it is decoded.
DECODE_ERRORS = (ValueError, KeyError, IndexError, TypeError, OSError, zlib.error,
                 lzma.LZMAError, ElementTree.ParseError)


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

