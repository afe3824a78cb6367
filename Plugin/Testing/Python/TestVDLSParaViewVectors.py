# SPDX-License-Identifier: BSD-3-Clause
"""Vector arrays in ParaView's "VDLS Volume": coloured by the colour map's Magnitude or by one
component, and RTData coloured with a component of the vector as the separate opacity array
(ParaView makes it a 2-component array drawn as LA), each within VOLUME_PSNR of ParaView's
own "Volume" of the same scene; the magnitude and component pictures differ.

usage: TestVDLSParaViewVectors.py <VDLS.so>
"""

import os

import vdls_plugin_testing as pt
import vdls_testing as t
from paraview import simple

VOLUME_PSNR = 35.0  # "VDLS Volume" against ParaView's "Volume" (as TestVDLSVolumeRepresentation)

pt.load_plugin(globals())
check = t.Checks()

print("vector arrays: the colour map's Magnitude and Component modes, a separate opacity array")


def vector_picture(representation, mode):
    """The Wavelet with a 3-component array `vec` (RTData, its mirror, a ramp along x),
    shown as `representation` coloured by |vec|, by vec's Y, or by RTData with vec's Y as
    the separate opacity array."""
    wavelet = simple.Wavelet(WholeExtent=pt.WAVELET_EXTENT)
    calc = simple.Calculator(Input=wavelet, ResultArrayName="vec",
                             Function="RTData*iHat + (320-RTData)*jHat + (2*coordsX+150)*kHat")
    view = simple.CreateView("RenderView")
    view.ViewSize = [400, 400]
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.32, 0.34, 0.43]
    display = simple.Show(calc, view)
    display.SetRepresentationType(representation)
    # VTK's vtkSmartVolumeMapper draws a component with the functions copied to that
    # component but the unit distance of component 1 left at 1 (ParaView sets component 0's):
    # a unit distance of 1 keeps "Volume" comparable (VDLS uses the one ParaView sets).
    display.ScalarOpacityUnitDistance = 1.0
    name = "vec"
    if mode == "magnitude":
        simple.ColorBy(display, ("POINTS", "vec", "Magnitude"))
    elif mode == "component":
        simple.ColorBy(display, ("POINTS", "vec", "Y"))
    else:
        name = "RTData"
        simple.ColorBy(display, ("POINTS", "RTData"))
        display.UseSeparateOpacityArray = 1
        display.OpacityArrayName = ["POINTS", "vec"]
        display.OpacityComponent = 1
    lut = simple.GetColorTransferFunction(name)
    lut.ApplyPreset("Jet", True)
    display.RescaleTransferFunctionToDataRange(True, False)
    opacity = simple.GetOpacityTransferFunction(name)
    r = lut.RGBPoints[0], lut.RGBPoints[-4]
    opacity.Points = [r[0], 0.0, 0.5, 0.0, 0.6 * r[0] + 0.4 * r[1], 0.0, 0.5, 0.0,
                      r[1], 0.6, 0.5, 0.0]
    if mode == "separate opacity":
        # The opacity map of the opacity array (vec's Y, 43 .. 283).
        opacity.Points = [40.0, 0.0, 0.5, 0.0, 180.0, 0.0, 0.5, 0.0, 290.0, 0.7, 0.5, 0.0]
    simple.Render(view)
    view.CameraPosition = [125, 94, 144]
    view.CameraFocalPoint = [0.5, 0.5, 0.5]
    view.CameraViewUp = [0, 1, 0]
    view.CameraViewAngle = 30
    path = os.path.join(pt.OUTPUT_DIR, "ParaViewDropIn.%s.%s.png" % (
        mode.replace(" ", ""), representation.replace(" ", "")))
    image = t.read_png(pt.screenshot(view, path))
    mapper = display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper()
    samples = mapper.GetNumberOfSamplesLastRender() if hasattr(
        mapper, "GetNumberOfSamplesLastRender") else -1
    for proxy in (display, view, calc, wavelet):
        simple.Delete(proxy)
    return image, samples


pictures = {}
for mode in ("magnitude", "component", "separate opacity"):
    (ours, samples), theirs = vector_picture("VDLS Volume", mode), vector_picture("Volume", mode)[0]
    pictures[mode] = ours
    p = t.psnr(ours, theirs)
    check(p >= VOLUME_PSNR and samples > 0,
          "'VDLS Volume' of a vector array by %s: %.2f dB from 'Volume' (>= %.0f), %d samples"
          % (mode, p, VOLUME_PSNR, samples))
p = t.psnr(pictures["magnitude"], pictures["component"])
check(p < 30.0, "the magnitude and the component pictures differ: %.1f dB (< 30)" % p)

check.finish("vector arrays reach the mapper as they reach VTK's")
