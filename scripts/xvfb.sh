#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Runs a command under a private Xvfb (started with -noreset, stopped afterwards), unless
# DISPLAY already names a working server. Exits with the command's status.
set -uo pipefail
if [ -n "${DISPLAY:-}" ] && xdpyinfo >/dev/null 2>&1; then
  exec "$@"
fi
# A display is free when no server holds it here: no socket or lock file in /tmp, and no
# abstract socket (those are shared by everything in this network namespace: a chroot with
# its own /tmp still sees the host's servers there).
display_free() {
  [ ! -e "/tmp/.X11-unix/X$1" ] && [ ! -e "/tmp/.X$1-lock" ] &&
    ! grep -q "@/tmp/.X11-unix/X$1\$" /proc/net/unix 2>/dev/null
}
xvfb_pid=
trap '[ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null; wait 2>/dev/null' EXIT
for n in $(seq 90 140); do
  display_free "$n" || continue
  Xvfb ":$n" -screen 0 1280x1024x24 -noreset -nolisten tcp >/dev/null 2>&1 &
  xvfb_pid=$!
  for _ in $(seq 1 100); do
    [ -e "/tmp/.X11-unix/X$n" ] && break
    kill -0 "$xvfb_pid" 2>/dev/null || break
    sleep 0.1
  done
  # Another server may have taken the display in the meantime: then this one has exited.
  if kill -0 "$xvfb_pid" 2>/dev/null && [ -e "/tmp/.X11-unix/X$n" ]; then
    break
  fi
  kill "$xvfb_pid" 2>/dev/null
  xvfb_pid=
done
if [ -z "$xvfb_pid" ]; then
  echo "xvfb.sh: could not start Xvfb on any display :90-:140" >&2
  exit 1
fi
export DISPLAY=":$n"
"$@"
