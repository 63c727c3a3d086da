"""The "ARM (NEON): instructions per pixel" section of BENCHMARKS.md and its appendix, from
tools/report/isa_loop_counts.py output.

Every figure comes from that file (instructions executed, counted under qemu); nothing here is a timing. When the
file is absent (no AArch64 build: scripts/report.sh says why), the section says so instead of showing numbers.
"""
import json
import os

LANES = {"scalar": 1, "sse41": 4, "avx2": 8, "avx512": 16, "neon": 4}
ORDER = ["neon", "sse41", "avx2"]


TITLE = "## ARM (AArch64 NEON): instructions per pixel"


def _load(path):
    if not path or not os.path.exists(path):
        return None
    with open(path) as f:
        doc = json.load(f)
    return doc, {(r["isa"], r["method"], r["material"]): r["per_pixel"] for r in doc["counts"]}


def _scan_sentence(doc):
    """What the scan of the `exact-ieee` kernels' disassembly found, or None if the file has no scan."""
    scans = doc.get("exact_ieee_scan", [])
    if not scans:
        return None
    parts = []
    for s in scans:
        verdict = "none" if not s["forbidden"] else f"{len(s['forbidden'])} found, e.g. `{s['forbidden'][0]}`"
        parts.append(f"`{s['isa']}` ({s['kernels']} kernels): {verdict}")
    return ("Fused multiply-adds and hardware estimates in the `exact-ieee` kernels' disassembly (the same script; "
            "there must be none, or `exact-ieee` could not round alike everywhere): " + "; ".join(parts) + ".")


def section(path, skipped_reason=None, appendix_link=None):
    """The main file's section: why there are no NEON timings, and the range of NEON's counts against x86's."""
    lines = [TITLE, ""]
    loaded = _load(path)
    if loaded is None:
        return lines + ["No timings for `neon` (qemu-user only runs it here), and no instruction counts in this "
                        f"report: {skipped_reason or 'no instruction-count file'}.", ""]
    doc, cells = loaded
    ratios = []
    for other in ("sse41", "avx2"):
        vals = [v / cells[(other, m, mat)] for (isa, m, mat), v in cells.items()
                if isa == "neon" and cells.get((other, m, mat))]
        if vals:
            ratios.append(f"{min(vals):.2f}-{max(vals):.2f} times as many as `{other}`'s ({LANES[other]} lanes)")
    scan = _scan_sentence(doc)
    lines.append("No timings for `neon`: it runs here under qemu-user only, whose time says nothing about an ARM core. "
                 f"Counted exactly under emulation instead, `neon`'s pixel loops ({LANES['neon']} lanes) execute "
                 "per pixel "
                 + " and ".join(ratios) + " instructions, over every method and material."
                 + (" " + scan if scan else "") + (f" The counts: {appendix_link}." if appendix_link else ""))
    return lines + [""]


def appendix(path):
    loaded = _load(path)
    if loaded is None:
        return []
    lines = [TITLE, ""]
    lines.append("No timings for `neon`: it is tested under qemu-user (`scripts/cross-aarch64.sh`), which "
                 "translates every guest instruction into host code, so time under emulation says nothing about an "
                 "ARM core. What emulation does give exactly is the number of instructions each pixel loop "
                 "executes, which is what a reader with ARM hardware can set against a core's issue width "
                 "(`neon` has 4 lanes, like `sse41`; `avx2` has 8).")
    lines.append("")
    doc, cells = loaded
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
    scan = _scan_sentence(doc)
    if scan:
        lines += [scan, ""]
    return lines
