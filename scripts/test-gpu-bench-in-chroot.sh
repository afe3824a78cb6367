#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The bare-machine check of the GPU benchmark archive (scripts/pack-gpu-bench.sh): debootstraps
# a minimal Debian chroot (no ParaView, no VTK, no X server, no Mesa, no glvnd: only the
# minbase packages, glibc among them), copies the archive in, unpacks it there (minbase has no
# xz: with the self-extracting copy beside it, whose payload is checked to be the archive's
# bytes) and runs its run.sh (the packed Xvfb, Mesa llvmpipe), then checks that the report's
# table has a row for every scene and that the benchmark exited 0 (no VTK error, no blank
# picture). Nothing is installed into the chroot: what the archive lacks fails here.
#
#   sudo scripts/test-gpu-bench-in-chroot.sh [ARCHIVE] [--release bookworm|trixie] [--reuse]
#                                            [-- run.sh options]
#
# ARCHIVE defaults to build/vdls-gpu-bench.tar.xz; run.sh's options to --quick. The chroot lives
# in $VDLS_CHROOT_DIR (default /var/tmp/vdls-chroot-gpubench-RELEASE); without --reuse it is
# deleted and debootstrapped again (downloads kept in $VDLS_CHROOT_DIR.debs). The mirror is the
# first Debian URI of /etc/apt/sources.list*, or $VDLS_DEBIAN_MIRROR. Everything goes to the
# log $VDLS_CHROOT_DIR.log as well as to stdout; the report alone to $VDLS_CHROOT_DIR.report.md.
# Needs root and debootstrap.
set -euo pipefail

usage() {
  echo "usage: $0 [ARCHIVE] [--release bookworm|trixie] [--reuse] [-- run.sh options]" >&2
  exit 2
}
root=$(cd "$(dirname "$0")/.." && pwd)
archive=
release=bookworm
reuse=${VDLS_CHROOT_REUSE:-0}
run_args=(--quick)
while [ $# -gt 0 ]; do
  case "$1" in
    --release)
      [ $# -ge 2 ] || usage
      release=$2
      shift 2
      ;;
    --reuse)
      reuse=1
      shift
      ;;
    --)
      shift
      run_args=("$@")
      break
      ;;
    -*) usage ;;
    *)
      [ -z "$archive" ] || usage
      archive=$1
      shift
      ;;
  esac
done
case "$release" in bookworm | trixie) ;; *) usage ;; esac
archive=${archive:-${VDLS_BUILD_DIR:-$root/build}/vdls-gpu-bench.tar.xz}
[ -f "$archive" ] || {
  echo "vdls: no archive $archive (scripts/pack-gpu-bench.sh makes it)" >&2
  exit 1
}
archive=$(cd "$(dirname "$archive")" && pwd)/$(basename "$archive")

if [ "$(id -u)" -ne 0 ]; then
  echo "vdls: $0 needs root (debootstrap, mount, chroot)" >&2
  exit 1
fi
command -v debootstrap >/dev/null || {
  echo "vdls: debootstrap is missing (apt-get install debootstrap)" >&2
  exit 1
}

dir=${VDLS_CHROOT_DIR:-/var/tmp/vdls-chroot-gpubench-$release}
log="$dir.log"
report="$dir.report.md"
debs="$dir.debs"

# The mirror (this machine's, or $VDLS_DEBIAN_MIRROR) and mount_in (undone at exit).
. "$(dirname "${BASH_SOURCE[0]}")/chroot-common.sh"

exec > >(tee "$log") 2>&1
size=$(stat -c %s "$archive")
echo "vdls: GPU benchmark archive $archive ($(awk -v b="$size" 'BEGIN { printf "%.1f", b / 1048576 }') MiB)"
echo "vdls: chroot of $release in $dir (mirror $mirror), log $log"


start=$(date +%s)
if [ "$reuse" = 1 ] && [ -f "$dir/.vdls-debootstrapped" ]; then
  echo "vdls: reusing the existing chroot (--reuse)"
else
  if grep -q " $dir/" /proc/mounts; then
    echo "vdls: something is still mounted under $dir (another run?); not touching it" >&2
    exit 1
  fi
  rm -rf "$dir"
  mkdir -p "$dir" "$debs/debootstrap"
  echo "vdls: debootstrap --variant=minbase $release"
  debootstrap --variant=minbase --cache-dir="$debs/debootstrap" "$release" "$dir" "$mirror"
  touch "$dir/.vdls-debootstrapped"
  echo "vdls: debootstrap took $(($(date +%s) - start)) s"
fi

# Bare: nothing of VTK, ParaView, X, Mesa or glvnd in the chroot.
packages=$(chroot "$dir" dpkg-query -W -f='${Package}\n')
graphics=$(grep -E '^(paraview|libvtk|vtk|python3-vtk|xvfb|xserver|x11-|xkb|libgl|libglx|libegl|libopengl|libglvnd|mesa|libosmesa|libllvm|libx11)' \
  <<<"$packages" || true)
echo "vdls: the chroot holds $(wc -l <<<"$packages") packages (minbase), of VTK/ParaView/X/GL:" \
  "${graphics:-none}"
[ -z "$graphics" ] || {
  echo "vdls: the chroot is not bare" >&2
  exit 1
}
for f in /usr/bin/Xvfb /usr/bin/xkbcomp; do
  [ ! -e "$dir$f" ] || {
    echo "vdls: $f is in the chroot" >&2
    exit 1
  }
done
if ls "$dir"/usr/lib/x86_64-linux-gnu/ | grep -q -E '^lib(vtk|GL|GLX|OpenGL|GLdispatch|LLVM)'; then
  echo "vdls: the chroot has VTK or GL libraries" >&2
  exit 1
fi
echo "vdls: chroot glibc $(chroot "$dir" getconf GNU_LIBC_VERSION | awk '{ print $2 }')," \
  "archive needs $(tar -xJOf "$archive" vdls-gpu-bench/glibc-version 2>/dev/null || echo '?')"

mount_in "$dir/proc" -t proc proc
mount_in "$dir/sys" -t sysfs sysfs
mount_in "$dir/dev" --bind /dev
mount_in "$dir/dev/pts" --bind /dev/pts
mount_in "$dir/dev/shm" -t tmpfs -o mode=1777 shm

rm -rf "$dir/root/vdls-gpu-bench" "$dir/root/vdls-gpu-bench.tar.xz" "$dir/root/vdls-gpu-bench.run"
# Unpacked inside the chroot with its own tools: tar -xJf where it has xz; minbase has none,
# then the self-extracting copy beside the archive (its own static unxz, tar and gzip).
in_chroot() {
  chroot "$dir" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin sh -c "$1"
}
if in_chroot 'command -v xz' >/dev/null; then
  cp "$archive" "$dir/root/vdls-gpu-bench.tar.xz"
  echo "vdls: chroot: tar -xJf vdls-gpu-bench.tar.xz"
  in_chroot 'cd /root && tar -xJf vdls-gpu-bench.tar.xz'
else
  run_file=${archive%.tar.xz}.run
  [ -f "$run_file" ] || {
    echo "vdls: the chroot has no xz, and there is no self-extracting $run_file" >&2
    exit 1
  }
  cp "$run_file" "$dir/root/vdls-gpu-bench.run"
  echo "vdls: the chroot has no xz (tar -xJf cannot work): sh vdls-gpu-bench.run --extract" \
    "($(stat -c %s "$run_file") bytes, its payload the archive's own bytes:" \
    "$(sh "$run_file" --payload | cmp -s - "$archive" && echo identical || echo DIFFERENT))"
  in_chroot 'cd /root && sh vdls-gpu-bench.run --extract /root'
fi
in_chroot 'du -sh /root/vdls-gpu-bench'

echo "vdls: chroot: ./vdls-gpu-bench/run.sh ${run_args[*]}"
t0=$(date +%s)
status=0
chroot "$dir" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  /root/vdls-gpu-bench/run.sh "${run_args[@]}" >"$report" || status=$?
cat "$report"
echo "vdls: run.sh exited with status $status after $(($(date +%s) - t0)) s"

# The scenes the run was to draw (the benchmark lists them without a display).
scenes=$(chroot "$dir" /usr/bin/env -i LD_LIBRARY_PATH=/root/vdls-gpu-bench/lib \
  /root/vdls-gpu-bench/bin/vdls-bench-gpu --list "${run_args[@]}" 2>/dev/null | cut -f 1 || true)
missing=()
for s in $scenes; do
  grep -q "^| $s | " "$report" || missing+=("$s")
done
rows=$(grep -c '^| [a-z0-9-]* | [0-9]*x[0-9]*x[0-9]* ' "$report" || true)
if [ "$status" -ne 0 ] || [ -z "$scenes" ] || [ ${#missing[@]} -gt 0 ]; then
  echo "vdls: FAILED: status $status; table rows $rows; missing rows: ${missing[*]:-none}"
  exit 1
fi
echo "vdls: passed: the archive ran in a bare $release chroot and printed its table ($rows" \
  "rows); $(grep -o 'OpenGL renderer: \*\*[^*]*' "$report" | sed 's/.*\*\*//');" \
  "whole run $(($(date +%s) - start)) s"
