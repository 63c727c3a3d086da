"""The "ARM (NEON): instructions per pixel" section of BENCHMARKS.md, from tools/report/isa_loop_counts.py output.

Every figure comes from that file (instructions executed, counted under qemu); nothing here is a timing. When the
file is absent (no AArch64 build: scripts/report.sh says why), the section says so instead of showing numbers.
"""
import json
import os

LANES = {"scalar": 1, "sse41": 4, "avx2": 8, "avx512": 16, "neon": 4}
ORDER = ["neon", "sse41", "avx2"]


def section(path, skipped_reason=None):
    lines = ["## ARM (AArch64 NEON): instructions per pixel", ""]
    lines.append("No timings for `neon`: it is tested under qemu-user (`scripts/cross-aarch64.sh`), which "
                 "translates every guest instruction into host code, so time under emulation says nothing about an "
                 "ARM core. What emulation does give exactly is the number of instructions each pixel loop "
                 "executes, which is what a reader with ARM hardware can set against a core's issue width "
                 "(`neon` has 4 lanes, like `sse41`; `avx2` has 8).")
    lines.append("")
    if not path or not os.path.exists(path):
        lines.append(f"*Not measured in this report: {skipped_reason or 'no instruction-count file'}.*")
        lines.append("")
        return lines
    with open(path) as f:
        doc = json.load(f)
    n1, n2 = doc["n1"], doc["n2"]
    lines.append(f"Counted by `tools/report/isa_loop_counts.py`: one span of {n1} and one of {n2} pixels (5 degrees "
                 f"between the end normals, one light, whole vectors only) through `shade_span()`, each run under "
                 f"qemu with one instruction per translation block and every executed block logged "
                 f"(`-singlestep -d exec,nochain`, filtered to the probe's own code, which holds the statically "
                 f"linked library); instructions per pixel = (count({n2}) - count({n1})) / {n2 - n1}, so per-span "
                 f"and per-process work cancels and the pixel loop is left as it runs, with its branches, "
                 f"stores and packing. x86 under `qemu-x86_64 -cpu Haswell` (this qemu has no AVX-512), AArch64 "
                 f"under `qemu-aarch64`; qemu: " + "; ".join(f"{k} {v}" for k, v in sorted(doc.get("qemu", {}).items()))
                 + ". Specular: n = 32, ks = 0.5.")
    lines.append("")
    cells = {(r["isa"], r["method"], r["material"]): r["per_pixel"] for r in doc["counts"]}
    isas = [i for i in ORDER if any(k[0] == i for k in cells)]
    methods = []
    for r in doc["counts"]:
        if r["method"] not in methods:
            methods.append(r["method"])
    for material in ("diffuse", "specular"):
        header = f"| {material} | " + " | ".join(f"`{i}` ({LANES.get(i, '?')} lanes)" for i in isas)
        header += " | neon / sse41 | neon / avx2 |"
        lines.append(header)
        lines.append("|---|" + "---:|" * (len(isas) + 2))
        for m in methods:
            row = [f"`{m}`"]
            for i in isas:
                v = cells.get((i, m, material))
                row.append("" if v is None else f"{v:.2f}")
            for other in ("sse41", "avx2"):
                a, b = cells.get(("neon", m, material)), cells.get((other, m, material))
                row.append(f"{a / b:.2f}" if a and b else "")
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    scans = doc.get("exact_ieee_scan", [])
    if scans:
        parts = []
        for s in scans:
            verdict = "none" if not s["forbidden"] else f"{len(s['forbidden'])} found, e.g. `{s['forbidden'][0]}`"
            parts.append(f"`{s['isa']}` ({s['kernels']} kernels): {verdict}")
        lines.append("Fused multiply-adds and hardware estimates in the `exact-ieee` kernels' disassembly (the "
                     "same script; there must be none, or `exact-ieee` could not round alike everywhere): "
                     + "; ".join(parts) + ".")
        lines.append("")
    return lines
