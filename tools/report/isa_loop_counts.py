#!/usr/bin/python3
"""Instructions per pixel of the span kernels' pixel loops, NEON beside SSE4.1 and AVX2, counted under qemu.

  isa_loop_counts.py --x86 build/bin/spanshade_crossarch --aarch64 build-aarch64/bin/spanshade_crossarch -o OUT.json

No timing: qemu-user translates every guest instruction, so time under emulation says nothing about a real core.
What it can say exactly is how many instructions run. Each (ISA, method, material) shades one span of N1 and one
of N2 pixels (`spanshade_crossarch probe`, the same ends, full vectors only) under qemu with one instruction per
translation block (-singlestep) and every executed block logged (-d exec,nochain) for the probe binary's own
.text (-dfilter; the binary is linked without PIE, the library statically). Instructions per pixel is the
difference of the two runs' counts over N2 - N1: everything per span and per process cancels, and what is left
is the pixel loop as it runs, including the loop's own branches and stores. The x86 ISAs run under qemu-x86_64
(-cpu Haswell: AVX2 and FMA; AVX-512 is not emulated by this qemu), the NEON ones under qemu-aarch64.
The binaries' exact-ieee kernels are also scanned for fused multiply-adds and estimates
(tools/crossarch/exact_ieee_scan.py; there must be none), recorded per ISA.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "crossarch"))
import exact_ieee_scan  # noqa: E402

N1, N2 = 1024, 2048
METHODS = ["floor", "exact", "exact-ieee", "exact-naive", "lyon", "gouraud", "adaptive"]
MATERIALS = ["diffuse", "specular"]
ARCHES = {
    "x86_64": {"qemu": ["qemu-x86_64", "-cpu", "Haswell"], "isas": ["sse41", "avx2"], "objdump": "objdump",
               "readelf": "readelf"},
    "aarch64": {"qemu": ["qemu-aarch64"], "isas": ["neon"], "objdump": "aarch64-linux-gnu-objdump",
                "readelf": "aarch64-linux-gnu-readelf"},
}


def text_range(readelf, binary):
    out = subprocess.run([readelf, "-SW", binary], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        m = re.search(r"\]\s+\.text\s+PROGBITS\s+([0-9a-f]+)\s+[0-9a-f]+\s+([0-9a-f]+)", line)
        if m:
            return int(m.group(1), 16), int(m.group(2), 16)
    raise RuntimeError(f"{binary}: no .text section")


def executed(qemu, binary, dfilter, isa, method, material, count):
    """Guest instructions executed inside .text by one probe run."""
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "exec.log")
        cmd = qemu + ["-singlestep", "-d", "exec,nochain", "-dfilter", dfilter, "-D", log, binary, "probe",
                      "--isa", isa, "--method", method, "--material", material, "--count", str(count)]
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        n = 0
        with open(log, errors="replace") as f:
            for line in f:
                if line.startswith("Trace "):
                    n += 1
        return n


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--x86", required=True, help="the x86-64 build's spanshade_crossarch")
    ap.add_argument("--aarch64", required=True, help="the AArch64 build's spanshade_crossarch")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    result = {"method": "qemu -singlestep -d exec,nochain over the probe's .text; (count(N2) - count(N1)) / "
                        "(N2 - N1)", "n1": N1, "n2": N2, "counts": [], "exact_ieee_scan": []}
    for arch, binary in (("x86_64", a.x86), ("aarch64", a.aarch64)):
        tools = ARCHES[arch]
        lo, size = text_range(tools["readelf"], binary)
        dfilter = f"0x{lo:x}+0x{size:x}"
        version = subprocess.run([tools["qemu"][0], "--version"], capture_output=True, text=True).stdout.split("\n")[0]
        result.setdefault("qemu", {})[arch] = version
        for isa in tools["isas"]:
            for method in METHODS:
                for material in MATERIALS:
                    c1 = executed(tools["qemu"], binary, dfilter, isa, method, material, N1)
                    c2 = executed(tools["qemu"], binary, dfilter, isa, method, material, N2)
                    per_pixel = (c2 - c1) / (N2 - N1)
                    result["counts"].append({"arch": arch, "isa": isa, "method": method, "material": material,
                                             "per_pixel": per_pixel, "count_n1": c1, "count_n2": c2})
                    print(f"isa_loop_counts: {isa:6} {method:12} {material:9} {per_pixel:7.3f} instructions/pixel",
                          file=sys.stderr)
            dis = exact_ieee_scan.disassemble(tools["objdump"], binary)
            kernels, bad = exact_ieee_scan.scan(dis, tools["objdump"], isa)
            result["exact_ieee_scan"].append({"arch": arch, "isa": isa, "kernels": kernels, "forbidden": bad[:20]})
    with open(a.output, "w") as f:
        json.dump(result, f, indent=1)
    problems = [s for s in result["exact_ieee_scan"] if s["forbidden"] or s["kernels"] == 0]
    for s in problems:
        print(f"isa_loop_counts: {s['isa']}: {s['kernels']} exact-ieee kernels, fused/estimate instructions: "
              f"{s['forbidden'][:3]}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
