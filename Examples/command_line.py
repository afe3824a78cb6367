# SPDX-License-Identifier: BSD-3-Clause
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

import vtk
from vtkmodules.util import numpy_support

from vdls import phantoms, pictures, render

COMMANDS = [
    "head.nii.gz --zoom 1.4",
    "head.nii.gz --blend average --window 0 150",
    "head.nii.gz --iso 130 --zoom 1.4",
]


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
            dims = reader.GetOutput().GetDimensions()
            rgb = numpy_support.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())
            text = "vdls-render %s\n    %s" % (words[0], " ".join(words[1:]))
            panels.append(pictures.label(
                rgb.reshape(dims[1], dims[0], -1)[:, :, :3].astype(float), text))

    pictures.save_montage(panels, args.output)
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
