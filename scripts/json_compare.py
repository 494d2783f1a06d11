#!/usr/bin/env python3
"""Compare two JSON files (or JSON Lines files, one value per line) as parsed values.

    json_compare.py [--lines] [--skip KEY]... [--tolerance REL] A B

Every key of A must be in B with an equal value (B may have more keys: outputs are extended,
never renamed); lists must have the same length. Numbers are equal when they are within REL
of each other (relative; default 0: the same double, whichever way each file printed it,
3 and 3.0 alike); a key named by --skip (at any depth) is not compared (measured wall times).
Prints every difference, at most 20, and exits 1 if there is any.
"""
import argparse
import json
import sys


def numbers_equal(a, b, tol):
    if a == b:
        return True
    return tol > 0 and abs(a - b) <= tol * max(abs(a), abs(b))


def compare(a, b, path, skip, tol, out):
    if isinstance(a, dict):
        if not isinstance(b, dict):
            out.append(f"{path}: object in A, {type(b).__name__} in B")
            return
        for k, v in a.items():
            if k in skip:
                continue
            if k not in b:
                out.append(f"{path}.{k}: missing in B")
            else:
                compare(v, b[k], f"{path}.{k}", skip, tol, out)
    elif isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            out.append(f"{path}: list of {len(a)} in A, {len(b) if isinstance(b, list) else type(b).__name__} in B")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare(x, y, f"{path}[{i}]", skip, tol, out)
    elif isinstance(a, bool) or isinstance(b, bool) or a is None or b is None or isinstance(a, str):
        if a != b or type(a) is not type(b):
            out.append(f"{path}: {json.dumps(a)} in A, {json.dumps(b)} in B")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if not numbers_equal(a, b, tol):
            out.append(f"{path}: {a!r} in A, {b!r} in B")
    else:
        out.append(f"{path}: {json.dumps(a)} in A, {json.dumps(b)} in B")


def load(path, lines):
    with open(path, encoding="utf-8") as f:
        if lines:
            return [json.loads(line) for line in f if line.strip()]
        return json.load(f)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--lines", action="store_true", help="JSON Lines: one value per line")
    p.add_argument("--skip", action="append", default=[], help="a key not compared (any depth)")
    p.add_argument("--tolerance", type=float, default=0.0, help="relative tolerance of numbers")
    p.add_argument("a")
    p.add_argument("b")
    args = p.parse_args()
    try:
        a, b = load(args.a, args.lines), load(args.b, args.lines)
    except (OSError, ValueError) as e:
        print(f"json_compare: {e}")
        return 1
    out = []
    compare(a, b, "$", set(args.skip), args.tolerance, out)
    for line in out[:20]:
        print(f"  {line}")
    if len(out) > 20:
        print(f"  ... {len(out) - 20} more")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())
