#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Configures (once) and builds VDLS in ./build with Ninja against ParaView 5.11's VTK.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${VDLS_BUILD_DIR:-$root/build}"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${VDLS_CMAKE_ARGS:-}
fi
cmake --build "$build" -j "$(nproc)"
