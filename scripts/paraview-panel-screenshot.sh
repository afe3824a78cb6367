#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Screenshot of the ParaView GUI (the whole window) showing a wavelet as "VDLS Volume", with
# its properties panel scrolled to ParaView's "Volume Rendering" group and the plugin's
# "VDLS Volume" group below it (advanced properties on), for the documentation.
# Runs paraview under a private Xvfb with a private settings directory; drives the window
# with xdotool (widens the panel, collapses the source's section, scrolls) and grabs it with
# Pillow. The scroll distance fits ParaView 5.11's panel: look at the picture.
# usage: scripts/paraview-panel-screenshot.sh [build dir] [output png]
# (VDLS_SCREENSHOT_REPRESENTATION=Volume shows ParaView's own "Volume" instead, to compare.)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${1:-$root/build}"
out="${2:-$root/Documents/images/paraview-vdls-volume-panel.png}"
plugin=$(ls "$build"/lib/paraview-*/plugins/VDLS/VDLS.so 2>/dev/null | head -1)
[ -n "$plugin" ] || { echo "no VDLS.so under $build/lib (build first)" >&2; exit 1; }
width=1400
height=1050

tmp=$(mktemp -d)
version=$(pvpython --version 2>/dev/null | sed -n 's/.*version \([0-9.]*\).*/\1/p')
mkdir -p "$tmp/config/ParaView"
cat > "$tmp/config/ParaView/ParaView$version.ini" <<INI
[General]
GeneralSettings.ShowWelcomeDialog=0
showAdvancedProperties=true

[MainWindow]
Size=@Size($width $height)
INI

for n in $(seq 90 140); do
  [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] || break
done
Xvfb ":$n" -screen 0 "${width}x${height}x24" -noreset -nolisten tcp >/dev/null 2>&1 &
xvfb_pid=$!
pv_pid=
cleanup() {
  [ -n "$pv_pid" ] && kill "$pv_pid" 2>/dev/null
  kill "$xvfb_pid" 2>/dev/null
  wait 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
for _ in $(seq 1 100); do
  [ -e "/tmp/.X11-unix/X$n" ] && break
  sleep 0.1
done
export DISPLAY=":$n"

HOME="$tmp" XDG_CONFIG_HOME="$tmp/config" VDLS_PLUGIN="$plugin" \
  VDLS_SCREENSHOT_REPRESENTATION="${VDLS_SCREENSHOT_REPRESENTATION:-VDLS Volume}" \
  paraview --script="$root/scripts/paraview-panel-screenshot.py" >"$tmp/paraview.log" 2>&1 &
pv_pid=$!
for _ in $(seq 1 120); do
  xdotool search --name 'ParaView' >/dev/null 2>&1 && break
  sleep 0.5
done
sleep 25 # the start-up script, the first render, the panel

# Widen the left docks, shorten the pipeline browser, fold the source's section, scroll.
xdotool mousemove 296 700 sleep 0.3 mousedown 1 sleep 0.3 mousemove 450 700 sleep 0.3 \
  mousemove 640 700 sleep 0.3 mouseup 1 sleep 1
xdotool mousemove 150 451 sleep 0.3 mousedown 1 sleep 0.3 mousemove 150 300 sleep 0.3 \
  mousemove 150 190 sleep 0.3 mouseup 1 sleep 1
xdotool mousemove 26 370 click 1 sleep 1.5
xdotool mousemove 300 800 click --repeat 22 --delay 50 5 sleep 2

mkdir -p "$(dirname "$out")"
/usr/bin/python3 - "$DISPLAY" "$out" <<'PY'
import sys
from PIL import ImageGrab
image = ImageGrab.grab(xdisplay=sys.argv[1])
image.quantize(colors=256).save(sys.argv[2], optimize=True)
print(sys.argv[2], image.size)
PY
