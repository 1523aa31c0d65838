#!/usr/bin/env bash
# Checks of the release bundle that scripts/build_release.sh wrote:
# its checksums, its files for every platform, the C example built with
# pkg-config against the bundle (shared and static, Linux x64), the
# Windows CLI under wine and the ARM64 CLI under qemu, an FMU for another
# robot made by the bundle's CLI, every binary of the bundle and of its FMUs
# as far as it can be checked unrun (tests/release/binaries.sh: glibc 2.17
# for the Linux ones; the macOS ones' Mach-O headers, exports, libraries and
# symbols), and fmpy's validation of the cross-check layout
# (pcr_studies.cross_check).
# Usage: tests/release/check.sh DIST    Last line: "Release: N passed, M failed".
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
dist="$(cd "$1" && pwd)"
PY="$(scripts/venv.sh)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
TALLY=Release
source tests/tally.sh

run "SHA256SUMS match every file" bash -c "cd '$dist' && sha256sum --quiet -c SHA256SUMS"
for f in fmus/PcrForward.fmu fmus/PcrInverse.fmu fmus/PcrWrench.fmu fmus/fmi3/PcrForward.fmu \
  fmus/fmi3/PcrInverse.fmu fmus/fmi3/PcrWrench.fmu \
  include/pcr.h include/pcr_fmu_vr.h README.md LICENSE examples/c/ik_helix.c \
  lib/linux64/libpcr_fmu.so lib/linux64/libpcr_fmu.a bin/linux64/pcr \
  lib/win64/pcr_fmu.dll lib/win64/libpcr_fmu.a bin/win64/pcr.exe \
  lib/aarch64-linux/libpcr_fmu.so lib/aarch64-linux/libpcr_fmu.a bin/aarch64-linux/pcr \
  lib/darwin64/libpcr_fmu.dylib lib/darwin64/libpcr_fmu.a bin/darwin64/pcr \
  lib/aarch64-darwin/libpcr_fmu.dylib lib/aarch64-darwin/libpcr_fmu.a bin/aarch64-darwin/pcr; do
  run "$f" test -s "$dist/$f"
done
for p in linux64 win64 aarch64-linux darwin64 aarch64-darwin; do
  run "lib/$p/pkgconfig/pcr-fmu.pc" test -s "$dist/lib/$p/pkgconfig/pcr-fmu.pc"
done

export PKG_CONFIG_PATH="$dist/lib/linux64/pkgconfig"
if ! command -v pkg-config >/dev/null; then
  apt-get install -y -qq pkg-config >/dev/null
fi
# shellcheck disable=SC2046
gcc -std=c11 -Wall -Wextra -Werror examples/c/ik_helix.c -o "$tmp/ik_helix" \
  $(pkg-config --cflags --libs pcr-fmu) -Wl,-rpath,"$dist/lib/linux64" -lm
# shellcheck disable=SC2046
gcc -std=c11 -Wall -Wextra -Werror examples/c/ik_helix.c -o "$tmp/ik_helix_static" \
  $(pkg-config --cflags pcr-fmu) "$dist/lib/linux64/libpcr_fmu.a" $(pkg-config --libs-only-l --static pcr-fmu | sed 's/-lpcr_fmu//')
rows() { "$@" 20 | tr -d '\r' | grep -c ' stable$'; }
run "ik_helix built with pkg-config (shared)" test "$(rows "$tmp/ik_helix")" = 21
run "ik_helix built with pkg-config (static)" test "$(rows "$tmp/ik_helix_static")" = 21

q1() { "$@" ik --pose 0,0,0.5,0,0,0 | "$PY" -c 'import json, sys; print(json.load(sys.stdin)["q"][0])'; }
# the motor angle of the home pose, as the bundle's C header defines it
home_q="$(sed -n 's/^#define PCR_HOME_Q //p' "$dist/include/pcr.h")"
home() { "$PY" -c 'import sys; sys.exit(not abs(float(sys.argv[1]) - float(sys.argv[2])) <= 1e-9)' "$1" "$home_q"; }
run "bin/linux64/pcr ik --pose" home "$(q1 "$dist/bin/linux64/pcr" || echo nan)"
run "bin/win64/pcr.exe ik --pose under wine" home "$(q1 scripts/cross.sh run win64 "$dist/bin/win64/pcr.exe" || echo nan)"
run "bin/aarch64-linux/pcr ik --pose under qemu" home "$(q1 scripts/cross.sh run aarch64-linux "$dist/bin/aarch64-linux/pcr" || echo nan)"

# The bundle's pcr makes an FMU for another robot from the bundle's FMUs
# (no --from: it finds fmus/ beside bin/), and fmpy simulates it to the
# bundle CLI's answer.
csg_fmu() {
  "$dist/bin/linux64/pcr" --robot csg_benchmark fmu --model inverse --fmi 2 --out "$tmp/csg.fmu" >/dev/null &&
    "$dist/bin/linux64/pcr" --robot csg_benchmark ik --pose 0,0.02,0.48,0,0,0 >"$tmp/csg.json" &&
    "$PY" -c '
import json, sys
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
assert validate_fmu(sys.argv[1]) == []
res = simulate_fmu(sys.argv[1], stop_time=0.02, output=[f"q[{i}]" for i in range(1, 7)])
q = json.load(open(sys.argv[2]))["q"]
sys.exit(not all(abs(res[f"q[{i + 1}]"][-1] - q[i]) < 1e-12 for i in range(6)))' "$tmp/csg.fmu" "$tmp/csg.json"
}
run "bin/linux64/pcr fmu --robot csg_benchmark: validated, simulated to the CLI's q" csg_fmu

run "every binary of the bundle and its FMUs (tests/release/binaries.sh)" \
  tests/release/binaries.sh "$dist/lib/linux64/libpcr_fmu.so" "$dist/lib" "$dist/bin" "$dist/fmus"

entries="$(find "$dist/cross-check/fmus" -name '*.fmu' | wc -l)"
run "cross-check: 30 entries (FMI 2.0 cs + me, 3.0 cs; 5 platforms; 2 models)" test "$entries" = 30
run "cross-check: fmpy validates every entry and its simulation matches the reference" \
  "$PY" -c '
import sys
from pathlib import Path
from pcr_studies.cross_check import check
dirs = sorted(p.parent for p in Path(sys.argv[1]).rglob("*.fmu"))
problems = [q for d in dirs for q in check(d)]
print("\n".join(problems), file=sys.stderr)
sys.exit(1 if problems or not dirs else 0)' "$dist/cross-check"

tally
