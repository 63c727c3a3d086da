"""adaptive against exact through single shade_span() calls: the table for the per-span hooks appendix.

From spanshade_bench_micro's single/<isa>/<scene>/<material>/len:<n> benchmarks (bench/bench_single.cpp: one
shade_span() call per span, psi 10 deg, packed RGBA, both methods checked against float64 before they are timed).
Each benchmark times a pass of exact and a pass of adaptive back to back, many times, and reports the median of
the per-pair ratios exact / adaptive (above 1: adaptive is faster) with its 10th and 90th percentiles.
"""
import json
import re

from md_format import fmt

NAME_RE = re.compile(r"^single/(?P<isa>[^/]+)/(?P<scene>[^/]+)/(?P<mat>[^/]+)/len:(?P<len>\d+)$")
ISA_ORDER = ["scalar", "sse41", "avx2", "avx512", "neon"]
SCENES = {"dir": "directional light, infinite viewer", "point": "point light, local viewer"}


def load(path):
    """{(isa, scene, material, len): the benchmark's counters, or {"error": msg}}."""
    if not path:
        return {}
    with open(path) as f:
        doc = json.load(f)
    out = {}
    for b in doc.get("benchmarks", []):
        m = NAME_RE.match(b.get("run_name", b["name"]))
        if not m:
            continue
        key = (m["isa"], m["scene"], m["mat"], int(m["len"]))
        if b.get("error_occurred"):
            out[key] = {"error": b.get("error_message", "error")}
        elif "ratio" in b:
            out[key] = b
    return out


def cell_text(c):
    if "error" in c:
        return "error: " + c["error"]
    return f"{fmt(c['ratio'])}x [{fmt(c['ratio_p10'])}-{fmt(c['ratio_p90'])}]"


def lines(path, command=None):
    cells = load(path)
    timed = {k: c for k, c in cells.items() if "ratio" in c}
    if not cells:
        return []
    lengths = sorted({k[3] for k in cells})
    isas = [i for i in ISA_ORDER if any(k[0] == i for k in cells)]
    out = ["### Single shade_span() calls, 1-64 px", "",
           "One `shade_span()` call per span of a synthetic pool (bench/bench_single.cpp: psi 10 deg per span, packed "
           "RGBA, `adaptive` at 0.5 LSB; both methods checked against float64 before they are timed). Each cell "
           "times a pass of `exact` and a pass of `adaptive` over the pool back to back, in alternating order, "
           "hundreds of times: the median of the per-pair ratios time of `exact` / time of `adaptive`, "
           "[10th-90th percentile]. Below 1.0x `adaptive` costs more. Pairs see the same machine load, which "
           "separately timed benchmarks of the two do not on this shared machine."
           + (f" Command: `{command}`." if command else ""), ""]
    out.append("| ISA | scene | material | " + " | ".join(f"len {n}" for n in lengths) + " |")
    out.append("|---|---|---|" + "---|" * len(lengths))
    for isa in isas:
        for scene in SCENES:
            for mat in ("diffuse", "specular"):
                row = [cell_text(cells[(isa, scene, mat, n)]) if (isa, scene, mat, n) in cells else "" for n in lengths]
                if any(row):
                    out.append(f"| {isa} | {scene} | {mat} | " + " | ".join(row) + " |")
    if timed:
        out += ["", summary_sentence(timed).strip(), ""]
    return out


def summary_sentence(timed):
    medians = [c["ratio"] for c in timed.values()]
    short = [c["ratio"] for k, c in timed.items() if k[3] <= 16]
    return (f" Single `shade_span()` calls of 1-{max(k[3] for k in timed)} px on synthetic spans (exact and adaptive "
            f"timed in pairs): `adaptive` at {fmt(min(medians))}x-{fmt(max(medians))}x `exact` over every ISA, "
            f"scene, material and length ({fmt(min(short))}x-{fmt(max(short))}x at 1-16 px).")


def summary(path):
    """One sentence for the main file's hooks section, or ''."""
    timed = {k: c for k, c in load(path).items() if "ratio" in c}
    return summary_sentence(timed) if timed else ""
