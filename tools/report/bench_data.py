"""Reading `spanshade bench --json` output, shared by the report scripts.

Every figure the reports print is computed here or in the scripts from the records; nothing is typed in.
"""
import json
import math
from collections import defaultdict

METHOD_ORDER = ["exact-naive", "exact", "exact-ieee", "gouraud", "lyon", "angular", "bisection", "adaptive", "floor"]
ISA_ORDER = ["scalar", "sse41", "avx2", "avx512", "neon"]
MATERIALS = ["diffuse", "specular"]
# The library entry point a record was timed through: shade_spans() (one batch per row) or shade_triangle()
# (the same runs grouped by triangle; only some methods, kind "shade" only).
ENTRIES = ["spans", "triangles"]
# The per-span entries of a host that calls a hook once per run (kind "shade", exact and adaptive only): one
# shade_span() call per run, or a SpanQueue fed one run at a time. Only hosts_section.py reads them: load()
# leaves them out unless asked, so the sections above compare the batched entries as they always did.
HOST_ENTRIES = ["span", "queue"]
HOST_METHODS = ["exact", "adaptive"]
# A scene's lights, '+'-joined in order ("dir", "point", "point+point+spot"), and its viewer.
LIGHT_KINDS = ["dir", "point", "spot"]
VIEWERS = ["infinite", "local"]
REQUIRED_FIELDS = ["mesh", "triangles", "view", "material", "lights", "viewer", "width", "height", "method", "isa", "entry", "tolerance_lsb",
                   "spans", "pixels", "mean_span_px", "ns_per_pixel_median", "ns_per_pixel_min",
                   "ns_per_pixel_max", "speedup_vs_exact", "speedup_vs_exact_naive", "max_err_lsb", "p999_err_lsb"]


def load(path, host_entries=False):
    with open(path) as f:
        doc = json.load(f)
    records = doc.get("records", [])
    if not host_entries:
        records = [r for r in records if entry_of(r) not in HOST_ENTRIES]
    return doc.get("metadata", {}), records


def method_label(r):
    """"adaptive@0.5" for methods that take a tolerance, else the method name."""
    t = r.get("tolerance_lsb")
    return r["method"] if t is None else f"{r['method']}@{t:g}"


def entry_of(r):
    """The record's entry point; records written before entries existed were all shade_spans()."""
    return r.get("entry", "spans")


def entry_label(label, entry):
    """"adaptive@0.5" through shade_spans(), "adaptive@0.5 (triangles)" through shade_triangle()."""
    return label if entry == "spans" else f"{label} ({entry})"


def entries_in(records):
    present = {entry_of(r) for r in records}
    return [e for e in ENTRIES if e in present]


def frame_key(r):
    """One captured frame at one ISA and kind, in one scene (lights, viewer): the unit every per-frame ratio is
    taken over."""
    return (r.get("kind", "shade"), r["mesh"], r["view"], r["material"], r["width"], r["height"], r["isa"],
            r.get("threads", 1), r.get("lights", "dir"), r.get("viewer", "infinite"))


def faster_entry(records):
    """Per frame_key, the record of the faster entry (highest speedup_vs_exact, i.e. lowest median time).
    Give it records of one method and tolerance."""
    best = {}
    for r in records:
        k = frame_key(r)
        if r.get("speedup_vs_exact") is None:
            continue
        if k not in best or r["speedup_vs_exact"] > best[k]["speedup_vs_exact"]:
            best[k] = r
    return list(best.values())


def sort_key_label(label):
    method, _, tol = label.partition("@")
    return (METHOD_ORDER.index(method) if method in METHOD_ORDER else 99, float(tol) if tol else -1.0)


def geomean(values):
    vals = [v for v in values if v is not None and v > 0 and math.isfinite(v)]
    if not vals:
        return None
    return math.exp(sum(math.log(v) for v in vals) / len(vals))


def median(values):
    vals = sorted(v for v in values if v is not None)
    if not vals:
        return None
    n = len(vals)
    return vals[n // 2] if n % 2 else 0.5 * (vals[n // 2 - 1] + vals[n // 2])


def shade_records(records):
    return [r for r in records if r.get("kind", "shade") == "shade"]


def frame_records(records):
    return [r for r in records if r.get("kind") == "frame"]


def per_method_summary(records, material):
    """{(label, entry, isa): dict(ns=total time / total pixels, max_err, p999 (max over cases), n=cases)}."""
    acc = defaultdict(lambda: {"time_ns": 0.0, "pixels": 0, "max_err": 0.0, "p999": 0.0, "n": 0,
                               "max_err_slerp": None})
    for r in shade_records(records):
        if r["material"] != material:
            continue
        a = acc[(method_label(r), entry_of(r), r["isa"])]
        a["time_ns"] += r["ns_per_pixel_median"] * r["pixels"]
        a["pixels"] += r["pixels"]
        a["max_err"] = max(a["max_err"], r["max_err_lsb"] if r["max_err_lsb"] is not None else math.inf)
        a["p999"] = max(a["p999"], r["p999_err_lsb"] if r["p999_err_lsb"] is not None else math.inf)
        if r.get("max_err_lsb_slerp") is not None:
            a["max_err_slerp"] = max(a["max_err_slerp"] or 0.0, r["max_err_lsb_slerp"])
        a["n"] += 1
    out = {}
    for k, a in acc.items():
        out[k] = dict(a, ns=a["time_ns"] / a["pixels"] if a["pixels"] else None)
    return out


def isas_in(records):
    present = {r["isa"] for r in records}
    return [i for i in ISA_ORDER if i in present]


def ratio_stats(recs, field):
    """(geometric mean, min, max, count) of a per-frame ratio field over records."""
    vals = [r[field] for r in recs if r.get(field) is not None]
    if not vals:
        return None, None, None, 0
    return geomean(vals), min(vals), max(vals), len(vals)
