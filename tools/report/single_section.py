"""adaptive against exact through single shade_span() calls: the table for the per-span hooks appendix.

From spanshade_bench_micro's single/<isa>/<scene>/<material>/<method>/len:<n> benchmarks (bench/bench_single.cpp:
one shade_span() call per span, psi 10 deg, packed RGBA, each checked against float64 before it is timed), run with
repetitions and random interleaving: per ISA, scene, material and length, exact's median ns per pixel over
adaptive's (above 1: adaptive is faster).
"""
import json
import re

from md_format import fmt

NAME_RE = re.compile(r"^single/(?P<isa>[^/]+)/(?P<scene>[^/]+)/(?P<mat>[^/]+)/(?P<method>[^/]+)/len:(?P<len>\d+)$")
ISA_ORDER = ["scalar", "sse41", "avx2", "avx512", "neon"]
SCENES = {"dir": "directional light, infinite viewer", "point": "point light, local viewer"}


def load(path):
    """{(isa, scene, material, method, len): {"ns": median, "min": .., "max": .., "error": msg}}."""
    if not path:
        return {}
    with open(path) as f:
        doc = json.load(f)
    out = {}
    for b in doc.get("benchmarks", []):
        m = NAME_RE.match(b.get("run_name", b["name"]))
        if not m:
            continue
        cell = out.setdefault((m["isa"], m["scene"], m["mat"], m["method"], int(m["len"])), {})
        if b.get("error_occurred"):
            cell["error"] = b.get("error_message", "error")
            continue
        agg = b.get("aggregate_name", "")
        if agg in ("median", "min", "max") or not agg:
            cell["ns" if agg in ("median", "") else agg] = b["ns_per_pixel"]
    return out


def ratios(cells, stat="ns"):
    """{(isa, scene, material, len): exact / adaptive} over the cells with both statistics (ns: the medians;
    min: the fastest repetitions, the steadier figure on a loaded machine)."""
    out = {}
    for (isa, scene, mat, method, n), c in cells.items():
        if method != "adaptive" or stat not in c:
            continue
        e = cells.get((isa, scene, mat, "exact", n), {})
        if stat in e:
            out[(isa, scene, mat, n)] = e[stat] / c[stat]
    return out


def lines(path, command=None):
    cells = load(path)
    r, fast = ratios(cells), ratios(cells, "min")
    if not r:
        return []
    lengths = sorted({k[3] for k in r})
    isas = [i for i in ISA_ORDER if any(k[0] == i for k in r)]
    out = ["### Single shade_span() calls, 1-64 px", "",
           "One `shade_span()` call per span of a synthetic pool (bench/bench_single.cpp: psi 10 deg per span, packed "
           "RGBA, `adaptive` at 0.5 LSB, each checked against float64 before it is timed): time of `exact` / time of "
           "`adaptive`, medians of interleaved repetitions, and in brackets the same from the fastest repetition "
           "of each (the steadier figure when the machine is loaded). Below 1.0x `adaptive` costs more."
           + (f" Command: `{command}`." if command else ""), ""]
    out.append("| ISA | scene | material | " + " | ".join(f"len {n}" for n in lengths) + " |")
    out.append("|---|---|---|" + "---|" * len(lengths))
    for isa in isas:
        for scene in SCENES:
            for mat in ("diffuse", "specular"):
                row = []
                for n in lengths:
                    k = (isa, scene, mat, n)
                    row.append((fmt(r[k]) + "x" + (f" ({fmt(fast[k])}x)" if k in fast else "")) if k in r else "")
                if any(row):
                    out.append(f"| {isa} | {scene} | {mat} | " + " | ".join(row) + " |")
    vals, fastest = list(r.values()), list(fast.values())
    out += ["", f"Over every cell: medians {fmt(min(vals))}x-{fmt(max(vals))}x"
            + (f", fastest repetitions {fmt(min(fastest))}x-{fmt(max(fastest))}x" if fastest else "") + ".", ""]
    return out


def summary(path):
    """One sentence for the main file's hooks section, or ''."""
    cells = load(path)
    r, fast = ratios(cells), ratios(cells, "min")
    if not r:
        return ""
    vals = list(r.values())
    tail = f" ({fmt(min(fast.values()))}x-{fmt(max(fast.values()))}x from the fastest repetitions)" if fast else ""
    return (f" Single `shade_span()` calls of 1-{max(k[3] for k in r)} px on synthetic spans: `adaptive` at "
            f"{fmt(min(vals))}x-{fmt(max(vals))}x `exact`{tail}.")
