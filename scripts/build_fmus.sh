#!/usr/bin/env bash
# Build both FMUs into target/fmu/ (FMI 2.0: Co-Simulation + Model Exchange)
# and target/fmu/fmi3/ (FMI 3.0 Co-Simulation): the release cdylib, then the
# packager (model descriptions from the variable table, checked against the
# committed modelDescription/fmi{2,3}/).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --lib
cargo run --release --quiet --bin pcr-package -- "$@"
echo "FMUs in $(pwd)/target/fmu/: PcrForward.fmu PcrInverse.fmu (FMI 2.0), fmi3/ (FMI 3.0)"
