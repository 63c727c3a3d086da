#!/usr/bin/python3
"""Instructions per vector of the pixel loops, counted on the disassembly (every ISA, AVX-512 included, which
valgrind and qemu cannot run), for the library and for the reference design of bench/lean_loop.hpp.

  loop_static_count.py --objects DIR [--objdump objdump] [-o loop_static.json] [--exponent 32]

DIR is a build directory: the library's kernel objects (kernel/CMakeFiles/spanshade.dir/src/isa_<isa>.cpp.o) and
the reference's (bench/CMakeFiles/spanshade_lean_loop.dir/lean_loop_<isa>.cpp.o) are read with objdump -d.

For each kernel function (the library's shade_batches<Arch, Method, Variant>, the reference's kernel<Kind,
Specular, OneLight, Output>) the pixel loops are the innermost loops that store to the caller's memory (a vector
store not relative to the stack): one per output, told apart by their stores (float: one store, no shift; rgba:
one store after the shifts of the packing; both: two stores). The count per vector is the path one iteration
takes from the loop head to its back edge: straight code, forward branches not taken (their targets are the
rare paths the compiler laid out of line), and the jump into the straight run of squarings of the specular
power taken at the entry that leaves `squarings` multiplies (n = 32: 5). callgrind's counts (loop_instructions.py)
check the method where valgrind runs.
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

METHODS = {"1": "exact", "8": "floor"}
VARIANTS = {"0": ("diffuse", 4), "1": ("specular", 4), "3": ("diffuse", 1), "4": ("specular", 1)}
OUTPUTS = {"0": "float", "1": "rgba", "2": "both"}
INSN = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")


def functions(objdump, path):
    """{demangled name: [(address, mnemonic, operands)]}"""
    text = subprocess.run([objdump, "-d", "--no-show-raw-insn", "-C", path], capture_output=True, text=True,
                          check=True).stdout
    out, name, body = {}, None, []
    for line in text.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            if name:
                out[name] = body
            name, body = m.group(1), []
            continue
        m = INSN.match(line)
        if m and name:
            ops = re.sub(r"\s+#.*$", "", m.group(3)).strip()
            body.append((int(m.group(1), 16), m.group(2), ops))
    if name:
        out[name] = body
    return out


def branch_target(mnemonic, ops):
    if not mnemonic.startswith("j"):
        return None
    m = re.match(r"^([0-9a-f]+)\s", ops + " ")
    return int(m.group(1), 16) if m else None


def operands(ops):
    """The operands of an AT&T instruction, split at the commas outside parentheses."""
    out, depth, cur = [], 0, ""
    for ch in ops:
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
            continue
        depth += ch == "("
        depth -= ch == ")"
        cur += ch
    return out + [cur.strip()] if cur.strip() else out


def is_output_store(mnemonic, ops):
    """A vector (or, one lane, scalar) store whose destination is memory not relative to the stack or frame
    pointer: the caller's outputs."""
    if not re.match(r"^v?mov(up|ap|dqu|dqa|ss|d)?\w*$", mnemonic):
        return False
    parts = operands(ops)
    if len(parts) != 2:
        return False
    dest = parts[1]
    if "(" not in dest or "%rsp" in dest or "%rbp" in dest or "%rip" in dest:
        return False
    if mnemonic == "mov":  # one lane: the packed pixel from a general register
        return re.match(r"%(e[a-z]{2}|r\d+d)$", parts[0]) is not None
    return re.match(r"%[xyz]mm", parts[0]) is not None


def is_square(mnemonic, ops):
    regs = operands(ops)
    return mnemonic in ("vmulps", "mulps", "vmulss", "mulss") and len(set(regs)) == 1 and len(regs) in (2, 3)


def loops(body):
    """(head index, back-edge index) of every backward branch."""
    index = {a: i for i, (a, _, _) in enumerate(body)}
    out = []
    for i, (a, mn, ops) in enumerate(body):
        t = branch_target(mn, ops)
        if t is not None and t <= a and t in index:
            out.append((index[t], i))
    return out


def hot_path(body, head, back, squarings):
    """Instructions one iteration executes, or None where the path cannot be told statically."""
    index = {a: i for i, (a, _, _) in enumerate(body)}
    i, count = head, 0
    while count < 2000:
        a, mn, ops = body[i]
        count += 1
        if i == back:
            return count
        t = branch_target(mn, ops)
        if mn.startswith("jmp") and "*" in ops:  # the power's jump into its run of squarings
            j = i + 1
            while j < len(body) and not is_square(*body[j][1:]):
                j += 1
            run = j
            while run < len(body) and is_square(*body[run][1:]):
                run += 1
            if run - j < 8:
                return None
            i = run - squarings
            continue
        if t is not None:
            if mn == "jmp":
                if t not in index:
                    return None
                i = index[t]
                continue
            if t < a:
                return None  # an inner loop
        i += 1
    return None


def output_of(body, head, back):
    stores = [(mn, ops) for _, mn, ops in body[head:back + 1] if is_output_store(mn, ops)]
    shifts = any(mn in ("vpslld", "pslld", "shl", "sal") for _, mn, _ in body[head:back + 1])
    if len(stores) == 1:
        return "rgba" if shifts else "float"
    if len(stores) == 2 and shifts:
        return "both"
    return None


def pixel_loops(body, squarings):
    """{output: instructions per vector} of a kernel function's pixel loops (the first loop per output: the
    common path's)."""
    found = {}
    ls = loops(body)
    for head, back in ls:
        if not any(is_output_store(mn, ops) for _, mn, ops in body[head:back + 1]):
            continue
        if any(h > head and b < back for h, b in ls if (h, b) != (head, back)
               and any(is_output_store(mn, ops) for _, mn, ops in body[h:b + 1])):
            continue  # not innermost among the loops that store
        out = output_of(body, head, back)
        if out and out not in found:
            n = hot_path(body, head, back, squarings)
            if n is not None:
                found[out] = n
    return found


def library(objdump, path, isa, squarings):
    rows = []
    pat = re.compile(r"shade_batches<[^,]+(?:<[^>]*>)?, \(spanshade::Method\)(\d+), \(spanshade::detail::Variant\)(\d)>")
    for name, body in functions(objdump, path).items():
        m = pat.search(name)
        if not m or m.group(1) not in METHODS or m.group(2) not in VARIANTS:
            continue
        material, lights = VARIANTS[m.group(2)]
        for out, n in pixel_loops(body, squarings).items():
            rows.append({"kernel": "lib", "isa": isa, "method": METHODS[m.group(1)], "material": material,
                         "lights": lights, "output": out, "per_vector": n})
    return rows


def reference(objdump, path, isa, squarings):
    rows = []
    pat = re.compile(r"lean::\w+::kernel<\(spanshade::bench::lean::Kind\)(\d), (true|false), (true|false), "
                     r"\(spanshade::bench::lean::Output\)(\d)>")
    for name, body in functions(objdump, path).items():
        m = pat.search(name)
        if not m:
            continue
        method = "exact" if m.group(1) == "0" else "floor"
        material = "specular" if m.group(2) == "true" else "diffuse"
        lights = 1 if m.group(3) == "true" else 4
        out = OUTPUTS[m.group(4)]
        found = pixel_loops(body, squarings)
        if out in found:
            rows.append({"kernel": "ref", "isa": isa, "method": method, "material": material, "lights": lights,
                         "output": out, "per_vector": found[out]})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objects", required=True, help="the build directory")
    ap.add_argument("--objdump", default="objdump")
    ap.add_argument("--exponent", type=int, default=32, help="the specular exponent (a power of two)")
    ap.add_argument("-o", "--output", default="loop_static.json")
    a = ap.parse_args()
    squarings = (a.exponent & -a.exponent).bit_length() - 1
    if a.exponent != 1 << squarings:
        sys.exit("loop_static_count.py: --exponent must be a power of two (the squarings alone)")
    rows = []
    for path in sorted(glob.glob(os.path.join(a.objects, "kernel/CMakeFiles/spanshade.dir/src/isa_*.cpp.o"))):
        isa = re.search(r"isa_(\w+)\.cpp\.o$", path).group(1)
        rows += library(a.objdump, path, isa, squarings)
    for path in sorted(glob.glob(os.path.join(a.objects, "bench/CMakeFiles/spanshade_lean_loop.dir/lean_loop_*.cpp.o"))):
        isa = re.search(r"lean_loop_(\w+)\.cpp\.o$", path).group(1)
        rows += reference(a.objdump, path, isa, squarings)
    if not rows:
        sys.exit(f"loop_static_count.py: no kernel objects under {a.objects}")
    with open(a.output, "w") as f:
        json.dump({"tool": "objdump -d, the hot path of each pixel loop", "exponent": a.exponent, "loops": rows},
                  f, indent=1)
    print(a.output)


if __name__ == "__main__":
    main()
