#!/usr/bin/env bash
# Cross-building and running the crate for the platforms beside the host:
# Windows x64 (mingw-w64, run under wine) and Linux ARM64 (aarch64 gcc, run
# under qemu-user). Used by scripts/build_fmus.sh and tests/cross/run.sh;
# any other artefact (a binary, a static library) builds the same way:
#
#   scripts/cross.sh setup [PLATFORM...]        install what is missing (apt), check the
#                                               pinned versions, print them
#   scripts/cross.sh cargo PLATFORM ARGS...     Debian's cargo for PLATFORM's target, e.g.
#                                               cargo win64 build --release --lib
#                                               cargo aarch64-linux build --release --bin pcr
#                                               cargo win64 test --release --lib
#   scripts/cross.sh triple PLATFORM            the Rust target triple
#   scripts/cross.sh outdir PLATFORM            target/cross/<triple>/release
#   scripts/cross.sh lib PLATFORM               path of the release cdylib (libpcr_fmu.so,
#                                               pcr_fmu.dll)
#   scripts/cross.sh cc PLATFORM                the C compiler for PLATFORM
#   scripts/cross.sh run PLATFORM PROG ARGS...  run a PLATFORM executable here (wine,
#                                               qemu-aarch64; on linux64 directly)
#
# PLATFORM is one of linux64 (the host, x86_64-unknown-linux-gnu), win64
# (x86_64-pc-windows-gnu) and aarch64-linux (aarch64-unknown-linux-gnu).
#
# The compiler: rustup's toolchain here has the host's standard library
# only, and no other can be downloaded. Debian's rustc-web and rust-web-src
# packages give a rustc (pinned below) with the standard library's sources,
# so the standard library is compiled for the target from source with
# cargo's -Zbuild-std, which is what cross-building tools rely on when no
# prebuilt standard library for the target can be had. -Zbuild-std is an
# unstable cargo flag: a stable cargo accepts it only with RUSTC_BOOTSTRAP=1,
# which this script sets for these cross builds alone (the host build with
# rustup's cargo never sees it). The crate itself uses no unstable feature,
# and the compiler is a stable release, pinned below.
#
# Build outputs go to target/cross/ (CARGO_TARGET_DIR), so the host builds in
# target/release are not invalidated by the other compiler; PCR_CROSS_TARGET_DIR
# names another folder for them (.ci/run keeps one in /var/cache/pcr-fmu
# between runs on the same machine, so a run rebuilds only what changed; a
# fresh machine builds everything, a few minutes more per platform).
#
# Linking: the Windows DLL links libgcc statically (+crt-static, -static-libgcc)
# so it imports only Windows system DLLs (tests/cross/run.sh checks that with
# objdump -p). The mingw gcc used is the win32-threads flavour, which needs no
# libwinpthread.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cross_dir="${PCR_CROSS_TARGET_DIR:-$root/target/cross}"

# Pinned versions (major.minor of Debian bookworm's packages).
RUSTC_PIN="1.96"
DEB_RUSTC=/usr/bin/rustc
DEB_CARGO=/usr/bin/cargo

triple() {
  case "$1" in
    linux64) echo x86_64-unknown-linux-gnu ;;
    win64) echo x86_64-pc-windows-gnu ;;
    aarch64-linux) echo aarch64-unknown-linux-gnu ;;
    *)
      echo "unknown platform '$1' (linux64, win64, aarch64-linux)" >&2
      return 2
      ;;
  esac
}

cc_of() {
  case "$1" in
    linux64) echo gcc ;;
    win64) echo x86_64-w64-mingw32-gcc ;;
    aarch64-linux) echo aarch64-linux-gnu-gcc ;;
    *) triple "$1" ;;
  esac
}

# Debian packages (command -> package) a platform needs.
packages_of() {
  case "$1" in
    linux64) ;;
    win64) echo "rustc-web rust-web-src cargo-web gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 wine64" ;;
    aarch64-linux) echo "rustc-web rust-web-src cargo-web gcc-aarch64-linux-gnu libc6-dev-arm64-cross binutils-aarch64-linux-gnu qemu-user" ;;
  esac
}

setup() {
  local platforms=("$@") missing=() p pkg
  [ ${#platforms[@]} -gt 0 ] || platforms=(win64 aarch64-linux)
  for p in "${platforms[@]}"; do
    triple "$p" >/dev/null
    for pkg in $(packages_of "$p"); do
      if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$pkg")
      fi
    done
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]} (apt-get)" >&2
    if [ "$(id -u)" != 0 ]; then
      echo "need root to install ${missing[*]}; install them and run again" >&2
      return 1
    fi
    DEBIAN_FRONTEND=noninteractive apt-get update -qq >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
  fi
  local need_rust=0
  for p in "${platforms[@]}"; do [ "$p" = linux64 ] || need_rust=1; done
  [ "$need_rust" = 1 ] || return 0
  local v
  v="$("$DEB_RUSTC" --version)"
  case "$v" in
    "rustc $RUSTC_PIN".*) ;;
    *)
      echo "cross compiler $DEB_RUSTC is '$v', pinned to $RUSTC_PIN.x (scripts/cross.sh RUSTC_PIN)" >&2
      return 1
      ;;
  esac
  if [ ! -d /usr/lib/rustlib/src/rust/library/std ]; then
    echo "the standard library's sources are missing (/usr/lib/rustlib/src; package rust-web-src)" >&2
    return 1
  fi
  echo "cross compiler: $v; $("$DEB_CARGO" --version)" >&2
  for p in "${platforms[@]}"; do
    [ "$p" = linux64 ] && continue
    echo "  $p: $(cc_of "$p") $("$(cc_of "$p")" -dumpfullversion) ($(dpkg-query -W -f='${Version}' "$(cc_pkg "$p")"))" >&2
  done
}

cc_pkg() {
  case "$1" in
    win64) echo gcc-mingw-w64-x86-64-win32 ;;
    aarch64-linux) echo gcc-12-aarch64-linux-gnu ;;
  esac
}

cargo_for() {
  local p="$1"
  shift
  if [ "$p" = linux64 ]; then
    (cd "$root" && exec cargo "$@")
    return
  fi
  local t up
  t="$(triple "$p")"
  up="$(echo "$t" | tr 'a-z-' 'A-Z_')"
  local -a env=(
    RUSTC="$DEB_RUSTC"
    RUSTDOC=/usr/bin/rustdoc
    # Only for -Zbuild-std (see the header).
    RUSTC_BOOTSTRAP=1
    CARGO_TARGET_DIR="$cross_dir"
    "CARGO_TARGET_${up}_LINKER=$(cc_of "$p")"
  )
  case "$p" in
    win64)
      env+=("CARGO_TARGET_${up}_RUSTFLAGS=-C target-feature=+crt-static -C link-arg=-static-libgcc"
        "CARGO_TARGET_${up}_RUNNER=$root/scripts/cross.sh run win64"
        "CC_x86_64_pc_windows_gnu=x86_64-w64-mingw32-gcc")
      ;;
    aarch64-linux)
      env+=("CARGO_TARGET_${up}_RUNNER=$root/scripts/cross.sh run aarch64-linux"
        "CC_aarch64_unknown_linux_gnu=aarch64-linux-gnu-gcc")
      ;;
  esac
  # Subcommand first, then the target and the standard library's build.
  local sub="$1"
  shift
  (cd "$root" && exec env -u RUSTFLAGS "${env[@]}" "$DEB_CARGO" "$sub" --target "$t" \
    -Zbuild-std=std,panic_unwind "$@")
}

# A stand-in for bcryptprimitives.dll's ProcessPrng, which Rust's std
# imports on Windows and wine 8 lacks. For running tests under wine only:
# it never goes into an FMU or a release (Windows 10 and later have the real
# one). Built once into target/cross/wine-dlls/.
prng_shim() {
  local dir="$cross_dir/wine-dlls"
  local dll="$dir/bcryptprimitives.dll"
  if [ ! -f "$dll" ]; then
    mkdir -p "$dir"
    cat >"$dir/bcryptprimitives.c" <<'EOF'
/* Test-only stand-in for bcryptprimitives.dll under wine 8 (no ProcessPrng). */
#include <windows.h>
#include <ntsecapi.h>
__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x40000000 ? 0x40000000 : (ULONG)len;
        if (!RtlGenRandom(data, chunk)) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
EOF
    x86_64-w64-mingw32-gcc -shared -O2 -o "$dll.tmp" "$dir/bcryptprimitives.c" -ladvapi32 \
      -static-libgcc
    mv "$dll.tmp" "$dll"
  fi
  echo "$dir"
}

run_on() {
  local p="$1"
  shift
  case "$p" in
    linux64) exec "$@" ;;
    win64)
      local dlls
      dlls="$(prng_shim)"
      export WINEPREFIX="${WINEPREFIX:-$cross_dir/wineprefix}"
      export WINEDEBUG="${WINEDEBUG:--all}"
      # The stand-in is found through WINEPATH; native before wine's builtin.
      export WINEPATH="$(winepath_of "$dlls")${WINEPATH:+;$WINEPATH}"
      export WINEDLLOVERRIDES="bcryptprimitives=n,b${WINEDLLOVERRIDES:+;$WINEDLLOVERRIDES}"
      exec "$(wine_loader)" "$@"
      ;;
    aarch64-linux)
      exec qemu-aarch64 -L /usr/aarch64-linux-gnu "$@"
      ;;
    *) triple "$p" ;;
  esac
}

# The wine loader: `wine` where Debian's `wine` package is installed, else
# the 64-bit loader that the `wine64` package alone installs.
wine_loader() {
  command -v wine || command -v wine64 || echo /usr/lib/wine/wine64
}

# A Unix path as wine sees it (drive Z: maps /).
winepath_of() { echo "Z:${1//\//\\}"; }

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  setup) setup "$@" ;;
  cargo) cargo_for "$@" ;;
  triple) triple "$1" ;;
  outdir)
    if [ "$1" = linux64 ]; then echo "$root/target/release"; else echo "$cross_dir/$(triple "$1")/release"; fi
    ;;
  lib)
    case "$1" in
      linux64) echo "$root/target/release/libpcr_fmu.so" ;;
      win64) echo "$cross_dir/$(triple win64)/release/pcr_fmu.dll" ;;
      aarch64-linux) echo "$cross_dir/$(triple aarch64-linux)/release/libpcr_fmu.so" ;;
      *) triple "$1" ;;
    esac
    ;;
  cc) cc_of "$1" ;;
  run) run_on "$@" ;;
  *)
    sed -n '2,20p' "$0" >&2
    exit 2
    ;;
esac
