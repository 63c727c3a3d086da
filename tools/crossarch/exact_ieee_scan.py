#!/usr/bin/python3
"""exact-ieee's no-contraction contract, checked on the machine code: no fused multiply-add and no hardware
reciprocal (square root) estimate in the exact-ieee kernels of the diffuse and integer-exponent variants.

  exact_ieee_scan.py --objdump OBJDUMP --binary FILE --isa I [--isa I]...

FILE is any binary holding the statically linked library (spanshade_crossarch, spanshade_kernel_tests). gcc contracts
a * b + c into an FMA by default on AArch64 (clang within expressions on every target), which the library's
-ffp-contract=off forbids; an explicit vfma (ops.hpp) or a rsqrt/rcp estimate in an exact-ieee path would change
its bits on some ISA. A non-integer exponent goes through xsimd's exp/log, whose FMAs the contract exempts, so
those variants are not scanned. Exits 1 if a kernel holds such an instruction or if no kernel was found.
"""
import argparse
import re
import subprocess
import sys

FORBIDDEN = {
    "x86_64": re.compile(r"\bv?f(n)?m(add|sub)\w*|\bv?rsqrt\w*|\bv?rcp\w*"),
    "aarch64": re.compile(r"\bf(n)?ml[as]\b|\bf(n)?m(add|sub)\b|\bfrecp[es]\b|\bfrsqrt[es]\b"),
}
EXACT_IEEE = 2                  # spanshade::Method::exact_ieee
BITWISE_VARIANTS = (0, 1, 3, 4)  # kernel_table.hpp: diffuse and integer-exponent variants


def disassemble(objdump, binary):
    return subprocess.run([objdump, "-d", "--no-show-raw-insn", "-C", binary], check=True, capture_output=True,
                          text=True).stdout


def scan(dis, objdump, isa):
    """(number of exact-ieee kernels of `isa` in the disassembly `dis`, their offending lines)."""
    arch = "aarch64" if isa == "neon" or "aarch64" in objdump else "x86_64"
    bad, kernels, inside = [], 0, False
    for line in dis.splitlines():
        head = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if head:
            name = head.group(1)
            inside = (f"spanshade::{isa}::span_kernel<" in name or f"spanshade::{isa}::triangle_kernel<" in name) \
                and f"(spanshade::Method){EXACT_IEEE}," in name \
                and any(f"(spanshade::detail::Variant){v}>" in name for v in BITWISE_VARIANTS)
            kernels += 1 if inside else 0
            continue
        if inside and "\t" in line and FORBIDDEN[arch].search(line.split("\t", 1)[1]):
            bad.append(line.strip())
    return kernels, bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objdump", default="objdump")
    ap.add_argument("--binary", required=True)
    ap.add_argument("--isa", action="append", required=True)
    a = ap.parse_args()
    failed = False
    dis = disassemble(a.objdump, a.binary)  # once: a large binary takes tens of seconds
    for isa in a.isa:
        kernels, bad = scan(dis, a.objdump, isa)
        print(f"exact_ieee_scan: {isa}: {kernels} exact-ieee kernels (diffuse, integer n), "
              f"{len(bad)} fused or estimated instructions" + "".join(f"\n  {b}" for b in bad[:5]))
        failed = failed or kernels == 0 or bool(bad)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
