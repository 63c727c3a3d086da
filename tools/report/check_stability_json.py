#!/usr/bin/python3
"""Checks `spanshade stability --json` output for properties (for CI; no timing is involved).

  check_stability_json.py STABILITY.json

- every family of FAMILIES and every shading method has a max-error record,
  with a finite error and pixels shaded (the "length 0, 1, 2, 3" family too: counts 1-3 shade pixels);
- no NaN or out-of-[0, 1] output anywhere (nan_or_out_of_range == 0);
- the drift sweep covers l in {16, 64, 256, 1024, 4096, 8192, 65535} x psi in {1, 10, 60} deg for both
  recurrence forms and both linear forms;
- the stable recurrence stays below 1e-5 rad and direct evaluation N0 + i dN below 1e-6 everywhere;
- the magnitude table (by_magnitude) has every decade -45..38 and the conditioning table (by_conditioning) every
  kappa decade 0..7, each for every method, with pixels, finite errors and no NaN / out-of-[0, 1] output; the
  exact methods stay below EXACT_MAX_LSB in both (float32 rounding at any magnitude and conditioning);
- the positional table (point lights and a local viewer on hostile geometry) has every family of
  POSITIONAL_FAMILIES for every positional method, with pixels, finite errors, no NaN / out-of-[0, 1] output, and
  no pixel over the bound where the record has one (bound_lsb).
Exits 1 with one line per problem.
"""
import json
import math
import sys

METHODS = ["exact-naive", "exact", "exact-ieee", "gouraud", "lyon", "angular", "bisection", "adaptive"]
# The hostile-input families the library documents a behaviour for, by the names `spanshade stability` gives
# them (tools/stability/families.cpp).
FAMILIES = [
    "psi 0 (identical ends)", "psi 179-179.99 (nearly antipodal)", "antipodal (Na + Nb = 0)",
    "psi 95-178 (> 90 deg)", "zero-length normals", "denormal normals (2^-140, 1e-41)",
    "huge normals (2^100, 1e30)", "NaN components", "Inf components", "overflowing end (n0 + m dn beyond float)",
    "non-unit ends (ratio 1000, 4, edge-interpolated)", "length 0, 1, 2, 3", "length 2^k - 1, 2^k, 2^k + 1",
    "length 8192, 65535", "tolerance 0", "tolerance 1e-6", "tolerance 1e6", "exponent 0", "exponent 1",
    "exponent 1000", "exponent 2.5 (non-integer)", "light parallel to the surface",
]
LENGTHS = [16, 64, 256, 1024, 4096, 8192, 65535]
PSIS = [1.0, 10.0, 60.0]
MAGNITUDE_DECADES = list(range(-45, 39))
KAPPA_DECADES = list(range(0, 8))
EXACT_METHODS = ["exact-naive", "exact", "exact-ieee"]
# spanshade.h's derived exact bound (Sum kd + n Sum ks) 4e-5 + 1e-6 at the sweeps' materials (kd 0.9 diffuse;
# kd 0.5, ks 0.4, n = 32 specular): 255 * ((0.5 + 32 * 0.4) * 4e-5 + 1e-6) = 0.136 LSB.
EXACT_MAX_LSB = 0.14
STABLE_MAX_RAD = 1e-5
# tools/cli/positional_hostile.cpp's families and the methods that shade positional scenes.
POSITIONAL_FAMILIES = [
    "light on the surface (d = 0 at a pixel)", "light behind the surface", "1/w crosses zero",
    "1/w -> 0 (positions x 2^-100)", "positions x 2^60", "positions x 2^-60", "viewer at the surface",
]
POSITIONAL_METHODS = ["exact-naive", "exact", "exact-ieee", "adaptive", "floor"]
DIRECT_MAX_ERR = 1e-6


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def check(doc):
    problems = []
    if doc.get("methods") != METHODS:
        problems.append(f"methods {doc.get('methods')} != {METHODS}")
    names = [f.get("name") for f in doc.get("families", [])]
    problems += [f"family '{f}' missing" for f in FAMILIES if f not in names]
    cells = {}
    for r in doc.get("max_error", []):
        key = (r.get("family"), r.get("method"))
        if key in cells:
            problems.append(f"duplicate max_error record {key}")
        cells[key] = r
    for fam in FAMILIES:
        for m in METHODS:
            r = cells.get((fam, m))
            if r is None:
                problems.append(f"no max_error record for {fam} / {m}")
                continue
            if not finite(r.get("max_err_lsb")):
                problems.append(f"{fam} / {m}: max_err_lsb {r.get('max_err_lsb')} is not a finite number")
            if not (isinstance(r.get("pixels"), int) and r["pixels"] > 0):
                problems.append(f"{fam} / {m}: no pixels shaded")
            if r.get("nan_or_out_of_range") != 0:
                problems.append(f"{fam} / {m}: {r.get('nan_or_out_of_range')} NaN or out-of-[0, 1] outputs")

    for table, forms, field, limit_form, limit in (
            ("recurrence_drift", ("naive", "stable"), "max_angle_rad", "stable", STABLE_MAX_RAD),
            ("linear_drift", ("accumulate", "direct"), "max_component_err", "direct", DIRECT_MAX_ERR)):
        recs = {(r.get("length"), float(r.get("psi_deg", -1)), r.get("form")): r for r in doc.get(table, [])}
        for length in LENGTHS:
            for psi in PSIS:
                for form in forms:
                    r = recs.get((length, psi, form))
                    if r is None:
                        problems.append(f"{table}: no record for l = {length}, psi = {psi:g}, {form}")
                        continue
                    v = r.get(field)
                    if not finite(v):
                        problems.append(f"{table} l = {length}, psi = {psi:g}, {form}: {field} {v} not finite")
                    elif form == limit_form and not v < limit:
                        problems.append(f"{table} l = {length}, psi = {psi:g}, {form}: {field} {v:.3g} >= {limit:g}")
        for (length, psi, form), r in recs.items():
            if form == limit_form and finite(r.get(field)) and not r[field] < limit:
                if length not in LENGTHS or psi not in PSIS:
                    problems.append(f"{table} l = {length}, psi = {psi:g}, {form}: {field} {r[field]:.3g} >= {limit:g}")
    positional = {(r.get("family"), r.get("method")): r for r in doc.get("positional", [])}
    for fam in POSITIONAL_FAMILIES:
        for m in POSITIONAL_METHODS:
            r = positional.get((fam, m))
            if r is None:
                problems.append(f"positional: no record for {fam} / {m}")
                continue
            if not finite(r.get("max_err_lsb")):
                problems.append(f"positional {fam} / {m}: max_err_lsb {r.get('max_err_lsb')} is not a finite number")
            if not (isinstance(r.get("pixels"), int) and r["pixels"] > 0):
                problems.append(f"positional {fam} / {m}: no pixels shaded")
            if r.get("nan_or_out_of_range") != 0:
                problems.append(f"positional {fam} / {m}: {r.get('nan_or_out_of_range')} NaN or out-of-[0, 1] outputs")
            if r.get("bound_lsb") is not None and (r.get("over_bound") != 0 or not r["max_err_lsb"] <= r["bound_lsb"]):
                problems.append(f"positional {fam} / {m}: {r.get('over_bound')} pixels over the bound "
                                f"{r['bound_lsb']:.3g} LSB (max {r.get('max_err_lsb')})")
    for key, field, decades in (("by_magnitude", "decade", MAGNITUDE_DECADES),
                                ("by_conditioning", "kappa_decade", KAPPA_DECADES)):
        recs = {(r.get(field), r.get("method")): r for r in doc.get(key, [])}
        for d in decades:
            for m in METHODS:
                r = recs.get((d, m))
                if r is None:
                    problems.append(f"{key}: no record for {field} {d}, {m}")
                    continue
                if not (isinstance(r.get("pixels"), int) and r["pixels"] > 0):
                    problems.append(f"{key} {field} {d} / {m}: no pixels")
                if not finite(r.get("max_err_lsb")):
                    problems.append(f"{key} {field} {d} / {m}: max_err_lsb {r.get('max_err_lsb')} not finite")
                elif m in EXACT_METHODS and not r["max_err_lsb"] < EXACT_MAX_LSB:
                    problems.append(f"{key} {field} {d} / {m}: {r['max_err_lsb']:.3g} LSB >= {EXACT_MAX_LSB}")
                if r.get("nan_or_out_of_range") != 0:
                    problems.append(f"{key} {field} {d} / {m}: {r.get('nan_or_out_of_range')} NaN or out-of-[0, 1]")
    return problems


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        doc = json.load(f)
    problems = check(doc)
    for p in problems:
        print(f"check_stability_json.py: {sys.argv[1]}: {p}")
    if problems:
        sys.exit(1)
    print(f"check_stability_json.py: {sys.argv[1]}: {len(FAMILIES)} families x {len(METHODS)} methods, "
          f"drift {len(LENGTHS)} lengths x {len(PSIS)} angles: ok")


if __name__ == "__main__":
    main()
