#!/usr/bin/env bash
# Checks (default) or fixes (--fix) the C, C++ and CUDA-free sources against .clang-format, with clang-format-14
# (Debian's clang-format-14, installed by scripts/setup.sh). Check mode lists the files that differ and exits 1
# if any does; --fix rewrites them in place. Extra arguments restrict it to those files.
#   scripts/format.sh            check every tracked source
#   scripts/format.sh --fix      reformat every tracked source
#   scripts/format.sh [--fix] FILE...
set -euo pipefail
cd "$(dirname "$0")/.."
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
cf=$(command -v clang-format-14 || command -v clang-format || true)
[ -n "$cf" ] || { echo "format.sh: clang-format-14 not found (scripts/setup.sh installs it)" >&2; exit 2; }
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp' '*.inl')
fi
if [ "$fix" -eq 1 ]; then
  "$cf" -i --style=file "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! "$cf" --style=file --dry-run -Werror "$f" >/dev/null 2>&1; then
    lines=$("$cf" --style=file "$f" | diff "$f" - | grep -c '^[<>]' || true)
    echo "format.sh: $f differs from .clang-format ($lines changed lines)"
    bad=$((bad + 1))
  fi
done
[ "$bad" -eq 0 ] || { echo "format.sh: $bad of ${#files[@]} files differ; run scripts/format.sh --fix" >&2; exit 1; }
echo "format.sh: all ${#files[@]} files match .clang-format"
