"""The "High resolution" section of BENCHMARKS.md and its per-mesh appendix, from the report's high-resolution
`spanshade bench` runs.

scripts/report.sh runs `spanshade bench` on a few low- and mid-poly meshes at 2048x2048 (one run per ISA), where the
visible runs are long: the regime in which adaptive normalization has the most to save. Every figure comes
from those JSON files; the one constant is the 1.3x threshold of the project's goal against `exact`.
"""
import os

import bench_data as bd
from claim_sections import PRIMARY_TOLERANCE, adaptive_name
from goal_section import GOAL_VS_EXACT, exact_entry_sentence
from md_format import fmt, fx

TITLE = f"## High resolution: where adaptive beats exact by {GOAL_VS_EXACT:g}x"


def _load_runs(paths):
    """([(metadata, records)] of the files that exist, [paths that do not])."""
    runs, missing = [], []
    for p in paths:
        if os.path.exists(p):
            runs.append(bd.load(p))
        else:
            missing.append(p)
    return runs, missing


def _stats_cell(recs):
    g, mn, mx, n = bd.ratio_stats(recs, "speedup_vs_exact")
    return "n/a" if g is None else f"{fx(g)} [{mn:.2f}-{mx:.2f}]", g


def _cells(paths):
    """(the appendix's lines or None without runs, the cells that reach the goal, the files missing)."""
    runs, missing = _load_runs(paths)
    if not paths or not runs:
        return None, [], missing
    records = [r for _, recs in runs for r in bd.shade_records(recs)]
    metas = [m for m, _ in runs]
    sizes = sorted({s for m in metas for s in m.get("sizes", [])})
    lines = [f"Shading only, sizes {', '.join(sizes)}, views {metas[0].get('views')}, "
             f"{metas[0].get('rounds')} rounds; `adaptive` at {PRIMARY_TOLERANCE:g} LSB through each entry and "
             "`floor` through its faster entry per frame, against `exact` through its faster entry "
             "(speedup_vs_exact, geometric mean [min-max] over views). Error: the largest over both adaptive "
             "entries. Runs:", ""]
    for m in metas:
        lines.append(f"- `{m.get('command_line', '?')}`: ISAs {', '.join(m.get('isas', []))}, commit "
                     f"`{m.get('commit', '?')}`, {fmt(m.get('elapsed_s'), 4)} s")
    if missing:
        lines.append(f"- missing (that run did not write its file): {', '.join(f'`{p}`' for p in missing)}")
    lines.append("")
    lines.append(exact_entry_sentence(records))
    lines.append("")
    lines.append(f"| mesh | triangles | isa | material | mean run px | {adaptive_name('spans')} vs exact | "
                 f"{adaptive_name('triangles')} vs exact | floor vs exact (the room) | adaptive max err LSB |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    meshes = sorted({(r["mesh"], r["triangles"]) for r in records}, key=lambda m: (m[1], m[0]))
    reached = []
    for mesh, tris in meshes:
        for isa in bd.isas_in(records):
            for mat in bd.MATERIALS:
                sub = [r for r in records if r["mesh"] == mesh and r["isa"] == isa and r["material"] == mat]
                ad = [r for r in sub if r["method"] == "adaptive" and r["tolerance_lsb"] == PRIMARY_TOLERANCE]
                if not ad:
                    continue
                cells = []
                for entry in bd.ENTRIES:
                    text, g = _stats_cell([r for r in ad if bd.entry_of(r) == entry])
                    cells.append(text)
                    if g is not None and g >= GOAL_VS_EXACT:
                        reached.append(f"{mesh} {isa} {mat} {adaptive_name(entry)} ({fx(g)})")
                room, _ = _stats_cell(bd.faster_entry([r for r in sub if r["method"] == "floor"]))
                mean_px = sum(r["pixels"] for r in ad) / max(1, sum(r["spans"] for r in ad))
                lines.append(f"| {mesh} | {tris} | {isa} | {mat} | {mean_px:.1f} | {cells[0]} | {cells[1]} | {room} | "
                             f"{fmt(max(r['max_err_lsb'] for r in ad))} |")
    lines.append("")
    return lines, reached, missing


def _reached_line(reached):
    if reached:
        return (f"Cells where `adaptive` reaches >= {GOAL_VS_EXACT:g}x `exact` (geometric mean): "
                + "; ".join(reached) + ".")
    return f"No cell reaches {GOAL_VS_EXACT:g}x `exact` (geometric mean over views), through either entry."


def section(paths, appendix_link=None):
    """The main file's section: which cells reach the goal, and where the per-mesh table is."""
    lines = [TITLE, ""]
    body, reached, missing = _cells(paths)
    if body is None:
        what = ", ".join(f"`{p}`" for p in missing) if missing else "no high-resolution JSON was given"
        return lines + [f"Not measured in this report: {what} (`scripts/report.sh` writes it with its "
                        "high-resolution `spanshade bench` runs; a report made by an older script has none).", ""]
    lines.append("Shading only, low- and mid-poly meshes at high resolution, where the visible runs are long: "
                 "the regime in which adaptive normalization has the most to save. " + _reached_line(reached)
                 + (f" Per mesh, ISA and material: {appendix_link}." if appendix_link else ""))
    return lines + [""]


def appendix(paths):
    body, reached, _ = _cells(paths)
    if body is None:
        return []
    return [TITLE, ""] + body + [_reached_line(reached), ""]
