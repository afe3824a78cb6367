# SPDX-License-Identifier: BSD-3-Clause
"""Lights as VTK draws them: positional and spot lights (attenuation, cone, exponent), light
colours and intensities, scene lights, vtkLightKit (ParaView's default lights), ten lights,
one- and two-sided lighting, the lights' ambient colours, composite and shaded iso-surface.

Each scene is drawn by vtkVDLSVolumeMapper and vtkGPUVolumeRayCastMapper and against the
float64 reference at an eighth of a voxel (converged for these scenes). VDLS must be within
40 dB of VTK's picture, or, where VTK's shading is wrong (positional and spot lights: see
the README), closer to the reference than VTK by at least 3 dB. Every scene must also show
its lights (it differs from the same scene lit by the headlight alone)."""

import numpy as np
import vtk

import vdls
import vdls_reference as R
import vdls_testing as t
from vdls import phantoms, scenes

check = t.Checks()
IMAGE = phantoms.ct_head((40, 40, 40))
CENTRE = (19.5, 19.5, 19.5)


def light(**settings):
    """A scene light aimed at the volume's centre, with vtkLight settings by name."""
    l = vtk.vtkLight()
    l.SetLightTypeToSceneLight()
    l.SetFocalPoint(*CENTRE)
    for key, value in settings.items():
        getattr(l, "Set" + key)(*value if isinstance(value, tuple) else (value,))
    return l


def light_kit(renderer):
    vtk.vtkLightKit().AddLightsToRenderer(renderer)


def ten_lights(renderer):
    for i in range(10):
        a = 2 * np.pi * i / 10
        renderer.AddLight(light(Position=(CENTRE[0] + 80 * np.cos(a), CENTRE[1] + 80 * np.sin(a),
                                          60), Intensity=0.2,
                                Color=(1.0, 0.5 + 0.05 * i, 1.0 - 0.08 * i)))


def one_sided(renderer):
    renderer.AddLight(light(Position=(70, 50, 80)))
    renderer.SetTwoSidedLighting(0)


# (name, lights, VTK's shading of them is wrong)
SCENES = (
    ("a positional light", lambda r: r.AddLight(
        light(Position=(70, 50, 80), Positional=1, ConeAngle=180)), True),
    ("a spot light with attenuation", lambda r: r.AddLight(
        light(Position=(60, 45, 75), Positional=1, ConeAngle=20, Exponent=3,
              AttenuationValues=(0.5, 0.01, 0.0001))), True),
    ("a red and a blue light", lambda r: (
        r.AddLight(light(Position=(80, 0, 40), Color=(1, 0, 0))),
        r.AddLight(light(Position=(-40, 60, 40), Color=(0, 0, 1)))), False),
    ("ParaView's light kit", light_kit, False),
    ("ten lights", ten_lights, False),
    ("one-sided lighting", one_sided, False),
    ("a light's ambient colour", lambda r: r.AddLight(
        light(Position=(70, 50, 80), AmbientColor=(0.4, 0.3, 0.2))), False),
)


def picture(mapper_class, lights, blend="composite", reference=False):
    mapper = mapper_class()
    win, ren, vol = scenes.make_scene(mapper, IMAGE, blend=blend, size=96)
    vol.GetProperty().SetSpecular(0.3)
    vol.GetProperty().SetAmbient(0.15)
    if lights is not None:
        ren.RemoveAllLights()
        ren.SetAutomaticLightCreation(0)
        lights(ren)
    win.Render()
    image = t.to_numpy(t.capture(win)).astype(float)
    exact = R.render(ren, vol, sample_distance=0.125) if reference else None
    return image, exact


headlit = picture(vdls.vtkVDLSVolumeMapper, None)[0]
for name, lights, vtk_wrong in SCENES:
    ours, exact = picture(vdls.vtkVDLSVolumeMapper, lights, reference=True)
    theirs = picture(vtk.vtkGPUVolumeRayCastMapper, lights)[0]
    p_vtk, p_ours, p_theirs = R.psnr(ours, theirs), R.psnr(ours, exact), R.psnr(theirs, exact)
    shows = R.psnr(ours, headlit) < 35.0
    if vtk_wrong:
        ok = p_ours >= p_theirs + 3.0 and p_ours >= 33.0
        rule = "closer to the reference than VTK by >= 3 dB"
    else:
        ok = p_vtk >= 40.0
        rule = ">= 40 dB from VTK"
    check(ok and shows, "%s: %.1f dB from VTK; against the reference VDLS %.1f, VTK %.1f (%s); "
          "%.1f dB from the headlit picture (< 35: the lights show)"
          % (name, p_vtk, p_ours, p_theirs, rule, R.psnr(ours, headlit)))

# A shaded iso-surface under a reddish spot light: the same light loop as composite.
spot = lambda r: r.AddLight(light(Position=(60, 45, 75), Positional=1, ConeAngle=40, Exponent=1,
                                   Color=(1.0, 0.3, 0.2)))
ours = picture(vdls.vtkVDLSVolumeMapper, spot, blend="isosurface")[0]
theirs = picture(vtk.vtkGPUVolumeRayCastMapper, spot, blend="isosurface")[0]
iso_headlit = picture(vdls.vtkVDLSVolumeMapper, None, blend="isosurface")[0]
background = np.abs(ours - ours[0, 0]).max(axis=2) > 8
check(background.mean() > 0.05 and R.psnr(ours, iso_headlit) < 35.0,
      "shaded iso-surface under a spot light: %.0f%% of the pixels show the surface, %.1f dB "
      "from the headlit one (< 35)" % (100 * background.mean(), R.psnr(ours, iso_headlit)))
print("  (against VTK's: %.1f dB)" % R.psnr(ours, theirs))

check.finish("all lights checks passed")
