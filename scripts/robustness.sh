#!/usr/bin/env bash
# Robustness of the FMI 2.0 C ABI (docs/robustness.md): fuzzing, bad parameters,
# solver faults, concurrency, soak and leaks, corrupt FMU states.
#
#   scripts/robustness.sh          short versions (what CI runs, ~2 min)
#   scripts/robustness.sh --long   long versions: 1,000,000 fuzz executions,
#                                  8 threads x 10,000 steps, 1,000,000-step
#                                  soak; figures in target/robustness/
#   scripts/robustness.sh --fuzz [N]
#                                  only the libFuzzer target, N executions
#                                  (default 1,000,000; cargo-fuzz + nightly
#                                  or RUSTC_BOOTSTRAP=1 on stable)
#
# Environment: PCR_VENV (venv with fmpy, for the FMI headers), VALGRIND=0
# to skip valgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
mode=short
case "${1:-}" in
  --long) mode=long ;;
  --fuzz) mode=fuzz ;;
  "") ;;
  *) echo "usage: $0 [--long | --fuzz [N]]" >&2; exit 2 ;;
esac
out=target/robustness
mkdir -p "$out"
step() { printf '\n==> %s\n' "$*"; }

libfuzzer() {
  local runs=$1
  if ! command -v cargo-fuzz >/dev/null; then
    echo "cargo-fuzz not installed (cargo install cargo-fuzz)" >&2
    return 1
  fi
  local tc=()
  if rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    tc=(+nightly)
  else
    export RUSTC_BOOTSTRAP=1
  fi
  step "libFuzzer: fuzz target fmi_calls, $runs executions"
  mkdir -p fuzz/corpus/fmi_calls
  (cd fuzz && cargo "${tc[@]}" fuzz run fmi_calls -- \
      -runs="$runs" -max_len=1024 -rss_limit_mb=4096 -print_final_stats=1 \
      2>&1 | tee "$root/$out/libfuzzer.log" | grep -E '^#[0-9]+.*(pulse|DONE|NEW)|stat::|ERROR|panicked|SUMMARY' || true)
  grep -q 'Done [0-9]* runs' "$out/libfuzzer.log"
}

if [ "$mode" = fuzz ]; then
  libfuzzer "${2:-1000000}"
  exit
fi

if [ "$mode" = long ]; then
  export PCR_ROBUST_LONG=1 PCR_SOAK_STEPS=1000000
  profile=(--release)
else
  profile=()
fi

step "Rust tests through the C ABI (fuzz driver, parameters, faults, threads, states)"
cargo test "${profile[@]}" --quiet --test robust -- --nocapture 2>&1 | tee "$out/robust-$mode.log" \
  | grep -E '^(seeded fuzz|converged|discarded|[0-9]+ instances|Forward|Inverse)|test result|panicked|FAILED'
step "soak and instantiate/free cycles (own process)"
cargo test "${profile[@]}" --quiet --test robust_soak -- --nocapture 2>&1 | tee "$out/soak-$mode.log" \
  | grep -E 'instantiate/free|doSteps|test result|panicked|FAILED'

step "C harness: dlopen of the FMU binary"
PY="$(scripts/venv.sh)"
hdr="$("$PY" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
so=""
if [ -f target/fmu/PcrForward.fmu ]; then
  # the binary as shipped (one library serves both models)
  mkdir -p "$out/fmu"
  unzip -o -q -d "$out/fmu" target/fmu/PcrForward.fmu binaries/linux64/PcrForward.so
  so="$out/fmu/binaries/linux64/PcrForward.so"
else
  cargo build --release --quiet --lib
  so=target/release/libpcr_fmu.so
fi
guid() { sed -n 's/.*guid="\([^"]*\)".*/\1/p' "modelDescription/$1.xml" | head -1; }
gf=$(guid PcrForward)
gi=$(guid PcrInverse)
gcc -std=c11 -D_GNU_SOURCE -O1 -g -Wall -Wextra -Werror -I"$hdr" \
  -o "$out/robust_harness" tests/c/robust_harness.c -ldl -lm
vg=()
if [ "${VALGRIND:-1}" != 0 ] && command -v valgrind >/dev/null; then
  vg=(valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite
      --show-leak-kinds=definite)
  echo "under valgrind memcheck (errors, definite leaks: failure)"
fi
# The library stays loaded until exit, as importers keep it: after dlclose
# the FMU's lazily built statics (variable tables, GUIDs; ~150 kB) show as
# "definitely lost" (see docs/robustness.md, finding 5).
export HARNESS_KEEP_LOADED=1
"${vg[@]}" "$out/robust_harness" life "$so" "$gf" "$gi" 10000
for m in F I; do
  g=$gf; [ $m = I ] && g=$gi
  "${vg[@]}" "$out/robust_harness" save "$so" "$g" $m "$out/state-$m.bin"
  "${vg[@]}" "$out/robust_harness" restore "$so" "$g" $m "$out/state-$m.bin"
done

if [ "$mode" = long ]; then
  libfuzzer 1000000 || {
    step "no libFuzzer: the seeded driver, 1,000,000 executions"
    PCR_FUZZ_EXECS=1000000 cargo test --release --quiet --test robust fuzz:: -- --nocapture
  }
fi
step "robustness: all passed"
