#!/usr/bin/env bash
# Installs what is missing (Debian packages only), configures and builds spanshade into build/.
# Extra arguments go to cmake's configure step. All executables land in build/bin/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release "$@" >/dev/null   # CMakePresets.json: Release, every ISA, -Werror, in build/
cmake --build --preset release -j"$(nproc)"
