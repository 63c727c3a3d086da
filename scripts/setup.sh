#!/usr/bin/env bash
# Installs the Debian packages spanshade builds and runs with, and nothing else.
# Quick when everything is present: dpkg-query only, apt-get runs just for what is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  clang-14 libclang-rt-14-dev llvm-14          # libFuzzer, sanitizers
  clang-format-14                              # scripts/format.sh (the CI format check)
  libxsimd-dev libglm-dev                      # SIMD codegen, float64 reference math
  libgtest-dev libgmock-dev libbenchmark-dev   # tests, micro-benchmarks
  libassimp-dev libpng-dev                     # mesh loading, PNG output
  qemu-user                                    # tests under lesser CPU models
  python3 python3-matplotlib                   # report plots
  python3-pil                                  # PNG decoding in tests/render_isa_check.py
)

# Installed for this machine's architecture (or arch-independent)? dpkg-query alone is not enough once the
# AArch64 cross build (scripts/cross-aarch64.sh) has added the arm64 -dev packages beside the native ones: it
# then prints one status per architecture ("installedinstalled").
native=$(dpkg --print-architecture)
installed_natively() {
  dpkg-query -W -f='${Architecture} ${db:Status-Status}\n' "$1" 2>/dev/null | grep -q -E "^($native|all) installed$"
}

missing=()
for p in "${packages[@]}"; do
  installed_natively "$p" || missing+=("$p")
done
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if ! "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
    "${sudo_cmd[@]}" apt-get update
    "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
  fi
fi

# Optional: Mesa's llvmpipe through EGL, for the report's whole-frame comparison (tools/llvmpipe). Without them
# spanshade builds and tests as before, and the report says the comparison was skipped.
optional=(libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri)
missing=()
for p in "${optional[@]}"; do
  installed_natively "$p" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]} (optional: the llvmpipe comparison)" >&2
  "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}" ||
    echo "setup: ${missing[*]} could not be installed; the report's llvmpipe comparison will be skipped" >&2
fi
