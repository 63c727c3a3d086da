#!/usr/bin/env bash
# Proves spanshade embeds: installs it (static, then shared) into a temporary prefix, moves the prefix
# (the package must be relocatable), and builds tests/consumer against it with find_package(CONFIG) and
# with pkg-config; then builds the consumer again with add_subdirectory() of the source tree.
# Also checks that the installed package names no xsimd/xtl/GLM and that the shared library exports
# only spanshade symbols. Usage: tests/consumer/run.sh [work-dir] (default: a fresh temporary directory).
# SPANSHADE_CONSUMER_STATIC_BUILD=<build dir>: install the static package from that already built Release tree
# (CI passes build/, the README's build) instead of configuring and building the library again.
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
work=${1:-$(mktemp -d /tmp/spanshade-consumer.XXXXXX)}
mkdir -p "$work"
jobs=${SPANSHADE_JOBS:-2}
cxx=${CXX:-c++}
cc=${CC:-cc}
say() { echo "consumer: $*"; }
# The static package has every ISA; the shared and add_subdirectory builds compile the scalar kernel only: what
# they check (relocation, exports, the parent's options) does not depend on the ISA set, and each SIMD kernel
# unit costs minutes of CI.
scalar_only=(-DSPANSHADE_ISAS=)
fail() { echo "consumer: FAIL: $*" >&2; exit 1; }
# Runs a command with its output in a log that is shown only if it fails.
quiet() {
  "$@" >"$work/step.log" 2>&1 || { tail -n 40 "$work/step.log" >&2; fail "$*"; }
}

# Configure + build + install the library alone into $work/<name>-prefix, then move it to <name>-moved.
install_library() {
  local name=$1; shift
  rm -rf "$work/$name-build" "$work/$name-prefix" "$work/$name-moved"
  cmake -S "$src" -B "$work/$name-build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPANSHADE_WERROR=ON \
    -DSPANSHADE_BUILD_TESTS=OFF -DSPANSHADE_BUILD_BENCH=OFF -DSPANSHADE_BUILD_TOOLS=OFF \
    -DCMAKE_INSTALL_PREFIX="$work/$name-prefix" "$@" >/dev/null
  quiet cmake --build "$work/$name-build" -j"$jobs"
  quiet cmake --install "$work/$name-build"
  move_prefix "$name"
}

# The same package from a tree built elsewhere (a user's `cmake --install build --prefix ...`).
install_prebuilt() {
  local name=$1 tree=$2
  rm -rf "$work/$name-prefix" "$work/$name-moved"
  grep -q '^CMAKE_BUILD_TYPE:STRING=Release$' "$tree/CMakeCache.txt" || fail "$tree is not a Release build"
  ! grep -q '^BUILD_SHARED_LIBS:BOOL=ON$' "$tree/CMakeCache.txt" || fail "$tree builds a shared library"
  quiet cmake --build "$tree" -j"$jobs" --target spanshade
  quiet cmake --install "$tree" --prefix "$work/$name-prefix"
  move_prefix "$name"
}

move_prefix() {
  local name=$1
  mv "$work/$name-prefix" "$work/$name-moved"  # nothing may point back at the install prefix
  if grep -rliE 'xsimd|xtl|glm' "$work/$name-moved/lib/cmake" "$work/$name-moved/lib/pkgconfig"; then
    fail "$name: the installed package refers to a build-only dependency (files above)"
  fi
  [ -f "$work/$name-moved/lib/cmake/spanshade/spanshadeConfigVersion.cmake" ] || fail "$name: no version file"
}

# Runs both consumer programs of a build dir; their shading must agree (same kernel via C and C++).
run_consumers() {
  local dir=$1 out_cxx out_c
  out_cxx=$("$dir/consumer_cxx") || fail "$dir/consumer_cxx"
  out_c=$("$dir/consumer_c") || fail "$dir/consumer_c"
  echo "  $out_cxx"; echo "  $out_c"
  [ "${out_cxx#consumer_cxx: }" = "${out_c#consumer_c: }" ] || fail "C and C++ consumers disagree"
}

# find_package(spanshade CONFIG) against a moved prefix.
consume_package() {
  local name=$1 out
  rm -rf "$work/$name-consumer"
  cmake -S "$src/tests/consumer" -B "$work/$name-consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DSPANSHADE_CONSUMER_MODE=package -DCMAKE_PREFIX_PATH="$work/$name-moved" >/dev/null
  quiet cmake --build "$work/$name-consumer" -j"$jobs"
  say "$name: find_package(spanshade CONFIG) from a moved prefix"
  run_consumers "$work/$name-consumer"
  rm -rf "$work/$name-c-only"
  cmake -S "$src/tests/consumer/c_only" -B "$work/$name-c-only" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$work/$name-moved" >/dev/null
  quiet cmake --build "$work/$name-c-only" -j"$jobs"
  say "$name: find_package from a project that enables only C"
  out=$("$work/$name-c-only/consumer_c") || fail "$name: C-only consumer"
  echo "  $out"
}

# pkg-config compile + link + run, C and C++, with plain --libs (what build systems pass) and with --static.
consume_pkgconfig() {
  local name=$1 static=$2 flags
  export PKG_CONFIG_PATH="$work/$name-moved/lib/pkgconfig"
  pkg-config --exists spanshade || fail "$name: pkg-config finds no spanshade"
  flags=$(pkg-config --cflags --libs $static spanshade)
  say "$name: pkg-config ${static:+$static }$flags"
  mkdir -p "$work/$name-pc"
  "$cc" -std=c99 -Wall -Werror "$src/tests/consumer/consumer.c" $flags -o "$work/$name-pc/consumer_c"
  "$cxx" -std=c++17 -Wall -Werror "$src/tests/consumer/consumer.cpp" $flags -o "$work/$name-pc/consumer_cxx"
  LD_LIBRARY_PATH="$work/$name-moved/lib" run_consumers "$work/$name-pc"
  unset PKG_CONFIG_PATH
}

t0=$SECONDS
if [ -n "${SPANSHADE_CONSUMER_STATIC_BUILD:-}" ]; then
  install_prebuilt static "$SPANSHADE_CONSUMER_STATIC_BUILD"
else
  install_library static
fi
consume_package static
consume_pkgconfig static ""
consume_pkgconfig static --static

install_library shared -DBUILD_SHARED_LIBS=ON "${scalar_only[@]}"
consume_package shared
consume_pkgconfig shared ""
# Visibility: the shared library exports the C++ API (namespace spanshade) and the C API (spanshade_*) only.
lib=$(ls "$work"/shared-moved/lib/libspanshade.so.*.*.*)
foreign=$(nm -D --defined-only "$lib" | awk '{print $3}' | c++filt | grep -vE '^(spanshade::|spanshade_)' || true)
[ -z "$foreign" ] || fail "libspanshade.so exports non-spanshade symbols:"$'\n'"$foreign"
say "shared: $(nm -D --defined-only "$lib" | wc -l) exported symbols, all spanshade:: or spanshade_*"

# add_subdirectory of the source tree: the parent's options must switch off tests, tools and benchmarks.
rm -rf "$work/subdir-consumer"
cmake -S "$src/tests/consumer" -B "$work/subdir-consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DSPANSHADE_CONSUMER_MODE=subdir -DSPANSHADE_SOURCE="$src" "${scalar_only[@]}" >/dev/null
if ninja -C "$work/subdir-consumer" -t targets all | grep -E '^spanshade_[a-z0-9_]+: phony'; then
  fail "add_subdirectory built spanshade's own tests/tools/benchmarks"
fi
quiet cmake --build "$work/subdir-consumer" -j"$jobs"
say "add_subdirectory(${src})"
run_consumers "$work/subdir-consumer"

say "all checks passed in $((SECONDS - t0)) s (work dir $work)"
