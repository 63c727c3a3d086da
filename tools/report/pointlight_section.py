"""The "Point lights and a local viewer" section of BENCHMARKS.md and its appendix (every cell), from
`spanshade bench --json` records whose scene has a point or spot light or a local viewer (fields `lights` and
`viewer`).

The goal for point lights and a local viewer on 300-1500-triangle meshes: `adaptive` >= 1.5x `exact` and >= 2.5x
`exact-naive` at the same ISA, within 1.3x of `floor`, max error <= the tolerance; and the verdict on the paper's
20-30 % claim in this setting (adaptive at least 1.2x the strongest exact kernel). Every figure is computed from
the records.
"""
import bench_data as bd
from claim_sections import CLAIM_TRIANGLES, PRIMARY_TOLERANCE
from md_format import fmt, fx

TITLE = "## Point lights and a local viewer"
GOAL_VS_EXACT, GOAL_VS_NAIVE, GOAL_FLOOR_RATIO = 1.5, 2.5, 1.3
PAPER_CLAIM = 1.2  # the paper's "20-30 %" speed-up, at its low end


def scene_of(r):
    """(lights, viewer) of a record; records written before scenes were recorded are directional/infinite."""
    return r.get("lights", "dir"), r.get("viewer", "infinite")


def is_directional(r):
    lights, viewer = scene_of(r)
    return viewer == "infinite" and all(k == "dir" for k in lights.split("+"))


def directional_records(records):
    return [r for r in records if is_directional(r)]


def _in_goal_range(r):
    lo, hi = CLAIM_TRIANGLES
    return lo <= r["triangles"] <= hi


def _cells(records):
    """(table lines, [(scene, material, isa, vs exact, vs exact-naive, goal met)]) of the point-light records on the
    goal's meshes; None when there are none."""
    # The batch entry points only (shade_spans() by row, shade_triangle() by triangle), each its own row: the
    # per-span host entries (span, queue) are timed for hosts, not for the goal.
    recs = [r for r in bd.shade_records(records) if not is_directional(r) and _in_goal_range(r)
            and bd.entry_of(r) in ("spans", "triangles")]
    if not recs:
        return None
    lines = ["| lights | viewer | material | isa | method | frames | vs exact | vs exact-naive | time / floor | "
             "max err (LSB) | goal |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    groups = {}
    for r in recs:
        groups.setdefault((scene_of(r), r["material"], r["isa"], bd.entry_of(r)), []).append(r)
    verdicts = []
    for (scene, material, isa, entry), group in sorted(
            groups.items(), key=lambda kv: (kv[0][0], kv[0][1], bd.ISA_ORDER.index(kv[0][2]), kv[0][3])):
        adaptive = [r for r in group if r["method"] == "adaptive" and r.get("tolerance_lsb") == PRIMARY_TOLERANCE]
        floors = {bd.frame_key(r): r for r in group if r["method"] == "floor"}
        if not adaptive:
            continue
        g_e, mn_e, mx_e, n = bd.ratio_stats(adaptive, "speedup_vs_exact")
        g_n, mn_n, mx_n, _ = bd.ratio_stats(adaptive, "speedup_vs_exact_naive")
        floor_ratios = [r["ns_per_pixel_median"] / floors[bd.frame_key(r)]["ns_per_pixel_median"]
                        for r in adaptive if bd.frame_key(r) in floors]
        g_f = bd.geomean(floor_ratios)
        max_err = max(r["max_err_lsb"] for r in adaptive)
        met = (g_e is not None and g_e >= GOAL_VS_EXACT and g_n is not None and g_n >= GOAL_VS_NAIVE and
               g_f is not None and g_f <= GOAL_FLOOR_RATIO and max_err <= PRIMARY_TOLERANCE)
        # The room: floor (no normalization at all) against exact on the same frames, through this entry.
        g_room = bd.ratio_stats(list(floors.values()), "speedup_vs_exact")[0] if floors else None
        verdicts.append((scene, material, isa, g_e, g_n, met, g_room))
        floor_cell = "n/a" if g_f is None else f"{g_f:.2f} [{min(floor_ratios):.2f}-{max(floor_ratios):.2f}]"
        method = bd.entry_label(f"adaptive@{PRIMARY_TOLERANCE:g}", entry)
        lines.append(f"| {scene[0]} | {scene[1]} | {material} | {isa} | {method} | {n} | {fx(g_e)} [{mn_e:.2f}-{mx_e:.2f}] | "
                     f"{fx(g_n)} [{mn_n:.2f}-{mx_n:.2f}] | {floor_cell} | {fmt(max_err)} | {'met' if met else 'not met'} |")
    return lines + [""], verdicts


def _intro():
    return (f"`adaptive` at {PRIMARY_TOLERANCE:g} LSB against the strongest exact kernel (`exact`, never weakened), "
            f"`exact-naive` and the no-normalization `floor`, same frame and ISA: geometric mean [min-max] over "
            f"frames. Goal: >= {GOAL_VS_EXACT:g}x exact, >= {GOAL_VS_NAIVE:g}x exact-naive, within "
            f"{GOAL_FLOOR_RATIO:g}x of floor (through the same entry point), max error <= the tolerance.")


def _room_line(verdicts):
    """Where the time goes: the floor's own speed-up over exact, the most any normalizing method can reach."""
    rooms = [v[6] for v in verdicts if v[6] is not None]
    if not rooms:
        return []
    below = sum(1 for r in rooms if r < GOAL_VS_EXACT)
    return [f"**Where the time goes:** `floor`, the same kernels with no normalization at all, runs at "
            f"{fx(min(rooms))}-{fx(max(rooms))} `exact` over these cells (geometric mean per cell, same entry): the "
            f"room any method that still normalizes has. It is below the goal's {GOAL_VS_EXACT:g}x in {below} of "
            f"{len(rooms)} cells: there even skipping every normalization cannot give {GOAL_VS_EXACT:g}x, because the "
            "work every method shares (the per-span setup, the dot products, the output) costs more than twice what "
            "exact's normalizations do."]


def _verdict_lines(verdicts):
    met_all = verdicts and all(v[5] for v in verdicts)
    claim = [v for v in verdicts if v[3] is not None and v[3] >= PAPER_CLAIM]
    return [f"**Goal:** {'met in every cell' if met_all else 'not met in every cell'} "
            f"({sum(v[5] for v in verdicts)} of {len(verdicts)} cells).",
            f"**The paper's 20-30 % claim in this setting** (adaptive >= {PAPER_CLAIM:g}x the strongest exact kernel): "
            f"holds in {len(claim)} of {len(verdicts)} cells."] + _room_line(verdicts) + [""]


NOT_MEASURED = ("Not measured in this report: the `spanshade bench` run had no point-light or local-viewer "
                "scene on the 300-1500-triangle meshes (`spanshade bench` without `--light` runs them).")


def section(records, appendix_link=None):
    """The main file's section: the goal's verdict, the range of the cells, and where the table is."""
    lines = [TITLE, ""]
    cells = _cells(records)
    if cells is None:
        return lines + [NOT_MEASURED, ""]
    _, verdicts = cells
    vs_exact = [v[3] for v in verdicts if v[3] is not None]
    vs_naive = [v[4] for v in verdicts if v[4] is not None]
    ranges = []
    if vs_exact:
        ranges.append(f"{fx(min(vs_exact))}-{fx(max(vs_exact))} `exact`")
    if vs_naive:
        ranges.append(f"{fx(min(vs_naive))}-{fx(max(vs_naive))} `exact-naive`")
    scenes = sorted({"/".join(v[0]) for v in verdicts})
    lines.append(_intro() + f" Scenes (lights/viewer): {', '.join(scenes)}; over the {len(verdicts)} cells (scene x "
                 "material x ISA x entry) `adaptive` runs at " + " and ".join(ranges) + "."
                 + (f" Every cell: {appendix_link}." if appendix_link else ""))
    return lines + [""] + _verdict_lines(verdicts)


def appendix(records):
    cells = _cells(records)
    if cells is None:
        return []
    table, verdicts = cells
    return ([TITLE, "", _intro() + " Each entry point (shade_spans() by row; shade_triangle() by triangle) is its own "
             "row; the exact baselines are taken through their faster entry on each frame.", ""]
            + table + _verdict_lines(verdicts))
