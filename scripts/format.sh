#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Formats the project's C++ sources in place with .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.h' '*.cxx' | xargs clang-format -i --style=file
