#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the Debian packages VDLS needs, if any is missing. Root installs them; anyone else
# gets the sudo line to run. Sourced by setup.sh and test.sh; safe to run on its own.
# The same names on Debian 12 "bookworm" (ParaView 5.11, VTK 9.2, Python 3.11) and Debian 13
# "trixie" (ParaView 5.13, VTK 9.3, Python 3.13); the release is read from /etc/os-release.
set -euo pipefail

release=$(. /etc/os-release 2>/dev/null && echo "${VERSION_CODENAME:-}")
case "$release" in
  bookworm | trixie) ;;
  *) echo "vdls: Debian ${release:-(unknown release)} is not bookworm or trixie;" \
    "trying the package names those two share" ;;
esac

vdls_packages=(
  cmake ninja-build g++ git
  paraview-dev python3-paraview libopenmpi-dev
  # VTK's CMake package asks for Python's development files (trixie's paraview-dev does not
  # pull them in).
  python3-dev
  libglm-dev libeigen3-dev
  # What ParaView's CMake package looks for but paraview-dev does not pull in:
  libdouble-conversion-dev liblz4-dev liblzma-dev libexpat1-dev libpng-dev libjpeg-dev
  libtiff-dev libfreetype-dev libglew-dev libgl2ps-dev libxml2-dev zlib1g-dev libutfcpp-dev
  libx11-dev libxt-dev libgl-dev
  xvfb xauth x11-utils libgl1-mesa-dri libosmesa6-dev
  # scripts/paraview-panel-screenshot.sh: drives the GUI, grabs the window.
  xdotool python3-pil
  clang-format
  python3-numpy python3-scipy python3-matplotlib
  # The main job's real scan: `pip download` of the nilearn wheel from PyPI (vdls.datasets).
  python3-pip
)

missing=()
for p in "${vdls_packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "vdls: all Debian packages present"
  exit 0
fi

echo "vdls: installing missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "vdls: not root; run this, then rerun me:"
  echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}"
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq "${missing[@]}"
