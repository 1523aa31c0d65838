"""Compare the helix CSVs that cosim3_dlopen wrote on each platform.

Usage: python compare_csv.py [--tol T] REFERENCE.csv OTHER.csv...

Every OTHER must have REFERENCE's header and number of rows (at least 10),
only finite numbers, and agree with it within T (default 1e-9) in every
column. Prints the largest difference of each file; exit status 1 if any
check fails.
"""
import argparse
import csv
import math
import sys


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(f"{path}: no data rows")
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("reference")
    ap.add_argument("others", nargs="+")
    a = ap.parse_args()
    head, ref = read(a.reference)
    bad = 0
    if len(ref) < 10 or not all(math.isfinite(x) for r in ref for x in r):
        print(f"{a.reference}: {len(ref)} rows or non-finite values", file=sys.stderr)
        bad += 1
    for path in a.others:
        h, rows = read(path)
        if h != head or len(rows) != len(ref):
            print(f"{path}: header or row count ({len(rows)}) differs from {a.reference}", file=sys.stderr)
            bad += 1
            continue
        worst, where = 0.0, None
        for i, (r, s) in enumerate(zip(ref, rows)):
            for name, x, y in zip(head, r, s):
                d = abs(x - y) if math.isfinite(y) else math.inf
                if d > worst or (math.isnan(d)):
                    worst, where = d, (i, name)
        print(f"    {path}: {len(rows)} rows, max |difference| {worst:.3e}"
              + (f" (row {where[0]}, {where[1]})" if where else ""))
        if not worst <= a.tol:
            print(f"{path}: differs by {worst:g} > {a.tol:g}", file=sys.stderr)
            bad += 1
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
