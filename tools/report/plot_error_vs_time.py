#!/usr/bin/python3
"""Error against time, one plot per material, from `spanshade bench --json` output.

  plot_error_vs_time.py BENCH.json [--outdir docs/images]

x = ns/pixel of the shading (total time / total pixels over every captured frame of that material),
y = largest error in LSB against float64 Phong over those frames (log scale); one point per
method x tolerance x ISA x entry point (marker shape = ISA, colour = method; filled = shade_spans(),
hollow = shade_triangle()). The Pareto front (no other point is both faster and more accurate) is drawn.
Writes error_vs_time_<material>.png.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_data as bd  # noqa: E402

MARKERS = {"scalar": "o", "sse41": "s", "avx2": "^", "avx512": "D", "neon": "v"}
ERR_FLOOR = 1e-4  # LSB; an error of exactly zero is drawn here (a log axis has no zero)


def pareto(points):
    """Points (x, y, ...) not dominated by another with x' <= x and y' <= y, sorted by x."""
    front = []
    best_y = float("inf")
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best_y:
            front.append(p)
            best_y = p[1]
    return front


def plot_material(records, material, path):
    summary = bd.per_method_summary(records, material)
    if not summary:
        return False
    methods = sorted({k[0].partition("@")[0] for k in summary}, key=lambda m: bd.METHOD_ORDER.index(m))
    colours = {m: plt.cm.tab10(i % 10) for i, m in enumerate(bd.METHOD_ORDER)}
    fig, ax = plt.subplots(figsize=(11.5, 6), dpi=110)
    points = []
    order = sorted(summary.items(), key=lambda kv: (bd.sort_key_label(kv[0][0]), kv[0][1], kv[0][2]))
    for (label, entry, isa), s in order:
        if s["ns"] is None:
            continue
        method, _, tol = label.partition("@")
        y = max(s["max_err"], ERR_FLOOR)
        points.append((s["ns"], y, label, entry, isa))
        if entry == "spans":
            style = dict(color=colours[method], edgecolors="black", linewidths=0.4)
        else:  # shade_triangle(): the same marker, hollow, in the method's colour
            style = dict(facecolors="none", edgecolors=colours[method], linewidths=1.4)
        ax.scatter(s["ns"], y, marker=MARKERS.get(isa, "x"), s=42, zorder=3, **style)
        if tol:
            ax.annotate(f"{tol}", (s["ns"], y), textcoords="offset points", xytext=(4, 3), fontsize=7)
    front = pareto(points)
    ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="grey", lw=1.2, zorder=2,
            label="Pareto front")
    for i, p in enumerate(front):
        name = p[2] if p[3] == "spans" else f"{p[2]} (tri)"
        # Alternate below / above: neighbours on the front are often close in both axes.
        ax.annotate(f"{name}/{p[4]}", (p[0], p[1]), textcoords="offset points", xytext=(4, -10 if i % 2 == 0 else 6),
                    fontsize=7, color="dimgrey")
    for m in methods:
        ax.scatter([], [], color=colours[m], marker="o", label=m)
    for isa, mk in MARKERS.items():
        if any(k[2] == isa for k in summary):
            ax.scatter([], [], color="lightgrey", edgecolors="black", linewidths=0.4, marker=mk, label=isa)
    ax.scatter([], [], color="black", marker="o", label="filled: shade_spans() (entry spans)")
    if any(k[1] == "triangles" for k in summary):
        ax.scatter([], [], facecolors="none", edgecolors="black", linewidths=1.4, marker="o",
                   label="hollow: shade_triangle() (entry triangles)")
    ax.set_yscale("log")
    ax.set_xscale("log")
    ax.set_xlabel("shading time, ns/pixel (all captured frames; log scale)")
    ax.set_ylabel(f"max error vs float64 Phong, LSB (log; 0 drawn at {ERR_FLOOR:g})")
    ax.set_title(f"spanshade bench: error against time, material '{material}' (labels: adaptive tolerance)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: the points fill the axes
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json")
    ap.add_argument("--outdir", default="docs/images")
    a = ap.parse_args()
    _, records = bd.load(a.json)
    os.makedirs(a.outdir, exist_ok=True)
    wrote = []
    for material in bd.MATERIALS:
        path = os.path.join(a.outdir, f"error_vs_time_{material}.png")
        if plot_material(records, material, path):
            wrote.append(path)
    if not wrote:
        sys.exit(f"plot_error_vs_time.py: no shading records in {a.json}")
    for p in wrote:
        print(p)


if __name__ == "__main__":
    main()
