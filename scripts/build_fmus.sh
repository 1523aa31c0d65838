#!/usr/bin/env bash
# Build both FMUs into target/fmu/: the release cdylib, then the packager.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --lib
cargo run --release --quiet --bin pcr-package -- "$@"
echo "FMUs in $(pwd)/target/fmu/: PcrForward.fmu PcrInverse.fmu"
