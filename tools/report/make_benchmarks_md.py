#!/usr/bin/python3
"""Writes BENCHMARKS.md from `spanshade bench --json` output and spanshade_bench_micro JSON output.

  make_benchmarks_md.py --bench BENCH.json [--micro MICRO.json] [--stability STABILITY.json]
                        [--images docs/images] [--command "CMD"]... [-o BENCHMARKS.md]

Every number in the document is computed here from the two JSON files (or copied from their metadata);
the only constants are the paper's claim (20-30 %, 300-1500 triangles) and the thresholds used to
classify it, which are stated where they are used.
"""
import argparse
import math
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_data as bd  # noqa: E402
import micro_table  # noqa: E402
import stability_section  # noqa: E402

# The paper (seed/paper.txt, conclusions): "for objects of medium detail, 300-1500 triangles, performance
# rises by 20-30 % on average". Read as a speedup factor of at least 1.20 against per-pixel normalisation.
CLAIM_TRIANGLES = (300, 1500)
CLAIM_LOW, CLAIM_HIGH = 1.20, 1.30
PRIMARY_TOLERANCE = 0.5  # LSB, the library default; the other tolerances are listed in the per-method table


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def fx(x):
    return "n/a" if x is None else f"{x:.2f}x"


def claim_meshes(records):
    lo, hi = CLAIM_TRIANGLES
    return sorted({(r["mesh"], r["triangles"]) for r in records if lo <= r["triangles"] <= hi},
                  key=lambda m: (m[1], m[0]))


def adaptive_at(records, kind, tol):
    return [r for r in records if r.get("kind") == kind and r["method"] == "adaptive" and r["tolerance_lsb"] == tol]


def isas_in(records):
    present = {r["isa"] for r in records}
    return [i for i in bd.ISA_ORDER if i in present]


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
        lines.append(f"| command | `{c}` |")
    lines.append("")
    return lines


def section_method(meta, records):
    shade = bd.shade_records(records)
    cases = {(r["mesh"], r["view"], r["material"], r["width"], r["height"]) for r in shade}
    return [
        "## How it was measured", "",
        f"- Meshes: {', '.join(meta.get('meshes', []))}; views {meta.get('views')}; sizes {', '.join(meta.get('sizes', []))}; "
        f"materials diffuse (ambient 0.1, diffuse 0.9) and specular (diffuse 0.6, specular 0.3, n = 32): "
        f"{len(cases)} captured frames. ISAs: {', '.join(meta.get('isas', []))}. "
        f"`adaptive` tolerances: {', '.join(f'{t:g}' for t in meta.get('tolerances_lsb', []))} LSB.",
        "- Each frame is rasterized once; its depth-visible runs are shaded with `shade_spans()`, one batch per row. "
        "Before timing, every configuration's float intensity is compared per pixel with float64 standard Phong "
        "(and slerp for angular, bisection, adaptive): max and 99.9th percentile, in LSB = 1/255.",
        f"- Timing: the process is pinned to one CPU; each round times every method x ISA x tolerance once, in a "
        f"shuffled order, after one untimed warm-up round; {meta.get('rounds')} rounds for shading, "
        f"{meta.get('frame_rounds')} for the whole frame (capture_frame + shade_frame; exact-naive, exact and "
        f"adaptive at {PRIMARY_TOLERANCE:g} LSB). Reported: median, min and max ns per shaded pixel.",
        "- Every speedup is a ratio of medians from the same rounds of the same frame, against `exact` (or "
        "`exact-naive`) at the same ISA. Aggregates over frames are geometric means of those per-frame ratios.",
        "",
    ]


def ratio_stats(recs, field):
    vals = [r[field] for r in recs if r.get(field) is not None]
    if not vals:
        return None, None, None, 0
    return bd.geomean(vals), min(vals), max(vals), len(vals)


def section_claim_meshes(records):
    meshes = claim_meshes(records)
    isas = isas_in(records)
    lo, hi = CLAIM_TRIANGLES
    lines = [f"## `adaptive` ({PRIMARY_TOLERANCE:g} LSB) against `exact-naive` and `exact`, {lo}-{hi}-triangle meshes", ""]
    if not meshes:
        return lines + [f"No mesh in this run has {lo}-{hi} triangles.", ""]
    for kind, title in (("shade", "Shading the captured frame's visible runs"),
                        ("frame", "Whole frame: raster + shade")):
        recs = adaptive_at(records, kind, PRIMARY_TOLERANCE)
        if not recs:
            continue
        lines.append(f"**{title}** (speedup vs exact-naive / vs exact, geometric mean over views and sizes)\n")
        lines.append("| mesh | triangles | material | mean run px | " + " | ".join(isas) + " |")
        lines.append("|---|---|---|---|" + "---|" * len(isas))
        for mesh, tris in meshes:
            for mat in bd.MATERIALS:
                cells = []
                sub = [r for r in recs if r["mesh"] == mesh and r["material"] == mat]
                if not sub:
                    continue
                mean_px = sum(r["pixels"] for r in sub) / max(1, sum(r["spans"] for r in sub))
                for isa in isas:
                    s = [r for r in sub if r["isa"] == isa]
                    n, _, _, _ = ratio_stats(s, "speedup_vs_exact_naive")
                    e, _, _, _ = ratio_stats(s, "speedup_vs_exact")
                    cells.append(f"{fx(n)} / {fx(e)}")
                lines.append(f"| {mesh} | {tris} | {mat} | {mean_px:.1f} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def section_verdict(records):
    lo, hi = CLAIM_TRIANGLES
    meshes = {m for m, _ in claim_meshes(records)}
    isas = isas_in(records)
    lines = ["## Verdict on the paper's 20-30 % claim", "",
             f"The paper reports that adaptive normalization speeds up shading of {lo}-{hi}-triangle objects by 20-30 % "
             "on average, without method, platform or data. Read as a speedup factor of at least "
             f"{CLAIM_LOW:.2f} against per-pixel normalisation, it is checked below on every frame of the "
             f"{len(meshes)} mesh(es) in that range ({', '.join(sorted(meshes)) or 'none'}), per ISA and material, "
             f"for `adaptive` at {PRIMARY_TOLERANCE:g} LSB. The paper's baseline is `exact-naive` (sqrt and three "
             "divisions per pixel); `exact` is the strongest exact kernel. Geometric mean [min-max] over the frames; "
             f"a cell reads **holds** when the mean is >= {CLAIM_LOW:.2f}, *faster* when in [1, {CLAIM_LOW:.2f}), "
             "and **no** when adaptive is slower. Everything in this section is computed from the bench JSON.", ""]
    if not meshes:
        return lines + ["No mesh in that range was benchmarked, so the claim is not checked.", ""]
    verdicts = defaultdict(list)
    for kind, title in (("shade", "shading only"), ("frame", "whole frame (raster + shade)")):
        recs = [r for r in adaptive_at(records, kind, PRIMARY_TOLERANCE) if r["mesh"] in meshes]
        if not recs:
            continue
        for field, base in (("speedup_vs_exact_naive", "exact-naive"), ("speedup_vs_exact", "exact")):
            lines.append(f"**{title}, against `{base}`**\n")
            lines.append("| material | " + " | ".join(isas) + " |")
            lines.append("|---|" + "---|" * len(isas))
            for mat in bd.MATERIALS:
                cells = []
                for isa in isas:
                    g, mn, mx, n = ratio_stats([r for r in recs if r["material"] == mat and r["isa"] == isa], field)
                    if g is None:
                        cells.append("n/a")
                        continue
                    word = "**holds**" if g >= CLAIM_LOW else ("*faster*" if g >= 1.0 else "**no**")
                    verdicts[(kind, base, word)].append(f"{isa}/{mat}")
                    cells.append(f"{word} {g:.2f}x [{mn:.2f}-{mx:.2f}] (n={n})")
                lines.append(f"| {mat} | " + " | ".join(cells) + " |")
            lines.append("")
    lines.append("In short (computed from the tables above):\n")
    for kind, title in (("shade", "Shading only"), ("frame", "Whole frame")):
        for base in ("exact-naive", "exact"):
            held = verdicts.get((kind, base, "**holds**"), [])
            faster = verdicts.get((kind, base, "*faster*"), [])
            slower = verdicts.get((kind, base, "**no**"), [])
            if not (held or faster or slower):
                continue
            lines.append(f"- {title}, against `{base}`: the claim holds for "
                         f"{', '.join(held) if held else 'no ISA/material'}; adaptive is faster but by less than "
                         f"{(CLAIM_LOW - 1) * 100:.0f} % for {', '.join(faster) if faster else 'none'}; "
                         f"it is slower for {', '.join(slower) if slower else 'none'}.")
    shade = [r for r in bd.shade_records(records) if r["mesh"] in meshes]
    if shade:
        lines.append(f"- Mean visible run length on these frames: "
                     f"{sum(r['pixels'] for r in shade) / sum(r['spans'] for r in shade):.1f} px "
                     f"(MATH.md section 5 puts adaptive's SIMD break-even at tens of pixels per segment).")
    lines.append("")
    return lines


# The project's goal for `adaptive` (issue "Make the paper's idea pay on SIMD"), checked from the same records.
GOAL_VS_EXACT, GOAL_VS_NAIVE, GOAL_FLOOR_RATIO = 1.3, 2.0, 1.3


def section_goal(records):
    lo, hi = CLAIM_TRIANGLES
    meshes = {m for m, _ in claim_meshes(records)}
    isas = isas_in(records)
    lines = [f"## The SIMD goal: `adaptive` >= {GOAL_VS_EXACT}x `exact`, >= {GOAL_VS_NAIVE}x `exact-naive`, "
             f"within {GOAL_FLOOR_RATIO}x of `floor`, error <= tolerance", "",
             f"Shading only, {lo}-{hi}-triangle meshes, `adaptive` at {PRIMARY_TOLERANCE:g} LSB, geometric mean over "
             "every frame. `floor` is the same kernel with no normalization at all: its speedup over `exact` is the "
             "room any normalizing method has. Computed from the bench JSON. The directions tried for `adaptive`, "
             "with their measured effects, are in [docs/EXPERIMENTS.md](docs/EXPERIMENTS.md).", ""]
    shade = [r for r in bd.shade_records(records) if r["mesh"] in meshes]
    if not shade:
        return lines + ["No mesh in that range was benchmarked.", ""]
    lines.append("| material | isa | adaptive vs exact | adaptive vs exact-naive | floor vs exact (the room) | "
                 "adaptive time / floor time | adaptive max err LSB | goal |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for mat in bd.MATERIALS:
        for isa in isas:
            sub = [r for r in shade if r["material"] == mat and r["isa"] == isa]
            ad = [r for r in sub if r["method"] == "adaptive" and r["tolerance_lsb"] == PRIMARY_TOLERANCE]
            fl = [r for r in sub if r["method"] == "floor"]
            if not ad or not fl:
                continue
            ve, _, _, _ = ratio_stats(ad, "speedup_vs_exact")
            vn, _, _, _ = ratio_stats(ad, "speedup_vs_exact_naive")
            fe, _, _, _ = ratio_stats(fl, "speedup_vs_exact")
            err = max(r["max_err_lsb"] for r in ad)
            to_floor = fe / ve if ve and fe else None
            ok = (ve is not None and ve >= GOAL_VS_EXACT and vn is not None and vn >= GOAL_VS_NAIVE and
                  to_floor is not None and to_floor <= GOAL_FLOOR_RATIO and err <= PRIMARY_TOLERANCE)
            lines.append(f"| {mat} | {isa} | {fx(ve)} | {fx(vn)} | {fx(fe)} | {fx(to_floor)} | {fmt(err)} | "
                         f"{'**met**' if ok else 'not met'} |")
    lines.append("")
    floors = [r["speedup_vs_exact"] for r in shade if r["method"] == "floor" and r.get("speedup_vs_exact")]
    if floors:
        lines.append(f"Over these frames `floor` is {min(floors):.2f}-{max(floors):.2f}x faster than `exact` "
                     f"(geometric mean {bd.geomean(floors):.2f}x): where that is below {GOAL_VS_EXACT}x, no method "
                     "that still normalizes anything can reach the goal against the strongest exact kernel, because "
                     "the per-span work and the output packing they share cost more than the normalization itself.")
        lines.append("")
    return lines


def section_all_methods(records):
    isas = isas_in(records)
    lines = ["## All methods, all frames", "",
             "Per material: ns/pixel over all frames (total time / total pixels, from the medians) and the geometric "
             "mean speedup against `exact` at the same ISA; errors are the largest over all frames and ISAs "
             "(99.9th percentile: the largest per-frame value).", ""]
    for mat in bd.MATERIALS:
        summary = bd.per_method_summary(records, mat)
        if not summary:
            continue
        speed = defaultdict(list)
        for r in bd.shade_records(records):
            if r["material"] == mat:
                speed[(bd.method_label(r), r["isa"])].append(r["speedup_vs_exact"])
        labels = sorted({k[0] for k in summary}, key=bd.sort_key_label)
        lines.append(f"**{mat}**\n")
        lines.append("| method | " + " | ".join(f"{i} ns/px (vs exact)" for i in isas) +
                     " | max err LSB | p99.9 err LSB | max err vs slerp |")
        lines.append("|---|" + "---|" * (len(isas) + 3))
        for lab in labels:
            cells = []
            errs, p999, slerp = [], [], []
            for isa in isas:
                s = summary.get((lab, isa))
                if s is None:
                    cells.append("")
                    continue
                cells.append(f"{fmt(s['ns'])} ({fx(bd.geomean(speed[(lab, isa)]))})")
                errs.append(s["max_err"])
                p999.append(s["p999"])
                if s["max_err_slerp"] is not None:
                    slerp.append(s["max_err_slerp"])
            lines.append(f"| {lab} | " + " | ".join(cells) +
                         f" | {fmt(max(errs))} | {fmt(max(p999))} | {fmt(max(slerp)) if slerp else ''} |")
        lines.append("")
    bad = [r for r in bd.shade_records(records) if not r.get("within_contract", True)]
    if bad:
        worst = defaultdict(float)
        for r in bad:
            worst[(bd.method_label(r), r["isa"], r["material"])] = max(worst[(bd.method_label(r), r["isa"], r["material"])],
                                                                      r["max_err_lsb"])
        lines.append("Outside the header's error bound (2e-6 = 5.1e-4 LSB for the exact family, the tolerance for "
                     f"adaptive) on {len(bad)} frame(s): " +
                     "; ".join(f"{k[0]}/{k[1]}/{k[2]} up to {v:.3g} LSB" for k, v in sorted(worst.items())) + ".")
        lines.append("")
    return lines


def section_plots(images_dir, out_dir):
    lines = ["## Error against time", "",
             "One point per method x tolerance x ISA (x: ns/pixel over all frames of the material; y: the largest error "
             "against float64 Phong, log scale); the grey line is the Pareto front.", ""]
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
            micro_table.speed_tables(results), "### Cycles per pixel of `exact` against the operation-count floor", "",
            micro_table.cycles_table(ctx, results)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", required=True)
    ap.add_argument("--micro")
    ap.add_argument("--stability", help="`spanshade stability --json` output: adds the Stability section")
    ap.add_argument("--images", default="docs/images")
    ap.add_argument("--command", action="append", default=[])
    ap.add_argument("-o", "--output", default="BENCHMARKS.md")
    a = ap.parse_args()
    meta, records = bd.load(a.bench)
    if not records:
        sys.exit(f"make_benchmarks_md.py: no records in {a.bench}")
    micro_ctx = micro_table.load(a.micro)[0] if a.micro else None
    out_dir = os.path.dirname(os.path.abspath(a.output))
    lines = ["# spanshade benchmarks", "",
             "Generated by `tools/report/make_benchmarks_md.py` from the JSON written by `spanshade bench` and "
             "`spanshade_bench_micro` (run `./scripts/report.sh` to regenerate). Do not edit by hand: every figure "
             "is computed from those files. The machine is a shared 2-core VM, so timings carry noise; the ranges "
             "show how much.", ""]
    lines += section_machine(meta, micro_ctx, a.command)
    lines += section_verdict(records)
    lines += section_claim_meshes(records)
    lines += section_goal(records)
    lines += section_all_methods(records)
    lines += section_plots(os.path.abspath(a.images), out_dir)
    lines += section_micro(a.micro)
    if a.stability:
        lines += stability_section.section(a.stability)
    lines += section_method(meta, records)
    with open(a.output, "w") as f:
        f.write("\n".join(lines).rstrip() + "\n")
    print(a.output)


if __name__ == "__main__":
    main()
