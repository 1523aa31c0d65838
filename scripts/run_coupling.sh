#!/usr/bin/env bash
# Run the coupled system (PCR FMUs + pythonfmu motor/PID/reference FMUs) and
# write the figures: Python master with and without a 5 N payload, the SSP
# file through fmpy.ssp.simulate_ssp, the C program on the PCR FMUs.
# Output: target/coupling/{path,tracking_error,motors}.png, summary.json, *.ssp
# Usage: scripts/run_coupling.sh [--fast]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
PY="$("$root/scripts/venv.sh")"
export PY
if [ ! -f "$root/target/fmu/PcrForward.fmu" ] || [ ! -f "$root/target/fmu/PcrInverse.fmu" ]; then
  bash "$root/scripts/build_fmus.sh" --host
fi
bash "$root/scripts/build_coupling_fmus.sh" >/dev/null
mkdir -p "$root/target/coupling"
include="$("$PY" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
gcc -std=c11 -O2 -Wall -Wextra -I "$include" "$root/scripts/coupling/c/coupled_loop.c" -ldl -lm \
    -o "$root/target/coupling/coupled_loop"
"$PY" -m pcr_studies.coupling.run --c-program "$root/target/coupling/coupled_loop" "$@"
