#!/usr/bin/env python3
"""Compares the probe histories of two output trees byte for byte.

    tests/tools/compare_outputs.py BEFORE AFTER

Every probes.csv (and eigen.csv) under BEFORE must exist under AFTER with the same
bytes; summary.json's final probe values and status must be equal too (its timings and
statistics of effort may differ). Prints one line per file and exits 1 on any
difference, naming the first differing row and column.
"""
import json
import pathlib
import sys


def first_difference(a: bytes, b: bytes) -> str:
    la, lb = a.decode().splitlines(), b.decode().splitlines()
    for i, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            header = la[0].split(",")
            for j, (u, v) in enumerate(zip(x.split(","), y.split(","))):
                if u != v:
                    col = header[j] if j < len(header) else str(j)
                    return f"row {i}, column {col}: {u} != {v}"
            return f"row {i}: {x!r} != {y!r}"
    return f"{len(la)} rows != {len(lb)} rows"


def main() -> int:
    before, after = map(pathlib.Path, sys.argv[1:3])
    files = sorted(p for p in before.rglob("*.csv"))
    if not files:
        print(f"no CSV files under {before}")
        return 1
    bad = 0
    for f in files:
        rel = f.relative_to(before)
        g = after / rel
        if not g.exists():
            print(f"MISSING  {rel}")
            bad += 1
            continue
        a, b = f.read_bytes(), g.read_bytes()
        if a == b:
            print(f"same     {rel} ({len(a.splitlines())} rows)")
        else:
            print(f"DIFFERS  {rel}: {first_difference(a, b)}")
            bad += 1
    for s in sorted(before.rglob("summary.json")):
        rel = s.relative_to(before)
        t = after / rel
        if not t.exists():
            print(f"MISSING  {rel}")
            bad += 1
            continue
        x, y = json.loads(s.read_text()), json.loads(t.read_text())
        for key in ("status", "final_probes"):
            if x.get(key) != y.get(key):
                print(f"DIFFERS  {rel}: {key}: {x.get(key)} != {y.get(key)}")
                bad += 1
    print(f"{len(files)} probe files compared, {bad} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
