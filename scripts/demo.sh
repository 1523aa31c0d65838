#!/usr/bin/env bash
# The README's first command: build the FMUs for this machine (the host's
# binary alone, linux64: no cross toolchain is installed), run the helix
# trajectory study of the ARK 2024 paper through fmpy, print where the plots
# went. The FMUs of every platform: scripts/build_fmus.sh.
#   scripts/demo.sh          helix: IK unloaded, FK with a 0.5 kg platform, round trip
#   scripts/demo.sh --all    all six studies (trajectories, stiffness, rotation,
#                            workspace, rigid vs continuum, rigid 6-RUS in PyBullet)
#   scripts/demo.sh --fast   the same with few samples (add to either)
# Output: out/studies/<study>/ (PNG figures, CSV numbers, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
all=0
fast=()
for a in "$@"; do
  case "$a" in
    --all) all=1 ;;
    --fast) fast=(--fast) ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown option $a (use --all, --fast)" >&2; exit 2 ;;
  esac
done

echo "==> building the FMUs for this machine (scripts/build_fmus.sh --host)"
scripts/build_fmus.sh --host
echo "==> building the pcr CLI (rod centre lines; URDF and rigid FK for PyBullet)"
cargo build --release --quiet --bin pcr
echo "==> Python venv (fmpy, numpy, matplotlib, tqdm, pybullet)"
PY="$(scripts/venv.sh)"
export PCR_CLI="$PWD/target/release/pcr"
if [ "$all" = 1 ]; then
  "$PY" scripts/run_studies.py all "${fast[@]}"
else
  "$PY" scripts/run_studies.py trajectories --paths helix "${fast[@]}"
  echo
  echo "plots: $PWD/out/studies/trajectories/helix_path3d.png, helix_deviation.png, helix_motors.png"
fi
