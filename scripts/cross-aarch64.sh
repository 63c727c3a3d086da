#!/usr/bin/env bash
# Cross-builds spanshade for AArch64 (scalar + neon) into build-aarch64/ and runs its tests under qemu-aarch64.
#
#   scripts/cross-aarch64.sh            install, build, every test under emulation, the cross-architecture check
#   scripts/cross-aarch64.sh --quick    the same with SPANSHADE_TEST_QUICK=1 and only the kernel tests (CI)
#   scripts/cross-aarch64.sh --build    install and build only
#   scripts/cross-aarch64.sh --probe    install and build only spanshade_crossarch (scripts/report.sh's NEON counts)
#   scripts/cross-aarch64.sh --install  install only (CI, before jobs that run apt-get no more run side by side)
#
# Debian packages only: the cross compiler (crossbuild-essential-arm64), qemu-user, and with
# `dpkg --add-architecture arm64` the arm64 -dev packages the build links (gtest, assimp, png; xsimd's
# headers come in its arm64 package too, for its CMake files) installed beside the native ones.
# Executables land in build-aarch64/bin/; ctest runs them through qemu-aarch64 with the arm64 multiarch libc
# (cmake/aarch64-linux-gnu.cmake says why not -L /usr/aarch64-linux-gnu). The cross-architecture check compares the AArch64 outputs with the x86
# build's in build/ (configured and built here if missing): tools/crossarch/.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=full
case "${1:-}" in
  "") ;;
  --quick) mode=quick ;;
  --build) mode=build ;;
  --probe) mode=probe ;;
  --install) mode=install ;;
  *) echo "usage: scripts/cross-aarch64.sh [--quick|--build|--probe|--install]" >&2; exit 2 ;;
esac

# ---- install ----
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
scripts/setup.sh  # the native toolchain and the x86 build's packages (the comparison needs the x86 build)
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "cross-aarch64: dpkg --add-architecture arm64" >&2
  "${sudo_cmd[@]}" dpkg --add-architecture arm64
  "${sudo_cmd[@]}" apt-get update
fi
packages=(
  crossbuild-essential-arm64 qemu-user
  libc6:arm64 libxsimd-dev:arm64 libglm-dev
  libgtest-dev:arm64 libgmock-dev:arm64
  libassimp-dev:arm64 libpng-dev:arm64
)
missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "cross-aarch64: installing ${missing[*]}" >&2
  if ! "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
    "${sudo_cmd[@]}" apt-get update
    "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
  fi
fi

[ "$mode" = install ] && exit 0

# ---- build ----
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}  # hits across clones and worktrees of the same sources
fi
# No micro-benchmarks: timings under emulation mean nothing (BENCHMARKS.md says why).
cmake -S . -B build-aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/aarch64-linux-gnu.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DSPANSHADE_WERROR=ON -DSPANSHADE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
targets=()
# The quick run builds what its tests need: the library, the test binaries and the CLI.
[ "$mode" = quick ] && targets=(--target spanshade_kernel_tests spanshade_c_api_test spanshade_cli spanshade_crossarch)
[ "$mode" = probe ] && targets=(--target spanshade_crossarch)
cmake --build build-aarch64 -j"$(nproc)" "${targets[@]}"
if [ "$mode" = build ] || [ "$mode" = probe ]; then exit 0; fi

qemu=(qemu-aarch64)

# ---- `spanshade isas` under emulation: scalar and neon compiled, neon active, no x86 ISA compiled ----
isas=$("${qemu[@]}" build-aarch64/bin/spanshade isas)
echo "$isas"
grep -Eq '^scalar +compiled supported' <<<"$isas" || { echo "cross-aarch64: scalar not supported" >&2; exit 1; }
grep -Eq '^neon +compiled supported active' <<<"$isas" || { echo "cross-aarch64: neon not active" >&2; exit 1; }
if grep -E '^(sse41|avx2|avx512) +compiled' <<<"$isas"; then
  echo "cross-aarch64: an x86 ISA is compiled into the AArch64 build" >&2
  exit 1
fi

# ---- the tests under emulation (each suite runs for scalar and for neon) ----
if [ "$mode" = quick ]; then
  # Every kernel suite (accuracy, contracts, extremes, cross-ISA, positional, triangles, buffers, formats, the
  # queue, dispatch, threads), the C API and the stability check, and the exact-ieee no-FMA scan of the AArch64
  # machine code; the rasterizer's, mesh loader's and CLI tools' tests are the same code as on x86 and stay
  # native. --no-tests=error: a filter that has drifted from the test names fails instead of passing empty.
  SPANSHADE_TEST_QUICK=1 ctest --test-dir build-aarch64 --output-on-failure --no-tests=error -j"$(nproc)" \
    -R '^(AllIsas/|Contracts\.|PixelFormat\.|Positional[A-Za-z]*\.|SpanQueue\.|Dispatch|Names\.|FuzzRegressions\.|Threads\.|c_api$|stability_cli_json$|exact_ieee_no_fma$)'
else
  ctest --test-dir build-aarch64 --output-on-failure -j"$(nproc)"
fi

# ---- the cross-architecture check: the same spans on x86 (every ISA) and AArch64 (scalar, neon) ----
# Always (re)built: an x86 binary older than the sources would compare two different versions of the kernels.
[ -f build/CMakeCache.txt ] || cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPANSHADE_WERROR=ON \
  "${launcher[@]}" >/dev/null
cmake --build build -j"$(nproc)" --target spanshade_crossarch
out=build-aarch64/crossarch
mkdir -p "$out"
build/bin/spanshade_crossarch write "$out/x86_64.bin"
"${qemu[@]}" build-aarch64/bin/spanshade_crossarch write "$out/aarch64.bin"
build/bin/spanshade_crossarch compare "$out/x86_64.bin" "$out/aarch64.bin" --require-isas scalar,neon
