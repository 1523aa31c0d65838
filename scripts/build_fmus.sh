#!/usr/bin/env bash
# Build the three FMUs into target/fmu/ (FMI 2.0: Co-Simulation + Model Exchange)
# and target/fmu/fmi3/ (FMI 3.0 Co-Simulation), each carrying the binaries
# of Linux x86-64, Windows x86-64 and Linux ARM64: the release cdylib of
# each platform, then the packager (model descriptions from the variable
# table, checked against the committed modelDescription/fmi{2,3}/).
#
# Usage: scripts/build_fmus.sh [--platforms LIST] [PACKAGER FLAGS...]
#   --platforms LIST   comma list of linux64, win64, aarch64-linux (default:
#                      all three, or $PCR_PLATFORMS); --platforms linux64 is
#                      the quick host-only build.
#   other flags go to the packager (pcr-package: --out DIR, --check, ...).
#
# linux64 is built with rustup's cargo into target/release; win64 and
# aarch64-linux with Debian's pinned rustc and -Zbuild-std into target/cross
# (scripts/cross.sh, which installs the cross toolchains with apt-get when
# they are missing and prints their versions). The first cross build takes
# several minutes per platform; later ones reuse target/cross.
set -euo pipefail
cd "$(dirname "$0")/.."

platforms="${PCR_PLATFORMS:-linux64,win64,aarch64-linux}"
pass=()
while [ $# -gt 0 ]; do
  case "$1" in
    --platforms)
      [ $# -ge 2 ] || { echo "--platforms needs a list" >&2; exit 2; }
      platforms="$2"
      shift 2
      ;;
    --platforms=*)
      platforms="${1#--platforms=}"
      shift
      ;;
    *)
      pass+=("$1")
      shift
      ;;
  esac
done

IFS=, read -r -a list <<<"$platforms"
[ ${#list[@]} -gt 0 ] || { echo "--platforms: empty list" >&2; exit 2; }
cross=()
for p in "${list[@]}"; do
  scripts/cross.sh triple "$p" >/dev/null # refuses an unknown name
  [ "$p" = linux64 ] || cross+=("$p")
done
if [ ${#cross[@]} -gt 0 ]; then
  scripts/cross.sh setup "${cross[@]}"
fi

libs=()
for p in "${list[@]}"; do
  start=$SECONDS
  if [ "$p" = linux64 ]; then
    cargo build --release --lib
  else
    scripts/cross.sh cargo "$p" build --release --lib
  fi
  echo "build_fmus: $p library built in $((SECONDS - start)) s" >&2
  libs+=(--lib "$p=$(scripts/cross.sh lib "$p")")
done
cargo run --release --quiet --bin pcr-package -- "${libs[@]}" ${pass[@]+"${pass[@]}"}
echo "FMUs in $(pwd)/target/fmu/: PcrForward.fmu PcrInverse.fmu PcrWrench.fmu (FMI 2.0), fmi3/ (FMI 3.0); platforms: ${list[*]}"
