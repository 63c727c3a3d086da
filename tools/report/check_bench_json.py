#!/usr/bin/python3
"""Checks that benchmark JSON output is complete (for CI; never looks at a timing's value).

  check_bench_json.py --bench BENCH.json [--micro MICRO.json] [--scenes LIGHTS/VIEWER,...]

bench: metadata present; records present; every required field in every record; "lights" names 1-4 light kinds
(dir, point, spot, '+'-joined) and "viewer" is infinite or local; a run without --light and --viewer has the
default scene sets (dir/infinite; point/local and point+point+spot/local where a mesh has 300-1500 triangles);
the method checks below hold per scene,
with the methods that shade it (positional scenes: exact-naive, exact, exact-ieee, adaptive, floor); "entry" is "spans",
"triangles", "span" or "queue", "triangles" only on "shade" records of the methods shade_triangle() serves, "span"
and "queue" only on "shade" records of exact and adaptive, and when present, both for both on every frame; every method of
the metadata's method list present for every ISA listed, as a "shade" record, and `adaptive` at every
listed tolerance; "frame" records for every method on every thread count of metadata.frame_threads (older
runs: exact-naive, exact and adaptive); when the run has triangle-entry
records, every shaded frame and ISA has `exact` through both entries (the speedups are against the faster
one); errors finite for every method (a NaN or Inf error is a broken kernel, not noise).
--scenes: the bench records' scenes are exactly these (e.g. "spot/infinite").
micro: at least one span benchmark per method, none reported an error, counters present.
Exits 1 with one line per problem.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_data as bd  # noqa: E402
import micro_table  # noqa: E402

# The methods `spanshade bench` times through shade_triangle() as well (the methods on planes).
TRIANGLE_METHODS = {"exact-naive", "exact", "exact-ieee", "lyon", "adaptive", "floor"}
META_FIELDS = ["cpu_model", "compiler", "flags", "commit", "date", "command_line", "isas", "methods", "tolerances_lsb"]


def check_bench(path, scenes=None):
    problems = []
    with open(path) as f:
        doc = json.load(f)
    meta = doc.get("metadata")
    records = doc.get("records")
    if not isinstance(meta, dict):
        return [f"{path}: no metadata object"]
    if not records:
        return [f"{path}: no records"]
    problems += [f"{path}: metadata lacks '{k}'" for k in META_FIELDS if k not in meta]
    for i, r in enumerate(records):
        missing = [k for k in bd.REQUIRED_FIELDS if k not in r]
        if missing:
            problems.append(f"{path}: record {i} lacks {', '.join(missing)}")
    if problems:
        return problems
    problems += check_entries(path, records)
    problems += check_scenes(path, records)
    if problems:
        return problems
    problems += check_default_scenes(path, meta, records)
    if scenes is not None:
        want = {tuple(s.split("/", 1)) for s in scenes.split(",")}
        got = {scene_of(r) for r in records}
        if got != want:
            problems.append(f"{path}: scenes {sorted(got)}, expected {sorted(want)}")
    # Per scene (lights, viewer): every method that shades it (all of them for directional lights and an infinite
    # viewer; those prepare() takes for point and spot lights or a local viewer otherwise), for every ISA.
    for scene in sorted({scene_of(r) for r in records}):
        in_scene = [r for r in records if scene_of(r) == scene]
        shade = [r for r in in_scene if r.get("kind") == "shade"]
        label = f"{scene[0]}/{scene[1]}"
        methods = [m for m in meta["methods"] if not is_positional(scene) or m in POSITIONAL_METHODS]
        for isa in meta["isas"]:
            for method in methods:
                got = [r for r in shade if r["isa"] == isa and r["method"] == method]
                if not got:
                    problems.append(f"{path}: no shade record for {method}/{isa} in scene {label}")
                if method == "adaptive":
                    tols = {r["tolerance_lsb"] for r in got}
                    problems += [f"{path}: no adaptive@{t:g}/{isa} record in scene {label}"
                                 for t in meta["tolerances_lsb"] if t not in tols]
            # Whole frames: every method on every thread count the run lists (older runs: exact-naive, exact and
            # adaptive on one thread).
            frame_methods = methods if "frame_threads" in meta else ("exact-naive", "exact", "adaptive")
            for threads in meta.get("frame_threads", [1]):
                for method in frame_methods:
                    if not any(r.get("kind") == "frame" and r["isa"] == isa and r["method"] == method
                               and r.get("threads", 1) == threads for r in in_scene):
                        problems.append(f"{path}: no frame record for {method}/{isa} on {threads} thread(s) in "
                                        f"scene {label}")
        problems += [f"{path}: {r['method']}/{r['isa']} in scene {label}: a method prepare() refuses for "
                     f"positional scenes" for r in shade if is_positional(scene) and r["method"] not in POSITIONAL_METHODS]
    shade = [r for r in records if r.get("kind") == "shade"]
    for r in shade:
        for k in ("max_err_lsb", "p999_err_lsb", "ns_per_pixel_median", "speedup_vs_exact", "speedup_vs_exact_naive"):
            v = r[k]
            if v is None or not math.isfinite(v):
                problems.append(f"{path}: {r['method']}/{r['isa']} on {r['mesh']} view {r['view']}: {k} = {v}")
    return problems


# The methods that shade point and spot lights and a local viewer (spanshade.h); prepare() refuses the others.
POSITIONAL_METHODS = ("exact-naive", "exact", "exact-ieee", "adaptive", "floor")
# `spanshade bench` without --light and --viewer runs these scene sets (tools/cli/cmd_bench.cpp).
DEFAULT_SCENES = [("dir", "infinite"), ("point", "local"), ("point+point+spot", "local")]


def scene_of(r):
    return r["lights"], r["viewer"]


def is_positional(scene):
    lights, viewer = scene
    return viewer == "local" or any(k != "dir" for k in lights.split("+"))


def check_default_scenes(path, meta, records):
    """A run without --light and --viewer has every default scene set (each in its own records)."""
    words = str(meta.get("command_line", "")).split()
    if "--light" in words or "--viewer" in words:
        return []
    present = {scene_of(r) for r in records}
    # The point-light sets run on the meshes of 300-1500 triangles only (the bench's budget).
    in_range = any(300 <= r["triangles"] <= 1500 for r in records)
    return [f"{path}: no records of the default scene {lights}/{viewer} (the run gave no --light or --viewer)"
            for lights, viewer in DEFAULT_SCENES
            if (lights, viewer) not in present and (in_range or (lights, viewer) == DEFAULT_SCENES[0])]


def check_scenes(path, records):
    """Every record names its lights ('+'-joined kinds, "dir", "point" or "spot", 1 to 4 of them) and its viewer."""
    problems = []
    for i, r in enumerate(records):
        kinds = r["lights"].split("+") if isinstance(r["lights"], str) else []
        if not 1 <= len(kinds) <= 4 or any(k not in bd.LIGHT_KINDS for k in kinds):
            problems.append(f"{path}: record {i} ({r['method']}/{r['isa']}): lights = {r['lights']!r}, expected "
                            f"1-4 of {', '.join(bd.LIGHT_KINDS)} joined by '+'")
        if r["viewer"] not in bd.VIEWERS:
            problems.append(f"{path}: record {i} ({r['method']}/{r['isa']}): viewer = {r['viewer']!r}, "
                            f"expected one of {', '.join(bd.VIEWERS)}")
    return problems


def check_entries(path, records):
    problems = []
    for i, r in enumerate(records):
        entry = r["entry"]
        if entry not in bd.ENTRIES + bd.HOST_ENTRIES:
            problems.append(f"{path}: record {i} ({r['method']}/{r['isa']}): entry = {entry!r}, "
                            f"expected one of {', '.join(bd.ENTRIES + bd.HOST_ENTRIES)}")
        elif entry in bd.HOST_ENTRIES and (r.get("kind") != "shade" or r["method"] not in bd.HOST_METHODS):
            problems.append(f"{path}: record {i}: a {entry}-entry record of kind {r.get('kind')!r}, "
                            f"method {r['method']} (expected kind shade and one of {', '.join(bd.HOST_METHODS)})")
        elif entry == "triangles" and r.get("kind") == "shade" and r["method"] not in TRIANGLE_METHODS:
            # (Whole frames go through shade_triangle() for every method, as the rasterizer does.)
            problems.append(f"{path}: record {i}: a triangles-entry shade record of method {r['method']} "
                            f"(expected one of {', '.join(sorted(TRIANGLE_METHODS))})")
    if any(r["entry"] in bd.HOST_ENTRIES for r in records):
        host = {}
        for r in records:
            if r.get("kind") == "shade" and r["method"] in bd.HOST_METHODS:
                host.setdefault(bd.frame_key(r), set()).add((r["method"], r["entry"]))
        for k in sorted({bd.frame_key(r) for r in records if r.get("kind") == "shade"}, key=str):
            missing = [f"{m} through {e}" for m in bd.HOST_METHODS for e in bd.HOST_ENTRIES + ["spans"]
                       if (m, e) not in host.get(k, set())]
            if missing:
                _, mesh, view, material, w, h, isa = k
                problems.append(f"{path}: {mesh} view {view} {w}x{h} {material} {isa}: no {', '.join(missing)}")
    if not any(r["entry"] == "triangles" for r in records):
        return problems  # a run through shade_spans() only: nothing to pair
    exact = {}
    for r in records:
        if r.get("kind") == "shade" and r["method"] == "exact":
            exact.setdefault(bd.frame_key(r), set()).add(r["entry"])
    for k in sorted({bd.frame_key(r) for r in records if r.get("kind") == "shade"}, key=str):
        missing = [e for e in bd.ENTRIES if e not in exact.get(k, set())]
        if missing:
            _, mesh, view, material, w, h, isa, _ = k
            problems.append(f"{path}: {mesh} view {view} {w}x{h} {material} {isa}: no exact record through "
                            f"{', '.join(missing)}")
    return problems


def check_micro(path):
    problems = []
    _, results = micro_table.load(path)
    if not results:
        return [f"{path}: no span/... benchmarks"]
    methods = {k[0] for k in results}
    problems += [f"{path}: no benchmark of method {m}" for m in bd.METHOD_ORDER if m not in methods]
    for k, r in sorted(results.items()):
        name = f"span/{k[0]}/{k[1]}/{k[2]}/len:{k[3]}/psi:{k[4]}"
        if r["error"]:
            problems.append(f"{path}: {name}: {r['error']}")
        elif r.get("err") is None or "ns" not in r or "tsc" not in r:
            problems.append(f"{path}: {name}: counters missing")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench")
    ap.add_argument("--micro")
    ap.add_argument("--scenes")
    a = ap.parse_args()
    if not a.bench and not a.micro:
        ap.error("give --bench and/or --micro")
    problems = (check_bench(a.bench, a.scenes) if a.bench else []) + (check_micro(a.micro) if a.micro else [])
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        sys.exit(1)
    print("benchmark JSON complete:", ", ".join(p for p in (a.bench, a.micro) if p))


if __name__ == "__main__":
    main()
