#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Quick start, step 2: build if needed and run the whole test suite offscreen (own Xvfb).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/deps.sh"
bash "$root/scripts/build.sh"
build="${VDLS_BUILD_DIR:-$root/build}"
cd "$build"
bash "$root/scripts/xvfb.sh" ctest --output-on-failure -j 2 "$@"
