#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Formats the project's C++ sources in place with .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
# clang-format 14 (Debian 12's), as the check in Testing/CMakeLists.txt: other versions
# format some constructs differently and would rewrite lines nobody changed.
clang_format=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$clang_format" ] || ! "$clang_format" --version | grep -q "version 14\."; then
  echo "format.sh: needs clang-format 14 (Debian 12's clang-format); found:" \
    "$([ -n "$clang_format" ] && "$clang_format" --version || echo none)" >&2
  exit 1
fi
git ls-files '*.h' '*.cxx' | xargs "$clang_format" -i --style=file
