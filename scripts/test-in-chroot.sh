#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The fresh-machine check: debootstraps a minimal Debian chroot of RELEASE (bookworm or
# trixie) from this machine's Debian mirror, clones this repository's committed HEAD into
# it and runs the README's two Quick start commands there, ending in ctest's summary.
#
#   sudo scripts/test-in-chroot.sh RELEASE [--reuse]
#
# The chroot lives in $VDLS_CHROOT_DIR (default /var/tmp/vdls-chroot-RELEASE). Without
# --reuse (or VDLS_CHROOT_REUSE=1) it is deleted and debootstrapped again: the honest run.
# With it, an existing chroot (its installed packages included) is kept and only the
# project is cloned again: fast, for iterating. Downloaded .deb files are kept in
# $VDLS_CHROOT_DIR.debs between runs either way (only downloads; every package is still
# installed from scratch in a fresh chroot). The mirror is the first Debian URI of
# /etc/apt/sources.list*, or $VDLS_DEBIAN_MIRROR. Everything goes to the log
# $VDLS_CHROOT_DIR.log as well as to stdout. Needs root, debootstrap and git.
set -euo pipefail

usage() {
  echo "usage: $0 bookworm|trixie [--reuse]" >&2
  exit 2
}
[ $# -ge 1 ] || usage
release=$1
shift
case "$release" in bookworm | trixie) ;; *) usage ;; esac
reuse=${VDLS_CHROOT_REUSE:-0}
for arg in "$@"; do
  case "$arg" in --reuse) reuse=1 ;; *) usage ;; esac
done

if [ "$(id -u)" -ne 0 ]; then
  echo "vdls: $0 needs root (debootstrap, mount, chroot)" >&2
  exit 1
fi
for tool in debootstrap git; do
  command -v "$tool" >/dev/null || {
    echo "vdls: $tool is missing (apt-get install $tool)" >&2
    exit 1
  }
done

root=$(cd "$(dirname "$0")/.." && pwd)
dir=${VDLS_CHROOT_DIR:-/var/tmp/vdls-chroot-$release}
log="$dir.log"
debs="$dir.debs"

# The mirror (this machine's, or $VDLS_DEBIAN_MIRROR) and mount_in (undone at exit).
. "$(dirname "${BASH_SOURCE[0]}")/chroot-common.sh"

exec > >(tee "$log") 2>&1
echo "vdls: chroot test of $release in $dir (mirror $mirror), log $log"
head_sha=$(git -C "$root" rev-parse HEAD)
echo "vdls: project $root at $(git -C "$root" log -1 --format='%h %s' HEAD)"
if [ -n "$(git -C "$root" status --porcelain)" ]; then
  echo "vdls: note: uncommitted changes in $root are not tested (committed HEAD only)"
fi

refuse_if_mounted() {
  if grep -q " $dir/" /proc/mounts; then
    echo "vdls: something is still mounted under $dir (another run?); not touching it" >&2
    exit 1
  fi
}

start=$(date +%s)
if [ "$reuse" = 1 ] && [ -f "$dir/.vdls-debootstrapped" ]; then
  echo "vdls: reusing the existing chroot (--reuse)"
else
  refuse_if_mounted
  rm -rf "$dir"
  mkdir -p "$dir" "$debs"
  echo "vdls: debootstrap --variant=minbase $release"
  mkdir -p "$debs/debootstrap"
  debootstrap --variant=minbase --include=ca-certificates --cache-dir="$debs/debootstrap" \
    "$release" "$dir" "$mirror"
  {
    echo "deb $mirror $release main"
    echo "deb $mirror $release-updates main"
  } >"$dir/etc/apt/sources.list"
  touch "$dir/.vdls-debootstrapped"
  echo "vdls: debootstrap took $(($(date +%s) - start)) s"
fi

cp -L /etc/resolv.conf "$dir/etc/resolv.conf"
mount_in "$dir/proc" -t proc proc
mount_in "$dir/sys" -t sysfs sysfs
mount_in "$dir/dev" --bind /dev
mount_in "$dir/dev/pts" --bind /dev/pts
mount_in "$dir/dev/shm" -t tmpfs -o mode=1777 shm
mkdir -p "$debs"
mount_in "$dir/var/cache/apt/archives" --bind "$debs"

rm -rf "$dir/root/vdls"
git clone -q --no-hardlinks "$root" "$dir/root/vdls"
git -C "$dir/root/vdls" checkout -q --detach "$head_sha"

# The README's two Quick start commands, each timed.
quick_start='cd /root/vdls
t0=$(date +%s)
./scripts/setup.sh || exit $?
t1=$(date +%s)
echo "vdls: ./scripts/setup.sh took $((t1 - t0)) s"
./scripts/test.sh
status=$?
echo "vdls: ./scripts/test.sh took $(($(date +%s) - t1)) s"
exit $status'
step=$(date +%s)
echo "vdls: chroot: ./scripts/setup.sh && ./scripts/test.sh"
status=0
chroot "$dir" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  bash -c "$quick_start" || status=$?
end=$(date +%s)
os=$(. "$dir/etc/os-release" && echo "$PRETTY_NAME")
version_of() { chroot "$dir" dpkg-query -W -f='${Version}' "$1" 2>/dev/null || echo none; }
echo "vdls: $release ($os; paraview-dev $(version_of paraview-dev), python3" \
  "$(version_of python3), g++ $(version_of g++), cmake $(version_of cmake), Mesa" \
  "$(version_of libgl1-mesa-dri)): exit status $status;" \
  "Quick start $((end - step)) s, whole run $((end - start)) s"
exit "$status"
