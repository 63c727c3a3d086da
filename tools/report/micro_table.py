#!/usr/bin/python3
"""Markdown tables from spanshade_bench_micro --benchmark_format=json output.

  micro_table.py MICRO.json [--material diffuse|specular] [--psi DEG] [-o OUT.md]

Prints, per material and angle psi, a table with rows = method x ISA and columns = span length; each
cell is the median ns/pixel over the repetitions (min-max when there were repetitions) and the speedup
against `exact` at the same ISA, material, length and psi (exact median / method median), all from the
same run. Then the TSC ticks per pixel of the SIMD `exact` kernel against the operation-count floor of
docs/MATH.md §8. Benchmarks that reported an error are shown as "error" with their message below.
"""
import argparse
import json
import re
import sys

NAME_RE = re.compile(r"^span/(?P<method>[^/]+)/(?P<isa>[^/]+)/(?P<material>[^/]+)/len:(?P<len>\d+)/psi:(?P<psi>\d+)$")
METHOD_ORDER = ["exact-naive", "exact", "exact-ieee", "gouraud", "lyon", "angular", "bisection", "adaptive", "floor"]
ISA_ORDER = ["scalar", "sse41", "avx2", "avx512", "neon"]

# The operation-count floor (docs/MATH.md §8, column "exact, dot form", which is what the `exact`
# kernel implements: N.L and N.H linear in t, |P|^2 quadratic, rsqrt + Newton step): operations per pixel
# per SIMD lane. These are model inputs from the spec, not measurements.
EXACT_OPS_PER_PIXEL = {"diffuse": 12, "specular": 21}
# Lanes per vector, and the machine assumption: two FP pipes that each take one 256-bit (or narrower)
# multiply/FMA-class operation per cycle (AMD Zen 4: FP0/FP1; a 512-bit operation occupies both halves,
# so AVX-512 retires 16 lanes per cycle like AVX2). Float lanes per cycle = 2 * min(lanes, 8).
LANES = {"scalar": 1, "sse41": 4, "avx2": 8, "avx512": 16, "neon": 4}


def lanes_per_cycle(isa):
    return 2 * min(LANES[isa], 8)


def load(path):
    """Returns (context, results) with results[(method, isa, material, len, psi)] = dict of
    ns (median), ns_min, ns_max, tsc (median), err, err_slerp, reps, error."""
    with open(path) as f:
        doc = json.load(f)
    groups = {}
    for b in doc.get("benchmarks", []):
        m = NAME_RE.match(b.get("run_name", b["name"]))
        if not m:
            continue
        key = (m["method"], m["isa"], m["material"], int(m["len"]), int(m["psi"]))
        g = groups.setdefault(key, {"iterations": [], "aggregates": {}, "error": None})
        if b.get("error_occurred"):
            g["error"] = b.get("error_message", "error")
        elif b.get("run_type") == "aggregate":
            g["aggregates"][b["aggregate_name"]] = b
        else:
            g["iterations"].append(b)
    results = {}
    for key, g in groups.items():
        r = {"error": g["error"]}
        if g["error"] is None:
            runs = g["iterations"]
            agg = g["aggregates"]
            if "median" in agg:
                r["ns"] = agg["median"]["ns_per_pixel"]
                r["ns_min"] = agg.get("min", agg["median"])["ns_per_pixel"]
                r["ns_max"] = agg.get("max", agg["median"])["ns_per_pixel"]
                r["tsc"] = agg["median"]["tsc_per_pixel"]
                src = agg["median"]
                r["reps"] = agg["median"].get("repetitions", len(runs))
            elif runs:
                vals = sorted(x["ns_per_pixel"] for x in runs)
                tscs = sorted(x["tsc_per_pixel"] for x in runs)
                r["ns"] = median(vals)
                r["ns_min"], r["ns_max"] = vals[0], vals[-1]
                r["tsc"] = median(tscs)
                src = runs[0]
                r["reps"] = len(runs)
            else:
                continue
            r["err"] = src.get("max_err_lsb")
            r["err_slerp"] = src.get("max_err_lsb_slerp")
            r["within_contract"] = src.get("within_contract", 1.0) >= 0.5
        results[key] = r
    return doc.get("context", {}), results


def median(sorted_vals):
    n = len(sorted_vals)
    return sorted_vals[n // 2] if n % 2 else 0.5 * (sorted_vals[n // 2 - 1] + sorted_vals[n // 2])


def fmt_ns(x):
    return f"{x:.3g}" if x < 10 else f"{x:.1f}"


def speed_tables(results, materials=None, psis=None):
    out = []
    errors = []
    keys = results.keys()
    mats = [m for m in ("diffuse", "specular") if any(k[2] == m for k in keys) and (not materials or m in materials)]
    all_psi = sorted({k[4] for k in keys})
    lens = sorted({k[3] for k in keys})
    for mat in mats:
        for psi in all_psi:
            if psis and psi not in psis:
                continue
            rows = [(me, isa) for me in METHOD_ORDER for isa in ISA_ORDER
                    if any((me, isa, mat, n, psi) in results for n in lens)]
            if not rows:
                continue
            with_range = any(results.get((me, isa, mat, n, psi), {}).get("reps", 1) > 1
                             for me, isa in rows for n in lens)
            out.append(f"**{mat}, psi = {psi} deg** (ns/pixel, median{' [min-max]' if with_range else ''}; "
                       "speedup vs `exact` at the same ISA)\n")
            out.append("| method | ISA | " + " | ".join(f"len {n}" for n in lens) + " |")
            out.append("|---|---|" + "---|" * len(lens))
            for me, isa in rows:
                cells = []
                for n in lens:
                    r = results.get((me, isa, mat, n, psi))
                    if r is None:
                        cells.append("")
                        continue
                    if r["error"]:
                        cells.append("error")
                        errors.append(f"span/{me}/{isa}/{mat}/len:{n}/psi:{psi}: {r['error']}")
                        continue
                    base = results.get(("exact", isa, mat, n, psi))
                    speed = f" {base['ns'] / r['ns']:.2f}x" if base and not base["error"] else ""
                    rng = f" [{fmt_ns(r['ns_min'])}-{fmt_ns(r['ns_max'])}]" if r.get("reps", 1) > 1 else ""
                    cells.append(f"{fmt_ns(r['ns'])}{rng}{speed}")
                out.append(f"| {me} | {isa} | " + " | ".join(cells) + " |")
            out.append("")
    outside = sorted(f"span/{k[0]}/{k[1]}/{k[2]}/len:{k[3]}/psi:{k[4]} ({r['err']:.3g} LSB)"
                     for k, r in results.items() if not r["error"] and not r.get("within_contract", True)
                     and (not materials or k[2] in materials) and (not psis or k[4] in psis))
    if outside:
        out.append("Timed, but outside the header's stated bound (2e-6 + 1e-7 n for the exact family at exponent n): "
                   + ", ".join(outside) + ".\n")
    if errors:
        out.append("Benchmarks that reported an error (not timed):\n")
        out.extend(f"- {e}" for e in sorted(set(errors)))
        out.append("")
    return "\n".join(out)


CYCLE_METHODS = ["floor", "exact", "adaptive"]


def cycles_table(context, results):
    tsc_mhz = context.get("spanshade.tsc_mhz_calibrated", "?")
    cpuinfo_mhz = context.get("spanshade.tsc_mhz_cpuinfo", "?")
    lens = sorted({k[3] for k in results})
    out = [f"TSC ticks per pixel of `floor`, `exact` and `adaptive` (rdtsc around the timed loop; TSC rate {tsc_mhz} "
           f"MHz calibrated against CLOCK_MONOTONIC_RAW, /proc/cpuinfo says {cpuinfo_mhz} MHz). The TSC ticks at a "
           "fixed rate; when the core runs faster (boost), core cycles are more than TSC ticks, so the ratio to the "
           "floor below understates the gap. Median over psi values and repetitions.\n",
           "Operation-count floor = docs/MATH.md §8 operations per pixel per lane for the exact dot form "
           f"({EXACT_OPS_PER_PIXEL['diffuse']} diffuse, {EXACT_OPS_PER_PIXEL['specular']} diffuse + specular) / "
           "(2 FP pipes x min(lanes, 8) float lanes per cycle); it leaves out the RGBA8 packing and stores. "
           "`floor` (no normalization) is the measured floor of every method: what `exact` spends above it is "
           "the normalization, what `adaptive` spends above it is its decisions and fits.\n",
           "| ISA | material | method | op-count floor cycles/px | " + " | ".join(f"len {n}" for n in lens) +
           " | best / op-count floor |",
           "|---|---|---|---|" + "---|" * len(lens) + "---|"]
    for isa in ISA_ORDER:
        for mat in ("diffuse", "specular"):
            for method in CYCLE_METHODS:
                per_len = []
                for n in lens:
                    vals = sorted(r["tsc"] for k, r in results.items()
                                  if k[:4] == (method, isa, mat, n) and not r["error"] and "tsc" in r)
                    per_len.append(median(vals) if vals else None)
                if all(v is None for v in per_len):
                    continue
                floor = EXACT_OPS_PER_PIXEL[mat] / lanes_per_cycle(isa)
                best = min(v for v in per_len if v is not None)
                cells = [f"{v:.2f}" if v is not None else "" for v in per_len]
                out.append(f"| {isa} | {mat} | {method} | {floor:.2f} | " + " | ".join(cells) +
                           f" | {best / floor:.1f}x |")
    out.append("")
    return "\n".join(out)


def adaptive_wins(results, threshold=1.3):
    """Markdown lines: the (ISA, material, psi, length) cells where adaptive is >= threshold x exact."""
    wins = []
    for (me, isa, mat, n, psi), r in sorted(results.items(), key=lambda kv: (ISA_ORDER.index(kv[0][1])
                                                                            if kv[0][1] in ISA_ORDER else 9,
                                                                            kv[0][2], kv[0][4], kv[0][3])):
        if me != "adaptive" or r["error"]:
            continue
        base = results.get(("exact", isa, mat, n, psi))
        if base and not base["error"] and base["ns"] / r["ns"] >= threshold:
            wins.append(f"{isa} {mat} psi {psi} deg, {n} px: {base['ns'] / r['ns']:.2f}x")
    head = f"Span lengths where `adaptive` is at least {threshold}x `exact` in this run (same ISA, material, psi): "
    return [head + ("; ".join(wins) if wins else "none") + ".", ""]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json")
    ap.add_argument("--material", action="append", choices=["diffuse", "specular"])
    ap.add_argument("--psi", action="append", type=int)
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    context, results = load(a.json)
    if not results:
        sys.exit(f"micro_table.py: no span/... benchmarks in {a.json}")
    text = speed_tables(results, a.material, a.psi) + "\n" + cycles_table(context, results)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
