#!/usr/bin/env bash
# The release bundle target/dist/pcr-fmu-<version>/:
#   fmus/            the six FMUs (PcrForward, PcrInverse, PcrWrench; FMI 2.0 CS+ME, FMI 3.0 CS),
#                    each with the binaries of every platform
#   lib/<platform>/  the C API's shared and static libraries (libpcr_fmu.so and
#                    libpcr_fmu.a; pcr_fmu.dll, its import library and libpcr_fmu.a;
#                    libpcr_fmu.dylib and libpcr_fmu.a) and lib/<platform>/pkgconfig/pcr-fmu.pc
#   include/pcr.h    the C API's header
#   include/pcr_fmu_vr.h  the FMUs' value references, for C importers
#   bin/<platform>/  the pcr command line (pcr, pcr.exe)
#   examples/c/      the C API example
#   cross-check/     the FMUs in the FMI Cross-Check layout, validated with fmpy
#   README.md, LICENSE, SHA256SUMS (of every other file)
#
# Usage: scripts/build_release.sh [--platforms LIST]   (default: all five, as
# scripts/build_fmus.sh). Every build goes through scripts/cross.sh (the Linux
# binaries for glibc 2.17 and newer).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
platforms="${PCR_PLATFORMS:-linux64,win64,aarch64-linux,darwin64,aarch64-darwin}"
if [ "${1:-}" = --platforms ]; then
  platforms="$2"
fi
IFS=, read -r -a list <<<"$platforms"
version="$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n 1)"
dist="$root/target/dist/pcr-fmu-$version"
rm -rf "$dist"
mkdir -p "$dist"/{fmus/fmi3,include,examples/c}

scripts/build_fmus.sh --platforms "$platforms" >&2
cp target/fmu/PcrForward.fmu target/fmu/PcrInverse.fmu target/fmu/PcrWrench.fmu "$dist/fmus/"
cp target/fmu/fmi3/PcrForward.fmu target/fmu/fmi3/PcrInverse.fmu target/fmu/fmi3/PcrWrench.fmu "$dist/fmus/fmi3/"
cp include/pcr.h include/pcr_fmu_vr.h "$dist/include/"
cp examples/c/ik_helix.c "$dist/examples/c/"
cp README.md LICENSE "$dist/"

for p in "${list[@]}"; do
  start=$SECONDS
  scripts/cross.sh cargo "$p" build --release --quiet --lib --bin pcr
  out="$(scripts/cross.sh outdir "$p")"
  mkdir -p "$dist/lib/$p/pkgconfig" "$dist/bin/$p"
  case "$p" in
    win64)
      cp "$out/pcr_fmu.dll" "$out/libpcr_fmu.a" "$dist/lib/$p/"
      if [ -f "$out/pcr_fmu.dll.lib" ]; then cp "$out/pcr_fmu.dll.lib" "$dist/lib/$p/"; fi
      if [ -f "$out/libpcr_fmu.dll.a" ]; then cp "$out/libpcr_fmu.dll.a" "$dist/lib/$p/"; fi
      cp "$out/pcr.exe" "$dist/bin/$p/"
      libs_private="-lws2_32 -lntdll -luserenv -lbcrypt"
      ;;
    darwin64 | aarch64-darwin)
      cp "$out/libpcr_fmu.dylib" "$out/libpcr_fmu.a" "$dist/lib/$p/"
      cp "$out/pcr" "$dist/bin/$p/"
      libs_private="-lSystem"
      ;;
    *)
      cp "$out/libpcr_fmu.so" "$out/libpcr_fmu.a" "$dist/lib/$p/"
      cp "$out/pcr" "$dist/bin/$p/"
      libs_private="-lpthread -ldl -lm"
      ;;
  esac
  cat >"$dist/lib/$p/pkgconfig/pcr-fmu.pc" <<PC
prefix=\${pcfiledir}/../../..
libdir=\${prefix}/lib/$p
includedir=\${prefix}/include

Name: pcr-fmu
Description: Statics of the 6-RUS parallel continuum robot with Cosserat rods (C API)
Version: $version
Libs: -L\${libdir} -lpcr_fmu
Libs.private: $libs_private
Cflags: -I\${includedir}
PC
  echo "build_release: $p libraries and CLI in $((SECONDS - start)) s" >&2
done

PY="$(scripts/venv.sh)"
# The references of the cross-check layout come from the bundle's own CLI
# (the host's build where the list has no linux64).
cli="$dist/bin/linux64/pcr"
if [ ! -x "$cli" ]; then
  cargo build --release --quiet --bin pcr
  cli=target/release/pcr
fi
"$PY" -m pcr_studies.cross_check "$dist/cross-check" "$dist/fmus" "$cli" "$version" "${list[@]}"

(cd "$dist" && find . -type f ! -name SHA256SUMS -print0 | sort -z | xargs -0 sha256sum >SHA256SUMS)
echo "release bundle: $dist"
