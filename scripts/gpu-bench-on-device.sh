#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# One-shot GPU run of the packed benchmark (scripts/pack-gpu-bench.sh), for a bare machine with
# an NVIDIA GPU: unpacks the self-extracting archive into a scratch directory, records what the
# machine has (OS, glibc, nvidia-smi, where libGLX_nvidia.so.0 is), runs run.sh with
# __GLX_VENDOR_LIBRARY_NAME=nvidia (every scene at 512x512 and the 512^3 CT phantom, 30 timed
# frames each; looking for libGLX_nvidia.so.0 under /usr and /usr/local once more if glvnd did
# not find it) and then --quick on the packed llvmpipe, each run time-boxed. Files in OUT_DIR:
# device-info.txt, gpu-bench-nvidia.md (the report), gpu-bench-nvidia.log (progress, every
# frame's ms), gpu-bench-llvmpipe.md / .log.
#
#   scripts/gpu-bench-on-device.sh [ARCHIVE.run] [OUT_DIR] [run.sh options for the GPU run]
#
# ARCHIVE.run defaults to build/vdls-gpu-bench.run, OUT_DIR to $OUT or ./gpu-bench-out; the
# GPU run's options to --frames 30 --scale. Time limits: 360 s for the GPU run (its retry
# follows only a quick exit 4), 120 s for the llvmpipe run: under 10 minutes in all. Exit
# status: the GPU run's.
set -uo pipefail
run_file=$(realpath "${1:-build/vdls-gpu-bench.run}")
out=${2:-${OUT:-gpu-bench-out}}
shift $(($# > 2 ? 2 : $#))
gpu_args=("$@")
[ ${#gpu_args[@]} -gt 0 ] || gpu_args=(--frames 30 --scale)
mkdir -p "$out"
out=$(realpath "$out")
work=$(mktemp -d "${TMPDIR:-/tmp}/vdls-gpu-bench-run.XXXXXX")
trap 'rm -rf "$work"' EXIT

{
  echo "== uname"
  uname -a
  echo "== os-release"
  cat /etc/os-release 2>/dev/null
  echo "== glibc: $(getconf GNU_LIBC_VERSION 2>/dev/null)"
  echo "== nvidia-smi"
  nvidia-smi -L 2>&1 || echo "(no nvidia-smi)"
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv 2>&1 || true
  echo "== GL libraries in the linker's cache"
  ldconfig -p 2>/dev/null | grep -E 'libGLX|libGL\.so|libOpenGL|libGLdispatch|libnvidia-gl' || true
  echo "== libGLX_nvidia.so.0 files"
  find /usr /usr/local /opt -name 'libGLX_nvidia.so.0' 2>/dev/null | head
  echo "== LD_LIBRARY_PATH=${LD_LIBRARY_PATH:-}"
} >"$out/device-info.txt" 2>&1
cat "$out/device-info.txt"

(cd "$work" && sh "$run_file" --extract .) || exit 1

echo "== GPU run: __GLX_VENDOR_LIBRARY_NAME=nvidia run.sh ${gpu_args[*]}"
__GLX_VENDOR_LIBRARY_NAME=nvidia timeout 360 "$work/vdls-gpu-bench/run.sh" "${gpu_args[@]}" \
  >"$out/gpu-bench-nvidia.md" 2>"$out/gpu-bench-nvidia.log"
status=$?
if [ "$status" -eq 4 ]; then
  # glvnd fell back to Mesa: add the directory of any libGLX_nvidia.so.0 found, once.
  lib=$(find /usr /usr/local /opt -name 'libGLX_nvidia.so.0' 2>/dev/null | head -n 1)
  if [ -n "$lib" ]; then
    echo "== GPU run again with $(dirname "$lib") on LD_LIBRARY_PATH"
    LD_LIBRARY_PATH="$(dirname "$lib")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
      __GLX_VENDOR_LIBRARY_NAME=nvidia timeout 360 "$work/vdls-gpu-bench/run.sh" \
      "${gpu_args[@]}" >"$out/gpu-bench-nvidia.md" 2>"$out/gpu-bench-nvidia.log"
    status=$?
  fi
fi
cat "$out/gpu-bench-nvidia.md"
tail -n 5 "$out/gpu-bench-nvidia.log"
echo "== GPU run exit status $status"

echo "== llvmpipe run: run.sh --quick"
env -u __GLX_VENDOR_LIBRARY_NAME timeout 120 "$work/vdls-gpu-bench/run.sh" --quick \
  >"$out/gpu-bench-llvmpipe.md" 2>"$out/gpu-bench-llvmpipe.log"
echo "== llvmpipe run exit status $?"
grep -E '^- OpenGL renderer|^Geometric' "$out/gpu-bench-llvmpipe.md"
exit "$status"
