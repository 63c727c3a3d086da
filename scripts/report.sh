#!/usr/bin/env bash
# Builds spanshade, runs `spanshade bench` on the default mesh set, a high-resolution `spanshade bench` on a few
# low- and mid-poly meshes (2048x2048, avx512 and avx2: about two minutes), Mesa's llvmpipe on the same scenes
# (spanshade_llvmpipe, when built: half a minute), the micro-benchmarks and `spanshade stability`, and writes
# BENCHMARKS.md with its plots in docs/images/. Takes about 21 minutes (build
# included); run it on an otherwise idle machine (timings are recorded, never judged, but noise shows in every
# number).
#
#   ./scripts/report.sh           the quick report (the default): the same pipeline with fewer rounds and
#                                 smaller frames, about two minutes after the build; prints the summary table
#                                 and writes the report and its images to build/report/quick/ (never
#                                 overwrites BENCHMARKS.md)
#   ./scripts/report.sh --full    the full report: BENCHMARKS.md, docs/benchmarks/*.md, docs/images/*.png
#                                 (about 21 minutes on a quiet 2-core machine)
#   --quick                       the default, accepted for scripts that name it
#   --bin DIR                     use the executables in DIR (e.g. build-foo/bin) instead of building
#                                 build/; output then goes to DIR/../report/
#   --extra-meshes DIR            add every mesh file in DIR to the default mesh set (configures build/
#                                 with SPANSHADE_EXTRA_MESH_DIR=DIR; without it the set is the bundled meshes/
#                                 and the procedural ones, whatever an earlier run configured)
# Raw JSON goes to build/report/ (bench.json, bench_hires_<isa>.json, micro.json, lean.json, single.json, loop_instructions.json,
# loop_static.json, stability.json, isa_loops.json).
# The ARM section (NEON instructions per pixel beside SSE4.1's and AVX2's, counted under qemu) needs the AArch64
# probe build-aarch64/bin/spanshade_crossarch: built here when the cross compiler is installed (as
# ./scripts/cross-aarch64.sh installs it); otherwise the section says it was skipped and why.
set -euo pipefail
cd "$(dirname "$0")/.."

quick=1
bin=
extra_meshes=
args=("$@")
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --full) quick=0 ;;
    --bin) bin=${2:?--bin needs a directory}; shift ;;
    --extra-meshes) extra_meshes=${2:?--extra-meshes needs a directory}; shift ;;
    *) echo "usage: $0 [--full | --quick] [--bin DIR] [--extra-meshes DIR]" >&2; exit 2 ;;
  esac
  shift
done

if [ -n "$bin" ] && [ -n "$extra_meshes" ]; then
  echo "$0: --extra-meshes configures build/; with --bin, configure that build with -DSPANSHADE_EXTRA_MESH_DIR" >&2
  exit 2
fi
if [ -z "$bin" ]; then
  [ -z "$extra_meshes" ] || extra_meshes=$(cd "$extra_meshes" && pwd)
  scripts/build.sh -DSPANSHADE_EXTRA_MESH_DIR="$extra_meshes"
  bin=build/bin
fi
py=/usr/bin/python3
report_dir=$(dirname "$bin")/report

if [ "$quick" -eq 1 ]; then
  out=$report_dir/quick
  md=$out/BENCHMARKS.md
  images=$out/images
  bench_args=(--quick)
  hires_args=(--quick --size 256 --viewer infinite)
  micro_args=(--quick --benchmark_repetitions=2)
  # The lean comparison at one light, float output, three lengths, and shade_span() per call at 4 px.
  lean_args=("--benchmark_filter=^lean/[^/]+/[^/]+/[^/]+/lights:1/len:(1|16|2048)/out:float$|^lean-call/[^/]+/[^/]+/[^/]+/lights:1/len:4/out:float$"
             --benchmark_min_time=0.01 --benchmark_repetitions=2)
else
  out=$report_dir
  md=BENCHMARKS.md
  images=docs/images
  bench_args=()
  # --viewer infinite: the directional scene only (the point-light scene sets are the main bench's).
  hires_args=(--size 2048 --rounds 7 --frame-rounds 1 --viewer infinite)
  # A moderate subset: every method, ISA, material and length at psi 10 and 30 deg, 5 interleaved repetitions.
  micro_args=("--benchmark_filter=^span/.*/psi:(10|30)$" --benchmark_min_time=0.03 --benchmark_repetitions=5)
  # Every lean/ and lean-call/ cell (1632 on a 4-ISA AVX-512 machine; about three minutes).
  lean_args=("--benchmark_filter=^lean(-call)?/" --benchmark_min_time=0.02 --benchmark_repetitions=3)
fi
micro_args+=(--benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
             --benchmark_format=json)
lean_args+=(--benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
            --benchmark_format=json)
mkdir -p "$out" "$images"

echo "report: spanshade bench ${bench_args[*]} (progress on stderr)" >&2
"$bin/spanshade" bench "${bench_args[@]}" --json "$out/bench.json" > "$out/bench_summary.txt"

# High resolution on low- and mid-poly meshes (80-1280 triangles; procedural or carried by the repository, so a
# clean clone has them all): long visible runs, where adaptive normalization has the most to save. One run per
# ISA (--isa takes one); an ISA the CPU lacks is skipped, and a run that fails leaves no file, which the report
# then says.
hires_meshes=(--mesh procedural:icosphere-80 --mesh procedural:sphere-240 --mesh procedural:torus-324
              --mesh meshes/mushroom.off --mesh meshes/teapot.obj --mesh procedural:icosphere-1280)
hires_files=()
hires_commands=()
for isa in avx512 avx2; do
  hires_json=$out/bench_hires_$isa.json
  rm -f "$hires_json"
  hires_files+=(--hires "$hires_json")
  if ! "$bin/spanshade" isas | grep -Eq "^$isa +compiled supported"; then
    echo "report: $isa not supported here, no high-resolution run for it" >&2
    continue
  fi
  hires_cmd=("$bin/spanshade" bench "${hires_meshes[@]}" "${hires_args[@]}" --isa "$isa" --json "$hires_json")
  hires_commands+=(--command "${hires_cmd[*]}")
  echo "report: spanshade bench (high resolution, $isa) ${hires_args[*]}" >&2
  "${hires_cmd[@]}" > "$out/bench_hires_${isa}_summary.txt" ||
    echo "report: the high-resolution run for $isa failed (see above)" >&2
done

# Mesa's llvmpipe on the same scenes as the bench's whole frames (view 0, 1024x1024 or the quick size, specular):
# the 300-1500-triangle meshes a clean clone has (and those of --extra-meshes DIR, e.g. the Spot meshes), on one
# raster thread (pinned to one CPU) and on every CPU. About half a minute. Without the tool (no EGL/GL
# development files at build time) or without a usable llvmpipe, the report says why instead.
lp_size=1024
lp_rounds=15
[ "$quick" -eq 1 ] && lp_size=512 && lp_rounds=3
lp_meshes=(meshes/teapot.obj meshes/mushroom.off meshes/spider.obj procedural:sphere-960 procedural:torus-1024
           procedural:icosphere-1280)
if [ -n "$extra_meshes" ]; then
  for f in spot_control_mesh.obj spot_1k.obj spot_1500.obj; do
    if [ -f "$extra_meshes/$f" ]; then lp_meshes+=("$extra_meshes/$f"); fi
  done
fi
lp_files=()
rm -f "$out"/llvmpipe_*.json
cpus=$(nproc)
if [ ! -x "$bin/spanshade_llvmpipe" ]; then
  echo '{"skipped": "spanshade_llvmpipe was not built (EGL or OpenGL development files not found: libegl-dev, libgl-dev)"}' \
    > "$out/llvmpipe_skipped.json"
  lp_files+=(--llvmpipe "$out/llvmpipe_skipped.json")
else
  echo "report: spanshade_llvmpipe on ${#lp_meshes[@]} meshes, 1 and $cpus threads" >&2
  for m in "${lp_meshes[@]}"; do
    name=$(basename "${m#procedural:}")
    name=${name%.*}
    for t in 1 "$cpus"; do
      json=$out/llvmpipe_${name}_t$t.json
      pin=()
      [ "$t" -eq 1 ] && command -v taskset >/dev/null && pin=(taskset -c 0)
      if ! err=$("${pin[@]}" "$bin/spanshade_llvmpipe" --mesh "$m" --size "$lp_size" --threads "$t" \
                  --rounds "$lp_rounds" --json "$json" 2>&1); then
        reason=${err//\"/\'}
        echo "report: llvmpipe on $m failed: $reason" >&2
        printf '{"skipped": "llvmpipe on %s, %s thread(s): %s"}\n' "$m" "$t" "$reason" > "$json"
      fi
      lp_files+=(--llvmpipe "$json")
      if [ "$cpus" -eq 1 ]; then break; fi
    done
  done
fi

echo "report: spanshade_bench_micro ${micro_args[*]}" >&2
"$bin/spanshade_bench_micro" "${micro_args[@]}" > "$out/micro.json"

# The library against its lean-loop variant (bench/bench_lean.cpp), and the instructions
# per vector of each output: callgrind where valgrind runs (spanshade_loop_count, a few seconds), the
# disassembly of every ISA's kernel objects in the full report (half a minute of objdump).
echo "report: spanshade_bench_micro ${lean_args[*]}" >&2
"$bin/spanshade_bench_micro" "${lean_args[@]}" > "$out/lean.json"
lean_md_args=(--lean "$out/lean.json" --command "$bin/spanshade_bench_micro ${lean_args[*]}")
# What each output format and the colour model's passes cost (bench/bench_outputs.cpp; about a minute).
outputs_args=("--benchmark_filter=^output/" --benchmark_min_time=0.02 --benchmark_repetitions=$([ "$quick" -eq 1 ] && echo 2 || echo 5)
              --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
              --benchmark_format=json)
echo "report: spanshade_bench_micro ${outputs_args[*]}" >&2
"$bin/spanshade_bench_micro" "${outputs_args[@]}" > "$out/outputs.json"
lean_md_args+=(--outputs "$out/outputs.json" --outputs-command "$bin/spanshade_bench_micro ${outputs_args[*]}")
# adaptive against exact through single shade_span() calls at 1-64 px (bench/bench_single.cpp; about two minutes).
# Each benchmark times exact and adaptive in pairs of passes and reports the median ratio itself.
single_args=("--benchmark_filter=^single/" --benchmark_min_time=$([ "$quick" -eq 1 ] && echo 0.05 || echo 0.3)
             --benchmark_format=json)
echo "report: spanshade_bench_micro ${single_args[*]}" >&2
"$bin/spanshade_bench_micro" "${single_args[@]}" > "$out/single.json"
lean_md_args+=(--single "$out/single.json" --single-command "$bin/spanshade_bench_micro ${single_args[*]}")
rm -f "$out/loop_instructions.json" "$out/loop_static.json"
if [ -x "$bin/spanshade_loop_count" ] && command -v valgrind >/dev/null; then
  echo "report: tools/report/loop_instructions.py (callgrind)" >&2
  if "$py" tools/report/loop_instructions.py --bin "$bin" -o "$out/loop_instructions.json" >/dev/null; then
    lean_md_args+=(--loop-counts "$out/loop_instructions.json"
                   --command "$py tools/report/loop_instructions.py --bin $bin -o $out/loop_instructions.json")
  else
    echo "report: loop_instructions.py failed (above)" >&2
  fi
else
  echo "report: no callgrind counts (spanshade_loop_count not built: valgrind/callgrind.h missing, or no valgrind)" >&2
fi
if [ "$quick" -eq 0 ]; then
  objects=$(dirname "$bin")
  echo "report: tools/report/loop_static_count.py --objects $objects" >&2
  if "$py" tools/report/loop_static_count.py --objects "$objects" -o "$out/loop_static.json" >/dev/null; then
    lean_md_args+=(--loop-static "$out/loop_static.json"
                   --command "$py tools/report/loop_static_count.py --objects $objects -o $out/loop_static.json")
  else
    echo "report: loop_static_count.py failed (above)" >&2
  fi
fi

echo "report: spanshade stability ${bench_args[*]}" >&2
rm -f "$out/stability.json"
"$bin/spanshade" stability "${bench_args[@]}" --json "$out/stability.json" > "$out/stability_summary.txt" ||
  echo "report: spanshade stability reported problems (see $out/stability_summary.txt)" >&2
stability_args=()
[ -f "$out/stability.json" ] && stability_args=(--stability "$out/stability.json"
  --command "$bin/spanshade stability ${bench_args[*]} --json $out/stability.json")

# Instructions per pixel of the pixel loops, NEON beside SSE4.1 and AVX2 (under qemu; about a minute).
isa_loop_args=()
aarch64_probe=build-aarch64/bin/spanshade_crossarch
rm -f "$out/isa_loops.json"
if [ ! -x "$aarch64_probe" ] && command -v aarch64-linux-gnu-g++ >/dev/null; then
  echo "report: building the AArch64 probe (scripts/cross-aarch64.sh --probe)" >&2
  scripts/cross-aarch64.sh --probe || echo "report: the AArch64 probe did not build (above)" >&2
fi
if [ ! -x "$aarch64_probe" ]; then
  why="no AArch64 build in build-aarch64/ and no cross compiler here (./scripts/cross-aarch64.sh --build makes one)"
  echo "report: skipping the ARM instruction counts: $why" >&2
  isa_loop_args=(--isa-loops-skipped "$why")
elif ! command -v qemu-x86_64 >/dev/null || ! command -v qemu-aarch64 >/dev/null; then
  why="qemu-user is not installed"
  echo "report: skipping the ARM instruction counts: $why" >&2
  isa_loop_args=(--isa-loops-skipped "$why")
else
  echo "report: tools/report/isa_loop_counts.py (NEON, SSE4.1 and AVX2 pixel loops under qemu)" >&2
  if "$py" tools/report/isa_loop_counts.py --x86 "$bin/spanshade_crossarch" --aarch64 "$aarch64_probe" \
      -o "$out/isa_loops.json"; then
    isa_loop_args=(--isa-loops "$out/isa_loops.json"
      --command "$py tools/report/isa_loop_counts.py --x86 $bin/spanshade_crossarch --aarch64 $aarch64_probe")
  else
    echo "report: isa_loop_counts.py failed or found fused/estimated instructions in exact-ieee (above)" >&2
    [ -f "$out/isa_loops.json" ] && isa_loop_args=(--isa-loops "$out/isa_loops.json")
  fi
fi

# Incomplete output (a missing method, a benchmark that failed its accuracy check) is reported, and the
# report is still written: it shows the failures too.
"$py" tools/report/check_bench_json.py --bench "$out/bench.json" --micro "$out/micro.json" ||
  echo "report: the JSON check found problems (listed above)" >&2
for f in "$out"/bench_hires_*.json; do
  [ -f "$f" ] || continue
  "$py" tools/report/check_bench_json.py --bench "$f" || echo "report: the JSON check found problems in $f" >&2
done
"$py" tools/report/plot_error_vs_time.py "$out/bench.json" --outdir "$images"
"$py" tools/report/make_benchmarks_md.py --bench "$out/bench.json" --micro "$out/micro.json" --images "$images" \
  --command "./scripts/report.sh ${args[*]}" \
  --command "$bin/spanshade bench ${bench_args[*]} --json $out/bench.json" \
  "${hires_commands[@]}" \
  --command "$bin/spanshade_bench_micro ${micro_args[*]}" \
  "${hires_files[@]}" "${stability_args[@]}" "${lp_files[@]}" "${isa_loop_args[@]}" "${lean_md_args[@]}" -o "$md"
echo "report: wrote $md" >&2
# The first screen of the report: its summary table and verdict, on the terminal.
awk '/^## Summary/ {on = 1; print; next} on && /^## / {exit} on' "$md"
