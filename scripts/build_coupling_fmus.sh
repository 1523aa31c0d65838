#!/usr/bin/env bash
# Build the coupling FMUs (pythonfmu, FMI 2.0 Co-Simulation) into target/fmu/:
#   ServoMotors.fmu     six DC motors with gearbox
#   PidControllers.fmu  six PID position controllers
#   HelixReference.fmu  the helix reference pose
# and check them with fmpy's validate_fmu. They need the pythonfmu runtime,
# i.e. the importer runs in the project's venv (scripts/venv.sh).
# Usage: scripts/build_coupling_fmus.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
PY="${PY:-$("$root/scripts/venv.sh")}"
src="$root/scripts/coupling"
pkg="$root/python/pcr_studies"
out="$root/target/fmu"
mkdir -p "$out"
for model in ServoMotors PidControllers HelixReference; do
  # the FMU scripts import drive_math as a top-level module, as it is in the FMU's resources;
  # ServoMotors starts at the start values of PcrForward's model description
  PYTHONPATH="$pkg/coupling" "$PY" -m pythonfmu build -f "$src/fmus/$model.py" -d "$out" \
    "$pkg/coupling/drive_math.py" "$pkg/reference_paths.json" "$root/modelDescription/fmi2/PcrForward.xml" >/dev/null
  "$PY" "$src/postprocess_fmu.py" "$out/$model.fmu"
  "$PY" - "$out/$model.fmu" <<'PYEOF'
import sys
from fmpy.validation import validate_fmu
problems = validate_fmu(sys.argv[1])
if problems:
    sys.exit("validate_fmu(%s):\n  %s" % (sys.argv[1], "\n  ".join(problems)))
PYEOF
  echo "$out/$model.fmu"
done
