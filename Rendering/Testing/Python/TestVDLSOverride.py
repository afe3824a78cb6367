# SPDX-License-Identifier: BSD-3-Clause
"""The opt-in object-factory override: vtkGPUVolumeRayCastMapper.New() gives a VDLS mapper,
so vtkSmartVolumeMapper renders through VDLS without a code change (in its GPU render mode,
with VDLS's picture to the pixel; its GPU mapper is not reachable from Python), and undoing
it gives VTK's mapper back.
The environment variable VDLS_OVERRIDE_GPU_MAPPER=1 does the same when vdls loads."""

import os
import subprocess
import sys

import vtk

import vdls
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()


IMAGE = phantoms.ct_head((40, 44, 36), spacing=(1.0, 0.9, 1.2))


def smart_scene():
    mapper = vtk.vtkSmartVolumeMapper()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=120)
    return t.to_numpy(t.capture(win)), mapper


def direct_vdls():
    # What vtkSmartVolumeMapper asks of its GPU mapper for a still render: the sample
    # distance locked to the input spacing, no automatic adjustment.
    mapper = vdls.vtkVDLSVolumeMapper()
    mapper.AutoAdjustSampleDistancesOff()
    mapper.LockSampleDistanceToInputSpacingOn()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, size=120)
    return t.to_numpy(t.capture(win))


check(not vdls.gpu_mapper_overridden(), "no override before the call")
check(vtk.vtkGPUVolumeRayCastMapper().GetClassName() == "vtkOpenGLGPUVolumeRayCastMapper",
      "without the override vtkGPUVolumeRayCastMapper() is VTK's")
vtk_picture, smart = smart_scene()
check(smart.GetLastUsedRenderMode() == smart.GPURenderMode,
      "vtkSmartVolumeMapper draws in its GPU render mode")

vdls.override_gpu_mapper()
check(vdls.gpu_mapper_overridden(), "override on")
made = vtk.vtkGPUVolumeRayCastMapper()
check(made.GetClassName() == "vtkVDLSVolumeMapper" and made.IsA("vtkGPUVolumeRayCastMapper"),
      "with the override vtkGPUVolumeRayCastMapper() is a %s" % made.GetClassName())
picture, smart = smart_scene()
check(smart.GetLastUsedRenderMode() == smart.GPURenderMode,
      "vtkSmartVolumeMapper still chooses its GPU render mode (IsRenderSupported)")
p_direct = t.psnr(picture, direct_vdls())
p_vtk = t.psnr(picture, vtk_picture)
check(p_direct == float("inf"), "its picture is VDLS's own (%.2f dB)" % p_direct)
check(40.0 <= p_vtk < float("inf"),
      "and VTK's picture differs from it, by little (%.2f dB, >= 40)" % p_vtk)

vdls.override_gpu_mapper(False)
check(not vdls.gpu_mapper_overridden(), "override off")
check(vtk.vtkGPUVolumeRayCastMapper().GetClassName() == "vtkOpenGLGPUVolumeRayCastMapper",
      "after undoing, vtkGPUVolumeRayCastMapper() is VTK's again")
again, smart = smart_scene()
check(t.psnr(again, vtk_picture) == float("inf"), "and vtkSmartVolumeMapper draws VTK's picture")
vdls.override_gpu_mapper()
vdls.override_gpu_mapper()  # twice is once
vdls.override_gpu_mapper(False)
check(vtk.vtkGPUVolumeRayCastMapper().GetClassName() == "vtkOpenGLGPUVolumeRayCastMapper",
      "turning it on twice and off once restores VTK's")

# The environment variable, read when the library loads (vtk imported first, and after).
for order in ("import vtk, vdls", "import vdls, vtk"):
    code = ("%s; import vtkmodules.vtkRenderingVolumeOpenGL2; "
            "print(vtk.vtkGPUVolumeRayCastMapper().GetClassName())" % order)
    env = dict(os.environ, VDLS_OVERRIDE_GPU_MAPPER="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    name = out.stdout.strip().splitlines()[-1] if out.stdout.strip() else out.stderr[-300:]
    check(name == "vtkVDLSVolumeMapper",
          "VDLS_OVERRIDE_GPU_MAPPER=1 (%s): vtkGPUVolumeRayCastMapper() is %s" % (order, name))

check.finish("override checks passed")
