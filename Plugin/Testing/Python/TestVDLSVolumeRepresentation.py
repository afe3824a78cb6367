# SPDX-License-Identifier: BSD-3-Clause
"""The "VDLS Volume" representation of image data.

Serial (pvpython): "VDLS Volume" is offered for image data, renders with
vtkVDLSVolumeMapper using the representation's colour and opacity maps, matches the
baseline TestVDLSVolumeRepresentation.png, and stays close to ParaView's own "Volume" of the
same scene (VTK's GPU ray caster). It writes its picture to the output directory as
TestVDLSVolumeRepresentation.serial.png for the parallel run.

Parallel (`mpiexec -n 2 pvbatch --mpi`, with --serial <png>): each rank renders its piece and
ParaView composites them in visibility order; the picture must match the serial one within
PARALLEL_RMS (8-bit RMS).

usage: TestVDLSVolumeRepresentation.py <VDLS.so> [--serial <serial png>]
"""

import os
import sys

import vdls_plugin_testing as pt
import vdls_testing as t
from paraview import simple

BASELINE_RMS = 1.0   # same machine type as the baseline's (llvmpipe): 0 here
PARALLEL_RMS = 2.0   # 2 ranks vs 1: samples restart at the piece boundary (measured 0.63)
VOLUME_PSNR = 35.0   # against ParaView's "Volume" (measured 40.4 dB)
BOXES_RMS = 8.0      # translucent wireframe boxes over the volume vs the volume alone

ranks = pt.load_plugin(globals())
serial_png = sys.argv[sys.argv.index("--serial") + 1] if "--serial" in sys.argv else None
name = "TestVDLSVolumeRepresentation"
failures = []

wavelet, view, display = pt.volume_scene("VDLS Volume")
if "VDLS Volume" not in display.Representation.Available:
    pt.fail("'VDLS Volume' is not among the representations of image data: %s"
            % display.Representation.Available)
path = pt.screenshot(view, os.path.join(pt.OUTPUT_DIR, name + (".serial" if ranks == 1 else
                                                                ".%dranks" % ranks) + ".png"))

# The active representation is ours, drawn by the VDLS mapper with ParaView's maps.
composite = display.GetClientSideObject()
rep = composite.GetActiveRepresentation()
mapper = rep.GetActor().GetMapper()
prop = rep.GetActor().GetProperty()
print("representation %s, mapper %s, samples %.0f, passes %d" % (
    rep.GetClassName(), mapper.GetClassName(), mapper.GetNumberOfSamplesLastRender(),
    mapper.GetNumberOfPassesLastRender()))
if rep.GetClassName() != "vtkVDLSVolumeRepresentation" or mapper.GetClassName() != "vtkVDLSVolumeMapper":
    failures.append("not drawn by vtkVDLSVolumeRepresentation / vtkVDLSVolumeMapper")
if mapper.GetNumberOfSamplesLastRender() <= 0:
    failures.append("the VDLS mapper took no samples")
lut = simple.GetColorTransferFunction("RTData").GetClientSideObject()
pwf = simple.GetOpacityTransferFunction("RTData").GetClientSideObject()
if prop.GetRGBTransferFunction(0) is not lut or prop.GetScalarOpacity(0) is not pwf:
    failures.append("the volume property does not use the representation's colour/opacity maps")
piece = wavelet.GetClientSideObject().GetOutputDataObject(0).GetExtent()
print("rank 0 renders extent", piece, "of", pt.WAVELET_EXTENT)

image = t.read_png(path)
if ranks == 1:
    try:
        rms = t.compare(image, name, threshold=BASELINE_RMS)
        print("baseline: RMS %.3f (threshold %.1f)" % (rms, BASELINE_RMS))
    except t.ImageMismatch as e:
        failures.append(str(e))
    # Translucent geometry in the view (ParaView then peels volumes with it): the mapper
    # takes part in the peeling, leaving the view's setting as it is.
    boxes = HomoRegionBoxes(Input=wavelet, NumberOfBuckets=16,  # noqa: F821 (LoadPlugin)
                            MinimumGeometryVoxelCount=4000)
    box_display = simple.Show(boxes, view)
    box_display.SetRepresentationType("Wireframe")
    box_display.ColorArrayName = ["POINTS", ""]
    box_display.Opacity = 0.35
    with_boxes = t.read_png(pt.screenshot(view, os.path.join(pt.OUTPUT_DIR, name + ".boxes.png")))
    rms, worst = t.image_error(with_boxes, image)
    print("with translucent boxes: RMS %.3f against the volume alone (threshold %.1f)"
          % (rms, BOXES_RMS))
    if rms > BOXES_RMS:
        failures.append("the volume is lost behind translucent geometry (RMS %.3f)" % rms)
    renderer = view.GetClientSideObject().GetRenderer()
    if not renderer.GetUseDepthPeelingForVolumes():
        failures.append("the view's DepthPeelingForVolumes was changed")
    simple.Delete(box_display)
    simple.Delete(boxes)
    # ParaView's own "Volume" of the same scene, for reference.
    simple.Delete(display)
    simple.Delete(view)
    simple.Delete(wavelet)
    wavelet, view, display = pt.volume_scene("Volume")
    volume = t.read_png(pt.screenshot(view, os.path.join(pt.OUTPUT_DIR, name + ".Volume.png")))
    rms, worst = t.image_error(image, volume)
    psnr = t.psnr(image, volume)
    print("against ParaView's 'Volume': RMS %.3f, max %.0f, PSNR %.2f dB (min %.0f)"
          % (rms, worst, psnr, VOLUME_PSNR))
    if psnr < VOLUME_PSNR:
        failures.append("PSNR %.2f dB against ParaView's Volume" % psnr)
else:
    if tuple(piece) == tuple(pt.WAVELET_EXTENT):
        failures.append("rank 0 holds the whole image: nothing was composited")
    if not serial_png or not os.path.exists(serial_png):
        pt.fail("no serial picture %s (run the serial test first)" % serial_png)
    serial = t.read_png(serial_png)
    rms, worst = t.image_error(image, serial)
    print("%d ranks against 1: RMS %.3f, max %.0f, PSNR %.2f dB (threshold RMS %.1f)"
          % (ranks, rms, worst, t.psnr(image, serial), PARALLEL_RMS))
    if rms > PARALLEL_RMS:
        failures.append("%d ranks differ from 1 by RMS %.3f" % (ranks, rms))

if failures:
    pt.fail("; ".join(failures))
print("OK")
