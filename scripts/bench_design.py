#!/usr/bin/env python3
"""Scaling of the design study on Dask: the same designs on 1 and on 2 (or more) workers.

Usage:
  PY="$(scripts/venv.sh)"; "$PY" scripts/bench_design.py [--designs N] [--full] [--workers 1,2]

Runs N hypercube designs (default 16, the studies' fast sampling unless
--full) on a LocalCluster of each worker count, into fresh folders (no
design is skipped), and prints the wall time (first submit to last row,
without the cluster's start), the time per design, the speed-up against
one worker and what 1,000 designs would take at that rate. A bench, not a
test: it prints figures and asserts nothing. Run it on an otherwise idle
machine: the CPU share of each task's wall time shows how much of it the
task got (below 100 %: other processes took the cores).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("PCR_NO_PROGRESS", "1")

import numpy as np  # noqa: E402

from pcr_studies import design, design_space  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--designs", type=int, default=16)
    ap.add_argument("--full", action="store_true", help="the studies' full sampling (slow)")
    ap.add_argument("--workers", default="1,2", help="worker counts to compare (default 1,2)")
    args = ap.parse_args(argv)
    counts = [int(w) for w in args.workers.split(",")]
    designs = design_space.latin_hypercube(args.designs)
    mode = "full" if args.full else "fast"
    print(f"bench_design: {len(designs)} designs ({mode} sampling), {os.cpu_count()} cores")
    base = None
    with tempfile.TemporaryDirectory() as tmp:
        for w in counts:
            res = design.sweep(designs, Path(tmp) / f"w{w}", fast=not args.full, workers=w, figures=False)
            frame = res["table"].frame()
            task = frame["seconds"]
            wall = res["wall_s"]
            base = wall if base is None else base
            speedup = base / wall
            per = wall / len(designs)
            cpu = frame["cpu_seconds"]
            status = {str(s): int((frame["status"] == s).sum()) for s in set(frame["status"])}
            print(f"  {w} worker(s): {wall:7.1f} s wall, {per:6.2f} s per design "
                  f"(task {np.mean(task):.2f} s mean, {np.max(task):.2f} s max, "
                  f"CPU {np.mean(cpu):.2f} s mean = {np.sum(cpu) / np.sum(task):.0%} of its wall time), "
                  f"speed-up vs {counts[0]} worker(s) {speedup:4.2f}x; "
                  f"1,000 designs at this rate: {1000 * per / 60:6.1f} min; rows {status}")
            for d, s, why in zip(frame["design"], frame["status"], frame["reason"]):
                if s != "ok":
                    print(f"    {d}: {s}: {why}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
