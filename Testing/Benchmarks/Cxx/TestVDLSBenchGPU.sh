#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# ctest driver of vdls.TestVDLSBenchGPU: a short vdls-bench-gpu run (BenchMappers.py's --quick
# volumes, a 96x96 window, one timed frame, three scenes: a float volume, a cropped CT phantom
# and a blend mode) under the suite's Xvfb, or a private one via xvfb.sh. Passes when the
# benchmark exits 0 (no VTK error, no blank picture, every PSNR above the floor) and its
# report holds the OpenGL renderer and a table row for every scene.
#
# usage: TestVDLSBenchGPU.sh <vdls-bench-gpu> <xvfb.sh>
set -euo pipefail
exe=$1 xvfb=$2
scenes=(ml41 ct64crop blend-maximum)
floor=30
out=$(bash "$xvfb" "$exe" --quick --size 96 --frames 1 --settle-s 10 --min-psnr "$floor" \
  --scenes "$(
    IFS=,
    echo "${scenes[*]}"
  )")
echo "$out"
fail() {
  echo "TestVDLSBenchGPU: FAILED: $*" >&2
  exit 1
}
grep -q '^- OpenGL renderer: \*\*' <<<"$out" || fail "no OpenGL renderer line"
grep -q '^| scene | volume | first frame s VDLS / VTK |' <<<"$out" || fail "no table header"
for s in "${scenes[@]}"; do
  row=$(grep "^| $s | " <<<"$out") || fail "no table row for $s"
  # The last column is the PSNR, the one before the fps ratio.
  psnr=$(awk -F'|' '{ gsub(/ /, "", $(NF-1)); print $(NF-1) }' <<<"$row")
  awk -v p="$psnr" -v f="$floor" 'BEGIN { exit !(p == "inf" || p + 0 >= f) }' ||
    fail "$s: PSNR $psnr dB below $floor"
done
echo "TestVDLSBenchGPU: passed (${#scenes[@]} scenes, PSNR floor $floor dB)"
