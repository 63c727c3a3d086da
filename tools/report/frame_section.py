"""The "Whole frames" section of BENCHMARKS.md (raster + shade per covered pixel: `exact` at every ISA, and Mesa's
llvmpipe on the same scenes) and its appendix (every method with its shading share and thread scaling, and
llvmpipe's images compared with spanshade's).

From the `spanshade bench --json` "frame" records (raster::FrameContext::render on 1 and N threads) and the
"shade" records of the same frames (shading only), and from `spanshade_llvmpipe` JSON files (one per mesh and
thread count; scripts/report.sh writes them, or a file saying why it could not). Every figure is computed
from those files; the constants are the project's goals for whole frames, stated where used.
"""
import json
import os

import bench_data as bd
from claim_sections import CLAIM_TRIANGLES, PRIMARY_TOLERANCE
from md_format import fmt, fx

# The goal: a whole `exact` Phong frame at 1024x1024 on one thread at most this fraction of llvmpipe's
# single-threaded Phong frame (and faster than its constant-colour frame); on all cores at least this scaling.
GOAL_VS_LLVMPIPE, GOAL_SCALING, GOAL_SIZE = 0.5, 1.8, 1024


def _label(r):
    return bd.method_label(r)


def _weighted_ns(recs):
    """Total median time over total pixels (ns per covered pixel)."""
    px = sum(r["pixels"] for r in recs)
    return sum(r["ns_per_pixel_median"] * r["pixels"] for r in recs) / px if px else None


def _frame_id(r):
    return (r["mesh"], r["view"], r["material"], r["width"], r["height"], r["isa"])


def _shade_ns(shade, r):
    """Shading-only median of the same frame and configuration: through shade_triangle() where the bench has
    that entry for the method (the whole frame shades through it), else through shade_spans()."""
    cands = [s for s in shade if _frame_id(s) == _frame_id(r) and _label(s) == _label(r)]
    tri = [s for s in cands if bd.entry_of(s) == "triangles"]
    pick = tri or cands
    return pick[0]["ns_per_pixel_median"] if pick else None


def load_llvmpipe(paths):
    """([runs], [skip reasons]): a run is the tool's JSON; a file with {"skipped": reason} records why none."""
    runs, skipped = [], []
    for p in paths:
        if not os.path.exists(p):
            skipped.append(f"`{p}` missing")
            continue
        with open(p) as f:
            doc = json.load(f)
        if "skipped" in doc:
            skipped.append(doc["skipped"])
        else:
            runs.append(doc)
    return runs, skipped


def _frames(records, default_isa):
    """(frame records with thread counts, the thread counts, the ISA the sections show) of a run."""
    frames = [r for r in records if r.get("kind") == "frame" and "threads" in r]
    threads = sorted({r["threads"] for r in frames})
    isa = default_isa if any(r["isa"] == default_isa for r in frames) else (bd.isas_in(frames) or ["?"])[-1]
    return frames, threads, isa


def _claim_sizes(frames):
    lo, hi = CLAIM_TRIANGLES
    claim = [r for r in frames if lo <= r["triangles"] <= hi]
    return claim, sorted({(r["width"], r["height"]) for r in claim}, reverse=True)


def section(records, llvmpipe_paths, default_isa, appendix_link=None):
    """The main file's section: what a frame is, `exact` at every ISA, and llvmpipe beside it."""
    frames, threads, isa = _frames(records, default_isa)
    lines = ["## Whole frames: the rasterizer, threads, and llvmpipe", ""]
    if not frames:
        return lines + ["No whole-frame records with thread counts in this run (a bench older than the frame "
                        "context).", ""]
    many = threads[-1]
    lo, hi = CLAIM_TRIANGLES
    claim, sizes = _claim_sizes(frames)
    passes = sorted({r.get("pass", "?") for r in frames})
    lines.append(
        "Each frame is `raster::FrameContext::render()`: float vertex transform, back faces culled on closed meshes "
        "(two-sided lighting on open ones), near/far and guard-band clipping, bands of 32 rows taken by the threads, "
        "per band a SIMD depth pass writing depth and triangle ids, then every triangle's visible runs shaded once "
        f"through `shade_triangle()` (pass: {', '.join(passes)}). Buffers belong to the reused context: no "
        "allocation or page fault per frame. Time per frame over covered pixels (median of the interleaved "
        f"rounds). Threads: {', '.join(map(str, threads))} "
        f"(extra threads pinned to the other CPUs). ISA {isa} (the default) unless stated; `adaptive` at "
        f"{PRIMARY_TOLERANCE:g} LSB.")
    if appendix_link:
        lines.append(f"Every method with its shading share and thread scaling, and llvmpipe's images compared "
                     f"with spanshade's: {appendix_link}.")
    lines.append("")

    # exact at every ISA, one thread.
    lines.append(f"**`exact`, every ISA, one thread, {lo}-{hi}-triangle meshes** (ns per covered pixel; the raster's "
                 "SIMD loops follow the shader's ISA: AVX-512, AVX2, scalar for sse41 and scalar)")
    lines.append("")
    isas = bd.isas_in(frames)
    lines.append("| material | size | " + " | ".join(isas) + " |")
    lines.append("|---|---|" + "---|" * len(isas))
    for mat in bd.MATERIALS:
        for w, h in sizes:
            cells = [fmt(_weighted_ns([r for r in claim if r["material"] == mat and (r["width"], r["height"]) == (w, h)
                                       and r["isa"] == i and r["method"] == "exact" and r["threads"] == 1]))
                     for i in isas]
            lines.append(f"| {mat} | {w}x{h} | " + " | ".join(cells) + " |")
    lines.append("")

    lines += _llvmpipe(frames, llvmpipe_paths, isa, many)
    return lines


def appendix(records, llvmpipe_paths, default_isa):
    """Every method's whole frames (time, shading share, thread scaling) and the images beside llvmpipe's."""
    frames, threads, isa = _frames(records, default_isa)
    if not frames:
        return []
    shade = bd.shade_records(records)
    many = threads[-1]
    lo, hi = CLAIM_TRIANGLES
    claim, sizes = _claim_sizes(frames)
    lines = ["## Whole frames, every method", "",
             "The shading share is the same frame's shading-only time (the bench's `shade` record, `shade_triangle()` "
             "entry where it has one) over the whole frame's.", ""]
    lines.append(f"**Every method, {lo}-{hi}-triangle meshes, ISA {isa}** (ns per covered pixel over all their frames "
                 f"and views; scaling = 1-thread time / {many}-thread time, geometric mean over frames)")
    lines.append("")
    lines.append(f"| material | size | method | 1 thread ns/px | shading share | {many} threads ns/px | scaling |")
    lines.append("|---|---|---|---|---|---|---|")
    for mat in bd.MATERIALS:
        for w, h in sizes:
            sub = [r for r in claim if r["material"] == mat and (r["width"], r["height"]) == (w, h) and r["isa"] == isa]
            for lab in sorted({_label(r) for r in sub}, key=bd.sort_key_label):
                one = [r for r in sub if _label(r) == lab and r["threads"] == 1]
                par = [r for r in sub if _label(r) == lab and r["threads"] == many]
                sh = [(_shade_ns(shade, r), r) for r in one]
                sh = [(s, r) for s, r in sh if s is not None]
                share = (sum(s * r["pixels"] for s, r in sh) / sum(r["ns_per_pixel_median"] * r["pixels"] for _, r in sh)
                         if sh else None)
                by_id = {_frame_id(r): r for r in one}
                scal = [by_id[_frame_id(p)]["ns_per_pixel_median"] / p["ns_per_pixel_median"]
                        for p in par if _frame_id(p) in by_id]
                lines.append(f"| {mat} | {w}x{h} | {lab} | {fmt(_weighted_ns(one))} | "
                             f"{'n/a' if share is None else f'{100 * share:.0f} %'} | "
                             f"{fmt(_weighted_ns(par)) if many > 1 else 'n/a'} | "
                             f"{fx(bd.geomean(scal)) if scal else 'n/a'} |")
    lines.append("")
    lines += _images_compared(llvmpipe_paths)
    return lines


def _llvmpipe(frames, paths, isa, many):
    lines = ["### Beside Mesa's llvmpipe", ""]
    runs, skipped = load_llvmpipe(paths)
    if not runs:
        why = "; ".join(skipped) if skipped else "no llvmpipe JSON was given"
        return lines + [f"Not measured in this report: {why}.", ""]
    r0 = runs[0]
    lines.append(
        f"`spanshade_llvmpipe` (tools/llvmpipe): {r0['renderer']}, OpenGL {r0['gl_version']}, EGL surfaceless, an "
        f"FBO (RGBA8, 24-bit depth), the same mesh, camera (view {r0['view']}), material ({r0['material']}), light "
        f"and size; back faces culled where spanshade culls them; per-pixel Blinn-Phong in the fragment shader with "
        f"{r0['normals']} normals normalized per fragment, and a constant-colour pass (same geometry, no lighting). "
        f"{r0['rounds']} frames each (glClear + glDrawElements + glFinish) after 3 warm-up frames; LP_NUM_THREADS = "
        "the thread count. ns per covered pixel, median [min]. spanshade: the bench's whole frame, `exact`, same "
        f"view, size and material, ISA {isa}, median [min]. Ratio: spanshade's median over llvmpipe's Phong median "
        f"at the same thread count; the goal: <= {GOAL_VS_LLVMPIPE:g}x on one thread, faster than llvmpipe's constant "
        f"colour, and {GOAL_SCALING:g}x scaling on {many} threads.")
    if skipped:
        lines.append(f"Skipped: {'; '.join(skipped)}.")
    lines.append("")
    lines.append("| mesh | triangles | threads | llvmpipe constant | llvmpipe Phong | spanshade exact | spanshade / "
                 "llvmpipe Phong | spanshade / llvmpipe constant | goal |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    goals = []
    for run in sorted(runs, key=lambda d: (d["triangles"], d["mesh"], d["lp_num_threads"])):
        t = run["lp_num_threads"]
        ours = [r for r in frames if r["mesh"] == run["mesh"] and r["view"] == run["view"] and r["width"] == run["width"]
                and r["material"] == run["material"] and r["method"] == "exact" and r["isa"] == isa and r["threads"] == t]
        c, p = run["constant"], run["phong"]
        cell = lambda d: f"{fmt(d['ns_per_pixel_median'])} [{fmt(d['ns_per_pixel_min'])}]"
        if ours:
            o = ours[0]
            ratio = o["ns_per_pixel_median"] / p["ns_per_pixel_median"]
            vs_const = o["ns_per_pixel_median"] / c["ns_per_pixel_median"]
            ok = None
            if t == 1 and run["width"] == GOAL_SIZE:
                ok = ratio <= GOAL_VS_LLVMPIPE and vs_const < 1.0
                goals.append((run["mesh"], ok))
            lines.append(f"| {run['mesh']} | {run['triangles']} | {t} | {cell(c)} | {cell(p)} | "
                         f"{fmt(o['ns_per_pixel_median'])} [{fmt(o['ns_per_pixel_min'])}] | {fx(ratio)} | {fx(vs_const)} | "
                         f"{'' if ok is None else ('**met**' if ok else 'not met')} |")
        else:
            lines.append(f"| {run['mesh']} | {run['triangles']} | {t} | {cell(c)} | {cell(p)} | not in the bench run | | | |")
    lines.append("")
    lo, hi = CLAIM_TRIANGLES
    in_range = [(m, ok) for m, ok in goals if any(r["mesh"] == m and lo <= r["triangles"] <= hi for r in frames)]
    if in_range:
        met = [m for m, ok in in_range if ok]
        lines.append(f"Single-thread goal met on {len(met)} of {len(in_range)} {lo}-{hi}-triangle meshes"
                     + (f" ({', '.join(met)})" if met else "") + ".")
    scal = []
    one = {(r["mesh"], r["view"], r["material"], r["width"], r["method"]): r for r in frames
           if r["threads"] == 1 and r["isa"] == isa and r["method"] == "exact"}
    for r in frames:
        k = (r["mesh"], r["view"], r["material"], r["width"], r["method"])
        if r["threads"] == many and many > 1 and r["isa"] == isa and r["method"] == "exact" and k in one \
                and lo <= r["triangles"] <= hi and r["width"] == GOAL_SIZE:
            scal.append(one[k]["ns_per_pixel_median"] / r["ns_per_pixel_median"])
    if scal:
        g = bd.geomean(scal)
        lines.append(f"Scaling of `exact` frames at {GOAL_SIZE}x{GOAL_SIZE} on {many} threads: {fx(g)} geometric mean "
                     f"[{min(scal):.2f}-{max(scal):.2f}] over {len(scal)} frames (goal {GOAL_SCALING:g}x: "
                     f"{'**met**' if g >= GOAL_SCALING else 'not met'}).")
    lines.append("")
    return lines


def _images_compared(paths):
    runs, _ = load_llvmpipe(paths)
    if not runs:
        return []
    lines = ["**Images compared** (llvmpipe's single-thread Phong image against spanshade's `exact` frame of the "
             "same scene, per pixel: coverage, and the largest channel difference where both cover)"]
    lines.append("")
    lines.append("| mesh | covered (llvmpipe) | covered (spanshade) | only llvmpipe | only spanshade | max channel diff | "
                 "mean channel diff | pixels > 1 apart |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for run in sorted(runs, key=lambda d: (d["triangles"], d["mesh"])):
        if run["lp_num_threads"] != 1:
            continue
        cmp = run["compare"]
        lines.append(f"| {run['mesh']} | {run['phong']['covered_pixels']} | {cmp['spanshade_covered']} | "
                     f"{cmp['only_llvmpipe']} | {cmp['only_spanshade']} | {cmp['max_channel_diff']} | "
                     f"{fmt(cmp['mean_channel_diff'])} | {cmp['pixels_diff_over_1']} |")
    lines.append("")
    return lines
