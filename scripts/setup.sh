#!/usr/bin/env bash
# Installs the Debian packages spanshade builds and runs with, and nothing else.
# Quick when everything is present: dpkg-query only, apt-get runs just for what is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  clang-14 libclang-rt-14-dev llvm-14          # libFuzzer, sanitizers
  libxsimd-dev libglm-dev                      # SIMD codegen, float64 reference math
  libgtest-dev libgmock-dev libbenchmark-dev   # tests, micro-benchmarks
  libassimp-dev libpng-dev                     # mesh loading, PNG output
  qemu-user                                    # tests under lesser CPU models
  python3 python3-matplotlib                   # report plots
  python3-pil                                  # PNG decoding in tests/render_isa_check.py
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
if ! "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
  "${sudo_cmd[@]}" apt-get update
  "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi
