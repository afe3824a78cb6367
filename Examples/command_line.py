"""vdls-render from Python: writes the generated head as NIfTI, renders it with three
command lines through vdls.render.main (what the vdls-render launcher runs) and puts the
three pictures side by side, each labelled with its command.

    python3 command_line.py [OUTPUT.png] [--size 320] [--shape 96]
"""

import argparse
import os
import shlex
import sys
import tempfile

import numpy as np
import vtk
from vtkmodules.util import numpy_support

from vdls import phantoms, render

COMMANDS = [
    "head.nii.gz --zoom 1.4",
    "head.nii.gz --blend average --window 0 150",
    "head.nii.gz --iso 130 --zoom 1.4",
]


def to_array(image):
    dims = image.GetDimensions()
    rgb = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    return rgb.reshape(dims[1], dims[0], -1)[:, :, :3].astype(np.float64)


def label(panel, text):
    """`panel` (RGB array, row 0 at the bottom) with `text` written in its lower left."""
    prop = vtk.vtkTextProperty()
    prop.SetFontSize(max(8, panel.shape[1] // 28))
    prop.SetFontFamilyToCourier()
    prop.SetColor(1, 1, 1)
    glyphs = vtk.vtkImageData()
    vtk.vtkTextRenderer.GetInstance().RenderString(prop, text, glyphs, [0, 0], 72)
    w, h = glyphs.GetDimensions()[:2]
    rgba = numpy_support.vtk_to_numpy(glyphs.GetPointData().GetScalars()).reshape(h, w, 4)
    h, w = min(h, panel.shape[0] - 4), min(w, panel.shape[1] - 4)
    alpha = rgba[:h, :w, 3:4] / 255.0
    out = panel.copy()
    out[4:4 + h, 4:4 + w] = (1 - alpha) * out[4:4 + h, 4:4 + w] + alpha * rgba[:h, :w, :3]
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="example-command-line.png")
    parser.add_argument("--size", type=int, default=320, help="pixels per picture")
    parser.add_argument("--shape", type=int, default=96, help="phantom size in voxels")
    args = parser.parse_args(argv)

    panels = []
    with tempfile.TemporaryDirectory() as work:
        writer = vtk.vtkNIFTIImageWriter()
        writer.SetFileName(os.path.join(work, "head.nii.gz"))
        writer.SetInputData(phantoms.ct_head((args.shape,) * 3))
        writer.Write()
        for i, command in enumerate(COMMANDS):
            words = shlex.split(command)
            out = os.path.join(work, "picture%d.png" % i)
            argv = ([os.path.join(work, words[0])] + words[1:]
                    + ["--size", str(args.size), str(args.size), "-o", out])
            print("vdls-render " + command)
            if render.main(argv) != 0:
                return 1
            reader = vtk.vtkPNGReader()
            reader.SetFileName(out)
            reader.Update()
            text = "vdls-render %s\n    %s" % (words[0], " ".join(words[1:]))
            panels.append(label(to_array(reader.GetOutput()), text))

    montage = np.concatenate(panels, axis=1).astype(np.uint8)
    image = vtk.vtkImageData()
    image.SetDimensions(montage.shape[1], montage.shape[0], 1)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(montage.reshape(-1, 3),
                                                               deep=True))
    png = vtk.vtkPNGWriter()
    png.SetFileName(args.output)
    png.SetInputData(image)
    png.Write()
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
