# SPDX-License-Identifier: BSD-3-Clause
# Sourced by the chroot scripts: mount_in TARGET MOUNT-ARGS... mounts and remembers, and
# every mount is undone, innermost first, when the script exits.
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
