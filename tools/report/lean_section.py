#!/usr/bin/python3
"""The "Lean kernels against the reference design" section of BENCHMARKS.md and its appendix.

  lean_section.py --lean LEAN.json [--loop-counts CALLGRIND.json] [--loop-static STATIC.json] [-o OUT.md]

LEAN.json: spanshade_bench_micro's lean/ and lean-call/ benchmarks (bench/bench_lean.cpp), whose `speedup`
counter is the median, over interleaved rounds, of the reference design's time over the library's (above 1: the
library is faster); with repetitions, the cells show the median over repetitions and their min-max.
CALLGRIND.json: tools/report/loop_instructions.py (instructions executed, ISAs valgrind runs); STATIC.json:
tools/report/loop_static_count.py (the pixel loops' paths on the disassembly, every ISA). Nothing is typed in:
every figure comes from these files.
"""
import argparse
import json
import re
import sys
from collections import defaultdict

ISA_ORDER = ["scalar", "sse41", "avx2", "avx512", "neon"]
METHODS = ["exact", "floor"]
OUTPUTS = ["float", "rgba", "both"]
NAME = re.compile(r"^(lean|lean-call)/(?P<method>[^/]+)/(?P<isa>[^/]+)/(?P<material>[^/]+)/lights:(?P<lights>\d+)/"
                  r"len:(?P<len>[^/]+)/out:(?P<out>\w+)$")


def length_key(s):
    return (0, 0) if s == "1-40" else (1, int(s))


def load(path):
    """Returns (context, cells): cells[(kind, method, isa, material, lights, len, out)] = dict of median, lo,
    hi (of the speedup over repetitions), ns, ref_ns (ns per pixel), ns_span, ref_ns_span, error."""
    with open(path) as f:
        doc = json.load(f)
    groups = defaultdict(lambda: {"runs": [], "agg": {}, "error": None})
    for b in doc.get("benchmarks", []):
        m = NAME.match(b.get("run_name", b["name"]))
        if not m:
            continue
        key = (b.get("run_name", b["name"]).split("/")[0], m["method"], m["isa"], m["material"], int(m["lights"]),
               m["len"], m["out"])
        g = groups[key]
        if b.get("error_occurred"):
            g["error"] = b.get("error_message", "error")
        elif b.get("run_type") == "aggregate":
            g["agg"][b["aggregate_name"]] = b
        else:
            g["runs"].append(b)
    cells = {}
    for key, g in groups.items():
        if g["error"]:
            cells[key] = {"error": g["error"]}
            continue
        src = g["agg"].get("median") or (g["runs"][len(g["runs"]) // 2] if g["runs"] else None)
        if src is None:
            continue
        lo = g["agg"].get("min", src)["speedup"] if g["agg"] else min(r["speedup"] for r in g["runs"])
        hi = g["agg"].get("max", src)["speedup"] if g["agg"] else max(r["speedup"] for r in g["runs"])
        cells[key] = {"median": src["speedup"], "lo": lo, "hi": hi, "ns": src["ns_per_pixel"],
                      "ref_ns": src["ref_ns_per_pixel"], "ns_span": src["ns_per_span"],
                      "ref_ns_span": src["ref_ns_per_span"],
                      "reps": len(g["runs"]) or int(src.get("repetitions", 1)), "error": None}
    return doc.get("context", {}), cells


def cell_text(c, with_range):
    if c is None:
        return ""
    if c["error"]:
        return "error"
    rng = f" [{c['lo']:.2f}-{c['hi']:.2f}]" if with_range else ""
    return f"{c['median']:.2f}{rng}"


def isas_of(cells):
    return [i for i in ISA_ORDER if any(k[2] == i for k in cells)]


def summary_table(cells):
    with_range = any(c.get("reps", 1) > 1 for c in cells.values())
    lines = ["| ISA | method | `shade_spans()`: lowest ratio (where) | median | cells >= 1.00 | "
             "`shade_span()` per call, 1-16 px: ratio range |", "|---|---|---|---|---|---|"]
    for isa in isas_of(cells):
        for method in METHODS:
            batch = [(k, c) for k, c in cells.items() if k[0] == "lean" and k[1] == method and k[2] == isa
                     and not c["error"]]
            if not batch:
                continue
            low_k, low = min(batch, key=lambda kc: kc[1]["median"])
            meds = sorted(c["median"] for _, c in batch)
            med = meds[len(meds) // 2]
            ok = sum(1 for m in meds if m >= 1.0)
            where = f"{low_k[3]}, {low_k[4]} light{'s' if low_k[4] > 1 else ''}, {low_k[5]} px, {low_k[6]}"
            calls = [c["median"] for k, c in cells.items() if k[0] == "lean-call" and k[1] == method and k[2] == isa
                     and not c["error"]]
            call_txt = f"{min(calls):.2f}-{max(calls):.2f}" if calls else ""
            rng = f" [{low['lo']:.2f}-{low['hi']:.2f}]" if with_range else ""
            lines.append(f"| {isa} | {method} | {low['median']:.2f}{rng} ({where}) | {med:.2f} | {ok} of {len(meds)} | "
                         f"{call_txt} |")
    return lines


def ratio_tables(cells, kind):
    with_range = any(c.get("reps", 1) > 1 for c in cells.values())
    lens = sorted({k[5] for k in cells if k[0] == kind}, key=length_key)
    lines = []
    for isa in isas_of(cells):
        rows = sorted({k[1:5] + (k[6],) for k in cells if k[0] == kind and k[2] == isa},
                      key=lambda r: (METHODS.index(r[0]) if r[0] in METHODS else 9, r[2], r[3], OUTPUTS.index(r[4])))
        if not rows:
            continue
        lines.append(f"**{isa}**" + (" (reference design's time / library's: above 1 the library is faster; median "
                                     "[min-max] over repetitions)" if with_range else ""))
        lines.append("")
        lines.append("| method | material | lights | output | " + " | ".join(f"{n} px" for n in lens) + " |")
        lines.append("|---|---|---|---|" + "---|" * len(lens))
        for method, _, material, lights, out in rows:
            cs = [cell_text(cells.get((kind, method, isa, material, lights, n, out)), with_range) for n in lens]
            lines.append(f"| {method} | {material} | {lights} | {out} | " + " | ".join(cs) + " |")
        lines.append("")
    return lines


def call_costs(cells):
    """ns per span: shade_span() per call against the reference's per-span share of a batch."""
    lens = sorted({k[5] for k in cells if k[0] == "lean-call"}, key=length_key)
    lines = ["| ISA | method | material | lights | output | " + " | ".join(f"{n} px: ns (ref)" for n in lens) + " |",
             "|---|---|---|---|---|" + "---|" * len(lens)]
    keys = sorted({k[1:5] + (k[6],) for k in cells if k[0] == "lean-call"},
                  key=lambda r: (ISA_ORDER.index(r[1]), METHODS.index(r[0]) if r[0] in METHODS else 9, r[2], r[3],
                                 OUTPUTS.index(r[4])))
    for method, isa, material, lights, out in keys:
        cs = []
        for n in lens:
            c = cells.get(("lean-call", method, isa, material, lights, n, out))
            cs.append("" if c is None else "error" if c["error"] else f"{c['ns_span']:.1f} ({c['ref_ns_span']:.1f})")
        lines.append(f"| {isa} | {method} | {material} | {lights} | {out} | " + " | ".join(cs) + " |")
    return lines + [""]


def instruction_rows(callgrind, static):
    """{(isa, method, material, lights, output): {"lib": n, "ref": n, "source": ...}}: callgrind where it ran
    (exact), else the static count."""
    rows = {}
    for src, doc in (("static", static), ("callgrind", callgrind)):
        if not doc:
            continue
        for r in doc["loops"]:
            k = (r["isa"], r["method"], r["material"], r["lights"], r["output"])
            row = rows.setdefault(k, {})
            row[r["kernel"]] = r["per_vector"]
            row[r["kernel"] + "_src"] = src
    return rows


def instruction_table(rows, lights_filter=None):
    lines = ["| ISA | method | material | lights | float: library (ref) | rgba: library (ref) | both: library (ref) | "
             "counted by |", "|---|---|---|---|---|---|---|---|"]
    groups = sorted({k[:4] for k in rows}, key=lambda g: (ISA_ORDER.index(g[0]), METHODS.index(g[1]), g[2], g[3]))
    for isa, method, material, lights in groups:
        if lights_filter and lights not in lights_filter:
            continue
        cells, srcs = [], set()
        for out in OUTPUTS:
            r = rows.get((isa, method, material, lights, out), {})
            if "lib" in r:
                ref = f" ({r['ref']:g})" if "ref" in r else ""
                cells.append(f"{r['lib']:g}{ref}")
                srcs.add(r["lib_src"])
            else:
                cells.append("n/a")
        lines.append(f"| {isa} | {method} | {material} | {lights} | " + " | ".join(cells) + " | "
                     + ", ".join(sorted(srcs)) + " |")
    return lines + [""]


def per_span_table(callgrind):
    if not callgrind:
        return []
    lines = ["| ISA | method | material | lights | output | library | reference design |", "|---|---|---|---|---|---|---|"]
    by = defaultdict(dict)
    for r in callgrind["loops"]:
        by[(r["isa"], r["method"], r["material"], r["lights"], r["output"])][r["kernel"]] = r["per_span"]
    for k in sorted(by, key=lambda k: (ISA_ORDER.index(k[0]), METHODS.index(k[1]), k[2], k[3], OUTPUTS.index(k[4]))):
        v = by[k]
        lines.append(f"| {k[0]} | {k[1]} | {k[2]} | {k[3]} | {k[4]} | {v.get('lib', '')} | {v.get('ref', '')} |")
    return lines + [""]


def call_instructions(callgrind):
    if not callgrind or not callgrind.get("calls_per_span"):
        return []
    by = defaultdict(dict)
    for r in callgrind["calls_per_span"]:
        by[(r["isa"], r["method"], r["material"], r["output"], r["length"])][r["kernel"]] = r["per_span"]
    lens = sorted({k[4] for k in by})
    lines = ["| ISA | method | material | output | " + " | ".join(f"{n} px: call (ref)" for n in lens) + " |",
             "|---|---|---|---|" + "---|" * len(lens)]
    for g in sorted({k[:4] for k in by}, key=lambda g: (ISA_ORDER.index(g[0]), METHODS.index(g[1]), g[2], OUTPUTS.index(g[3]))):
        cs = [f"{by[g + (n,)].get('lib', '')} ({by[g + (n,)].get('ref', '')})" for n in lens]
        lines.append(f"| {g[0]} | {g[1]} | {g[2]} | {g[3]} | " + " | ".join(cs) + " |")
    return lines + [""]


def intro(ctx):
    return [f"`spanshade_bench_micro`'s lean/ benchmarks (bench/bench_lean.cpp) time the library beside the reference "
            "design, built into the benchmarks (bench/lean_loop.hpp: W spans at a time with their records "
            "copied into lanes, per lane the dot-form coefficients, then per span a plain loop over its vectors with one "
            "rsqrt and one Newton step, or none for the floor, and a masked store for the last vector, whose lanes past "
            "the span's end take its last pixel's index in the specular variants as the library's do (else their "
            "extrapolated N.H made denormal powers: docs/EXPERIMENTS.md 26); it keeps none of "
            "the library's contracts, its shading model, clamps and RGBA8 rounding are the library's, and its output "
            "is checked against the library's before it is timed). Spans: unit ends 20 deg apart with "
            "their bisector within 40 deg of +z, ~4096 pixels per call (len:1-40: uniform lengths); light L = "
            "normalize(1, 1, 2) and three more for lights:4, H = normalize(L + V) as half vectors, ambient 0.1, diffuse "
            "0.6, specular 0 or 0.3 with n = 32. Each iteration times both kernels once, in alternating order "
            "(interleaved, pinned to one CPU); a cell is the median over those rounds of the reference's time over the "
            f"library's (above 1: the library is faster). CPU: {ctx.get('spanshade.cpu_model', '?')}, pinned to CPU "
            f"{ctx.get('spanshade.pinned_cpu', '?')}, commit `{ctx.get('spanshade.commit', '?')}`.", ""]


def summary_line(cells):
    """One line: per ISA and method, the lowest `shade_spans()` ratio (and where), the share of cells at or above
    1.00, and the range of the `shade_span()` per-call ratios."""
    parts = []
    for isa in isas_of(cells):
        for method in METHODS:
            batch = [(k, c) for k, c in cells.items() if k[0] == "lean" and k[1] == method and k[2] == isa
                     and not c["error"]]
            if not batch:
                continue
            low_k, low = min(batch, key=lambda kc: kc[1]["median"])
            ok = sum(1 for _, c in batch if c["median"] >= 1.0)
            calls = [c["median"] for k, c in cells.items() if k[0] == "lean-call" and k[1] == method and k[2] == isa
                     and not c["error"]]
            call_txt = f", per `shade_span()` call {min(calls):.2f}-{max(calls):.2f}" if calls else ""
            parts.append(f"{isa} `{method}` lowest {low['median']:.2f} ({low_k[3]}, {low_k[4]} light"
                         f"{'s' if low_k[4] > 1 else ''}, {low_k[5]} px, {low_k[6]}), {ok} of {len(batch)} cells "
                         f">= 1.00{call_txt}")
    errors = sum(1 for c in cells.values() if c["error"])
    tail = f"; {errors} case(s) failed their check and were not timed" if errors else ""
    return ("Library against its lean-loop variant (the reference design's time over the library's, above 1 the "
            "library is faster): " + "; ".join(parts) + tail + ".")


TITLE = "## Lean kernels against the reference design"


def section(lean_path, appendix_link=None):
    """Lines of the main file's section: one summary line and a link to the appendix."""
    lines = [TITLE, ""]
    if not lean_path:
        return lines + ["*Not measured in this report (no lean/ benchmarks).*", ""]
    _, cells = load(lean_path)
    if not cells:
        return lines + [f"*No lean/ benchmarks in {lean_path}.*", ""]
    lines += [summary_line(cells), ""]
    if appendix_link:
        lines += [f"The comparison at every length, material, light count and output, the instructions per vector of "
                  f"each output and the per-call cost of `shade_span()`: {appendix_link}.", ""]
    return lines


def appendix(lean_path, callgrind_path=None, static_path=None):
    if not lean_path:
        return []
    ctx, cells = load(lean_path)
    if not cells:
        return []
    callgrind = json.load(open(callgrind_path)) if callgrind_path else None
    static = json.load(open(static_path)) if static_path else None
    lines = intro(ctx)
    lines += ["## Summary", ""] + summary_table(cells) + [""]
    rows = instruction_rows(callgrind, static)
    if rows:
        lines += ["## Instructions per vector of the pixel loop, per output", "",
                  "Library, and in parentheses the reference design: callgrind where valgrind runs (exact counts of "
                  "what executes: " + (callgrind["tool"] if callgrind else "not run") + "), else the disassembly's "
                  "hot path (tools/report/loop_static_count.py: " + (static["tool"] if static else "not run") +
                  "). Specular n = " + (str(static["exponent"]) if static else "32") + "; n/a: the counter did not "
                  "find that loop.", ""] + instruction_table(rows)
    lines += ["## `shade_spans()` against the reference design, every cell", ""] + ratio_tables(cells, "lean")
    lines += ["## `shade_span()` once per span against the reference's per-span share of a batch", "",
              "lean-call/: the same pools, `shade_span()` called once per span (a rasterizer's per-span hook) against "
              "the reference design shading the pool as one batch; ratio cells as above, then ns per span.", ""]
    lines += ratio_tables(cells, "lean-call") + call_costs(cells)
    if callgrind:
        lines += ["## Instructions per span outside the pixel loop (callgrind)", "",
                  "count(64 px) / spans - vectors x instructions per vector: the setup and plumbing a span pays in a "
                  "batch of 16 (" + callgrind["tool"] + ").", ""] + per_span_table(callgrind)
        lines += ["## Instructions per `shade_span()` call (callgrind)", "",
                  "16 calls of one span each, and the reference design's per-span share of the same 16 spans as one "
                  "batch.", ""] + call_instructions(callgrind)
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lean", required=True)
    ap.add_argument("--loop-counts")
    ap.add_argument("--loop-static")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    text = "\n".join(section(a.lean) + appendix(a.lean, a.loop_counts, a.loop_static))
    if a.output:
        with open(a.output, "w") as f:
            f.write(text + "\n")
    else:
        sys.stdout.write(text + "\n")


if __name__ == "__main__":
    main()
