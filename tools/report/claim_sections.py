"""BENCHMARKS.md sections on the paper's claim: the verdict, and `adaptive` per mesh in the claim's range.

Both are computed from `spanshade bench --json` records, per entry point (`adaptive`: shade_spans(), one
batch per row; `adaptive (triangles)`: shade_triangle()). The baselines are each record's own
speedup_vs_exact / speedup_vs_exact_naive, which the bench takes against the faster entry of exact /
exact-naive on the same frame.
"""
from collections import defaultdict

import bench_data as bd
from md_format import fx

# The paper (seed/paper.txt, conclusions): "for objects of medium detail, 300-1500 triangles, performance
# rises by 20-30 % on average". Read as a speedup factor of at least 1.20 against per-pixel normalisation.
CLAIM_TRIANGLES = (300, 1500)
CLAIM_LOW, CLAIM_HIGH = 1.20, 1.30
PRIMARY_TOLERANCE = 0.5  # LSB, the library default; the other tolerances are listed in the per-method table


def claim_meshes(records):
    lo, hi = CLAIM_TRIANGLES
    return sorted({(r["mesh"], r["triangles"]) for r in records if lo <= r["triangles"] <= hi},
                  key=lambda m: (m[1], m[0]))


def adaptive_at(records, kind, tol, entry=None):
    """adaptive records at one tolerance and kind, through one entry (None: both); whole frames single-threaded
    only (the section "Whole frames" has the thread scaling)."""
    return [r for r in records if r.get("kind", "shade") == kind and r["method"] == "adaptive"
            and r["tolerance_lsb"] == tol and (entry is None or bd.entry_of(r) == entry) and r.get("threads", 1) == 1]


def adaptive_name(entry):
    return bd.entry_label("adaptive", entry)


def section_claim_meshes(records):
    meshes = claim_meshes(records)
    isas = bd.isas_in(records)
    lo, hi = CLAIM_TRIANGLES
    lines = [f"## `adaptive` ({PRIMARY_TOLERANCE:g} LSB) against `exact-naive` and `exact`, {lo}-{hi}-triangle meshes", ""]
    if not meshes:
        return lines + [f"No mesh in this run has {lo}-{hi} triangles.", ""]
    for kind, title in (("shade", "Shading the captured frame's visible runs"),
                        ("frame", "Whole frame: raster + shade")):
        recs = adaptive_at(records, kind, PRIMARY_TOLERANCE)
        if not recs:
            continue
        entries = bd.entries_in(recs)
        lines.append(f"**{title}** (speedup vs exact-naive / vs exact, geometric mean over views and sizes; each "
                     "baseline through its faster entry on the frame)\n")
        lines.append("| mesh | triangles | material | mean run px | method | " + " | ".join(isas) + " |")
        lines.append("|---|---|---|---|---|" + "---|" * len(isas))
        for mesh, tris in meshes:
            for mat in bd.MATERIALS:
                for entry in entries:
                    sub = [r for r in recs if r["mesh"] == mesh and r["material"] == mat and bd.entry_of(r) == entry]
                    if not sub:
                        continue
                    mean_px = sum(r["pixels"] for r in sub) / max(1, sum(r["spans"] for r in sub))
                    cells = []
                    for isa in isas:
                        s = [r for r in sub if r["isa"] == isa]
                        n, _, _, _ = bd.ratio_stats(s, "speedup_vs_exact_naive")
                        e, _, _, _ = bd.ratio_stats(s, "speedup_vs_exact")
                        cells.append(f"{fx(n)} / {fx(e)}")
                    lines.append(f"| {mesh} | {tris} | {mat} | {mean_px:.1f} | {adaptive_name(entry)} | " +
                                 " | ".join(cells) + " |")
        lines.append("")
    return lines


def _verdict_word(g):
    return "**holds**" if g >= CLAIM_LOW else ("*faster*" if g >= 1.0 else "**no**")


def section_verdict(records):
    lo, hi = CLAIM_TRIANGLES
    meshes = {m for m, _ in claim_meshes(records)}
    isas = bd.isas_in(records)
    lines = ["## Verdict on the paper's 20-30 % claim", "",
             f"The paper reports that adaptive normalization speeds up shading of {lo}-{hi}-triangle objects by 20-30 % "
             "on average, without method, platform or data. Read as a speedup factor of at least "
             f"{CLAIM_LOW:.2f} against per-pixel normalisation, it is checked below on every frame of the "
             f"{len(meshes)} mesh(es) in that range ({', '.join(sorted(meshes)) or 'none'}), per ISA and material, "
             f"for `adaptive` at {PRIMARY_TOLERANCE:g} LSB through each entry point: `adaptive` is `shade_spans()` "
             "(one batch per row), `adaptive (triangles)` is `shade_triangle()` (the same runs grouped by triangle; "
             "the whole frame, on one thread, goes through `shade_triangle()` as the rasterizer does). The paper's baseline is "
             "`exact-naive` (sqrt and three divisions per pixel); `exact` is the strongest exact kernel; each is "
             "taken through whichever of its own two entries was faster on the frame. Geometric mean [min-max] over "
             f"the frames; a cell reads **holds** when the mean is >= {CLAIM_LOW:.2f}, *faster* when in "
             f"[1, {CLAIM_LOW:.2f}), and **no** when adaptive is slower. Everything in this section is computed from "
             "the bench JSON.", ""]
    if not meshes:
        return lines + ["No mesh in that range was benchmarked, so the claim is not checked.", ""]
    verdicts = defaultdict(list)
    for kind, title in (("shade", "shading only"), ("frame", "whole frame (raster + shade)")):
        recs = [r for r in adaptive_at(records, kind, PRIMARY_TOLERANCE) if r["mesh"] in meshes]
        if not recs:
            continue
        entries = bd.entries_in(recs)
        for field, base in (("speedup_vs_exact_naive", "exact-naive"), ("speedup_vs_exact", "exact")):
            lines.append(f"**{title}, against `{base}`**\n")
            lines.append("| material | method | " + " | ".join(isas) + " |")
            lines.append("|---|---|" + "---|" * len(isas))
            for mat in bd.MATERIALS:
                for entry in entries:
                    cells = []
                    for isa in isas:
                        g, mn, mx, n = bd.ratio_stats([r for r in recs if r["material"] == mat and r["isa"] == isa
                                                       and bd.entry_of(r) == entry], field)
                        if g is None:
                            cells.append("n/a")
                            continue
                        word = _verdict_word(g)
                        verdicts[(kind, base, word)].append(bd.entry_label(f"{isa}/{mat}", entry))
                        cells.append(f"{word} {g:.2f}x [{mn:.2f}-{mx:.2f}] (n={n})")
                    lines.append(f"| {mat} | {adaptive_name(entry)} | " + " | ".join(cells) + " |")
            lines.append("")
    lines.append("In short (computed from the tables above; \"(triangles)\" marks `adaptive` through "
                 "`shade_triangle()`):\n")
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
                     f"(docs/MATH.md §8 puts adaptive's SIMD break-even at tens of pixels per segment).")
    lines.append("")
    return lines
