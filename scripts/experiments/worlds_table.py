#!/usr/bin/env python3
"""Success per world and per tag of a scripts/experiments/worlds.sh benchmark.

    python3 scripts/experiments/worlds_table.py OUTDIR

Reads OUTDIR/worlds/index.yaml (no YAML module needed: one flow map per line) and every run's
OUTDIR/runs/<world>/<setting>/seed_<N>/summary.json; prints Markdown tables.
"""
import glob
import json
import os
import re
import sys


def worlds(index):
    out = []
    for line in open(index):
        m = re.match(r"\s*- \{name: (\S+), seed: (\d+), .*tags: \[([^\]]*)\]", line)
        if m:
            out.append((m.group(1), int(m.group(2)), [t.strip() for t in m.group(3).split(",") if t.strip()]))
    return out


def main():
    root = sys.argv[1]
    rows, per_tag, total = [], {}, [0, 0]
    for name, seed, tags in worlds(os.path.join(root, "worlds", "index.yaml")):
        outcomes = []
        for s in sorted(glob.glob(os.path.join(root, "runs", name, "**", "summary.json"), recursive=True)):
            with open(s) as f:
                j = json.load(f)
            outcomes.append((j["seed"], j["outcome"], j["success"]))
        ok = sum(1 for _, _, good in outcomes if good)
        fails = ", ".join("%d %s" % (sd, o) for sd, o, good in outcomes if not good)
        rows.append((name, seed, tags, ok, len(outcomes), fails))
        total[0] += ok
        total[1] += len(outcomes)
        for t in tags:
            a = per_tag.setdefault(t, [0, 0, 0])
            a[0] += ok
            a[1] += len(outcomes)
            a[2] += 1
    print("| world | tags | success | failed seeds |\n|---|---|---|---|")
    for name, seed, tags, ok, n, fails in rows:
        print("| %s | %s | %d/%d | %s |" % (name, ", ".join(tags), ok, n, fails))
    print("\n| tag | worlds | success |\n|---|---|---|")
    for t in sorted(per_tag):
        ok, n, w = per_tag[t]
        print("| %s | %d | %d/%d |" % (t, w, ok, n))
    print("\nall: %d/%d" % tuple(total))


if __name__ == "__main__":
    main()
