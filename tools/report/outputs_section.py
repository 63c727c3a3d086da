"""The BENCHMARKS.md section on what each output format and the colour model cost.

From spanshade_bench_micro's output/<isa>/<output>/len:<n> benchmarks (bench/bench_outputs.cpp: `exact`,
specular, psi 10 deg, shade_spans() over the same span pool per length, each checked against float64 before
it is timed), run with repetitions and random interleaving: per ISA and length the median ns per pixel of each
output and its time over rgba8's (one colour for every term, the setup every other table times) in the same run.
"""
import json
import math
import re

from md_format import fmt

NAME_RE = re.compile(r"^output/(?P<isa>[^/]+)/(?P<output>[^/]+)/len:(?P<len>\d+)$")
OUTPUT_ORDER = ["rgba8", "bgra8", "intensity", "both", "colours", "two-terms"]
ISA_ORDER = ["scalar", "sse41", "avx2", "avx512", "neon"]
WHAT = {
    "rgba8": "one colour for every term (rgba = I c): the baseline",
    "bgra8": "the same, bytes B, G, R, A",
    "intensity": "the float output alone",
    "both": "float output and rgba8",
    "colours": "coloured material, white specular colour: one pass per channel, packed",
    "two-terms": "float output as T_d and T_s: two passes",
}


def context(path):
    with open(path) as f:
        return json.load(f).get("context", {})


def load(path):
    """{(isa, output, len): {"ns": median, "min": .., "max": .., "error": msg}}."""
    if not path:
        return {}
    with open(path) as f:
        doc = json.load(f)
    out = {}
    for b in doc.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        m = NAME_RE.match(name)
        if not m:
            continue
        key = (m["isa"], m["output"], int(m["len"]))
        cell = out.setdefault(key, {})
        if b.get("error_occurred"):
            cell["error"] = b.get("error_message", "error")
            continue
        agg = b.get("aggregate_name", "")
        if agg in ("median", "min", "max") or not agg:
            cell["ns" if agg in ("median", "") else agg] = b["ns_per_pixel"]
    return out


def _table(cells, isa, lengths):
    rows = ["| output | what | " + " | ".join(f"len {n}" for n in lengths) + " |",
            "|---|---|" + "---|" * len(lengths)]
    for o in OUTPUT_ORDER:
        parts = []
        for n in lengths:
            c, base = cells.get((isa, o, n), {}), cells.get((isa, "rgba8", n), {})
            if "error" in c:
                parts.append("error: " + c["error"])
            elif "ns" not in c:
                parts.append("")
            else:
                ratio = f" ({fmt(c['ns'] / base['ns'])}x)" if base.get("ns") else ""
                spread = f" [{fmt(c['min'])}-{fmt(c['max'])}]" if "min" in c and "max" in c else ""
                parts.append(f"{fmt(c['ns'])}{spread}{ratio}")
        rows.append(f"| {o} | {WHAT[o]} | " + " | ".join(parts) + " |")
    return rows


def _isas(cells):
    present = {k[0] for k in cells}
    return [i for i in ISA_ORDER if i in present]


def appendix(path, command=None):
    cells = load(path)
    if not cells:
        return []
    lengths = sorted({k[2] for k in cells})
    lines = ["## Output formats and the colour model", "",
             "`exact`, specular, psi 10 deg, `shade_spans()` over one pool of spans per length, each output checked "
             "against float64 before it is timed (per channel for rgba, per factor for two-terms). Cells: median ns "
             "per pixel [min-max] over the repetitions, and in brackets the time over `rgba8`'s at the same ISA and "
             "length in the same run (1.00x: costs nothing more).", ""]
    ctx = context(path)
    lines += [f"Run on {ctx.get('spanshade.cpu_model', 'an unrecorded CPU')}, pinned to CPU "
              f"{ctx.get('spanshade.pinned_cpu', '?')}, at commit {ctx.get('spanshade.commit', 'unrecorded')}"
              + (f": `{command}`" if command else "") + ".", ""]
    for isa in _isas(cells):
        lines += [f"**{isa}**", ""] + _table(cells, isa, lengths) + [""]
    return lines


def section(path, appendix_link):
    """A few lines for the main file: the ratios to rgba8 per output, over every ISA and length."""
    cells = load(path)
    if not cells:
        return []
    spans = {}
    for (isa, o, n), c in cells.items():
        base = cells.get((isa, "rgba8", n), {})
        if "ns" in c and base.get("ns"):
            spans.setdefault(o, []).append(c["ns"] / base["ns"])
    def geomean(v):
        return math.exp(sum(math.log(x) for x in v) / len(v))

    lines = ["## Output formats and the colour model", "",
             "Time of each output over packed `rgba8` with one colour for every term (`exact`, specular, every ISA and "
             "span length of the `output/` micro-benchmarks, same run), geometric mean [min-max] over those cells: "
             + "; ".join(f"`{o}` {fmt(geomean(spans[o]))}x [{fmt(min(spans[o]))}-{fmt(max(spans[o]))}]"
                         for o in OUTPUT_ORDER[1:] if o in spans)
             + ". `colours` is a coloured material with the default white specular colour, shaded once per channel "
               "and packed (spanshade.h, the colour model's cost)."
             + (f" Every cell: {appendix_link}." if appendix_link else ""), ""]
    return lines
