"""Translucent geometry with the renderer's UseDepthPeelingForVolumes on (3D medical viewers
and ParaView's default view turn it on): VTK's dual depth peeling draws volumes inside its
peels through vtkOpenGLGPUVolumeRayCastMapper's own shader replacements, which VDLS does not
take part in. VDLS draws the volume after the translucent geometry instead, with one
warning, never leaving it out: from the first frame (drawn at the end of the renderer's
render), then in every frame with the setting off during the render and set back after.

A translucent plane in front of, through and behind the volume: the picture is VDLS's with
UseDepthPeelingForVolumes off (VTK's order without peeling), in the first frame as in the
next; the renderer's setting is unchanged between frames; behind the volume it is VTK's
peeled picture (>= 40 dB); in front of it and through it the plane shows behind the volume
(measured against VTK's peeled picture: printed, not asserted)."""

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()
IMAGE = phantoms.ct_head((40, 40, 40))
B = IMAGE.GetBounds()
CENTRE = [0.5 * (B[0] + B[1]), 0.5 * (B[2] + B[3]), 0.5 * (B[4] + B[5])]


def picture(mapper_class, peel, where):
    mapper = mapper_class()
    messages = t.collect_messages(mapper, "WarningEvent", "ErrorEvent")
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=96)
    z = {"in front of": B[5] + 20, "through": CENTRE[2], "behind": B[4] - 20}[where]
    plane = vtk.vtkPlaneSource()
    plane.SetOrigin(B[0] - 10, B[2] - 10, z)
    plane.SetPoint1(B[1] + 10, B[2] - 10, z)
    plane.SetPoint2(B[0] - 10, B[3] + 10, z)
    pm = vtk.vtkPolyDataMapper()
    pm.SetInputConnection(plane.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(pm)
    actor.GetProperty().SetOpacity(0.4)
    actor.GetProperty().SetColor(1.0, 0.5, 0.2)
    ren.AddActor(actor)
    camera = ren.GetActiveCamera()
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


for where in ("in front of", "through", "behind"):
    first, second, messages, setting, mapper = picture(vdls.vtkVDLSVolumeMapper, True, where)
    unpeeled = picture(vdls.vtkVDLSVolumeMapper, False, where)[1]
    vtk_peeled = picture(vtk.vtkGPUVolumeRayCastMapper, True, where)[1]
    warnings = messages["WarningEvent"]
    p_first, p_order = t.psnr(first, second), t.psnr(second, unpeeled)
    check(p_first == float("inf") and p_order == float("inf") and setting == 1 and
          mapper.GetNumberOfSamplesLastRender() > 0,
          "a plane %s the volume: the first frame is the next one (%.1f dB), both are the "
          "unpeeled picture (%.1f dB), the renderer's setting is unchanged" % (
              where, p_first, p_order))
    check(len(warnings) == 1 and "UseDepthPeelingForVolumes" in warnings[0] and
          not messages["ErrorEvent"], "... one warning naming UseDepthPeelingForVolumes")
    p_vtk = t.psnr(second, vtk_peeled)
    if where == "behind":
        check(p_vtk >= 40.0, "... against VTK's peeled picture: %.1f dB (>= 40)" % p_vtk)
    else:
        print("  (against VTK's peeled picture: %.1f dB; the plane shows behind the volume)"
              % p_vtk)

check.finish("all translucent-geometry checks passed")
