#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# ctest driver of VDLSRendering-TestVDLSOSMesa: renders the scene of TestVDLSOSMesa.cxx in an
# OSMesa context with DISPLAY unset, then in an X window (the suite's Xvfb, or a private one
# via xvfb.sh), and fails unless the two images agree within the RMS threshold.
#
# usage: TestVDLSOSMesa.sh <TestVDLSOSMesa> <libvdlsOSMesaShim.so> <libOSMesa.so> <xvfb.sh>
#                          <output dir> <max RMS difference, 8-bit units>
set -euo pipefail
exe=$1 shim=$2 osmesa=$3 xvfb=$4 out=$5 threshold=$6
mkdir -p "$out"
osmesa_png="$out/TestVDLSOSMesa_osmesa.png"
x_png="$out/TestVDLSOSMesa_x.png"
rm -f "$osmesa_png" "$x_png"

echo "== OSMesa, no X server (DISPLAY unset)"
# The shim first (glXGetProcAddress*), then libOSMesa ahead of glvnd (OpenGL 1.1 entry points).
env -u DISPLAY -u WAYLAND_DISPLAY -u XAUTHORITY \
  LD_PRELOAD="$shim:$osmesa${LD_PRELOAD:+:$LD_PRELOAD}" \
  "$exe" --osmesa "$osmesa_png"

echo "== X (DISPLAY=${DISPLAY:-none: xvfb.sh starts one})"
bash "$xvfb" "$exe" --x "$x_png"

echo "== compare"
"$exe" --compare "$osmesa_png" "$x_png" "$threshold"
