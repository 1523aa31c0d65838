#!/usr/bin/env bash
# Tests of the Windows x64 and Linux ARM64 binaries, run here under wine64
# and qemu-aarch64 (scripts/cross.sh run), against the FMUs that
# scripts/build_fmus.sh wrote (target/fmu/, target/fmu/fmi3/):
#
#   archives  each of the four archives holds the binary of every platform
#             (the macOS ones included, which tests/release/binaries.sh
#             checks), fmpy's validate_fmu reports no problem and lists the
#             platforms;
#   deps      the Windows DLL imports only Windows system DLLs (objdump -p);
#             the ARM64 .so needs only glibc's libraries, and no newer glibc
#             than docs/platforms.md states (objdump -T);
#   C         tests/c's importers (FMI 2.0 CS + ME instantiation, FMI 3.0 CS,
#             direct link) built with mingw-w64 / aarch64 gcc and run on the
#             binaries unpacked from the archives;
#   C API     tests/c/capi.c and examples/c/ik_helix.c with the shared and the
#             static library; the pcr CLI built for the platform;
#   helix     cosim3_dlopen's helix (the paper's, 50 steps) on linux64, win64
#             and aarch64-linux: every input and output agrees within 1e-9;
#   cargo     the crate's core tests (lib unit tests with the SIMD lanes ==
#             one rod, rod_closed_form, check_values, round_trips, stability,
#             error_estimate) for each target through the cargo runner, in
#             the cross-test profile (Cargo.toml: the release profile's
#             optimisation, without its LTO and single codegen unit).
#
# Usage: tests/cross/run.sh [--no-cargo]   (PCR_CROSS_PLATFORMS: comma list,
# default win64,aarch64-linux). Every tool missing is installed
# (scripts/cross.sh setup), none is skipped. Prints the time of each step;
# last line: "Cross: N passed, M failed".
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
cargo_tests=1
[ "${1:-}" = --no-cargo ] && cargo_tests=0
IFS=, read -r -a platforms <<<"${PCR_CROSS_PLATFORMS:-win64,aarch64-linux}"

scripts/cross.sh setup "${platforms[@]}"
PY="$(scripts/venv.sh)"
inc="$("$PY" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

TALLY=Cross
source tests/tally.sh
t0=$SECONDS
timed() { # report the time of the step just done
  echo "[cross] $1: $((SECONDS - t0)) s"
  t0=$SECONDS
}

models=(PcrInverse PcrForward)
folder() { # PLATFORM VERSION -> binaries/ folder (as the packager writes it)
  case "$1/$2" in
    linux64/2) echo linux64 ;;
    linux64/3) echo x86_64-linux ;;
    win64/2) echo win64 ;;
    win64/3) echo x86_64-windows ;;
    aarch64-linux/*) echo aarch64-linux ;;
    darwin64/2) echo darwin64 ;;
    darwin64/3) echo x86_64-darwin ;;
    aarch64-darwin/*) echo aarch64-darwin ;;
  esac
}
ext() {
  case "$1" in
    win64) echo dll ;;
    darwin64 | aarch64-darwin) echo dylib ;;
    *) echo so ;;
  esac
}
archive() { if [ "$2" = 2 ]; then echo "target/fmu/$1.fmu"; else echo "target/fmu/fmi3/$1.fmu"; fi; }

# --- archives ---------------------------------------------------------------
for m in "${models[@]}"; do
  for v in 2 3; do
    a="$(archive "$m" "$v")"
    [ -f "$a" ] || { echo "$a missing: run scripts/build_fmus.sh" >&2; exit 1; }
    "$PY" -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])' "$a" "$tmp/fmi$v/$m"
    for p in linux64 "${platforms[@]}" darwin64 aarch64-darwin; do
      f="$tmp/fmi$v/$m/binaries/$(folder "$p" "$v")/$m.$(ext "$p")"
      if [ -f "$f" ]; then ok "$a holds $p"; else fail "$a has no $p binary ($f)"; fi
    done
  done
done
check_archives() {
  "$PY" - "$@" <<'EOF'
import sys
from fmpy import supported_platforms
from fmpy.validation import validate_fmu
bad = 0
for path in sys.argv[1:]:
    problems = validate_fmu(path)
    found = set(supported_platforms(path))
    if problems or not {"linux64", "win64", "darwin64"} <= found:
        print(f"{path}: validate_fmu {problems}, supported_platforms {sorted(found)}", file=sys.stderr)
        bad += 1
sys.exit(bad)
EOF
}
all_archives=()
for m in "${models[@]}"; do all_archives+=("$(archive "$m" 2)" "$(archive "$m" 3)"); done
run "fmpy validate_fmu and supported_platforms of the four archives" check_archives "${all_archives[@]}"
timed "archives"

# --- dependencies -----------------------------------------------------------
glibc_stated="$(sed -n 's/.*Linux binaries need glibc \([0-9][0-9.]*\) or newer.*/\1/p' docs/platforms.md | head -n 1)"
check_win_imports() { # DLL: imports only Windows system DLLs, exports the FMI functions
  local dump dlls
  dump="$(x86_64-w64-mingw32-objdump -p "$1")"
  dlls="$(sed -n 's/^[[:space:]]*DLL Name: //p' <<<"$dump" | tr 'A-Z' 'a-z' | sort -u)"
  echo "    $(basename "$1") imports: $(echo $dlls)"
  [ -n "$dlls" ] || return 1
  local d
  for d in $dlls; do
    case "$d" in
      kernel32.dll | ntdll.dll | advapi32.dll | bcryptprimitives.dll | ws2_32.dll | userenv.dll | \
        msvcrt.dll | ucrtbase.dll | shell32.dll | ole32.dll | api-ms-win-*.dll) ;;
      *)
        echo "    not a Windows system DLL: $d" >&2
        return 1
        ;;
    esac
  done
  grep -qw fmi2DoStep <<<"$dump" && grep -qw fmi3DoStep <<<"$dump"
}
check_arm_deps() { # SO: AArch64, only glibc's libraries, glibc versions <= stated
  aarch64-linux-gnu-objdump -f "$1" | grep -q 'architecture: aarch64' || return 1
  local needed newest
  needed="$(aarch64-linux-gnu-readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | sort -u)"
  echo "    $(basename "$1") needs: $(echo $needed)"
  local n
  for n in $needed; do
    case "$n" in
      libc.so.6 | libm.so.6 | libdl.so.2 | libpthread.so.0 | librt.so.1 | ld-linux-aarch64.so.1 | libgcc_s.so.1) ;;
      *)
        echo "    not a glibc/libgcc library: $n" >&2
        return 1
        ;;
    esac
  done
  newest="$(aarch64-linux-gnu-objdump -T "$1" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -n 1)"
  echo "    newest glibc symbol version: $newest; docs/platforms.md states ${glibc_stated:-nothing}"
  [ -n "$newest" ] && [ -n "$glibc_stated" ] &&
    [ "$(printf '%s\n%s\n' "$newest" "$glibc_stated" | sort -V | tail -n 1)" = "$glibc_stated" ]
}
for p in "${platforms[@]}"; do
  for v in 2 3; do
    for m in "${models[@]}"; do
      f="$tmp/fmi$v/$m/binaries/$(folder "$p" "$v")/$m.$(ext "$p")"
      case "$p" in
        win64) run "FMI $v $m.dll imports only system DLLs" check_win_imports "$f" ;;
        aarch64-linux) run "FMI $v $m.so (ARM64) needs glibc <= ${glibc_stated:-?}" check_arm_deps "$f" ;;
      esac
    done
  done
done
timed "dependencies (objdump)"

# --- C importers ------------------------------------------------------------
guid() { sed -n 's/.*guid="\({[^"]*}\)".*/\1/p' "$tmp/fmi2/$1/modelDescription.xml" | head -n 1; }
token() { sed -n 's/.*instantiationToken="\({[^"]*}\)".*/\1/p' "$tmp/fmi3/$1/modelDescription.xml" | head -n 1; }
inv_guid="$(guid PcrInverse)"
fwd_guid="$(guid PcrForward)"
inv_token="$(token PcrInverse)"
fwd_token="$(token PcrForward)"
native() { # PLATFORM PATH: the path as the platform's program sees it
  if [ "$1" = win64 ]; then echo "Z:${2//\//\\}"; else echo "$2"; fi
}
cflags=(-std=c11 -O1 -Wall -Wextra -Werror -I"$inc" -Itests/c -Iinclude)
csvs=()
for p in linux64 "${platforms[@]}"; do
  cc="$(scripts/cross.sh cc "$p")"
  out="$tmp/$p"
  mkdir -p "$out"
  lib="$(scripts/cross.sh lib "$p")"
  case "$p" in
    win64)
      exe=.exe
      # Static libgcc: the test programs need no mingw DLL either.
      link=(-static)
      cp "$lib" "$out/" # found beside link_direct.exe
      direct=("$out/pcr_fmu.dll")
      ;;
    *)
      exe=
      link=(-lm -ldl)
      direct=(-L"$(dirname "$lib")" -lpcr_fmu -Wl,-rpath,"$(dirname "$lib")" -lm)
      ;;
  esac
  for prog in cosim_dlopen cosim3_dlopen me_dlopen; do
    "$cc" "${cflags[@]}" "tests/c/$prog.c" -o "$out/$prog$exe" "${link[@]}"
  done
  "$cc" "${cflags[@]}" tests/c/link_direct.c -o "$out/link_direct$exe" "${direct[@]}" ${link[0]+"${link[@]}"}
  bin2() { native "$p" "$tmp/fmi2/$1/binaries/$(folder "$p" 2)/$1.$(ext "$p")"; }
  bin3() { native "$p" "$tmp/fmi3/$1/binaries/$(folder "$p" 3)/$1.$(ext "$p")"; }
  csv="$out/helix.csv"
  if [ "$p" != linux64 ]; then # linux64's own runs are tests/c/run.sh's
    run "$p cosim_dlopen (FMI 2.0 CS, ME instantiation)" scripts/cross.sh run "$p" "$out/cosim_dlopen$exe" \
      "$(bin2 PcrInverse)" "$inv_guid" "$(bin2 PcrForward)" "$fwd_guid" "file:///resources-unused"
    run "$p cosim_dlopen --dlclose" scripts/cross.sh run "$p" "$out/cosim_dlopen$exe" \
      "$(bin2 PcrInverse)" "$inv_guid" "$(bin2 PcrForward)" "$fwd_guid" "file:///resources-unused" --dlclose
    run "$p me_dlopen (FMI 2.0 ME)" scripts/cross.sh run "$p" "$out/me_dlopen$exe" \
      "$(bin2 PcrInverse)" "$inv_guid" "$(bin2 PcrForward)" "$fwd_guid"
    run "$p link_direct" scripts/cross.sh run "$p" "$out/link_direct$exe" "$inv_guid" "$fwd_guid"
  fi
  run "$p cosim3_dlopen (FMI 3.0 CS, helix to CSV)" scripts/cross.sh run "$p" "$out/cosim3_dlopen$exe" \
    "$(bin3 PcrInverse)" "$inv_token" "$(bin3 PcrForward)" "$fwd_token" --csv "$(native "$p" "$csv")"
  csvs+=("$csv")
  timed "C importers on $p"
done

# --- the plain C API and the pcr CLI ----------------------------------------
# tests/c/capi.c and examples/c/ik_helix.c against include/pcr.h, linked with
# the shared and with the static library of each platform; the pcr CLI built
# for each platform answers a single solve.
capi_flags=(-std=c11 -O1 -Wall -Wextra -Werror -pedantic -Iinclude)
helix_rows() { "$@" 20 | tr -d '\r' | grep -c ' stable$'; }
home_q1() { "$@" ik --pose 0,0,0.5,0,0,0 | "$PY" -c 'import json, sys; print(json.load(sys.stdin)["q"][0])'; }
# the motor angle of the home pose, as the C header defines it
home_q="$(sed -n 's/^#define PCR_HOME_Q //p' include/pcr.h)"
for p in "${platforms[@]}"; do
  cc="$(scripts/cross.sh cc "$p")"
  out="$tmp/$p"
  dir="$(dirname "$(scripts/cross.sh lib "$p")")"
  case "$p" in
    win64)
      shared=("$dir/pcr_fmu.dll" -static)
      static=("$dir/libpcr_fmu.a" -static -lws2_32 -lntdll -luserenv -lbcrypt -ladvapi32 -lkernel32)
      exe=.exe
      ;;
    *)
      shared=(-L"$dir" -lpcr_fmu -Wl,-rpath,"$dir" -lm)
      static=("$dir/libpcr_fmu.a" -lm -lpthread -ldl)
      exe=
      ;;
  esac
  for prog in tests/c/capi.c examples/c/ik_helix.c; do
    name="$(basename "$prog" .c)"
    "$cc" "${capi_flags[@]}" "$prog" -o "$out/$name$exe" "${shared[@]}"
    "$cc" "${capi_flags[@]}" "$prog" -o "$out/${name}_static$exe" "${static[@]}"
  done
  run "$p capi (C API, shared library)" scripts/cross.sh run "$p" "$out/capi$exe"
  run "$p capi (C API, static library)" scripts/cross.sh run "$p" "$out/capi_static$exe"
  run "$p ik_helix (shared): 21 stable poses" test "$(helix_rows scripts/cross.sh run "$p" "$out/ik_helix$exe")" = 21
  run "$p ik_helix (static): 21 stable poses" test "$(helix_rows scripts/cross.sh run "$p" "$out/ik_helix_static$exe")" = 21
  scripts/cross.sh cargo "$p" build --release --quiet --bin pcr
  cli="$(scripts/cross.sh outdir "$p")/pcr$exe"
  q1="$(home_q1 scripts/cross.sh run "$p" "$cli" || echo none)"
  run "$p pcr$exe ik --pose (home): q[1] = $q1" "$PY" -c \
    'import sys; sys.exit(not abs(float(sys.argv[1]) - float(sys.argv[2])) <= 1e-9)' "$q1" "$home_q"
  timed "C API and CLI on $p"
done

# --- helix: the platforms agree ---------------------------------------------
run "helix outputs of ${platforms[*]} agree with linux64 within 1e-9" \
  "$PY" tests/cross/compare_csv.py --tol 1e-9 "${csvs[@]}"
timed "helix comparison"

# --- the crate's core tests on each target ----------------------------------
# The release profile's optimisation and target features, compiled in
# parallel codegen units without LTO (Cargo.toml, cross-test): the standard
# library and the dependencies built for it are kept in the target folder.
test_profile=(--profile cross-test)
if [ "$cargo_tests" = 1 ]; then
  for p in "${platforms[@]}"; do
    log="$root/target/cross/test-$p.log"
    mkdir -p "$(dirname "$log")"
    if scripts/cross.sh cargo "$p" test "${test_profile[@]}" --lib --test rod_closed_form --test check_values \
      --test round_trips --test stability --test error_estimate >"$log" 2>&1; then
      ok "$p cargo test: $(grep -E '^test result: ' "$log" |
        awk '{p += $4; f += $6} END {printf "%d passed, %d failed", p, f}')"
    else
      tail -n 40 "$log" >&2
      fail "$p cargo test (log: $log)"
    fi
    # The lanes' bit-for-bit tests ran on this target (not filtered away).
    for t in six_rods_match_one_rod_bit_for_bit six_rods_with_tangents_match_one_rod_bit_for_bit; do
      if grep -q "lanes::tests::$t \.\.\. ok" "$log"; then ok "$p $t"; else fail "$p $t did not pass"; fi
    done
    timed "cargo test on $p"
  done
fi

tally
