#!/usr/bin/python3
"""Writes BENCHMARKS.md from `spanshade bench --json` output and spanshade_bench_micro JSON output.

  make_benchmarks_md.py --bench BENCH.json [--micro MICRO.json] [--stability STABILITY.json]
                        [--hires HIRES.json]... [--isa-loops ISA_LOOPS.json | --isa-loops-skipped WHY]
                        [--images docs/images] [--command "CMD"]... [-o BENCHMARKS.md]

Every number in the document is computed from the JSON files (or copied from their metadata); the only
constants are the paper's claim (20-30 %, 300-1500 triangles) and the project's thresholds used to
classify results, which are stated where they are used. The sections live in summary_section.py,
claim_sections.py, goal_section.py, frame_section.py, hires_section.py, hosts_section.py, pointlight_section.py,
stability_section.py, isa_loop_section.py, lean_section.py, outputs_section.py and micro_table.py; the rest are here.

Layout: BENCHMARKS.md opens with the summary table, the error-against-time plots and the verdict, then the
short sections a reader needs (each a few lines, computed from the same JSON, linking to its appendix), then
the list of appendices, then machine and commands. The long tables are appendices, one file each under
--appendix-dir (default: docs/benchmarks/ beside the output), listed in APPENDICES below: to add one, write a
function returning its lines and add a row there.
"""
import argparse
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_data as bd  # noqa: E402
import frame_section  # noqa: E402
import hires_section  # noqa: E402
import hosts_section  # noqa: E402
import pointlight_section  # noqa: E402
import isa_loop_section  # noqa: E402
import lean_section  # noqa: E402
import outputs_section  # noqa: E402
import single_section  # noqa: E402
import micro_table  # noqa: E402
import stability_section  # noqa: E402
import summary_section  # noqa: E402
from claim_sections import PRIMARY_TOLERANCE, section_claim_meshes, section_verdict  # noqa: E402
from goal_section import section_goal  # noqa: E402
from md_format import fmt, fx  # noqa: E402

def section_machine(meta, micro_ctx, commands):
    lines = ["## Machine, build and commands", "", "| | |", "|---|---|"]
    lines.append(f"| CPU | {meta.get('cpu_model', '?')} (TSC {fmt(meta.get('tsc_mhz_calibrated'), 6)} MHz calibrated "
                 f"against CLOCK_MONOTONIC_RAW; /proc/cpuinfo {fmt(meta.get('cpu_mhz_cpuinfo'), 6)} MHz); "
                 f"pinned to CPU {meta.get('pinned_cpu', '?')}; default ISA {meta.get('default_isa', '?')} |")
    lines.append(f"| compiler | {meta.get('compiler', '?')} |")
    # The flags string separates its parts with " | ", which would split a table cell.
    lines.append(f"| flags | `{meta.get('flags', '?').replace(' | ', '; ')}` |")
    lines.append(f"| commit | `{meta.get('commit', '?')}` |")
    lines.append(f"| date (UTC) | {meta.get('date', '?')} |")
    lines.append(f"| `spanshade bench` | `{meta.get('command_line', '?')}` ({fmt(meta.get('elapsed_s'), 4)} s) |")
    if micro_ctx:
        lines.append(f"| micro-benchmarks | commit `{micro_ctx.get('spanshade.commit', '?')}`, "
                     f"{micro_ctx.get('date', '?')}, pinned to CPU {micro_ctx.get('spanshade.pinned_cpu', '?')} |")
    for c in commands:
        # A pipe in a command (a benchmark filter's alternation) would end the table cell.
        lines.append(f"| command | `{c.replace('|', chr(92) + '|')}` |")
    lines.append("")
    return lines


def section_method(meta, records):
    shade = bd.shade_records(records)
    cases = {(r["mesh"], r["view"], r["material"], r["width"], r["height"]) for r in shade}
    tri_methods = [m for m in bd.METHOD_ORDER
                   if any(r["method"] == m and bd.entry_of(r) == "triangles" for r in shade)]
    entries = ("- Each frame is rasterized once; its depth-visible runs are shaded with `shade_spans()`, one batch "
               "per row (entry `spans`)")
    if tri_methods:
        entries += (", and for " + ", ".join(f"`{m}`" for m in tri_methods) + " also with `shade_triangle()`, the "
                    "same runs grouped by triangle (entry `triangles`, labelled e.g. \"adaptive (triangles)\"). ")
    else:
        entries += ". "
    return [
        "## How it was measured", "",
        f"- Meshes: {', '.join(meta.get('meshes', []))}; views {meta.get('views')}; sizes {', '.join(meta.get('sizes', []))}; "
        f"materials diffuse (ambient 0.1, diffuse 0.9) and specular (diffuse 0.6, specular 0.3, n = 32): "
        f"{len(cases)} captured frames. ISAs: {', '.join(meta.get('isas', []))}. "
        f"`adaptive` tolerances: {', '.join(f'{t:g}' for t in meta.get('tolerances_lsb', []))} LSB.",
        entries + "Before timing, every configuration's float intensity is compared per pixel with float64 standard "
        "Phong (and slerp for angular, bisection, adaptive): max and 99.9th percentile, in LSB = 1/255.",
        f"- Timing: the process is pinned to one CPU; each round times every method x ISA x tolerance x entry once, "
        f"in a shuffled order, after one untimed warm-up round; {meta.get('rounds')} rounds for shading, "
        f"{meta.get('frame_rounds')} for the whole frame (raster::FrameContext::render: setup, SIMD depth pass, "
        f"`shade_triangle()` per triangle and band; every method, adaptive at {PRIMARY_TOLERANCE:g} LSB, on "
        f"{' and '.join(str(t) for t in meta.get('frame_threads', [1]))} thread(s)). Reported: median, min and max "
        "ns per shaded (covered) pixel.",
        "- Every speedup is a ratio of medians from the same rounds of the same frame, against `exact` (or "
        "`exact-naive`) at the same ISA through whichever of its two entries was faster on that frame: the "
        "strongest exact kernel the library has. Aggregates over frames are geometric means of those per-frame "
        "ratios.",
        "",
    ]


def section_all_methods(records):
    isas = bd.isas_in(records)
    lines = ["## All methods, all frames", "",
             "Per material and entry point (`spans`: `shade_spans()`, one batch per row; `triangles`: "
             "`shade_triangle()`, for the methods it serves): ns/pixel over all frames (total time / total pixels, "
             "from the medians) and the geometric mean speedup against `exact` at the same ISA (through exact's "
             "faster entry on each frame); errors are the largest over all frames and ISAs (99.9th percentile: the "
             "largest per-frame value).", ""]
    for mat in bd.MATERIALS:
        summary = bd.per_method_summary(records, mat)
        if not summary:
            continue
        speed = defaultdict(list)
        for r in bd.shade_records(records):
            if r["material"] == mat:
                speed[(bd.method_label(r), bd.entry_of(r), r["isa"])].append(r["speedup_vs_exact"])
        rows = sorted({k[:2] for k in summary}, key=lambda k: (bd.sort_key_label(k[0]), bd.ENTRIES.index(k[1])))
        lines.append(f"**{mat}**\n")
        lines.append("| method | entry | " + " | ".join(f"{i} ns/px (vs exact)" for i in isas) +
                     " | max err LSB | p99.9 err LSB | max err vs slerp |")
        lines.append("|---|---|" + "---|" * (len(isas) + 3))
        for lab, entry in rows:
            cells = []
            errs, p999, slerp = [], [], []
            for isa in isas:
                s = summary.get((lab, entry, isa))
                if s is None:
                    cells.append("")
                    continue
                cells.append(f"{fmt(s['ns'])} ({fx(bd.geomean(speed[(lab, entry, isa)]))})")
                errs.append(s["max_err"])
                p999.append(s["p999"])
                if s["max_err_slerp"] is not None:
                    slerp.append(s["max_err_slerp"])
            lines.append(f"| {lab} | {entry} | " + " | ".join(cells) +
                         f" | {fmt(max(errs))} | {fmt(max(p999))} | {fmt(max(slerp)) if slerp else ''} |")
        lines.append("")
    bad = [r for r in bd.shade_records(records) if not r.get("within_contract", True)]
    if bad:
        worst = defaultdict(float)
        for r in bad:
            k = (bd.entry_label(bd.method_label(r), bd.entry_of(r)), r["isa"], r["material"])
            worst[k] = max(worst[k], r["max_err_lsb"])
        lines.append("Outside the header's error bound (2e-6 + 1e-7 n for the exact family at exponent n, the tolerance for "
                     f"adaptive) in {len(bad)} record(s) (frame x configuration): " +
                     "; ".join(f"{k[0]}/{k[1]}/{k[2]} up to {v:.3g} LSB" for k, v in sorted(worst.items())) + ".")
        lines.append("")
    return lines


DIRECTIONS_MD = os.path.join(os.path.dirname(os.path.abspath(__file__)), "adaptive_directions.md")


def section_directions():
    """The record of the directions tried for `adaptive` (development measurements, a static file)."""
    with open(DIRECTIONS_MD) as f:
        return f.read().rstrip("\n").split("\n") + [""]


def section_directions_link(appendix_link):
    """The main file's pointer to that record: how many directions, how many kept (counted from the file)."""
    lines = section_directions()
    rows = [ln for ln in lines if ln.startswith("| ") and not ln.startswith("| direction")]
    verdicts = [ln.rstrip(" |").rsplit("|", 1)[-1].strip() for ln in rows]
    kept, dropped = sum(v.startswith("yes") for v in verdicts), sum(v.startswith("no") for v in verdicts)
    return [lines[0], "",
            f"{len(rows)} directions tried during development, each with its measured effect and whether it was kept "
            f"({kept} kept, {dropped} dropped, {len(rows) - kept - dropped} kept in part or measurements only): "
            f"{appendix_link}; [docs/EXPERIMENTS.md](docs/EXPERIMENTS.md) has the harnesses and every figure.", ""]


def section_plots(images_dir, out_dir):
    lines = ["## Error against time", "",
             "One point per method x tolerance x ISA x entry (x: ns/pixel over all frames of the material; y: the "
             "largest error against float64 Phong, log scale); filled markers are `shade_spans()`, hollow ones "
             "`shade_triangle()`; the grey line is the Pareto front.", ""]
    for mat in bd.MATERIALS:
        png = os.path.join(images_dir, f"error_vs_time_{mat}.png")
        if os.path.exists(png):
            lines.append(f"![error against time, {mat}]({os.path.relpath(png, out_dir)})")
            lines.append("")
    return lines


def section_micro(micro_path):
    if not micro_path:
        return []
    ctx, results = micro_table.load(micro_path)
    if not results:
        return ["## Micro-benchmarks", "", f"No span benchmarks in {micro_path}.", ""]
    return ["## Micro-benchmarks (synthetic spans)", "",
            "`spanshade_bench_micro`: a seeded pool of spans per length and end-normal angle psi (non-unit ends), "
            "output checked against float64 before timing; `adaptive` at "
            f"{ctx.get('spanshade.adaptive_tolerance_lsb', '?')} LSB. Cells: median ns/pixel [min-max over repetitions] "
            "and speedup against `exact` at the same ISA, length and psi, from the same run.", "",
            micro_table.speed_tables(results)] + micro_table.adaptive_wins(results) + [
            "### Cycles per pixel against the operation-count floor", "", micro_table.cycles_table(ctx, results)]


# The appendices: (file name, title, function of the parsed arguments and the run's records returning its
# lines; an empty list leaves the appendix out). The main file keeps one short section per topic and links
# here for the long tables.
APPENDICES = [
    ("per-mesh.md", "`adaptive` per mesh, 300-1500 triangles", lambda a, run: section_claim_meshes(run.records)),
    ("all-methods.md", "All methods, all frames", lambda a, run: section_all_methods(run.records)),
    ("frames.md", "Whole frames, every method",
     lambda a, run: frame_section.appendix(run.records, a.llvmpipe, run.meta.get("default_isa"))),
    ("high-resolution.md", "High resolution, per mesh", lambda a, run: hires_section.appendix(a.hires)),
    ("point-lights.md", "Point lights and a local viewer, every cell",
     lambda a, run: pointlight_section.appendix(run.all_records)),
    ("directions.md", "Directions tried for `adaptive`", lambda a, run: section_directions()),
    ("hooks.md", "Per-span hooks",
     lambda a, run: hosts_section.appendix(run.host_records) + single_section.lines(a.single, a.single_command)),
    ("arm.md", "ARM (AArch64 NEON) instructions per pixel", lambda a, run: isa_loop_section.appendix(a.isa_loops)),
    ("micro.md", "Micro-benchmarks and cycles per pixel", lambda a, run: section_micro(a.micro)),
    ("lean.md", "Lean kernels against the reference design",
     lambda a, run: lean_section.appendix(a.lean, a.loop_counts, a.loop_static)),
    ("outputs.md", "Output formats and the colour model",
     lambda a, run: outputs_section.appendix(a.outputs, a.outputs_command)),
    ("stability.md", "Stability", lambda a, run: stability_section.section(a.stability) if a.stability else []),
]


class Run:
    """The bench run's records as the sections read them."""

    def __init__(self, bench_path):
        self.meta, self.all_records = bd.load(bench_path)
        # The directional sections read directional scenes only; point lights have their own section.
        self.records = pointlight_section.directional_records(self.all_records)
        self.host_records = bd.load(bench_path, host_entries=True)[1]


def write_appendices(a, run, appendix_dir, out_dir):
    """Writes each appendix file; returns the main file's list of links and {file name: link} of those written."""
    os.makedirs(appendix_dir, exist_ok=True)
    links = ["## Appendices", ""]
    written = {}
    for name, title, make in APPENDICES:
        body = make(a, run)
        path = os.path.join(appendix_dir, name)
        if not body:
            if os.path.exists(path):
                os.remove(path)  # a file from an earlier report that this run's inputs no longer make
            continue
        back = os.path.relpath(os.path.abspath(a.output), appendix_dir)
        with open(path, "w") as f:
            f.write("\n".join([f"# Benchmarks appendix: {title}", "",
                               f"Part of [BENCHMARKS.md]({back}), generated with it by "
                               "`tools/report/make_benchmarks_md.py` from the same JSON; do not edit by hand.", ""]
                              + body).rstrip() + "\n")
        rel = os.path.relpath(path, out_dir)
        links.append(f"- [{title}]({rel})")
        written[name] = f"[appendix]({rel})"
    return links + [""], written


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", required=True)
    ap.add_argument("--micro")
    ap.add_argument("--stability", help="`spanshade stability --json` output: adds the Stability section")
    ap.add_argument("--hires", action="append", default=[],
                    help="a high-resolution `spanshade bench --json` run (repeatable, one per ISA); a missing file "
                         "is reported in the section")
    ap.add_argument("--llvmpipe", action="append", default=[],
                    help="a `spanshade_llvmpipe` JSON file (repeatable: one per mesh and thread count), or one holding "
                         "{\"skipped\": reason}; feeds the llvmpipe part of the Whole frames section")
    ap.add_argument("--isa-loops", help="tools/report/isa_loop_counts.py output: the ARM (NEON) section")
    ap.add_argument("--isa-loops-skipped", help="why there is no --isa-loops file (said in the ARM section)")
    ap.add_argument("--lean", help="spanshade_bench_micro's lean/ and lean-call/ JSON: the lean kernels section")
    ap.add_argument("--single", help="spanshade_bench_micro's single/ JSON: single shade_span() calls")
    ap.add_argument("--single-command", help="the command that wrote --single (quoted in the hooks appendix)")
    ap.add_argument("--outputs", help="spanshade_bench_micro's output/ JSON: the output formats section")
    ap.add_argument("--outputs-command", help="the command that wrote --outputs (quoted in its appendix)")
    ap.add_argument("--loop-counts", help="tools/report/loop_instructions.py output (callgrind counts)")
    ap.add_argument("--loop-static", help="tools/report/loop_static_count.py output (disassembly counts)")
    ap.add_argument("--images", default="docs/images")
    ap.add_argument("--command", action="append", default=[])
    ap.add_argument("-o", "--output", default="BENCHMARKS.md")
    ap.add_argument("--appendix-dir", help="where the appendix files go (default: docs/benchmarks/ beside --output)")
    a = ap.parse_args()
    run = Run(a.bench)
    meta, records = run.meta, run.records
    if not run.all_records:
        sys.exit(f"make_benchmarks_md.py: no records in {a.bench}")
    micro_ctx = micro_table.load(a.micro)[0] if a.micro else None
    out_dir = os.path.dirname(os.path.abspath(a.output))
    lines = ["# spanshade benchmarks", "",
             "Generated by `tools/report/make_benchmarks_md.py` from the JSON written by `spanshade bench` and "
             "`spanshade_bench_micro` (run `./scripts/report.sh --full` to regenerate). Do not edit by hand: every figure "
             "is computed from those files. The machine is a shared 2-core VM, so timings carry noise; the ranges "
             "show how much.", ""]
    appendix_dir = a.appendix_dir or os.path.join(out_dir, "docs", "benchmarks")
    appendix_list, link = write_appendices(a, run, appendix_dir, out_dir)
    lines += summary_section.section(records)
    lines += section_plots(os.path.abspath(a.images), out_dir)
    lines += section_verdict(records)
    lines += section_goal(records)
    lines += frame_section.section(records, a.llvmpipe, meta.get("default_isa"), link.get("frames.md"))
    lines += hires_section.section(a.hires, link.get("high-resolution.md"))
    lines += pointlight_section.section(run.all_records, link.get("point-lights.md"))
    lines += section_directions_link(link["directions.md"])
    hosts = hosts_section.section(run.host_records, link.get("hooks.md"))
    if hosts and a.single:
        hosts[2] = hosts[2] + single_section.summary(a.single)
    lines += hosts
    lines += isa_loop_section.section(a.isa_loops, a.isa_loops_skipped, link.get("arm.md"))
    lines += lean_section.section(a.lean, link.get("lean.md"))
    lines += outputs_section.section(a.outputs, link.get("outputs.md"))
    lines += section_method(meta, records)
    lines += appendix_list
    lines += section_machine(meta, micro_ctx, a.command)
    with open(a.output, "w") as f:
        f.write("\n".join(lines).rstrip() + "\n")
    print(a.output)


if __name__ == "__main__":
    main()
