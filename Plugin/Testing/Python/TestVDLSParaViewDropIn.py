# SPDX-License-Identifier: BSD-3-Clause
"""ParaView with VDLS as a drop-in (pvpython):

- "VDLS Volume" honours the representation's crop box (Cropping, CroppingOrigin,
  CroppingScale, as ParaView's "Volume" does): the cropped picture matches ParaView's
  cropped "Volume" and differs from the uncropped one;
- with the object-factory override (vdls.override_gpu_mapper(), or the plugin's option, the
  environment variable VDLS_OVERRIDE_GPU_MAPPER=1 checked in a second pvpython), ParaView's
  own "Volume" representation, with all of its controls, renders through VDLS: its picture
  is VDLS's at VTK's settings: identical to "VDLS Volume" given the settings ParaView's
  "Volume" gives its mapper, close to VTK's (not identical); undoing the override gives VTK's
  picture again, to the pixel.

usage: TestVDLSParaViewDropIn.py <VDLS.so>
"""

import os
import shutil
import subprocess
import sys

import vdls_plugin_testing as pt
import vtk
import vdls_testing as t
from paraview import simple

VOLUME_PSNR = 35.0  # "VDLS Volume" against ParaView's "Volume" (as TestVDLSVolumeRepresentation)

pt.load_plugin(globals())
import vdls  # noqa: E402

check = t.Checks()


def picture(representation, crop=False, tag="", as_smart=False):
    wavelet, view, display = pt.volume_scene(representation)
    if as_smart:
        # What ParaView's "Volume" (vtkMultiBlockVolumeMapper, vtkSmartVolumeMapper) asks of
        # its GPU mapper for a still render (the sample distance locked to the spacing,
        # jittering), on the "VDLS Volume" representation's own mapper.
        simple.Render(view)
        mapper = display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper()
        mapper.AutoAdjustSampleDistancesOff()
        mapper.LockSampleDistanceToInputSpacingOn()
        mapper.UseJitteringOn()
    if crop:
        # A box over part of the wavelet: the representation turns origin + extent x scale
        # into the mapper's cropping planes.
        display.UseCropping = 1
        display.CroppingOrigin = [-20.0, -25.0, -31.0]
        display.CroppingScale = [0.6, 0.7, 0.55]
    name = "ParaViewDropIn.%s%s%s.png" % (representation.replace(" ", ""), ".crop" if crop else "",
                                          tag)
    image = t.read_png(pt.screenshot(view, os.path.join(pt.OUTPUT_DIR, name)))
    simple.Delete(display)
    simple.Delete(view)
    simple.Delete(wavelet)
    return image


print("crop box")
vtk_crop = picture("Volume", crop=True)
vdls_crop = picture("VDLS Volume", crop=True)
vdls_full = picture("VDLS Volume")
p = t.psnr(vdls_crop, vtk_crop)
check(p >= VOLUME_PSNR, "cropped 'VDLS Volume' against cropped 'Volume': %.2f dB (>= %.0f)"
      % (p, VOLUME_PSNR))
p = t.psnr(vdls_crop, vdls_full)
check(p < 30.0, "the crop box changes the picture (%.2f dB from uncropped)" % p)

print("object-factory override")
vtk_volume = picture("Volume")
vdls.override_gpu_mapper()
overridden = picture("Volume", tag=".override")
vdls.override_gpu_mapper(False)
restored = picture("Volume", tag=".restored")
# The overriding mapper gets every setting VTK's got (through vtkMultiBlockVolumeMapper and
# vtkSmartVolumeMapper: the sample distance locked to the spacing, where "VDLS Volume"
# samples at the spacing), so its picture is VDLS's at VTK's settings: near VTK's, not it.
p = t.psnr(overridden, vtk_volume)
check(VOLUME_PSNR <= p < float("inf"),
      "'Volume' with the override is drawn by VDLS at VTK's settings: %.2f dB from VTK's "
      "'Volume' (>= %.0f, not identical)" % (p, VOLUME_PSNR))
check(t.psnr(restored, vtk_volume) == float("inf"), "undone, 'Volume' is VTK's picture again")
as_smart = picture("VDLS Volume", tag=".smartsettings", as_smart=True)
p = t.psnr(overridden, as_smart)
check(p == float("inf"), "'Volume' with the override against 'VDLS Volume' at the same "
      "settings: %.2f dB (identical)" % p)

# The plugin's option: the environment variable, in a fresh pvpython that loads the plugin.
code = ("import sys; from paraview import simple; simple.LoadPlugin(sys.argv[1], remote=False); "
        "import vtk; print(vtk.vtkGPUVolumeRayCastMapper().GetClassName())")
out = subprocess.run([shutil.which("pvpython") or "pvpython", "-c", code, sys.argv[1]],
                     env=dict(os.environ, VDLS_OVERRIDE_GPU_MAPPER="1"),
                     capture_output=True, text=True)
lines = out.stdout.strip().splitlines()
name = lines[-1] if lines else out.stderr[-300:]
check(name == "vtkVDLSVolumeMapper",
      "VDLS_OVERRIDE_GPU_MAPPER=1 with the plugin loaded: vtkGPUVolumeRayCastMapper() is %s" % name)

print("coloured by a cell array")


def cell_picture(representation):
    wavelet, view, display = pt.volume_scene(representation, cells=True)
    name = "ParaViewDropIn.cells.%s.png" % representation.replace(" ", "")
    image = t.read_png(pt.screenshot(view, os.path.join(pt.OUTPUT_DIR, name)))
    mapper = display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper()
    mode = mapper.GetScalarMode()
    cell_source = display.Input
    for proxy in (display, view, cell_source, wavelet):
        simple.Delete(proxy)
    return image, mode


(vdls_cells, mode), vtk_cells = cell_picture("VDLS Volume"), cell_picture("Volume")[0]
p, q = t.psnr(vdls_cells, vtk_cells), t.psnr(vdls_cells, vdls_full)
check(p >= VOLUME_PSNR and q < 50.0 and mode == vtk.VTK_SCALAR_MODE_USE_CELL_FIELD_DATA,
      "'VDLS Volume' coloured by a cell array: %.2f dB from 'Volume' (>= %.0f), %.2f from the "
      "point-data picture (< 50: the cell array is drawn), the mapper in cell field mode"
      % (p, VOLUME_PSNR, q))

print("ParaView's selection")


def selected_cells(representation, field="CELL"):
    """Cells of the wavelet that ParaView's rectangle selection (a hardware selection of the
    view) picks over the middle of the view."""
    wavelet, view, display = pt.volume_scene(representation)
    simple.Render(view)
    w, h = view.ViewSize
    rect = [w // 4, h // 4, 3 * w // 4, 3 * h // 4]
    if field == "CELL":
        simple.SelectSurfaceCells(Rectangle=rect, View=view)
    else:
        simple.SelectSurfacePoints(Rectangle=rect, View=view)
    extract = simple.ExtractSelection(Input=wavelet)
    extract.UpdatePipeline()
    n = extract.GetDataInformation().GetNumberOfCells()
    simple.ClearSelection(wavelet)
    for proxy in (extract, display, view, wavelet):
        simple.Delete(proxy)
    return n


# ParaView 5.11's "Volume" selects none of the volume's cells (its mapper writes no usable
# ids into ParaView's selection passes); VDLS selects the visible ones, as
# vtkGPUVolumeRayCastMapper does in plain VTK (TestVDLSPicking).
ours, theirs = selected_cells("VDLS Volume"), selected_cells("Volume")
check(ours > 100, "a rectangle cell selection over the volume selects %d of its cells with "
      "'VDLS Volume' (> 100; %d with ParaView's 'Volume')" % (ours, theirs))

check.finish("OK", fail_with=pt.fail)
