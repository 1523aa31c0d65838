#!/usr/bin/env bash
# Design-space exploration on Dask: sweep robot designs (a Latin hypercube over
# r, kappa, L, t, b, l1 within +-30 % of PACOMA, plus PACOMA) through the FMUs.
# Usage: scripts/run_design.sh [--fast] [--designs N] [--csv FILE] [--workers N]
#                              [--scheduler ADDRESS] [--out DIR] [--no-figures]
#   --fast               the studies' fast sampling (minutes instead of hours)
#   --designs N          hypercube designs (default 64)
#   --workers N          LocalCluster worker processes (default: one per core)
#   --scheduler ADDRESS  use an existing Dask cluster (tcp://host:8786) instead
#   --out DIR            output folder (default out/design): designs.parquet,
#                        designs.csv, pareto.png, sensitivity.png; a re-run
#                        with the same DIR skips the designs already done
# Builds the FMUs first if they are missing (scripts/build_fmus.sh --host), and the pcr
# CLI (the default parameters: pcr params --json) if there is none.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
case "${1:-}" in -h|--help) sed -n '2,14p' "$0"; exit 0 ;; esac
if [ ! -f "$root/target/fmu/PcrForward.fmu" ] || [ ! -f "$root/target/fmu/PcrInverse.fmu" ]; then
  bash "$root/scripts/build_fmus.sh" --host >&2
fi
if [ -z "${PCR_CLI:-}" ] && [ ! -x "$root/target/release/pcr" ] && [ ! -x "$root/target/debug/pcr" ]; then
  (cd "$root" && cargo build --release --quiet --bin pcr) >&2
fi
PY="$("$root/scripts/venv.sh")"
exec "$PY" -m pcr_studies.design "$@"
