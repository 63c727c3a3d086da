#!/usr/bin/env bash
# Installs what is missing (Debian packages only), configures and builds spanshade into build/.
# Extra arguments go to cmake's configure step. All executables land in build/bin/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPANSHADE_WERROR=ON "$@" >/dev/null
cmake --build build -j"$(nproc)"
