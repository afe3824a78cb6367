#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Quick start, step 1: install what is missing, configure, build, and run the main job.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/deps.sh"
bash "$root/scripts/build.sh"
build="${VDLS_BUILD_DIR:-$root/build}"
export PYTHONPATH="$build/lib/python3/dist-packages${PYTHONPATH:+:$PYTHONPATH}"
echo "vdls: built. Use it from Python with:"
echo "  export PYTHONPATH=$build/lib/python3/dist-packages"
bash "$root/scripts/xvfb.sh" /usr/bin/python3 -m vdls.demo --output "$root/vdls-demo.png" "$@"
