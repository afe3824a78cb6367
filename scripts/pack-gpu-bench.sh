#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Packs the stand-alone benchmark vdls-bench-gpu into one archive that runs on an x86-64 Linux
# machine with no ParaView, VTK, X server or Mesa: the executable, our libraries, VTK's, and
# every library they load (resolved with ldd on this machine), glvnd's dispatch libraries
# (libGL, libGLX, libOpenGL, libGLdispatch), Mesa's GLX vendor library and its swrast DRI
# driver (llvmpipe, for machines without a GPU driver, and for Xvfb's own GLX), Xvfb with
# xkbcomp and the XKB data, and run.sh (Testing/Benchmarks/Cxx/vdls-gpu-bench-run.sh), which
# starts Xvfb and runs the benchmark. Not packed: glibc (libc, libm, libdl, libpthread, librt,
# ld-linux, ...: the target's own) and NVIDIA's driver libraries (the target's own, loaded by
# glvnd with __GLX_VENDOR_LIBRARY_NAME=nvidia).
#
#   scripts/pack-gpu-bench.sh [BUILD_DIR] [OUT.tar.xz]
#
# BUILD_DIR defaults to $VDLS_BUILD_DIR or ./build (vdls-bench-gpu is built there first);
# OUT to BUILD_DIR/vdls-gpu-bench.tar.xz. The binaries are copies, stripped
# (--strip-unneeded). Two libraries that only satisfy the linker are replaced by stubs of the
# same name, unless VDLS_PACK_NO_STUBS=1: libicudata (ICU's 31 MB data, needed by libicuuc <-
# libxml2 <- libLLVM; llvmpipe never converts text) and libz3 (the SMT solver libLLVM links for
# clang's static analyzer; llvmpipe never calls it). A stub exports the symbols the packed
# libraries import from it: its functions print what was called and abort, its data is zeros.
# Checks before the archive is written: every packed file's dependencies resolve inside the
# archive or to glibc, with no undefined symbol (ldd -r); a short benchmark run from the staged
# directory loads nothing from this machine outside it but glibc (LD_DEBUG=libs, also what is
# dlopen()ed: the GLX vendor library, the DRI driver); VDLS_PACK_NO_RUN_CHECK=1 skips the run.
# Fails when the archive is over VDLS_PACK_LIMIT_MIB (default 60) MiB. Compression: xz -9e with
# the x86 filter, two threads (VDLS_PACK_XZ_PRESET=1 for a quick try). Beside OUT it writes
# OUT without .tar.xz plus .run: the same archive, self-extracting (a static unxz in front of
# it: `sh vdls-gpu-bench.run [run.sh options]`), for machines without xz-utils, whose tar
# cannot open .xz. Prints the archive's size last.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-${VDLS_BUILD_DIR:-$root/build}}" && pwd)
out=${2:-$build/vdls-gpu-bench.tar.xz}
case "$out" in /*) ;; *) out=$PWD/$out ;; esac
limit_mib=${VDLS_PACK_LIMIT_MIB:-60}
name=vdls-gpu-bench

say() { echo "pack-gpu-bench: $*"; }
die() {
  echo "pack-gpu-bench: $*" >&2
  exit 1
}
for tool in ldd readelf nm strip xz tar cc ldconfig awk gzip sha256sum cmp; do
  command -v "$tool" >/dev/null || die "$tool is missing"
done

say "building vdls-bench-gpu in $build"
cmake --build "$build" --target vdls-bench-gpu -j 2 >/dev/null ||
  die "cmake --build $build --target vdls-bench-gpu failed"
exe=$build/bin/vdls-bench-gpu
shim=$build/lib/libvdlsXvfbShim.so
[ -x "$exe" ] && [ -f "$shim" ] || die "no $exe or $shim after the build"

# The x86-64 library of this name in the linker's cache.
cached() {
  ldconfig -p | awk -v n="$1" '$1 == n && /x86-64/ { print $NF; exit }'
}
xvfb=$(command -v Xvfb) || die "Xvfb is missing (apt-get install xvfb)"
xkbcomp=$(command -v xkbcomp) || die "xkbcomp is missing (apt-get install x11-xkb-utils)"
xkbdata=/usr/share/X11/xkb
[ -d "$xkbdata/rules" ] || die "no XKB data in $xkbdata (apt-get install xkb-data)"
glx_mesa=$(cached libGLX_mesa.so.0)
[ -n "$glx_mesa" ] || die "no libGLX_mesa.so.0 (apt-get install libglx-mesa0)"
swrast=
for d in "/usr/lib/$(gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)/dri" \
  /usr/lib64/dri /usr/lib/dri; do
  [ -f "$d/swrast_dri.so" ] && swrast=$d/swrast_dri.so && break
done
[ -n "$swrast" ] || die "no swrast_dri.so (apt-get install libgl1-mesa-dri)"

# Not packed: glibc's libraries, and the GPU vendors' GL drivers (the target's own).
glibc_re='^(ld-linux[-a-z0-9_.]*|libc|libm|libmvec|libdl|libpthread|librt|libresolv|libutil|libanl|libnsl|libBrokenLocale|libthread_db|libc_malloc_debug|libnss_[a-z0-9]+)\.so(\.[0-9.]+)?$'
driver_re='^(libGLX_nvidia|libEGL_nvidia|libGLESv[12]_nvidia|libnvidia-[-a-z0-9]+|libcuda|libnvcuvid|libvdpau_nvidia)\.so'

tmp=$(mktemp -d "${TMPDIR:-/tmp}/vdls-pack.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
stage=$tmp/$name
mkdir -p "$stage/bin" "$stage/lib/dri" "$stage/share"

declare -A packed=() # soname -> the file it was copied from
# Copies the libraries `file` loads (ldd's closure; our build's lib first) into lib/.
add_deps() {
  local line lib path
  while IFS= read -r line; do
    case "$line" in
      *"=> not found"*) die "$1 needs ${line%% =>*} (not found)" ;;
      *" => "*) ;;
      *) continue ;; # linux-vdso, the dynamic loader
    esac
    lib=$(awk '{ print $1 }' <<<"$line")
    path=$(awk '{ print $3 }' <<<"$line")
    if [[ "$lib" =~ $glibc_re ]] || [[ "$lib" =~ $driver_re ]] || [ -n "${packed[$lib]:-}" ]; then
      continue
    fi
    packed[$lib]=$path
    cp -L "$path" "$stage/lib/$lib"
  done < <(LD_LIBRARY_PATH="$build/lib" ldd "$1")
}

say "collecting the benchmark, Xvfb, xkbcomp, glvnd and Mesa, and what they load"
cp -L "$exe" "$stage/bin/vdls-bench-gpu"
cp -L "$xvfb" "$stage/bin/Xvfb"
cp -L "$xkbcomp" "$stage/bin/xkbcomp"
cp -L "$shim" "$stage/lib/libvdlsXvfbShim.so"
cp -L "$glx_mesa" "$stage/lib/libGLX_mesa.so.0"
cp -L "$swrast" "$stage/lib/dri/swrast_dri.so"
packed[libGLX_mesa.so.0]=$glx_mesa
for lib in libGL.so.1 libGLX.so.0 libOpenGL.so.0 libGLdispatch.so.0 libglapi.so.0; do
  path=$(cached "$lib")
  [ -n "$path" ] || die "no $lib on this machine (glvnd: apt-get install libgl1 libopengl0)"
  packed[$lib]=$path
  cp -L "$path" "$stage/lib/$lib"
done
for f in "$exe" "$xvfb" "$xkbcomp" "$shim" "$glx_mesa" "$swrast" "$stage"/lib/lib*.so*; do
  add_deps "$f"
done
# The XKB data Xvfb compiles its keymap from (-xkbdir); not the cache of compiled keymaps.
cp -rL "$xkbdata" "$stage/share/xkb"
rm -rf "$stage/share/xkb/compiled"
cp "$root/Testing/Benchmarks/Cxx/vdls-gpu-bench-run.sh" "$stage/run.sh"
chmod 755 "$stage/run.sh"

elves=("$stage"/bin/* "$stage"/lib/*.so* "$stage"/lib/dri/*.so)
before=$(du -cb "${elves[@]}" | tail -n 1 | cut -f 1)
strip --strip-unneeded "${elves[@]}"
after=$(du -cb "${elves[@]}" | tail -n 1 | cut -f 1)
say "$((${#elves[@]})) binaries and libraries, $((before / 1048576)) MiB, stripped $((after / 1048576)) MiB"

# Stubs: the symbols the packed libraries import from `soname`, exported by a small library of
# that name. Functions abort with a message; data objects are zeros.
make_stub() {
  local soname=$1 real=$2 src=$tmp/stub-$1.c needers=() f
  for f in "$stage"/lib/*.so* "$stage"/lib/dri/*.so "$stage"/bin/*; do
    [ "$f" = "$stage/lib/$soname" ] && continue
    if readelf -d "$f" 2>/dev/null | grep -q "(NEEDED).*\[$soname\]"; then
      needers+=("$f")
    fi
  done
  [ ${#needers[@]} -gt 0 ] || return 0
  if readelf -V "$real" | grep -q "Version definition"; then
    die "$soname defines symbol versions: no stub (set VDLS_PACK_NO_STUBS=1)"
  fi
  nm -D --undefined-only "${needers[@]}" 2>/dev/null | awk '$1 == "U" || $1 == "w" { sub(/@.*/, "", $2); print $2 }' |
    sort -u >"$tmp/wanted"
  {
    echo "/* Stub of $soname, made by scripts/pack-gpu-bench.sh for: ${needers[*]##*/}. */"
    echo '#include <stdio.h>'
    echo '#include <stdlib.h>'
    echo "static void vdls_stub_called(const char* s) { fprintf(stderr, \"vdls-gpu-bench:" \
      "%s was called, but $soname is a stub in this archive\\n\", s); abort(); }"
    nm -D --defined-only "$real" | awk 'NR == FNR { want[$1] = 1; next }
      ($3 in want) && $3 ~ /^[A-Za-z_][A-Za-z0-9_]*$/ {
        if ($2 ~ /^[TtWi]$/) printf "void %s(void) { vdls_stub_called(\"%s\"); }\n", $3, $3
        else if ($2 ~ /^[DdBbRrVvG]$/) printf "unsigned char %s[64];\n", $3
      }' "$tmp/wanted" -
  } >"$src"
  cc -shared -fPIC -O2 -w -Wl,-soname,"$soname" -o "$stage/lib/$soname" "$src"
  strip --strip-unneeded "$stage/lib/$soname"
  say "stub $soname ($(grep -c -E '^(void|unsigned char) ' "$src") symbols for" \
    "${needers[*]##*/}) in place of $real ($(($(stat -L -c %s "$real") / 1048576)) MiB)"
  stubs+=("$soname (stub of $real)")
}
stubs=()
if [ "${VDLS_PACK_NO_STUBS:-0}" != 1 ]; then
  for lib in "${!packed[@]}"; do
    case "$lib" in libicudata.so.* | libz3.so.*) make_stub "$lib" "${packed[$lib]}" ;; esac
  done
fi

say "checking that everything resolves inside the archive (or to glibc)"
problems=0
for f in "$stage"/bin/* "$stage"/lib/*.so* "$stage"/lib/dri/*.so; do
  while IFS= read -r line; do
    case "$line" in
      *"not found"* | *"undefined symbol"*)
        echo "  ${f#"$stage"/}: $line" >&2
        problems=$((problems + 1))
        ;;
      *" => /"*)
        lib=$(awk '{ print $1 }' <<<"$line")
        path=$(awk '{ print $3 }' <<<"$line")
        if [[ "$path" != "$stage"/* ]] && ! [[ "$lib" =~ $glibc_re ]]; then
          echo "  ${f#"$stage"/}: $lib from this machine ($path)" >&2
          problems=$((problems + 1))
        fi
        ;;
    esac
  done < <(env -i PATH=/usr/bin:/bin LD_LIBRARY_PATH="$stage/lib" ldd -r "$f" 2>&1)
done
[ "$problems" -eq 0 ] || die "$problems unresolved or outside dependencies (above)"

# The oldest glibc the packed files accept: the newest GLIBC_x.y symbol version they need.
glibc_min=$(for f in "$stage"/bin/* "$stage"/lib/*.so* "$stage"/lib/dri/*.so; do
  readelf -V --wide "$f" 2>/dev/null | grep -o 'Name: GLIBC_[0-9.]*' | sed 's/Name: GLIBC_//'
done | sort -u -V | tail -n 1)
echo "$glibc_min" >"$stage/glibc-version"

if [ "${VDLS_PACK_NO_RUN_CHECK:-0}" != 1 ]; then
  say "a short run from the staged directory (its own Xvfb), LD_DEBUG=libs"
  mkdir -p "$tmp/lddebug"
  env -u DISPLAY -u LD_LIBRARY_PATH -u LIBGL_DRIVERS_PATH -u __GLX_VENDOR_LIBRARY_NAME \
    LD_DEBUG=libs LD_DEBUG_OUTPUT="$tmp/lddebug/trace" \
    "$stage/run.sh" --quick --size 64 --frames 1 --scenes ml41,blend-maximum \
    >"$tmp/run.out" 2>"$tmp/run.err" || {
    cat "$tmp/run.out" "$tmp/run.err" >&2
    die "the staged run failed"
  }
  grep -q '^| ml41 | ' "$tmp/run.out" || die "the staged run printed no table"
  # The packed programs' traces only (run.sh's own grep, sleep... are this machine's).
  for trace in "$tmp"/lddebug/trace.*; do
    grep -q "initialize program: $stage/bin/" "$trace" || continue
    grep 'calling init: ' "$trace" | sed 's/.*calling init: //'
  done | sort -u >"$tmp/loaded"
  programs=$(grep -l "initialize program: $stage/bin/" "$tmp"/lddebug/trace.* | wc -l)
  outside=$(while IFS= read -r path; do
    [[ "$path" == "$stage"/* ]] && continue
    [[ "$(basename "$path")" =~ $glibc_re ]] && continue
    echo "$path"
  done <"$tmp/loaded")
  [ -z "$outside" ] || die "the staged run loaded from this machine: $outside"
  say "the staged run's $programs packed processes loaded $(wc -l <"$tmp/loaded") objects," \
    "none from outside the archive but glibc;" \
    "renderer: $(grep -o 'OpenGL renderer: \*\*[^*]*' "$tmp/run.out" | sed 's/.*\*\*//')"
fi

{
  echo "vdls-gpu-bench: vdls-bench-gpu with its libraries, Xvfb and Mesa (scripts/pack-gpu-bench.sh)"
  echo "VDLS commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)" \
    "$(git -C "$root" diff --quiet HEAD 2>/dev/null || echo '(with uncommitted changes)')"
  echo "packed on: $(. /etc/os-release && echo "$PRETTY_NAME"), $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "needs: x86-64 Linux, glibc $glibc_min or later, /bin/sh"
  echo "run: ./run.sh [--quick] [--size WxH] [--frames N] [--scenes a,b] [--scale]"
  echo "     __GLX_VENDOR_LIBRARY_NAME=nvidia ./run.sh ...   (the NVIDIA GPU)"
  echo
  echo "stubs:"
  for s in "${stubs[@]}"; do echo "  $s"; done
  echo
  echo "packed libraries (soname <- file on the packing machine, Debian package):"
  for lib in $(printf '%s\n' "${!packed[@]}" | sort); do
    pkg=$(dpkg-query -S "${packed[$lib]}" 2>/dev/null | head -n 1 | cut -d: -f1 || true)
    echo "  $lib <- ${packed[$lib]}${pkg:+ ($pkg)}"
  done
  echo "  dri/swrast_dri.so <- $swrast"
  echo "  bin/Xvfb <- $xvfb, bin/xkbcomp <- $xkbcomp, share/xkb <- $xkbdata"
} >"$stage/MANIFEST.txt"

preset=${VDLS_PACK_XZ_PRESET:-9e}
say "compressing (xz preset $preset, x86 filter)"
mkdir -p "$(dirname "$out")"
tar -C "$tmp" --sort=name --owner=0 --group=0 --numeric-owner -cf - "$name" |
  nice xz --x86 --lzma2=preset="$preset" -T 2 >"$out.part"
mv "$out.part" "$out"
bytes=$(stat -c %s "$out")
mib=$(awk -v b="$bytes" 'BEGIN { printf "%.1f", b / 1048576 }')
unpacked=$(du -sb "$stage" | cut -f 1)
[ "$bytes" -le $((limit_mib * 1048576)) ] || die "$out is $mib MiB, over the $limit_mib MiB limit"

# The same archive, self-extracting, for machines without xz-utils (tar cannot open .xz by
# itself; Debian's minbase, many container images): vdls-gpu-bench-selfextract.sh, a static
# unxz (gzip-compressed) and the .tar.xz, byte for byte.
run_file=${out%.tar.xz}.run
[ "$run_file" != "$out" ] || run_file=$out.run
say "self-extracting copy $run_file (static unxz: liblzma.a, from liblzma-dev)"
cc -static -Os -o "$tmp/unxz" "$root/Testing/Benchmarks/Cxx/vdlsUnxz.c" -l:liblzma.a ||
  die "cannot link a static unxz (apt-get install liblzma-dev)"
strip "$tmp/unxz"
gzip -9cn "$tmp/unxz" >"$tmp/unxz.gz"
unxz_size=$(stat -c %s "$tmp/unxz.gz")
sha=$(sha256sum "$out" | cut -d' ' -f1)
header_size=0
for _ in 1 2 3; do # the offsets are in the header: iterate until its length settles
  sed -e "s/@UNXZ_OFFSET@/$header_size/" -e "s/@UNXZ_SIZE@/$unxz_size/" \
    -e "s/@PAYLOAD_OFFSET@/$((header_size + unxz_size))/" -e "s/@PAYLOAD_SIZE@/$bytes/" \
    -e "s/@PAYLOAD_SHA256@/$sha/" "$root/Testing/Benchmarks/Cxx/vdls-gpu-bench-selfextract.sh" \
    >"$tmp/header"
  [ "$(stat -c %s "$tmp/header")" -eq "$header_size" ] && break
  header_size=$(stat -c %s "$tmp/header")
done
cat "$tmp/header" "$tmp/unxz.gz" "$out" >"$run_file.part"
chmod 755 "$run_file.part"
mv "$run_file.part" "$run_file"
sh "$run_file" --payload | cmp -s - "$out" || die "$run_file: its payload is not $out"
mkdir -p "$tmp/unpacked"
sh "$run_file" --extract "$tmp/unpacked" 2>/dev/null
diff -r -x .payload-sha256 "$stage" "$tmp/unpacked/$name" >/dev/null || die "$run_file unpacks to something else"
run_bytes=$(stat -c %s "$run_file")
run_mib=$(awk -v b="$run_bytes" 'BEGIN { printf "%.1f", b / 1048576 }')
[ "$run_bytes" -le $((limit_mib * 1048576)) ] ||
  die "$run_file is $run_mib MiB, over the $limit_mib MiB limit"
say "$run_file: $run_mib MiB ($run_bytes bytes; unpacks to the same files)"
say "$out: $mib MiB ($bytes bytes; $((unpacked / 1048576)) MiB unpacked, ${#packed[@]} libraries," \
  "needs glibc $glibc_min)"
