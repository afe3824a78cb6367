# SPDX-License-Identifier: BSD-3-Clause
"""Translucent geometry with the renderer's UseDepthPeelingForVolumes on (3D medical viewers
and ParaView's default view turn it on): VTK's dual depth peeling draws volumes inside its
peels. VDLS takes part in it as vtkGPUVolumeRayCastMapper does (vtkVDLSPeelPass: in each
peeling stage, the ray casts over VTK's depth intervals, written into the peeling targets as
VTK's shader writes them); where it cannot (blend modes other than composite and
iso-surface), it draws the volume after the translucent geometry with one warning, never
leaving it out.

A translucent plane in front of, through and behind the volume, and a translucent sphere
around part of it: VDLS's picture is VTK's peeled one (>= 45 dB), without a message, in the
first frame as in the next, and differs from the picture without peeling where the surface
is in front of the volume; a maximum-intensity volume is drawn after the plane, with one
warning."""

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()
IMAGE = phantoms.ct_head((40, 40, 40))
B = IMAGE.GetBounds()
CENTRE = [0.5 * (B[0] + B[1]), 0.5 * (B[2] + B[3]), 0.5 * (B[4] + B[5])]


def picture(mapper_class, peel, where, blend="composite", right_half=False):
    mapper = mapper_class()
    messages = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    win, ren, vol = scenes.make_scene(mapper, IMAGE, blend=blend, size=96)
    if right_half:
        # The peeled renderer in the right half of the window, another one in the left half.
        win.SetSize(192, 96)
        ren.SetViewport(0.5, 0.0, 1.0, 1.0)
        left = vtk.vtkRenderer()
        left.SetViewport(0.0, 0.0, 0.5, 1.0)
        left.SetBackground(0.3, 0.2, 0.1)
        win.AddRenderer(left)
    if where == "around part of":
        # A closed surface: two layers per pixel, the volume inside it peeled between them.
        source = vtk.vtkSphereSource()
        source.SetCenter(CENTRE[0] + 6, CENTRE[1], CENTRE[2])
        source.SetRadius(13)
        source.SetThetaResolution(32)
        source.SetPhiResolution(32)
    else:
        z = {"in front of": B[5] + 20, "through": CENTRE[2], "behind": B[4] - 20}[where]
        source = vtk.vtkPlaneSource()
        source.SetOrigin(B[0] - 10, B[2] - 10, z)
        source.SetPoint1(B[1] + 10, B[2] - 10, z)
        source.SetPoint2(B[0] - 10, B[3] + 10, z)
    pm = vtk.vtkPolyDataMapper()
    pm.SetInputConnection(source.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(pm)
    actor.GetProperty().SetOpacity(0.4)
    actor.GetProperty().SetColor(1.0, 0.5, 0.2)
    ren.AddActor(actor)
    camera = ren.GetActiveCamera()  # looking down -z: z = B[5] + 20 is nearest the eye
    camera.SetFocalPoint(*CENTRE)
    camera.SetPosition(CENTRE[0] + 40, CENTRE[1] + 30, CENTRE[2] + 200)
    camera.SetViewUp(0, 1, 0)
    ren.ResetCameraClippingRange()
    ren.SetUseDepthPeeling(1)
    ren.SetUseDepthPeelingForVolumes(1 if peel else 0)
    ren.SetMaximumNumberOfPeels(8)
    ren.SetOcclusionRatio(0.0)
    win.Render()
    first = t.to_numpy(t.capture(win)).astype(float)
    win.Render()
    second = t.to_numpy(t.capture(win)).astype(float)
    return first, second, messages, ren.GetUseDepthPeelingForVolumes(), mapper


for where in ("in front of", "through", "behind", "around part of"):
    first, second, messages, setting, mapper = picture(vdls.vtkVDLSVolumeMapper, True, where)
    unpeeled = picture(vdls.vtkVDLSVolumeMapper, False, where)[1]
    vtk_peeled = picture(vtk.vtkGPUVolumeRayCastMapper, True, where)[1]
    p_vtk, p_first = t.psnr(second, vtk_peeled), t.psnr(first, second)
    check(p_vtk >= 45.0 and p_first == float("inf") and setting == 1 and
          not messages["WarningEvent"] and not messages["ErrorEvent"],
          "a surface %s the volume, peeled: %.1f dB from VTK's peeled picture (>= 45), the first "
          "frame is the next, no message, the renderer's setting unchanged" % (where, p_vtk))
    p_order = t.psnr(second, unpeeled)
    if where in ("in front of", "around part of"):
        check(p_order < 40.0, "... and not the picture without peeling (%.1f dB, < 40): the "
              "plane is composited with the volume in depth order" % p_order)

print("a peeled renderer that is not at the window's origin")
ours = picture(vdls.vtkVDLSVolumeMapper, True, "around part of", right_half=True)[1]
theirs = picture(vtk.vtkGPUVolumeRayCastMapper, True, "around part of", right_half=True)[1]
p = t.psnr(ours, theirs)
check(p >= 45.0, "the right half of the window, a sphere around part of the volume: %.1f dB "
      "from VTK's (>= 45; the peeling's scissor box was left on the left half once)" % p)

print("a blend mode that cannot take part: drawn after the translucent geometry")
first, second, messages, setting, mapper = picture(vdls.vtkVDLSVolumeMapper, True, "through",
                                                   blend="maximum")
unpeeled = picture(vdls.vtkVDLSVolumeMapper, False, "through", blend="maximum")[1]
warnings = messages["WarningEvent"]
check(len(warnings) == 1 and "UseDepthPeelingForVolumes" in warnings[0] and setting == 1 and
      t.psnr(first, unpeeled) == float("inf") and t.psnr(second, unpeeled) == float("inf"),
      "maximum intensity: one warning naming UseDepthPeelingForVolumes, the picture without "
      "peeling from the first frame on, the renderer's setting unchanged")

check.finish("all translucent-geometry checks passed")
