#!/usr/bin/env python3
"""Prints the analytic tables of docs/MATH.md (float64, standard library only).

Every figure in those tables is a closed form or a dense float64 sweep of one, evaluated here; none is a
timing or a float32 measurement (those come from `spanshade stability`, `spanshade accuracy` and the tests).
`--check FILE` exits 1 if a table printed here is missing, word for word, from FILE (tests/math_doc.cmake
runs it on docs/MATH.md, so the document cannot drift from its formulas).
"""
import argparse
import math
import os
import re
import sys

LSB = 1.0 / 255.0
DEG = math.pi / 180.0


def kernel_constant(source, name):
    """The value of `inline constexpr float <name> = <value>f;` in kernel/src/<source>."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "kernel", "src", source)
    with open(path, encoding="utf-8") as f:
        m = re.search(r"inline constexpr float " + name + r" = ([0-9.eE+-]+)f;", f.read())
    if m is None:
        sys.exit(f"math_tables.py: no constant {name} in {path}")
    return float(m.group(1))


def nlerp_angle(t, psi, rho=1.0):
    """Angle from N_a of normalize((1-t) N_a + t rho N_b) for unit N_a, N_b psi apart."""
    return math.atan2(t * rho * math.sin(psi), 1.0 - t + t * rho * math.cos(psi))


def slerp_gap(psi, rho=1.0, steps=4000):
    """max over t of |nlerp angle - slerp angle| (rad), by a dense sweep."""
    return max(abs(nlerp_angle(k / steps, psi, rho) - k / steps * psi) for k in range(steps + 1))


def specular_slope(n):
    """M_n = max over theta of |d/dtheta cos^n theta| = sqrt(n) ((n-1)/n)^((n-1)/2)."""
    if n == 0:
        return 0.0
    if n <= 1:
        return 1.0
    return math.sqrt(n) * ((n - 1.0) / n) ** (0.5 * (n - 1.0))


def largest_psi(bound_of_psi, limit):
    """Largest psi (deg, 0.01 steps) with bound_of_psi(psi rad) <= limit; bound increasing in psi."""
    lo, hi = 0.0, 179.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        (lo, hi) = (mid, hi) if bound_of_psi(mid * DEG) <= limit else (lo, mid)
    return lo


def residual_budget(kd, ks, n, budget):
    """Largest d with kd d + ks (1 - (1-d)^n) <= budget (kernel/src/adaptive_budget.cpp's residual_budget)."""
    err = lambda d: kd * d + (ks * -math.expm1(n * math.log1p(-d)) if n > 0 else 0.0)
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        (lo, hi) = (mid, hi) if err(mid) <= budget else (lo, mid)
    return lo


def fmt(x, digits=3):
    if x == 0:
        return "0"
    if abs(x) >= 1e-2 and abs(x) < 1e4:
        return f"{x:.{digits}g}"
    return f"{x:.{digits - 1}e}".replace("e-0", "e-").replace("e+0", "e")


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def tables():
    t = {}
    # Slerp against standard Phong between unit ends (section 4.1).
    rows = []
    for psi_deg in (10, 16, 20, 32, 45, 60, 90, 120):
        psi = psi_deg * DEG
        gap = slerp_gap(psi)
        approx = psi ** 3 / (36.0 * math.sqrt(3.0))
        diffuse = 2.0 * math.sin(0.5 * gap) / LSB
        spec = [min(1.0, specular_slope(n) * gap) / LSB for n in (8, 32, 128)]
        rows.append([f"{psi_deg}", fmt(gap / DEG), fmt(approx / DEG), fmt(gap / approx, 4), fmt(diffuse)] +
                    [fmt(s) for s in spec])
    t["slerp_gap"] = table(["psi (deg)", "max gap (deg)", "psi^3/(36 sqrt 3) (deg)", "ratio", "diffuse (LSB)",
                            "spec n=8 (LSB)", "n=32", "n=128"], rows)
    # Largest psi at which slerp stays within a tolerance of standard Phong (section 4.1).
    rows = []
    for tol in (0.5, 1.0):
        cells = [fmt(largest_psi(lambda p: 2.0 * math.sin(0.5 * slerp_gap(p, steps=800)), tol * LSB), 3)]
        for n in (8, 32, 128):
            cells.append(fmt(largest_psi(lambda p, n=n: specular_slope(n) * slerp_gap(p, steps=800), tol * LSB), 3))
        rows.append([f"{tol} LSB"] + cells)
    t["slerp_limit"] = table(["tolerance", "diffuse (deg)", "spec n=8", "n=32", "n=128"], rows)
    # Non-unit ends (section 4.2): nlerp of the unit ends against nlerp of the real ends.
    rows = []
    for psi_deg, alpha_deg in ((10, 20), (10, 60), (30, 40), (60, 40)):
        psi, rho = psi_deg * DEG, math.cos(0.5 * alpha_deg * DEG)
        steps = 4000
        unit_vs_real = max(abs(nlerp_angle(k / steps, psi) - nlerp_angle(k / steps, psi, rho))
                           for k in range(steps + 1))
        slerp_vs_real = slerp_gap(psi, rho)
        rows.append([f"{psi_deg}", fmt(rho, 4), fmt(unit_vs_real / DEG),
                     fmt(2 * math.sin(0.5 * unit_vs_real) / LSB), fmt(slerp_vs_real / DEG),
                     fmt(2 * math.sin(0.5 * slerp_vs_real) / LSB)])
    t["end_length"] = table(["psi (deg)", "rho", "unit-end nlerp vs Phong (deg)", "(diffuse LSB)",
                             "unit-end slerp vs Phong (deg)", "(diffuse LSB)"], rows)
    # The residual d_1 = 1 - cos(psi/2) and the level ratio (section 5.1).
    rows = [[f"{p}", fmt(1.0 - math.cos(0.5 * p * DEG), 4), fmt(100.0 * (1.0 - math.cos(0.5 * p * DEG)), 3) + " %"]
            for p in (16, 32, 90, 120, 180)]
    t["residual"] = table(["psi (deg)", "d_1 = 1 - cos(psi/2)", "as a percentage"], rows)
    # Specular threshold, the paper's and the corrected one (section 10, E1).
    rows = []
    delta = 0.5 * LSB
    for n in (1, 8, 32, 128):
        paper = 2.0 * (1.0 + delta) ** (2.0 / n) - 1.0
        right = 2.0 * (1.0 - delta) ** (2.0 / n) - 1.0
        rows.append([f"{n}", f"{paper:.5f}", f"{right:.5f}", fmt(math.acos(right) / DEG)])
    t["threshold"] = table(["n", "paper: 2(1+delta)^(2/n) - 1", "corrected: 2(1-delta)^(2/n) - 1",
                            "largest segment angle (deg)"], rows)
    # The paper's two-term specular expansion against the exact value (section 10, E2).
    rows = []
    for n, eta_deg in ((4, 5), (10, 10), (32, 2), (32, 10), (100, 5)):
        eta = eta_deg * DEG
        exact = 1.0 - math.cos(0.5 * eta) ** n
        paper = 1.0 - math.sqrt(2.0) ** n / 2.0 ** n - math.sqrt(2.0) ** n / 2.0 ** n * n * math.cos(eta) / 2.0
        rows.append([f"{n}", f"{eta_deg}", fmt(exact), fmt(paper, 4), fmt(n * (1.0 - math.cos(0.5 * eta)))])
    t["delta_s"] = table(["n", "eta (deg)", "exact 1 - cos^n(eta/2)", "paper's two terms", "bound n d"], rows)
    # Residual budgets prepare() derives (section 5.3): half of 0.98 tolerance, k = 1 units.
    rows = []
    for tol in (0.5, 1.0):
        for n in (0, 8, 32, 128):
            budget = 0.5 * 0.98 * tol * LSB
            d = residual_budget(1.0, 1.0 if n else 0.0, n, budget)
            chi = 2.0 * math.acos(1.0 - d)  # segment angle psi/2^j with d = 1 - cos(chi/2)
            rows.append([f"{tol}", "diffuse" if n == 0 else f"{n}", fmt(d), fmt(chi / DEG)])
    t["d_max"] = table(["tolerance (LSB)", "exponent", "d_max", "largest segment angle (deg)"], rows)
    # Gouraud's terminator error and Lyon's length error (sections 6.4, 6.5), unit ends.
    rows = []
    for p in (5, 10, 16, 32, 45, 60, 90):
        e = math.sin(0.5 * p * DEG) ** 2
        lyon = abs(1.0 - math.sqrt(1.0 - e) * (1.0 + e / 2.0 + 3.0 * e * e / 8.0))
        rows.append([f"{p}", fmt(0.5 * math.sin(0.5 * p * DEG) / LSB), fmt(lyon), fmt(lyon / LSB),
                     fmt(5.0 * e ** 3 / 16.0)])
    t["baselines"] = table(["psi (deg)", "gouraud diffuse (LSB)", "lyon max abs(len - 1)", "lyon diffuse (LSB)",
                            "5 e^3/16"], rows)
    # Tier 1's third-derivative constant (docs/MATH.md §5.9): max over x, c of |g'''|, g(x) = cos(atan x - c).
    h, best = 1e-3, 0.0
    for ci in range(0, 181, 2):
        c = ci * DEG
        g = lambda x: math.cos(math.atan(x) - c)
        for xi in range(-3000, 3001, 5):
            x = xi / 1000.0
            d3 = (g(x + 2 * h) - 2 * g(x + h) + 2 * g(x - h) - g(x - 2 * h)) / (2 * h ** 3)
            best = max(best, abs(d3))
    node_factor = 1.0 / (72.0 * math.sqrt(3.0))
    # The kernel's constant itself, so that the table (and with it docs/MATH.md) says what the code uses.
    fit_cubic = kernel_constant("method_adaptive.inl", "kFitCubic")
    if fit_cubic < 4.95 * node_factor:
        sys.exit(f"math_tables.py: kFitCubic = {fit_cubic} is below 4.95 / (72 sqrt 3) = {4.95 * node_factor:.6f}")
    t["tier1"] = table(["quantity", "value"], [
        ["max over x, c of g'''(x), g(x) = cos(atan x - c) (sweep)", fmt(best, 4)],
        ["analytic bound the kernel uses", "4.95"],
        ["1 / (72 sqrt 3): quadratic through 3 equally spaced nodes, per unit of m^3 max abs(f''')", fmt(node_factor, 4)],
        ["4.95 / (72 sqrt 3)", fmt(4.95 * node_factor, 4)],
        ["kernel's coefficient kFitCubic (kernel/src/method_adaptive.inl)", fmt(fit_cubic, 4)],
    ])
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", metavar="FILE", help="fail unless every table appears verbatim in FILE")
    args = ap.parse_args()
    t = tables()
    if not args.check:
        for name, text in t.items():
            print(f"<!-- math_tables.py: {name} -->\n{text}\n")
        return 0
    doc = open(args.check, encoding="utf-8").read()
    missing = [name for name, text in t.items() if text not in doc]
    for name in missing:
        print(f"{args.check}: table '{name}' differs from tools/report/math_tables.py's:\n{t[name]}\n", file=sys.stderr)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
