#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# vdls-gpu-bench, self-extracting (made by scripts/pack-gpu-bench.sh from this template): the
# archive vdls-gpu-bench.tar.xz behind a small static unxz, for machines whose tar cannot open
# .xz (no xz-utils). Needs /bin/sh, tail, head, gzip, tar.
#
#   sh vdls-gpu-bench.run [run.sh options]   unpack into ./vdls-gpu-bench (unless it holds this
#                                            archive already) and run its run.sh there
#   sh vdls-gpu-bench.run --extract [DIR]    only unpack, into DIR (default .)
#   sh vdls-gpu-bench.run --payload >F       write the plain vdls-gpu-bench.tar.xz to F
set -eu
unxz_offset=@UNXZ_OFFSET@
unxz_size=@UNXZ_SIZE@
payload_offset=@PAYLOAD_OFFSET@
payload_size=@PAYLOAD_SIZE@
payload_sha256=@PAYLOAD_SHA256@
self=$0

payload() {
  tail -c +$((payload_offset + 1)) "$self" | head -c "$payload_size"
}

extract() { # extract DIR
  mkdir -p "$1"
  tmp=$(mktemp -d "${TMPDIR:-/tmp}/vdls-unxz.XXXXXX")
  tail -c +$((unxz_offset + 1)) "$self" | head -c "$unxz_size" | gzip -dc >"$tmp/unxz"
  chmod 700 "$tmp/unxz"
  if command -v sha256sum >/dev/null 2>&1; then
    sum=$(payload | sha256sum | cut -d' ' -f1)
    if [ "$sum" != "$payload_sha256" ]; then
      rm -rf "$tmp"
      echo "vdls-gpu-bench.run: the archive is damaged (sha256 $sum, expected $payload_sha256)" >&2
      exit 1
    fi
  fi
  if ! payload | "$tmp/unxz" | tar -xf - -C "$1"; then
    rm -rf "$tmp"
    echo "vdls-gpu-bench.run: unpacking into $1 failed" >&2
    exit 1
  fi
  rm -rf "$tmp"
  echo "$payload_sha256" >"$1/vdls-gpu-bench/.payload-sha256"
}

case "${1:-}" in
  --payload)
    payload
    exit 0
    ;;
  --extract)
    extract "${2:-.}"
    echo "vdls-gpu-bench.run: unpacked into ${2:-.}/vdls-gpu-bench" >&2
    exit 0
    ;;
esac
if [ "$(cat vdls-gpu-bench/.payload-sha256 2>/dev/null || true)" != "$payload_sha256" ]; then
  rm -rf vdls-gpu-bench
  extract .
fi
exec ./vdls-gpu-bench/run.sh "$@"
exit 1
