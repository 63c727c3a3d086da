"""The BENCHMARKS.md section on the entry points of hosts that shade from a per-span hook.

From `spanshade bench --json` records of kind "shade" (every entry timed in the same interleaved rounds on the
same captured frame, so each per-frame ratio is between medians of one run): the span queue and one
shade_span() call per run against shade_spans() (one batch per row) on the same runs, and `adaptive` against
`exact` through each entry point, same entry on both sides. Nothing here is typed in.
"""
import bench_data as bd
from md_format import fmt, fx

# The goal for the queue: a per-span hook through it within 10 % of shade_spans().
QUEUE_WITHIN = 0.9


def _frame_times(records, method, tol, entry):
    """{frame_key: ns/px median} of one method (at tolerance tol, None for exact) through one entry."""
    out = {}
    for r in bd.shade_records(records):
        if r["method"] != method or bd.entry_of(r) != entry:
            continue
        if tol is not None and r["tolerance_lsb"] != tol:
            continue
        out[bd.frame_key(r)] = r["ns_per_pixel_median"]
    return out


def _ratios(num, den, isa, material):
    return [num[k] / den[k] for k in num if k in den and k[6] == isa and k[3] == material and den[k] and num[k]]


def _ratio_cell(num, den, isa, material):
    """Geometric mean [min-max] (n) over frames of num/den (ratios of times: > 1 means den is faster)."""
    vals = _ratios(num, den, isa, material)
    if not vals:
        return "", None
    g = bd.geomean(vals)
    return f"{fx(g)} [{fmt(min(vals))}-{fmt(max(vals))}] ({len(vals)})", min(vals)


TITLE = "## Per-span hooks: the span queue, shade_span() and adaptive through every entry"


def _host_records(records):
    recs = [r for r in records if bd.entry_of(r) in bd.HOST_ENTRIES]
    return recs, bd.isas_in(recs), sorted({r["tolerance_lsb"] for r in recs if r["method"] == "adaptive"})


def section(records, appendix_link=None):
    """The main file's section: the range of the queue's and shade_span()'s cells against shade_spans(), and
    whether the queue meets its goal. records: as appendix() takes them."""
    recs, isas, tols = _host_records(records)
    if not recs:
        return []
    means = {entry: [] for entry in bd.HOST_ENTRIES[::-1]}
    for method, tol in [("exact", None)] + [("adaptive", t) for t in tols]:
        spans = _frame_times(records, method, tol, "spans")
        for entry in bd.HOST_ENTRIES:
            theirs = _frame_times(records, method, tol, entry)
            for isa in isas:
                for mat in bd.MATERIALS:
                    vals = _ratios(spans, theirs, isa, mat)
                    if vals:
                        means[entry].append(bd.geomean(vals))
    labels = {"queue": "through a `SpanQueue`", "span": "one `shade_span()` call per run"}
    parts = [f"{labels.get(e, e)} {fx(min(v))}-{fx(max(v))}" for e, v in means.items() if v]
    queue = means.get("queue", [])
    goal = (f"; the queue's goal, at least {QUEUE_WITHIN:g}x, holds in {sum(g >= QUEUE_WITHIN for g in queue)} of "
            f"{len(queue)} cells" if queue else "")
    methods = ", ".join(["`exact`"] + [f"`adaptive@{t:g}`" for t in tols])
    return [TITLE, "",
            "A host whose pixel shader is a per-span hook, against `shade_spans()` (one batch per row) on the same "
            "visible runs (time of `shade_spans()` / time of the entry, geometric means per ISA and material, "
            f"{methods}): "
            + "; ".join(parts) + goal + "." + (f" Every cell, and `adaptive` against `exact` through each entry: "
                                                f"{appendix_link}." if appendix_link else ""), ""]


def appendix(records):
    """records: every record of the run, the host entries included (bench_data.load(..., host_entries=True))."""
    recs, isas, tols = _host_records(records)
    if not recs:
        return []
    lines = [TITLE, "",
             "A host whose pixel shader is a per-span hook pushes each run into a `SpanQueue` (`queue`, flushed at "
             "the end of the frame) or calls `shade_span()` once per run (`span`); `spans` is `shade_spans()` with "
             "one batch per row, `triangles` is `shade_triangle()`: the same visible runs of the same frames, timed "
             "in the same interleaved rounds. Cells: time of `spans` / time of the entry on each frame, geometric "
             f"mean [min-max] (frames); at least {QUEUE_WITHIN:g}x is the queue's goal (within 10 %).", ""]
    for method, tol in [("exact", None)] + [("adaptive", t) for t in tols]:
        label = method if tol is None else f"{method}@{tol:g}"
        spans = _frame_times(records, method, tol, "spans")
        lines.append(f"**{label}**\n")
        lines.append("| material | " + " | ".join(f"{isa} queue | {isa} span" for isa in isas) + " |")
        lines.append("|---|" + "---|---|" * len(isas))
        for mat in bd.MATERIALS:
            cells = []
            for isa in isas:
                for entry in bd.HOST_ENTRIES[::-1]:
                    cell, _ = _ratio_cell(spans, _frame_times(records, method, tol, entry), isa, mat)
                    cells.append(cell)
            if any(cells):
                lines.append(f"| {mat} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["`adaptive` against `exact` through each entry, the same entry on both sides: time of `exact` / time "
              "of `adaptive` per frame, geometric mean [min-max] (frames); below 1.0x `adaptive` costs more than "
              "`exact` there. On sse41, avx2 and avx512 `adaptive` shades with `exact`'s kernels (the same code: "
              "kernels.hpp's cost model), so those rows measure this comparison's noise, and their spread is what "
              "\"beyond noise\" means for the scalar rows.", ""]
    entries = bd.ENTRIES + bd.HOST_ENTRIES
    for tol in tols:
        lines.append(f"**adaptive@{tol:g}**\n")
        lines.append("| material | ISA | " + " | ".join(entries) + " |")
        lines.append("|---|---|" + "---|" * len(entries))
        for mat in bd.MATERIALS:
            for isa in isas:
                cells = [_ratio_cell(_frame_times(records, "exact", None, e),
                                     _frame_times(records, "adaptive", tol, e), isa, mat)[0] for e in entries]
                if any(cells):
                    lines.append(f"| {mat} | {isa} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines
