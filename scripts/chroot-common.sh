# SPDX-License-Identifier: BSD-3-Clause
# Sourced by the chroot scripts: $mirror, the Debian mirror to debootstrap from; and
# mount_in TARGET MOUNT-ARGS..., which mounts and remembers: every mount is undone,
# innermost first, when the script exits.
# The first Debian archive URI this machine's apt uses (one-line or deb822 sources).
mirror_of_this_machine() {
  { cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources \
    2>/dev/null || true; } | sed -n -E \
    -e 's|^deb[[:space:]]+(\[[^]]*\][[:space:]]+)?([a-z]+://[^[:space:]]+/debian/?)[[:space:]].*|\2|p' \
    -e 's|^URIs:[[:space:]]+([a-z]+://[^[:space:]]+/debian/?)([[:space:]].*)?$|\1|p' | awk 'NR == 1'
}
mirror=${VDLS_DEBIAN_MIRROR:-$(mirror_of_this_machine)}
mirror=${mirror:-http://deb.debian.org/debian}
mirror=${mirror%/}
mounted=()
unmount_all() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount "${mounted[$i]}" 2>/dev/null || umount -l "${mounted[$i]}" || true
  done
  mounted=()
}
trap unmount_all EXIT
mount_in() { # mount_in TARGET MOUNT-ARGS...
  local target=$1
  shift
  mkdir -p "$target"
  mount "$@" "$target"
  mounted+=("$target")
}
