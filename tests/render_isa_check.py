#!/usr/bin/python3
"""Every ISA renders the same picture: the cross-ISA contract (spanshade.h) checked on whole rendered images:

  render_isa_check.py --cli SPANSHADE --outdir DIR [--size 128x128] [--mesh M|default]... [--runner CMD]

`spanshade render MESH --material K --method M --isa I -o PNG` for every mesh, both materials, every method
and every ISA this CPU supports (`spanshade isas`; the others are skipped and listed). Then:
  exact-ieee: the PNG files are byte-identical across the ISAs;
  every other method: decoded images differ by at most 1 per channel between any two ISAs.
--runner: the emulator a cross build's CLI runs under (e.g. "qemu-aarch64").
At least two ISAs must be supported for the check to mean anything; with fewer it fails.
Exits 1 with one line per problem.
"""
import argparse
import itertools
import os
import shlex
import subprocess
import sys

from PIL import Image

ISAS = ["scalar", "sse41", "avx2", "avx512", "neon"]
METHODS = ["exact-naive", "exact", "exact-ieee", "gouraud", "lyon", "angular", "bisection", "adaptive", "floor"]
MATERIALS = ["diffuse", "specular"]
DEFAULT_MESH = "default"  # --mesh value meaning: no mesh argument, render's own default


def supported_isas(cli):
    out = subprocess.run(cli + ["isas"], check=True, capture_output=True, text=True).stdout
    ok = {line.split()[0] for line in out.splitlines() if " supported" in line}
    return [i for i in ISAS if i in ok]


def render(cli, mesh, material, method, isa, size, path):
    cmd = cli + ["render"] + ([mesh] if mesh else []) + ["--material", material, "--method", method, "--isa", isa,
                                                        "--size", size, "-o", path]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")


def max_channel_diff(a, b):
    if a.size != b.size:
        return None
    pa, pb = a.convert("RGBA").tobytes(), b.convert("RGBA").tobytes()
    return max((abs(x - y) for x, y in zip(pa, pb)), default=0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", required=True)
    ap.add_argument("--outdir", required=True)
    ap.add_argument("--size", default="128x128")
    ap.add_argument("--runner", default="", help="emulator command the CLI runs under (cross builds)")
    ap.add_argument("--mesh", action="append", default=[],
                    help=f"mesh path, or '{DEFAULT_MESH}' for render's default (procedural) mesh")
    a = ap.parse_args()
    meshes = ["" if m == DEFAULT_MESH else m for m in (a.mesh or [DEFAULT_MESH])]
    os.makedirs(a.outdir, exist_ok=True)
    cli = shlex.split(a.runner) + [a.cli]
    isas = supported_isas(cli)
    skipped = [i for i in ISAS if i not in isas]
    if len(isas) < 2:
        sys.exit(f"render_isa_check.py: only {isas} supported: nothing to compare")
    problems = []
    compared = 0
    for mesh, material, method in itertools.product(meshes, MATERIALS, METHODS):
        label = f"{os.path.basename(mesh) or 'default mesh'} / {material} / {method}"
        stem = f"{os.path.splitext(os.path.basename(mesh))[0] or 'default'}_{material}_{method}"
        paths = {}
        for isa in isas:
            paths[isa] = os.path.join(a.outdir, f"{stem}_{isa}.png")
            render(cli, mesh, material, method, isa, a.size, paths[isa])
        base = isas[0]
        for isa in isas[1:]:
            compared += 1
            if method == "exact-ieee":
                with open(paths[base], "rb") as f0, open(paths[isa], "rb") as f1:
                    if f0.read() != f1.read():
                        problems.append(f"{label}: {isa} PNG differs from {base} (exact-ieee must be byte-identical)")
                continue
            with Image.open(paths[base]) as i0, Image.open(paths[isa]) as i1:
                d = max_channel_diff(i0, i1)
            if d is None or d > 1:
                problems.append(f"{label}: {isa} differs from {base} by {d if d is not None else 'size'} per channel "
                                "(at most 1 allowed)")
        # Every pair, not only against the first ISA: 1 LSB from scalar each way could be 2 apart.
        if method != "exact-ieee":
            for x, y in itertools.combinations(isas[1:], 2):
                with Image.open(paths[x]) as i0, Image.open(paths[y]) as i1:
                    d = max_channel_diff(i0, i1)
                if d is None or d > 1:
                    problems.append(f"{label}: {y} differs from {x} by {d} per channel (at most 1 allowed)")
    for p in problems:
        print(f"render_isa_check.py: {p}")
    print(f"render_isa_check.py: {len(meshes)} mesh(es) x {len(MATERIALS)} materials x {len(METHODS)} methods, "
          f"ISAs {', '.join(isas)}" + (f" (skipped, not supported: {', '.join(skipped)})" if skipped else "") +
          f", {a.size}: {compared} comparisons against {isas[0]}, {len(problems)} problem(s)")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
