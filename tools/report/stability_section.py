"""The "Stability" section of BENCHMARKS.md, from `spanshade stability --json` output.

Every figure comes from that file: our measurements, and the independent check's figures (docs/MATH.md §7.3-§7.4) that `spanshade stability`
records beside them (fields math_md*, labelled as MATH.md's in the tables).
"""
import json
import math


def _g(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return ""
    return f"{x:.{digits}g}"


def load(path):
    with open(path) as f:
        return json.load(f)


def _error_table(doc):
    methods = doc["methods"]
    cells = {(r["family"], r["method"]): r for r in doc["max_error"]}
    lines = ["| family | reference | pixels | " + " | ".join(f"`{m}`" for m in methods) + " | NaN / out of [0, 1] |",
             "|---|---|---|" + "---|" * (len(methods) + 1)]
    total_bad = 0
    for fam in doc["families"]:
        recs = [cells.get((fam["name"], m)) for m in methods]
        bad = sum(r["nan_or_out_of_range"] for r in recs if r)
        total_bad += bad
        pixels = recs[0]["pixels"] if recs[0] else 0
        row = [fam["name"], "ambient only" if fam["reference"] == "ambient" else "Phong", str(pixels)]
        row += [_g(r["max_err_lsb"]) if r else "missing" for r in recs]
        row.append(str(bad))
        lines.append("| " + " | ".join(row) + " |")
    return lines, total_bad


def _drift_tables(doc):
    rec = {(r["length"], r["psi_deg"], r["form"]): r for r in doc["recurrence_drift"]}
    lin = {(r["length"], r["psi_deg"], r["form"]): r for r in doc["linear_drift"]}
    keys = sorted({(r["length"], r["psi_deg"]) for r in doc["recurrence_drift"]})
    a = ["| l | psi (deg) | naive (rad) | MATH.md naive | stable (rad) | MATH.md stable | naive max abs(len-1) |",
         "|---|---|---|---|---|---|---|"]
    for l, psi in keys:
        n, s = rec.get((l, psi, "naive")), rec.get((l, psi, "stable"))
        if not (n and s):
            continue
        a.append(f"| {l} | {psi:g} | {_g(n['max_angle_rad'])} | {_g(n['math_md_angle_rad'], 2)} | "
                 f"{_g(s['max_angle_rad'])} | {_g(s['math_md_angle_rad'], 2)} | {_g(n['max_length_err'])} |")
    b = ["| l | psi (deg) | repeated N += dN | MATH.md 4.3 repeated | direct N0 + i dN | MATH.md 4.3 direct |",
         "|---|---|---|---|---|---|"]
    for l, psi in keys:
        acc, d = lin.get((l, psi, "accumulate")), lin.get((l, psi, "direct"))
        if not (acc and d):
            continue
        b.append(f"| {l} | {psi:g} | {_g(acc['max_component_err'])} | {_g(acc['math_md'], 2)} | "
                 f"{_g(d['max_component_err'])} | {_g(d['math_md'], 2)} |")
    return a, b


def _sweep_table(doc, key, field, label):
    """Tables 3 and 4 of `spanshade stability`: one row per decade, one column per method (max error, LSB)."""
    methods = doc["methods"]
    recs = {(r[field], r["method"]): r for r in doc.get(key, [])}
    decades = sorted({r[field] for r in doc.get(key, [])})
    lines = [f"| {label} | pixels | " + " | ".join(f"`{m}`" for m in methods) + " |",
             "|---|---|" + "---|" * len(methods)]
    last = decades[-1] if decades else None
    for d in decades:
        row_recs = [recs.get((d, m)) for m in methods]
        pixels = row_recs[0]["pixels"] if row_recs[0] else 0
        name = (f">= 1e{d}" if key == "by_conditioning" and d == last else f"1e{d}")
        cells = [("-" if r and r["pixels"] == 0 else _g(r["max_err_lsb"])) if r else "missing" for r in row_recs]
        lines.append(f"| {name} | {pixels} | " + " | ".join(cells) + " |")
    return lines


def _positional_table(doc):
    methods = []
    for r in doc["positional"]:
        if r["method"] not in methods:
            methods.append(r["method"])
    families = []
    for r in doc["positional"]:
        if r["family"] not in families:
            families.append(r["family"])
    cells = {(r["family"], r["method"]): r for r in doc["positional"]}
    lines = ["| family | bounded | pixels | " + " | ".join(f"`{m}`" for m in methods) +
             " | over bound | NaN / out of [0, 1] |", "|---|---|---|" + "---|" * (len(methods) + 2)]
    for fam in families:
        recs = [cells.get((fam, m)) for m in methods]
        bounded = any(r and r.get("bound_lsb") is not None for r in recs)
        over = sum(r.get("over_bound", 0) for r in recs if r)
        bad = sum(r["nan_or_out_of_range"] for r in recs if r)
        pixels = recs[0]["pixels"] if recs[0] else 0
        row = [fam, "yes" if bounded else "no", str(pixels)] + [_g(r["max_err_lsb"]) if r else "missing" for r in recs]
        lines.append("| " + " | ".join(row + [str(over), str(bad)]) + " |")
    lines += ["", "Documented behaviour:", ""]
    seen = set()
    for r in doc["positional"]:
        if r["family"] not in seen:
            seen.add(r["family"])
            lines.append(f"- {r['family']}: {r['behaviour']}")
    return lines


def section(path):
    doc = load(path)
    table1, total_bad = _error_table(doc)
    table2a, table2b = _drift_tables(doc)
    stable = [r["max_angle_rad"] for r in doc["recurrence_drift"] if r["form"] == "stable"]
    naive = [r["max_angle_rad"] for r in doc["recurrence_drift"] if r["form"] == "naive"]
    direct = [r["max_component_err"] for r in doc["linear_drift"] if r["form"] == "direct"]
    acc = [r["max_component_err"] for r in doc["linear_drift"] if r["form"] == "accumulate"]
    lines = ["## Stability: stiff and extreme inputs, float32 drift", "",
             f"From `spanshade stability{' --quick' if doc.get('quick') else ''} --json` (ISA {doc['isa']}).", "",
             "**Max error (LSB = 1/255) of every method against float64 standard Phong**, per input family. "
             "For NaN/Inf inputs the documented result is ambient only, and the error is against that. "
             f"Outputs that were NaN or outside [0, 1], over all families and methods: **{total_bad}**.", ""]
    lines += table1
    lines += ["", "Documented behaviour of each family (fallbacks named):", ""]
    lines += [f"- {f['name']}: {f['behaviour']}" for f in doc["families"]]
    lines += ["", "**Sphere-angle recurrence against float64 slerp** (`kernel/src/chebyshev.inl`, which runs it on the "
              "coefficient pair (cos p phi, sin p phi); pixels p = 0..l, phi = psi / l; max over "
              f"{doc.get('drift_trials', '?')} random arc planes). The MATH.md columns are the independent check's figures quoted in "
              "docs/MATH.md §7.4 (written for the recurrence on the 3D normal), where the sweeps overlap. "
              f"Largest drift: naive {_g(max(naive))} rad, stable {_g(max(stable))} rad.", ""]
    lines += table2a
    lines += ["", "**Linear normal against the float64 lerp of the same float32 inputs** (dN = (Nb - Na) / l, max "
              "component error over pixels 0..l; docs/MATH.md §7.3's figures are per segment of S = l px and state no psi). "
              f"Largest: repeated addition {_g(max(acc))}, direct evaluation {_g(max(direct))}.", ""]
    lines += table2b
    if doc.get("by_magnitude"):
        lines += ["", "**Max error (LSB) by the magnitude of the normals** (the decade of each span's largest end "
                  "component; benign random spans, psi up to 60 deg, 1-300 px, diffuse and specular n = 32; adaptive "
                  "at 0.5 LSB). Every shading method normalizes, so the magnitude should change nothing.", ""]
        lines += _sweep_table(doc, "by_magnitude", "decade", "magnitude")
    if doc.get("by_conditioning"):
        lines += ["", "**Max error (LSB) by the pixel's condition number** kappa = (\\|n0\\| + i \\|dn\\|) / "
                  "\\|P_i\\| (spans that end, start or pass near zero, and benign ones; each pixel in the decade of "
                  "its kappa). The exact methods take a recentred path on such spans, so kappa should not show.", ""]
        lines += _sweep_table(doc, "by_conditioning", "kappa_decade", "kappa")
    if doc.get("positional"):
        lines += ["", "**Point lights and a local viewer on hostile geometry**: max error (LSB) against float64 standard "
                  "Phong of every method that shades positional scenes (adaptive at 0.5 LSB). Bounded families are "
                  "held to float32 rounding (exact methods) or the tolerance (adaptive); in the others the float64 "
                  "reference itself turns on a cancellation of rounded positions (d -> 0, L = -V, V -> 0), and only "
                  "finite outputs in [0, 1] are required.", ""]
        lines += _positional_table(doc)
    lines.append("")
    return lines
