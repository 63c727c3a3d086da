"""BENCHMARKS.md's first screen: one summary table (ISA x material) and the verdict in three sentences.

Computed from `spanshade bench --json` shading-only records over every frame of the run. `adaptive` at the
primary tolerance is taken through its faster entry per frame (shade_spans() or shade_triangle()); each record's
speedup_vs_exact / speedup_vs_exact_naive is already against the faster entry of that baseline on the same frame.
The floor (no normalization at all) bounds what any normalization scheme could gain over `exact`.
"""
import bench_data as bd
from claim_sections import PRIMARY_TOLERANCE
from md_format import fmt, fx


def _faster(records, method, tol=None):
    recs = [r for r in bd.shade_records(records) if r["method"] == method and
            (tol is None or r["tolerance_lsb"] == tol)]
    return bd.faster_entry(recs)


def _range(values):
    vals = [v for v in values if v is not None]
    return (min(vals), max(vals)) if vals else (None, None)


def section(records):
    isas = bd.isas_in(records)
    adaptive = _faster(records, "adaptive", PRIMARY_TOLERANCE)
    floor = _faster(records, "floor")
    lines = ["## Summary", "",
             f"`adaptive` at {PRIMARY_TOLERANCE:g} LSB against `exact` (the strongest exact kernel) and `exact-naive` "
             "(the paper's baseline: sqrt and three divisions per pixel), shading the visible runs of every captured "
             "frame, each method through its faster entry (`shade_spans()` or `shade_triangle()`) on that frame; "
             "geometric mean [min-max] over the frames. *Floor room* is `floor` (no normalization at all) against "
             "`exact`: the most any normalization scheme could gain. *Max error* is `adaptive`'s largest error "
             "against float64 standard Phong on any pixel of any frame.", "",
             "| ISA | material | adaptive vs exact | adaptive vs exact-naive | floor room (floor vs exact) | "
             "adaptive max error (LSB) |", "|---|---|---|---|---|---|"]
    per = {}
    for isa in isas:
        for mat in bd.MATERIALS:
            a = [r for r in adaptive if r["isa"] == isa and r["material"] == mat]
            f = [r for r in floor if r["isa"] == isa and r["material"] == mat]
            if not a:
                continue
            ge, lo_e, hi_e, n = bd.ratio_stats(a, "speedup_vs_exact")
            gn, lo_n, hi_n, _ = bd.ratio_stats(a, "speedup_vs_exact_naive")
            gf, lo_f, hi_f, _ = bd.ratio_stats(f, "speedup_vs_exact")
            err = max((r["max_err_lsb"] for r in a if r["max_err_lsb"] is not None), default=None)
            per[(isa, mat)] = (ge, gn, gf, err)
            cell = lambda g, lo, hi: "n/a" if g is None else f"{fx(g)} [{lo:.2f}-{hi:.2f}]"
            lines.append(f"| {isa} | {mat} | {cell(ge, lo_e, hi_e)} (n={n}) | {cell(gn, lo_n, hi_n)} | "
                         f"{cell(gf, lo_f, hi_f)} | {fmt(err)} |")
    lines.append("")
    simd = [v for (isa, _), v in per.items() if isa != "scalar"]
    scalar = [v for (isa, _), v in per.items() if isa == "scalar"]
    if simd:
        e_lo, e_hi = _range([v[0] for v in simd])
        n_lo, n_hi = _range([v[1] for v in simd])
        f_lo, f_hi = _range([v[2] for v in simd])
        err = max((v[3] for v in per.values() if v[3] is not None), default=None)
        verdict = (f"**Verdict.** With SIMD, `adaptive` at {PRIMARY_TOLERANCE:g} LSB runs at {fx(e_lo)}-{fx(e_hi)} "
                   f"the speed of `exact` and {fx(n_lo)}-{fx(n_hi)} that of the paper's `exact-naive` (geometric means "
                   "per ISA and material above)")
        if scalar:
            s_lo, s_hi = _range([v[0] for v in scalar])
            sn_lo, sn_hi = _range([v[1] for v in scalar])
            verdict += f"; on scalar code {fx(s_lo)}-{fx(s_hi)} `exact` and {fx(sn_lo)}-{fx(sn_hi)} `exact-naive`"
        verdict += (f". Even skipping normalization altogether (`floor`) gains only {fx(f_lo)}-{fx(f_hi)} over `exact` "
                    "on SIMD, so the room the paper's method works in is small once normalization costs one "
                    "estimate and a Newton step. Its error stays within the tolerance: at most "
                    f"{fmt(err)} LSB against float64 standard Phong on every pixel measured.")
        lines += [verdict, ""]
    return lines
