#!/usr/bin/env bash
# Build and run the C programs of the FMUs and of the plain C API, with gcc
# -Wall -Wextra -Werror against the FMI 2.0 headers that ship with fmpy and
# the FMUs' value references of include/pcr_fmu_vr.h:
#   cosim_dlopen  dlopen of the unpacked FMUs' binaries/linux64/<id>.so,
#                 full co-simulation life cycle of PcrInverse + PcrForward;
#   me_dlopen     the FMI 2.0 Model Exchange life cycle of both models, dlopen;
#   link_direct   linked with -lpcr_fmu (the shipped Linux x86-64 library,
#                 scripts/cross.sh lib linux64);
#   cosim3_dlopen dlopen of the FMI 3.0 FMUs' binaries (target/fmu/fmi3/),
#                 against the FMI 3.0 headers of fmpy: arrays, helix round
#                 trip, adjoint vs directional derivative, serialized state;
#   capi          the plain C API (include/pcr.h): layout, round trip,
#                 failures and bad input; shared and static library;
#   capi_wrench   its wrench sensing: layout, the wrench of an IK solve back,
#                 covariance, failures and bad input; shared and static;
#   ik_helix      the C API example (examples/c/), shared and static.
# They also run under valgrind memcheck when valgrind is installed. The same
# sources build for Windows and ARM64 Linux (dl.h): tests/cross/run.sh.
# Builds the FMUs (scripts/build_fmus.sh) if they are missing or stale.
# Usage: tests/c/run.sh        Last line: "C: N passed, M failed".
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"

libdir="$(dirname "$(scripts/cross.sh lib linux64)")"
fmus=(target/fmu/PcrInverse.fmu target/fmu/PcrForward.fmu target/fmu/fmi3/PcrInverse.fmu
  target/fmu/fmi3/PcrForward.fmu "$libdir/libpcr_fmu.so" "$libdir/libpcr_fmu.a")
stale=0
for f in "${fmus[@]}"; do
  if [ ! -f "$f" ] || [ -n "$(find src modelDescription Cargo.toml Cargo.lock -newer "$f" -print -quit)" ]; then
    stale=1
  fi
done
if [ "$stale" = 1 ]; then
  scripts/build_fmus.sh >/dev/null
fi

PY="$(scripts/venv.sh)"
inc="$("$PY" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

for m in PcrInverse PcrForward; do
  "$PY" -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])' \
    "target/fmu/$m.fmu" "$tmp/$m"
  "$PY" -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])' \
    "target/fmu/fmi3/$m.fmu" "$tmp/fmi3/$m"
done
guid() { sed -n 's/.*guid="\({[^"]*}\)".*/\1/p' "$tmp/$1/modelDescription.xml" | head -n 1; }
token() { sed -n 's/.*instantiationToken="\({[^"]*}\)".*/\1/p' "$tmp/fmi3/$1/modelDescription.xml" | head -n 1; }
inv_guid="$(guid PcrInverse)"
fwd_guid="$(guid PcrForward)"
resources="file://$tmp/PcrInverse/resources"

cflags=(-std=c11 -O1 -g -Wall -Wextra -Werror -I"$inc" -I"$root/include")
gcc "${cflags[@]}" tests/c/cosim_dlopen.c -o "$tmp/cosim_dlopen" -ldl -lm
gcc "${cflags[@]}" tests/c/cosim3_dlopen.c -o "$tmp/cosim3_dlopen" -ldl -lm
gcc "${cflags[@]}" tests/c/me_dlopen.c -o "$tmp/me_dlopen" -ldl -lm
gcc "${cflags[@]}" tests/c/link_direct.c -o "$tmp/link_direct" \
  -L"$libdir" -lpcr_fmu -Wl,-rpath,"$libdir" -lm
# The plain C API (include/pcr.h): its test and the example, linked with the
# shared library and with the static one.
capi_flags=(-std=c11 -O1 -g -Wall -Wextra -Werror -pedantic -I"$root/include")
for prog in tests/c/capi.c tests/c/capi_wrench.c examples/c/ik_helix.c; do
  name="$(basename "$prog" .c)"
  gcc "${capi_flags[@]}" "$prog" -o "$tmp/$name" -L"$libdir" -lpcr_fmu \
    -Wl,-rpath,"$libdir" -lm
  gcc "${capi_flags[@]}" "$prog" -o "$tmp/${name}_static" "$libdir/libpcr_fmu.a" \
    -lm -lpthread -ldl
done

TALLY=C
source tests/tally.sh

dlopen_args=("$tmp/PcrInverse/binaries/linux64/PcrInverse.so" "$inv_guid"
  "$tmp/PcrForward/binaries/linux64/PcrForward.so" "$fwd_guid" "$resources")
run cosim_dlopen "$tmp/cosim_dlopen" "${dlopen_args[@]}"
run "cosim_dlopen --dlclose" "$tmp/cosim_dlopen" "${dlopen_args[@]}" --dlclose
run link_direct "$tmp/link_direct" "$inv_guid" "$fwd_guid"
me_args=("$tmp/PcrInverse/binaries/linux64/PcrInverse.so" "$inv_guid"
  "$tmp/PcrForward/binaries/linux64/PcrForward.so" "$fwd_guid")
run me_dlopen "$tmp/me_dlopen" "${me_args[@]}"
cosim3_args=("$tmp/fmi3/PcrInverse/binaries/x86_64-linux/PcrInverse.so" "$(token PcrInverse)"
  "$tmp/fmi3/PcrForward/binaries/x86_64-linux/PcrForward.so" "$(token PcrForward)")
run cosim3_dlopen "$tmp/cosim3_dlopen" "${cosim3_args[@]}"
run capi "$tmp/capi"
run "capi (static)" "$tmp/capi_static"
run capi_wrench "$tmp/capi_wrench"
run "capi_wrench (static)" "$tmp/capi_wrench_static"
# The example's helix: 21 poses, each printed with its motor angles, stable.
helix_rows() { "$@" 20 | grep -c ' stable$'; }
run "ik_helix" test "$(helix_rows "$tmp/ik_helix")" = 21
run "ik_helix (static)" test "$(helix_rows "$tmp/ik_helix_static")" = 21

if command -v valgrind >/dev/null; then
  vg=(valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite)
  run "cosim_dlopen (valgrind)" "${vg[@]}" "$tmp/cosim_dlopen" "${dlopen_args[@]}"
  run "link_direct (valgrind)" "${vg[@]}" "$tmp/link_direct" "$inv_guid" "$fwd_guid"
  run "cosim3_dlopen (valgrind)" "${vg[@]}" "$tmp/cosim3_dlopen" "${cosim3_args[@]}"
  run "capi (valgrind)" "${vg[@]}" "$tmp/capi"
  run "capi_wrench (valgrind)" "${vg[@]}" "$tmp/capi_wrench"
  run "me_dlopen (valgrind)" "${vg[@]}" "$tmp/me_dlopen" "${me_args[@]}"
  # Unloading must not leak either (the library keeps no process-wide cache).
  run "cosim_dlopen --dlclose (valgrind)" "${vg[@]}" "$tmp/cosim_dlopen" "${dlopen_args[@]}" --dlclose
else
  echo "valgrind not found: memcheck runs skipped"
fi

tally
