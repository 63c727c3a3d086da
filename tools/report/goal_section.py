"""The "SIMD goal" section of BENCHMARKS.md: `adaptive` against the project's targets, per material x ISA.

From `spanshade bench --json` records of the claim's meshes. `adaptive` and `floor` are shown through their
faster entry point per frame (shade_spans() or shade_triangle(), whichever was faster there) and `adaptive`
through each entry separately; the exact baseline is every record's own speedup_vs_exact, which the bench
takes against the faster of exact's two entries on the same frame.
"""
import bench_data as bd
from claim_sections import CLAIM_TRIANGLES, PRIMARY_TOLERANCE, adaptive_name, claim_meshes
from md_format import fmt, fx

# The project's goal for `adaptive`: make the paper's idea pay on SIMD.
GOAL_VS_EXACT, GOAL_VS_NAIVE, GOAL_FLOOR_RATIO = 1.3, 2.0, 1.3


def _by_frame(recs):
    return {bd.frame_key(r): r for r in recs}


def exact_entry_counts(records):
    """Per ISA, (frames where exact through shade_triangle() was faster than through shade_spans(), frames
    with both), over the "shade" records given."""
    pairs = {}
    for r in records:
        if r.get("kind", "shade") == "shade" and r["method"] == "exact":
            pairs.setdefault(bd.frame_key(r), {})[bd.entry_of(r)] = r["ns_per_pixel_median"]
    counts = {}
    for k, p in pairs.items():
        if "spans" in p and "triangles" in p:
            won, n = counts.get(k[-1], (0, 0))
            counts[k[-1]] = (won + (p["triangles"] < p["spans"]), n + 1)
    return counts


def exact_entry_sentence(records):
    counts = exact_entry_counts(records)
    if not counts:
        return "Every frame had `exact` through `shade_spans()` only, so that is the baseline throughout."
    won = sum(c[0] for c in counts.values())
    n = sum(c[1] for c in counts.values())
    per_isa = ", ".join(f"{isa} {counts[isa][0]}/{counts[isa][1]}" for isa in bd.ISA_ORDER if isa in counts)
    return (f"The `exact` baseline came from `shade_triangle()` on {won} of {n} frames (the triangles entry was "
            f"faster there) and from `shade_spans()` on the other {n - won} (per ISA, triangles faster: {per_isa}).")


def goal_row(sub):
    """The goal figures for one material x ISA from its shade records; None when adaptive or floor is absent."""
    ad = [r for r in sub if r["method"] == "adaptive" and r["tolerance_lsb"] == PRIMARY_TOLERANCE]
    fl = [r for r in sub if r["method"] == "floor"]
    if not ad or not fl:
        return None
    ad_best, fl_best = _by_frame(bd.faster_entry(ad)), _by_frame(bd.faster_entry(fl))
    # adaptive's best time over floor's best time, per frame (the exact baseline cancels).
    to_floor = bd.geomean([fl_best[k]["speedup_vs_exact"] / a["speedup_vs_exact"]
                           for k, a in ad_best.items() if k in fl_best])
    row = {
        "best": bd.ratio_stats(list(ad_best.values()), "speedup_vs_exact")[0],
        "naive": bd.ratio_stats(list(ad_best.values()), "speedup_vs_exact_naive")[0],
        "room": bd.ratio_stats(list(fl_best.values()), "speedup_vs_exact")[0],
        "to_floor": to_floor,
        "err": max(r["max_err_lsb"] for r in ad),
        "tri_wins": sum(bd.entry_of(r) == "triangles" for r in ad_best.values()),
        "frames": len(ad_best),
    }
    for entry in bd.ENTRIES:
        row[entry] = bd.ratio_stats([r for r in ad if bd.entry_of(r) == entry], "speedup_vs_exact")[0]
    v = row["best"], row["naive"], row["to_floor"]
    row["met"] = (None not in v and v[0] >= GOAL_VS_EXACT and v[1] >= GOAL_VS_NAIVE and v[2] <= GOAL_FLOOR_RATIO
                  and row["err"] <= PRIMARY_TOLERANCE)
    return row


def section_goal(records):
    lo, hi = CLAIM_TRIANGLES
    meshes = {m for m, _ in claim_meshes(records)}
    isas = bd.isas_in(records)
    lines = [f"## The SIMD goal: `adaptive` >= {GOAL_VS_EXACT}x `exact`, >= {GOAL_VS_NAIVE}x `exact-naive`, "
             f"within {GOAL_FLOOR_RATIO}x of `floor`, error <= tolerance", "",
             f"Shading only, {lo}-{hi}-triangle meshes, `adaptive` at {PRIMARY_TOLERANCE:g} LSB, geometric mean over "
             "every frame. \"Faster entry\" takes, per frame, whichever of `shade_spans()` and `shade_triangle()` was "
             "faster for that method; the goal is judged on it. `floor` is the same kernel with no normalization at "
             "all: its speedup over `exact` (through its faster entry) is the room any normalizing method has. The "
             "floor ratio is adaptive's best time over floor's best time per frame; the error is the largest over "
             "every `adaptive` record at this tolerance, both entries. Computed from the bench JSON. The directions "
             "tried for `adaptive`, with their measured effects, are in the section \"Directions tried for "
             "`adaptive`\" below and in [docs/EXPERIMENTS.md](docs/EXPERIMENTS.md).",
             ""]
    shade = [r for r in bd.shade_records(records) if r["mesh"] in meshes]
    if not shade:
        return lines + ["No mesh in that range was benchmarked.", ""]
    lines.append(exact_entry_sentence(shade))
    lines.append("")
    lines.append(f"| material | isa | adaptive vs exact (faster entry) | {adaptive_name('spans')} vs exact | "
                 f"{adaptive_name('triangles')} vs exact | frames where adaptive's triangles entry was faster | "
                 "adaptive vs exact-naive (faster "
                 "entry) | floor vs exact (the room) | adaptive time / floor time | adaptive max err LSB | goal |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for mat in bd.MATERIALS:
        for isa in isas:
            row = goal_row([r for r in shade if r["material"] == mat and r["isa"] == isa])
            if row is None:
                continue
            lines.append(f"| {mat} | {isa} | {fx(row['best'])} | {fx(row['spans'])} | {fx(row['triangles'])} | "
                         f"{row['tri_wins']}/{row['frames']} | {fx(row['naive'])} | {fx(row['room'])} | "
                         f"{fx(row['to_floor'])} | {fmt(row['err'])} | {'**met**' if row['met'] else 'not met'} |")
    lines.append("")
    floors = [r["speedup_vs_exact"] for r in bd.faster_entry([r for r in shade if r["method"] == "floor"])]
    if floors:
        lines.append(f"Over these frames `floor` (faster entry) is {min(floors):.2f}-{max(floors):.2f}x faster than "
                     f"`exact` (geometric mean {bd.geomean(floors):.2f}x): where that is below {GOAL_VS_EXACT}x, no "
                     "method that still normalizes anything can reach the goal against the strongest exact kernel, "
                     "because the per-span work and the output packing they share cost more than the normalization "
                     "itself.")
        lines.append("")
    return lines
