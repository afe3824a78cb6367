#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# run.sh of the archive scripts/pack-gpu-bench.sh makes: runs vdls-bench-gpu with the
# libraries, Xvfb and Mesa packed beside it, on a machine with neither VTK nor ParaView nor an X
# server. Starts the packed Xvfb (-noreset) on a free display, runs the benchmark there (its
# options pass through: --quick, --size WxH, --frames N, --scenes a,b, --scale, --help),
# prints its report (stdout; progress on stderr), stops Xvfb and exits with the benchmark's
# status.
#
#   ./run.sh [options]                                  Mesa llvmpipe (software)
#   __GLX_VENDOR_LIBRARY_NAME=nvidia ./run.sh [options] the NVIDIA GPU, through Xvfb's GLX
#
# With __GLX_VENDOR_LIBRARY_NAME=nvidia, glvnd (packed) loads the target's libGLX_nvidia.so.0
# (from the linker's cache, LD_LIBRARY_PATH, or /usr/local/nvidia/lib64): the benchmark's
# windows render on the GPU while Xvfb, which gets no vendor setting, runs on the packed
# Mesa. The report's first lines give the OpenGL renderer that ran it. VDLS_BENCH_DISPLAY=:N
# uses a running X server instead of starting Xvfb. Needs glibc (not packed) of at least the
# version in ./glibc-version, /bin/sh and the usual base tools (grep, mkdir, sleep).
set -u
here=$(cd "$(dirname "$0")" && pwd)

LD_LIBRARY_PATH="$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# Where NVIDIA's container toolkit and driver packages put the GL driver, if not in the cache.
for d in /usr/local/nvidia/lib64 /usr/local/nvidia/lib /usr/lib/x86_64-linux-gnu/nvidia/current \
  /usr/lib64/nvidia; do
  [ -d "$d" ] && LD_LIBRARY_PATH="$LD_LIBRARY_PATH:$d"
done
export LD_LIBRARY_PATH
export LIBGL_DRIVERS_PATH="$here/lib/dri"
unset LD_PRELOAD

note() { echo "run.sh: $*" >&2; }

if [ -r "$here/glibc-version" ] && command -v getconf >/dev/null 2>&1; then
  need=$(cat "$here/glibc-version")
  have=$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{ print $2 }')
  if [ -n "$have" ] && [ "$(printf '%s\n%s\n' "$need" "$have" | sort -V | head -n 1)" != "$need" ]; then
    note "this machine has glibc $have; the packed libraries need $need or later"
  fi
fi

vendor=${__GLX_VENDOR_LIBRARY_NAME:-}
if [ -n "$vendor" ] && [ "$vendor" != mesa ]; then
  found=
  for d in $(echo "$LD_LIBRARY_PATH" | tr ':' ' '); do
    [ -e "$d/libGLX_$vendor.so.0" ] && found="$d/libGLX_$vendor.so.0" && break
  done
  if [ -z "$found" ] && command -v ldconfig >/dev/null 2>&1; then
    found=$(ldconfig -p 2>/dev/null | awk -v n="libGLX_$vendor.so.0" '$1 == n { print $NF; exit }')
  fi
  if [ -n "$found" ]; then
    note "GLX vendor $vendor: $found"
  else
    note "GLX vendor $vendor asked for, but libGLX_$vendor.so.0 is not on the library path"
  fi
fi

xvfb_pid=
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vdls-gpu-bench.XXXXXX")
cleanup() {
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null && wait "$xvfb_pid" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A display is free when no server holds it: no socket or lock file in /tmp, and no abstract
# socket (those are shared by everything in the network namespace, chroots included).
display_free() {
  [ ! -e "/tmp/.X11-unix/X$1" ] && [ ! -e "/tmp/.X$1-lock" ] &&
    ! grep -q "@/tmp/.X11-unix/X$1\$" /proc/net/unix 2>/dev/null
}

if [ -n "${VDLS_BENCH_DISPLAY:-}" ]; then
  display=$VDLS_BENCH_DISPLAY
else
  n=90
  while [ "$n" -le 140 ]; do
    if display_free "$n"; then
      # Xvfb's GLX runs on the packed Mesa (swrast_dri.so via LIBGL_DRIVERS_PATH) whatever
      # the benchmark's vendor; the shim points it at the packed xkbcomp.
      env -u __GLX_VENDOR_LIBRARY_NAME LD_PRELOAD="$here/lib/libvdlsXvfbShim.so" \
        VDLS_XKB_BIN_DIR="$here/bin" "$here/bin/Xvfb" ":$n" -screen 0 1280x1024x24 -noreset \
        -nolisten tcp -xkbdir "$here/share/xkb" -fp built-ins >"$tmp/xvfb.log" 2>&1 &
      xvfb_pid=$!
      i=0
      while [ "$i" -lt 100 ] && [ ! -e "/tmp/.X11-unix/X$n" ] && kill -0 "$xvfb_pid" 2>/dev/null; do
        sleep 0.1
        i=$((i + 1))
      done
      if kill -0 "$xvfb_pid" 2>/dev/null && [ -e "/tmp/.X11-unix/X$n" ]; then
        break
      fi
      kill "$xvfb_pid" 2>/dev/null
      wait "$xvfb_pid" 2>/dev/null
      xvfb_pid=
    fi
    n=$((n + 1))
  done
  if [ -z "$xvfb_pid" ]; then
    note "could not start the packed Xvfb on any display :90-:140; its last log:"
    cat "$tmp/xvfb.log" >&2 2>/dev/null
    exit 1
  fi
  display=":$n"
  note "Xvfb on $display (pid $xvfb_pid); GLX vendor for the benchmark: ${vendor:-from the server (mesa)}"
fi

DISPLAY=$display "$here/bin/vdls-bench-gpu" "$@"
status=$?
if [ "$status" -ne 0 ] && [ -s "$tmp/xvfb.log" ]; then
  note "vdls-bench-gpu exited with status $status; Xvfb's log:"
  cat "$tmp/xvfb.log" >&2
fi
exit "$status"
