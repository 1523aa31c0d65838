#!/usr/bin/env bash
# Build the three FMUs into target/fmu/ (FMI 2.0: Co-Simulation + Model Exchange)
# and target/fmu/fmi3/ (FMI 3.0 Co-Simulation), each carrying the binaries
# of Linux x86-64, Windows x86-64, Linux ARM64, macOS x86-64 and macOS ARM64:
# the release cdylib of each platform, then the packager (model descriptions
# from the variable table, checked against the committed modelDescription/fmi{2,3}/).
#
# Usage: scripts/build_fmus.sh [--platforms LIST | --host] [PACKAGER FLAGS...]
#   --platforms LIST   comma list of linux64, win64, aarch64-linux, darwin64,
#                      aarch64-darwin (default: all five, or $PCR_PLATFORMS)
#   --host             the host's binary alone (linux64), built and linked by
#                      the host's toolchain into target/release: no cross
#                      toolchain is installed, and the binary needs this
#                      machine's glibc (scripts/demo.sh; for use here only)
#   other flags go to the packager (pcr-package: --out DIR, --check, ...).
#
# Every platform is built by scripts/cross.sh into target/cross: linux64 with
# rustup's cargo, the others with Debian's pinned rustc and -Zbuild-std; the
# Linux and macOS ones linked by zig (Linux: for glibc 2.17 and newer), the
# Windows one by mingw-w64. scripts/cross.sh installs what is missing (apt-get,
# pip) and prints the versions. The first cross build takes several minutes
# per platform; later ones reuse target/cross.
set -euo pipefail
cd "$(dirname "$0")/.."

platforms="${PCR_PLATFORMS:-linux64,win64,aarch64-linux,darwin64,aarch64-darwin}"
host=0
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
    --host)
      host=1
      shift
      ;;
    *)
      pass+=("$1")
      shift
      ;;
  esac
done

libs=()
if [ "$host" = 1 ]; then
  start=$SECONDS
  cargo build --release --lib
  echo "build_fmus: the host's library built in $((SECONDS - start)) s" >&2
  libs+=(--lib "linux64=$(pwd)/target/release/libpcr_fmu.so")
  platforms="linux64 (the host's build)"
else
  IFS=, read -r -a list <<<"$platforms"
  [ ${#list[@]} -gt 0 ] || { echo "--platforms: empty list" >&2; exit 2; }
  for p in "${list[@]}"; do
    scripts/cross.sh triple "$p" >/dev/null # refuses an unknown name
  done
  scripts/cross.sh setup "${list[@]}"
  for p in "${list[@]}"; do
    start=$SECONDS
    scripts/cross.sh cargo "$p" build --release --lib
    echo "build_fmus: $p library built in $((SECONDS - start)) s" >&2
    libs+=(--lib "$p=$(scripts/cross.sh lib "$p")")
  done
  platforms="${list[*]}"
fi
# The packager, built as the libraries were (--host: by the host's toolchain;
# else as linux64, which shares that build's dependencies). It makes the FMI
# 2.0 darwin64 binary universal with llvm-lipo.
if [ "$host" = 1 ]; then
  package=(cargo run --release --quiet --bin pcr-package --)
else
  package=(scripts/cross.sh cargo linux64 run --release --quiet --bin pcr-package --)
fi
PCR_LIPO="$(scripts/cross.sh llvm-dir)/llvm-lipo" "${package[@]}" "${libs[@]}" ${pass[@]+"${pass[@]}"}
echo "FMUs in $(pwd)/target/fmu/: PcrForward.fmu PcrInverse.fmu PcrWrench.fmu (FMI 2.0), fmi3/ (FMI 3.0); platforms: $platforms"
