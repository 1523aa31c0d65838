#!/usr/bin/env bash
# Every test of the project: Rust (fmt, clippy, docs, unit/integration
# tests), the FMUs and C programs, and the Python tests through fmpy.
# Usage: scripts/test.sh        (installs what it needs: a Python venv)
set -euo pipefail
cd "$(dirname "$0")/.."
# A whole run builds each crate once: incremental caches would only cost
# their writing (an edit loop keeps cargo's default).
export CARGO_INCREMENTAL=0
# Each step prints its wall time (CI time) and the disk space left.
last=""
t_step=$SECONDS
disk_free() { df -h --output=avail . | tail -n 1 | tr -d ' '; }
# Disk: a run on a fresh machine writes about fresh_gb GB (the cross toolchains
# from apt and pip, the builds of five platforms, the venv; docs/platforms.md
# has the figures). Where less than PCR_SPARE_GB (default fresh_gb) is left
# after the Rust steps, their build folders, which no later step reads, are
# removed.
fresh_gb=12
spare_gb="${PCR_SPARE_GB:-$fresh_gb}"
free_gb() { echo $(($(df -k --output=avail . | tail -n 1) / 1048576)); }
echo "disk: $(disk_free) free in $(pwd)"
if [ "$(free_gb)" -lt "$fresh_gb" ]; then
  echo "disk: less than $fresh_gb GB free, which a run on a fresh machine needs" >&2
fi
step() {
  if [ -n "$last" ]; then printf '    (%s: %d s; %s free)\n' "$last" $((SECONDS - t_step)) "$(disk_free)"; fi
  last="$*"
  t_step=$SECONDS
  printf '\n==> %s\n' "$*"
}

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --all-targets -- -D warnings"
cargo clippy --quiet --all-targets -- -D warnings

step "cargo doc --no-deps (the public items, then every item)"
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps --document-private-items

step "cargo test"
cargo test --quiet 2>&1 | tee target/cargo-test.log
grep -E '^test result: ' target/cargo-test.log | awk '{p+=$4; f+=$6} END {printf "Rust: %d passed, %d failed\n", p, f}'

if [ "$(uname -m)" = x86_64 ]; then
  # The default build runs the AVX-512 kernels where the CPU has them; this
  # one runs the AVX2 kernels and their four-lane passes (src/rod/lanes.rs).
  # On a CPU without AVX-512 the default build's tests above ran those.
  step "rod kernels without AVX-512, bit for bit against one rod"
  if grep -q -w avx512f /proc/cpuinfo; then
    RUSTFLAGS="--cfg pcr_no_avx512" cargo test --quiet --lib --target-dir target/no-avx512 rod::
  else
    echo "skipped: this CPU has no AVX-512, so 'cargo test' ran the AVX2 kernels"
  fi
fi

if [ "$(free_gb)" -lt "$spare_gb" ]; then
  step "free disk space: remove the Rust steps' build folders"
  echo "$(disk_free) free, less than $spare_gb GB: removing target/debug and target/no-avx512"
  rm -rf target/debug target/no-avx512
fi

if [ -x scripts/build_fmus.sh ]; then
  step "build the FMUs (every platform)"
  scripts/build_fmus.sh
  # The shipped Linux x86-64 build (scripts/cross.sh), whose dependencies
  # the FMUs' build has compiled: the C and Python tests run on it.
  step "build the pcr CLI (release: the Python studies call it)"
  scripts/cross.sh cargo linux64 build --release --quiet --bin pcr
  PCR_CLI="$(scripts/cross.sh outdir linux64)/pcr"
  export PCR_CLI
fi

if [ -x scripts/build_release.sh ]; then
  step "release bundle (FMUs, C libraries, CLI of every platform, cross-check layout)"
  scripts/build_release.sh
  tests/release/check.sh "target/dist/pcr-fmu-$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n 1)"
fi

if [ -x tests/c/run.sh ]; then
  step "C programs"
  tests/c/run.sh
fi

if [ -x tests/cross/run.sh ]; then
  step "Windows x64 (wine) and Linux ARM64 (qemu) binaries"
  tests/cross/run.sh
fi

if [ -d tests/python ]; then
  step "Python tests (fmpy)"
  PY="$(scripts/venv.sh)"
  "$PY" -m pytest -q tests/python
fi

step "all tests passed"
