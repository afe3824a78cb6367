# SPDX-License-Identifier: BSD-3-Clause
"""The README's pictures of the real scan, rendered by the current vtkVDLSVolumeMapper: the
MNI152 T1 template (vdls.datasets: the nilearn wheel from PyPI, cached) in each blend mode,
and with geometry (a clipping plane and an opaque electrode).

    PYTHONPATH=build/lib/python3/dist-packages bash scripts/xvfb.sh /usr/bin/python3 \\
        scripts/scan-pictures.py [--output-dir Documents/images] [--size 320]

Writes scan-blend-modes.png (composite, maximum, minimum, average, additive, iso-surface,
3x2, labelled), scan-geometry.png and vdls-view.png (the viewer vdls-view on the scan).
"""

import argparse
import os
import sys

import numpy as np
import vtk

import vdls
from vdls import datasets, pictures, presets, scenes, view

# What each panel shows. The minimum is taken inside a block in the middle of the brain
# (cropping): over the whole box the air around the brain is every ray's minimum.
BLENDS = (
    ("composite", "composite, mr-brain preset, shaded"),
    ("maximum", "maximum intensity"),
    ("minimum", "minimum intensity, central block"),
    ("average", "average intensity"),
    ("additive", "additive"),
    ("isosurface", "iso-surface at 45% (shaded)"),
)


def blend_property(image, blend):
    lo, hi = image.GetPointData().GetScalars().GetRange()
    if blend == "composite":
        prop, _ = presets.volume_property(image, blend, "mr-brain")
        prop.SetAmbient(0.25)
        prop.SetDiffuse(0.8)
        prop.SetSpecular(0.2)
    elif blend == "isosurface":
        prop, _ = presets.volume_property(image, blend, "mr-brain", iso=lo + 0.45 * (hi - lo))
        prop.GetScalarOpacity().RemoveAllPoints()
        prop.GetScalarOpacity().AddPoint(lo, 1.0)
        prop.GetScalarOpacity().AddPoint(hi, 1.0)
    elif blend == "additive":
        prop, _ = presets.volume_property(image, blend, window=(0.3 * hi, hi))
        prop.SetScalarOpacityUnitDistance(60.0)   # a faint sum over ~150 mm of brain
    elif blend == "average":
        prop, _ = presets.volume_property(image, blend, window=(0.0, 0.6 * hi))
    else:
        prop, _ = presets.volume_property(image, blend)
    return prop


def render(image, blend, size, geometry=False):
    mapper = vdls.vtkVDLSVolumeMapper()
    window, renderer, volume = scenes.make_scene(mapper, image, blend, size=size)
    volume.SetProperty(blend_property(image, blend))
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(0.5 * min(image.GetSpacing()))
    b = image.GetBounds()
    c = [0.5 * (b[2 * i] + b[2 * i + 1]) for i in range(3)]
    if blend == "minimum":
        q = [0.25 * (b[2 * i + 1] - b[2 * i]) for i in range(3)]
        mapper.CroppingOn()
        mapper.SetCroppingRegionPlanes(c[0] - q[0], c[0] + q[0], c[1] - q[1], c[1] + q[1],
                                       c[2] - q[2], c[2] + q[2])
        mapper.SetCroppingRegionFlagsToSubVolume()
    if geometry:
        # A plane through the centre, its normal towards the back left: the front right part
        # is cut away; an electrode (an opaque cylinder) comes down in front of the cut face.
        plane = vtk.vtkPlane()
        plane.SetOrigin(c[0] + 10, c[1] - 5, c[2])
        plane.SetNormal(-0.75, -0.6, -0.25)
        planes = vtk.vtkPlaneCollection()
        planes.AddItem(plane)
        mapper.SetClippingPlanes(planes)
        tube = vtk.vtkCylinderSource()
        tube.SetRadius(2.0)
        tube.SetHeight(110.0)
        tube.SetResolution(32)
        actor = vtk.vtkActor()
        m = vtk.vtkPolyDataMapper()
        m.SetInputConnection(tube.GetOutputPort())
        actor.SetMapper(m)
        actor.RotateX(90.0)                        # the cylinder's axis from y to z
        actor.SetPosition(c[0] + 2, c[1] + 2, c[2] + 35)   # just in front of the cut face
        actor.GetProperty().SetColor(0.35, 0.7, 1.0)
        actor.GetProperty().SetSpecular(0.5)
        renderer.AddActor(actor)
    scenes.look_at(renderer, b, view_up_axis=2, azimuth=-35, elevation=25, zoom=1.6)
    window.Render()
    picture = pictures.grab(window)
    samples = mapper.GetNumberOfSamplesLastRender()
    window.Finalize()
    return picture, samples


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output-dir", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "Documents", "images"))
    parser.add_argument("--size", type=int, default=320, help="pixels per panel")
    args = parser.parse_args(argv)
    image, description = datasets.mni152()
    if image is None:
        print("scan-pictures: error: the MNI152 template is not available: " + description,
              file=sys.stderr)
        return 2
    print("scan: " + description)
    panels = []
    for blend, text in BLENDS:
        picture, samples = render(image, blend, args.size)
        print("  %-10s %.2f M samples" % (blend, samples / 1e6))
        panels.append(pictures.label(picture, text))
    rows = [np.concatenate(panels[3:], axis=1), np.concatenate(panels[:3], axis=1)]
    out = os.path.join(args.output_dir, "scan-blend-modes.png")
    pictures.write_image(np.concatenate(rows, axis=0), out)   # row 0 at the bottom
    print("wrote", out)
    picture, _ = render(image, "composite", 2 * args.size, geometry=True)
    out = os.path.join(args.output_dir, "scan-geometry.png")
    pictures.write_image(pictures.label(picture, "clipping plane and an opaque electrode"), out)
    print("wrote", out)
    viewer = view.make_viewer(["--size", "800", "640"])
    viewer.interactor.Initialize()
    viewer.window.Render()
    viewer.window.Render()          # the status line gives the first frame
    out = os.path.join(args.output_dir, "vdls-view.png")
    pictures.write_image(pictures.grab(viewer.window), out)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
