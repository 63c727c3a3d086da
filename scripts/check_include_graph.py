#!/usr/bin/env python3
"""Checks that the include graph runs only downward: kernel <- raster <- tools <- bench.

Every #include of every C/C++ file under the project's source directories is resolved to the project file it
names (relative to the including file first, then by path suffix anywhere in the tree, as the targets' include
directories would find it); includes that name no project file are system or third-party headers and are
skipped. The include is an error when the file it reaches belongs to a part the includer may not use:

  * a library's private sources (kernel/src, raster/*.cpp|hpp) are for that library alone; the kernel's
    tests, tools and fuzzers reach only the internals spanshade_internal exports (EXPORTED below);
  * the installed headers (kernel/include) include only installed headers;
  * nothing includes a part above it (raster nothing of tools, tools nothing of bench, ...);
  * a relative path ("../x") never leaves the includer's part: another part is reached through its target.

Exit status 0 when clean, 1 with one line per violation. Usage: check_include_graph.py [SOURCE_DIR]
"""
import os
import re
import sys

# Parts, by path prefix (the longest prefix wins), each with the parts it may include. A part may always
# include itself.
PARTS = {
    "kernel/include": [],
    "kernel/src": ["kernel/include"],
    "kernel/reference": ["kernel/include"],
    "raster/include": ["kernel/include"],
    "raster": ["kernel/include", "kernel/reference", "raster/include"],
    "tools": ["kernel/include", "kernel:exported", "kernel/reference", "raster/include"],
    "bench": ["kernel/include", "kernel/reference", "raster/include", "tools"],
    "tests/support": ["kernel/include", "kernel/reference"],
    "tests/kernel": ["kernel/include", "kernel:exported", "kernel/reference", "tests/support"],
    "tests/c": ["kernel/include"],
    "tests/raster": ["kernel/include", "kernel/reference", "raster/include", "tests/support"],
    "tests/tools": ["kernel/include", "kernel/reference", "raster/include", "tools", "tests/support"],
    "tests/consumer": ["kernel/include"],
    "fuzz": ["kernel/include", "kernel:exported", "kernel/reference", "raster/include"],
}
# The kernel internals spanshade_internal exports (kernel/CMakeLists.txt); every other kernel/src file is
# the kernel's alone.
EXPORTED = {"kernel/src/shader_state.hpp", "kernel/src/method_traits.hpp", "kernel/src/chebyshev.inl"}
SOURCE_SUFFIXES = (".c", ".cpp", ".h", ".hpp", ".inl")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def part_of(rel):
    best = None
    for prefix in PARTS:
        if rel == prefix or rel.startswith(prefix + "/"):
            if best is None or len(prefix) > len(best):
                best = prefix
    return best


def project_files(root):
    files = []
    for top in sorted({p.split("/")[0] for p in PARTS}):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames[:] = sorted(d for d in dirnames if not d.startswith("build") and d != "corpus")
            for name in sorted(filenames):
                if name.endswith(SOURCE_SUFFIXES):
                    files.append(os.path.relpath(os.path.join(dirpath, name), root).replace(os.sep, "/"))
    return files


def allowed(includer_part, target):
    target_part = part_of(target)
    if target_part is None or target_part == includer_part:
        return True
    uses = PARTS[includer_part]
    return target_part in uses or (target in EXPORTED and "kernel:exported" in uses)


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    files = project_files(root)
    known = set(files)
    violations = []
    for rel in files:
        includer_part = part_of(rel)
        if includer_part is None:
            continue
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
        for number, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            name = m.group(2).strip()
            where = f"{rel}:{number}: #include {m.group(1)}{name}{'>' if m.group(1) == '<' else chr(34)}"
            if m.group(1) == '"':
                local = os.path.normpath(os.path.join(os.path.dirname(rel), name)).replace(os.sep, "/")
                if local in known:
                    if part_of(local) != includer_part:
                        violations.append(f"{where}: a relative path into {part_of(local)}/ (link its target instead)")
                    continue
            candidates = [p for p in files if p == name or p.endswith("/" + name)]
            if not candidates:
                continue  # a system or third-party header
            if not any(allowed(includer_part, c) for c in candidates):
                violations.append(f"{where}: {candidates[0]} is not for {includer_part}/ "
                                  f"(it may include: {', '.join([includer_part] + PARTS[includer_part])})")
    for v in violations:
        print(v)
    if violations:
        print(f"check_include_graph: {len(violations)} include(s) against the layering "
              "kernel <- raster <- tools <- bench (scripts/check_include_graph.py)")
        return 1
    print(f"check_include_graph: {len(files)} files, every include within its part or below it")
    return 0


if __name__ == "__main__":
    sys.exit(main())
