#!/usr/bin/python3
"""Checks the layout of a BENCHMARKS.md that make_benchmarks_md.py wrote (for CI; no figure is judged).

  check_benchmarks_md.py BENCHMARKS.md [--max-lines N]

- the main file is under N lines (default 250: one screen of summary, then short sections that link out);
- it opens with the summary table, then the error-against-time plots, and ends with machine and commands;
- every relative link in it and in the appendices it links (docs/benchmarks/*.md) resolves to a file, beside the
  file or, for the repository's own documents when the report was written elsewhere, in the repository; and each
  appendix links back.
Exits 1 with one line per problem.
"""
import argparse
import os
import re
import sys

LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def resolves(base, target):
    return any(os.path.exists(os.path.normpath(os.path.join(d, target))) for d in (base, REPO))


def local_links(path):
    with open(path) as f:
        text = f.read()
    return text, [t for t in LINK.findall(text) if "://" not in t]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("main")
    ap.add_argument("--max-lines", type=int, default=250)
    a = ap.parse_args()
    problems = []
    text, links = local_links(a.main)
    lines = text.splitlines()
    if len(lines) >= a.max_lines:
        problems.append(f"{a.main}: {len(lines)} lines, the main file must stay under {a.max_lines}")
    titles = [ln for ln in lines if ln.startswith("## ")]
    if titles[:2] != ["## Summary", "## Error against time"]:
        problems.append(f"{a.main}: opens with {titles[:2]}, not the summary and the error-against-time plots")
    if not titles or not titles[-1].startswith("## Machine"):
        problems.append(f"{a.main}: its last section is {titles[-1:]}, not machine and commands")
    base = os.path.dirname(os.path.abspath(a.main))
    for target in links:
        if not resolves(base, target):
            problems.append(f"{a.main}: link to {target}, which does not exist")
            continue
        path = os.path.normpath(os.path.join(base, target))
        if not (target.startswith("docs/benchmarks/") and target.endswith(".md")):
            continue
        # An appendix: its own links resolve, and one of them is the main file.
        _, inner = local_links(path)
        back = [t for t in inner if os.path.normpath(os.path.join(os.path.dirname(path), t)) == os.path.abspath(a.main)]
        if not back:
            problems.append(f"{path}: no link back to {a.main}")
        for t in inner:
            if not resolves(os.path.dirname(path), t):
                problems.append(f"{path}: link to {t}, which does not exist")
    for p in problems:
        print(p)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
