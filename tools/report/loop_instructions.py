#!/usr/bin/python3
"""Instruction counts of the span kernels: runs spanshade_loop_count under callgrind and writes JSON.

  loop_instructions.py --bin DIR [-o loop_instructions.json] [--valgrind valgrind]

spanshade_loop_count (bench/loop_count.cpp) dumps one callgrind count per configuration: the library's
shade_spans() and the reference design (bench/lean_loop.hpp) over 16 spans of 64 and of 128 pixels, and
shade_span() called once per span at 1, 4, 8, 16 pixels. From them, per ISA valgrind runs (valgrind has no
AVX-512: that ISA is absent here) x method x material x lights x output:
  per_vector: instructions per vector of the pixel loop, (count(128) - count(64)) / (calls x spans x vectors
              added); the setup and plumbing of a span cancel;
  per_span:   instructions per span outside its pixel loop, count(64) / (calls x spans) - 64 / W x per_vector;
and per shade_span() call (library) against the reference's instructions per span of a batch. Counts are
exact and repeatable (callgrind counts the instructions executed, not time).
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

WIDTH = {"scalar": 1, "sse41": 4, "avx2": 8, "avx512": 16}
SPANS, CALLS = 16, 4


def run_counts(binary, valgrind):
    """Returns {dump name: instructions} from one callgrind run of spanshade_loop_count."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        proc = subprocess.run([valgrind, "--tool=callgrind", "--collect-atstart=no", f"--callgrind-out-file={out}",
                               binary], capture_output=True, text=True)
        if proc.returncode != 0:
            sys.exit(f"loop_instructions.py: {binary} under callgrind failed:\n{proc.stderr[-2000:]}")
        counts = {}
        for path in glob.glob(out + "*"):
            name, total = None, None
            with open(path) as f:
                for line in f:
                    if line.startswith("desc: Trigger: Client Request: "):
                        name = line.split("Client Request: ", 1)[1].strip()
                    elif line.startswith("summary:") or line.startswith("totals:"):
                        total = int(line.split()[1])
            if name is not None and total is not None:
                counts[name] = total
        return counts, proc.stdout


def build(counts):
    loops, calls = [], []
    pat = re.compile(r"^loop/(lib|ref)/([^/]+)/([^/]+)/([^/]+)/lights:(\d+)/out:([^/]+)/len:(\d+)$")
    groups = {}
    for name, n in counts.items():
        m = pat.match(name)
        if m:
            kernel, method, isa, material, lights, out, length = m.groups()
            groups.setdefault((method, isa, material, int(lights), out, kernel), {})[int(length)] = n
    for (method, isa, material, lights, out, kernel), by_len in sorted(groups.items()):
        if 64 not in by_len or 128 not in by_len:
            continue
        w = WIDTH[isa]
        per_vector = (by_len[128] - by_len[64]) / (CALLS * SPANS * (64 // w))
        per_span = by_len[64] / (CALLS * SPANS) - (64 // w) * per_vector
        loops.append({"kernel": kernel, "method": method, "isa": isa, "material": material, "lights": lights,
                      "output": out, "per_vector": round(per_vector, 2), "per_span": round(per_span, 1)})
    cpat = re.compile(r"^(call|callref)/([^/]+)/([^/]+)/([^/]+)/lights:(\d+)/out:([^/]+)/len:(\d+)$")
    for name, n in sorted(counts.items()):
        m = cpat.match(name)
        if m:
            kind, method, isa, material, lights, out, length = m.groups()
            calls.append({"kernel": "lib" if kind == "call" else "ref", "method": method, "isa": isa,
                          "material": material, "lights": int(lights), "output": out, "length": int(length),
                          "per_span": round(n / SPANS, 1)})
    return loops, calls


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="directory holding spanshade_loop_count")
    ap.add_argument("--valgrind", default="valgrind")
    ap.add_argument("-o", "--output", default="loop_instructions.json")
    a = ap.parse_args()
    binary = os.path.join(a.bin, "spanshade_loop_count")
    if not os.path.exists(binary):
        sys.exit(f"loop_instructions.py: no {binary} (built only where valgrind/callgrind.h is installed)")
    counts, stdout = run_counts(binary, a.valgrind)
    loops, calls = build(counts)
    version = subprocess.run([a.valgrind, "--version"], capture_output=True, text=True).stdout.strip()
    doc = {"tool": f"{version} --tool=callgrind", "command": f"{a.valgrind} --tool=callgrind --collect-atstart=no {binary}",
           "skipped": [line for line in stdout.splitlines() if line.startswith("skipped")],
           "spans": SPANS, "calls": CALLS, "loops": loops, "calls_per_span": calls}
    with open(a.output, "w") as f:
        json.dump(doc, f, indent=1)
    print(a.output)


if __name__ == "__main__":
    main()
