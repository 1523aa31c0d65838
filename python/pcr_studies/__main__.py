"""Run the paper's studies through the PCR FMUs (fmpy), and the poster's PyBullet study.

Usage (also scripts/run_studies.py, or the pcr-studies command):
  python -m pcr_studies [STUDY ...] [--fast] [--out DIR] [--paths circle,helix]
                        [--workers N] [--scheduler ADDRESS]

STUDY is one of trajectories, stiffness, rotation, workspace, rigid, pybullet,
wrench, or all (default: all). Each study writes into DIR/<study>/ (default
out/studies/<study>/) and prints where its files went. --fast runs few
samples (the test mode). The workspace study runs on Dask: a LocalCluster
of --workers processes (default 2), or the existing cluster at --scheduler
(as scripts/run_design.sh does). The FMUs must be built first (scripts/build_fmus.sh);
rods are drawn from `pcr --centerlines` when the CLI is built, else straight.
The pybullet study (the poster's rigid 6-RUS in PyBullet) needs no FMU but
the CLI (`pcr urdf`, `pcr rigid-fk`: cargo build --release --bin pcr).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time
from pathlib import Path

from . import STUDIES
from .paths import default_out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("studies", nargs="*", default=["all"], choices=[*STUDIES, "all"], metavar="STUDY")
    ap.add_argument("--fast", action="store_true", help="few samples (test mode)")
    ap.add_argument("--out", type=Path, help="base output folder (default out/studies)")
    ap.add_argument("--paths", default="circle,helix", help="trajectories: circle, helix or both")
    ap.add_argument("--workers", type=int, default=2, help="workspace: LocalCluster workers (default 2)")
    ap.add_argument("--scheduler", help="workspace: address of an existing Dask scheduler")
    args = ap.parse_args(argv)
    todo = STUDIES if "all" in args.studies else args.studies
    for name in todo:
        mod = importlib.import_module(f"pcr_studies.{name}")
        folder = (args.out / name) if args.out else default_out(name)
        t0 = time.perf_counter()
        kwargs = {"paths": tuple(args.paths.split(","))} if name == "trajectories" else {}
        if name == "workspace":
            kwargs = {"processes": args.workers, "scheduler": args.scheduler}
        mod.run(folder, fast=args.fast, **kwargs)
        print(f"[{name}] done in {time.perf_counter() - t0:.1f} s: figures, CSV and summary.json in {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
