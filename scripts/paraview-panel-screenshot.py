# SPDX-License-Identifier: BSD-3-Clause
"""ParaView GUI start-up script of paraview-panel-screenshot.sh: loads the plugin named by
VDLS_PLUGIN and shows a wavelet as VDLS_SCREENSHOT_REPRESENTATION ("VDLS Volume"), coloured
by RTData."""

import os

from paraview import simple

simple.LoadPlugin(os.environ["VDLS_PLUGIN"], remote=False, ns=globals())
wavelet = simple.Wavelet()
display = simple.Show(wavelet)
simple.ColorBy(display, ("POINTS", "RTData"))
display.SetRepresentationType(os.environ.get("VDLS_SCREENSHOT_REPRESENTATION", "VDLS Volume"))
simple.SetActiveSource(wavelet)
simple.Render()
