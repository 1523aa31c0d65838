#!/usr/bin/env bash
# Building the crate for the platforms it ships on, and running what can run
# here: Linux x86-64 and Linux ARM64 (glibc 2.17 and newer; ARM64 run under
# qemu-user), Windows x64 (mingw-w64, run under wine), macOS x86-64 and
# ARM64 (built and checked, never run: nothing here runs a Mach-O file).
# Used by scripts/build_fmus.sh, scripts/build_release.sh and
# tests/cross/run.sh; any other artefact (a binary, a static library) builds
# the same way:
#
#   scripts/cross.sh setup [PLATFORM...]        install what is missing (apt, pip), check the
#                                               pinned versions, print them
#   scripts/cross.sh cargo PLATFORM ARGS...     cargo for PLATFORM's target, e.g.
#                                               cargo win64 build --release --lib
#                                               cargo aarch64-darwin build --release --bin pcr
#                                               cargo win64 test --release --lib
#   scripts/cross.sh triple PLATFORM            the Rust target triple
#   scripts/cross.sh outdir PLATFORM            target/cross/<triple>/release
#   scripts/cross.sh lib PLATFORM               path of the release cdylib (libpcr_fmu.so,
#                                               pcr_fmu.dll, libpcr_fmu.dylib)
#   scripts/cross.sh cc PLATFORM                the C compiler of PLATFORM's test programs
#   scripts/cross.sh run PLATFORM PROG ARGS...  run a PLATFORM executable here (wine,
#                                               qemu-aarch64; on linux64 directly)
#   scripts/cross.sh llvm TOOL ARGS...          a tool of the pinned LLVM (llvm-lipo, llvm-nm,
#                                               llvm-objdump, ...) for the Mach-O files
#   scripts/cross.sh llvm-dir                   the folder of those tools
#
# PLATFORM is one of linux64 (x86_64-unknown-linux-gnu), win64
# (x86_64-pc-windows-gnu), aarch64-linux (aarch64-unknown-linux-gnu),
# darwin64 (x86_64-apple-darwin) and aarch64-darwin (aarch64-apple-darwin).
#
# The compiler: rustup's toolchain here has the host's standard library
# only, and no other can be downloaded. linux64 is built with it, for the
# host's target named explicitly (so that its outputs go to target/cross and
# the build scripts are linked like the rest). For the other targets,
# Debian's rustc-web and rust-web-src packages give a rustc (pinned below)
# with the standard library's sources, so the standard library is compiled
# for the target from source with cargo's -Zbuild-std, which is what
# cross-building tools rely on when no prebuilt standard library for the
# target can be had. -Zbuild-std is an unstable cargo flag: a stable cargo
# accepts it only with RUSTC_BOOTSTRAP=1, which this script sets for these
# cross builds alone (the host build with rustup's cargo never sees it). The
# crate itself uses no unstable feature, and the compiler is a stable
# release, pinned below.
#
# The linker of the Linux and macOS targets is zig (PyPI's ziglang) through
# cargo-zigbuild's `zig cc` (PyPI's cargo-zigbuild, which adapts rustc's
# linker arguments to zig), both pinned below and installed with pip into
# their own venv, target/cross/zig/venv. zig links a Linux binary against
# the symbol versions of an older glibc (GLIBC below), so that it loads on
# every glibc since, and a macOS binary against zig's own stubs of
# libSystem, with no SDK, for the oldest macOS below (MACOS_*), signed ad
# hoc as Apple silicon requires. The macOS builds keep their symbol tables
# (CARGO_PROFILE_RELEASE_STRIP=none): rustc strips a Mach-O file with a tool
# that is not here. Windows is linked by mingw-w64 gcc.
#
# Build outputs go to target/cross/ (CARGO_TARGET_DIR), so the host builds in
# target/release are not invalidated by the other compilers and linkers;
# PCR_CROSS_TARGET_DIR names another folder for them (.ci/run keeps one in
# /var/cache/pcr-fmu between runs on the same machine, so a run rebuilds only
# what changed; a fresh machine builds everything, a few minutes more per
# platform). zig's venv and cache are in the same folder (zig/).
#
# Linking: the Windows DLL links libgcc statically (+crt-static, -static-libgcc)
# so it imports only Windows system DLLs (tests/cross/run.sh checks that with
# objdump -p). The mingw gcc used is the win32-threads flavour, which needs no
# libwinpthread. zig links its own unwinder statically in place of libgcc_s.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cross_dir="${PCR_CROSS_TARGET_DIR:-$root/target/cross}"
zig_dir="$cross_dir/zig"

# Pinned versions: Debian bookworm's packages (rustc major.minor), PyPI's.
RUSTC_PIN="1.96"
DEB_RUSTC=/usr/bin/rustc
DEB_CARGO=/usr/bin/cargo
ZIG_PIN="0.17.1"
ZIGBUILD_PIN="0.24.1"
LLVM_PKG=llvm-14
LLVM_BIN=/usr/lib/llvm-14/bin
# The oldest glibc that the Linux binaries load on (manylinux2014's).
GLIBC="2.17"
# The oldest macOS that the macOS binaries load on (rustc's deployment
# targets; zig's linker would write its own, newer, default).
MACOS_X86_64="10.12"
MACOS_ARM64="11.0"

PLATFORMS=(linux64 win64 aarch64-linux darwin64 aarch64-darwin)

triple() {
  case "$1" in
    linux64) echo x86_64-unknown-linux-gnu ;;
    win64) echo x86_64-pc-windows-gnu ;;
    aarch64-linux) echo aarch64-unknown-linux-gnu ;;
    darwin64) echo x86_64-apple-darwin ;;
    aarch64-darwin) echo aarch64-apple-darwin ;;
    *)
      echo "unknown platform '$1' (${PLATFORMS[*]})" >&2
      return 2
      ;;
  esac
}

# zig's target of a platform that zig links (nothing for win64).
zig_target() {
  case "$1" in
    linux64) echo "x86_64-linux-gnu.$GLIBC" ;;
    aarch64-linux) echo "aarch64-linux-gnu.$GLIBC" ;;
    darwin64) echo "x86_64-macos.$MACOS_X86_64-none" ;;
    aarch64-darwin) echo "aarch64-macos.$MACOS_ARM64-none" ;;
  esac
}

cc_of() {
  case "$1" in
    linux64) echo gcc ;;
    win64) echo x86_64-w64-mingw32-gcc ;;
    aarch64-linux) echo aarch64-linux-gnu-gcc ;;
    darwin64 | aarch64-darwin)
      echo "no C compiler for $1 here: the macOS binaries are built and checked, not run" >&2
      return 1
      ;;
    *) triple "$1" ;;
  esac
}

# Debian packages a platform needs.
packages_of() {
  case "$1" in
    linux64) ;;
    win64) echo "rustc-web rust-web-src cargo-web gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 wine64" ;;
    aarch64-linux) echo "rustc-web rust-web-src cargo-web gcc-aarch64-linux-gnu libc6-dev-arm64-cross binutils-aarch64-linux-gnu qemu-user" ;;
    darwin64 | aarch64-darwin) echo "rustc-web rust-web-src cargo-web $LLVM_PKG" ;;
  esac
}

# zig and cargo-zigbuild in their own venv, and one linker script per zig
# target, whose name holds the target: cargo fingerprints the linker's path,
# so a change of target (of GLIBC, say) relinks.
zig_setup() {
  local venv="$zig_dir/venv" want
  want="ziglang==$ZIG_PIN cargo-zigbuild==$ZIGBUILD_PIN"
  if [ ! -x "$venv/bin/cargo-zigbuild" ] || [ "$(cat "$venv/.pins" 2>/dev/null)" != "$want" ]; then
    echo "installing $want (pip, into $venv)" >&2
    mkdir -p "$zig_dir"
    python3 -m venv "$venv" >&2
    # shellcheck disable=SC2086
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-cache-dir $want >&2
    echo "$want" >"$venv/.pins"
  fi
  local p t w
  for p in linux64 aarch64-linux darwin64 aarch64-darwin; do
    t="$(zig_target "$p")"
    w="$zig_dir/cc-$t"
    {
      echo '#!/bin/sh'
      echo "# The linker of $(triple "$p"): zig cc -target $t (written by scripts/cross.sh)."
      echo "export CARGO_ZIGBUILD_ZIG_COMMAND='$venv/bin/python' CARGO_ZIGBUILD_ZIG_COMMAND_ARGS='-m ziglang'"
      echo "export CARGO_ZIGBUILD_ZIG_VERSION='$ZIG_PIN' ZIG_GLOBAL_CACHE_DIR='$zig_dir/cache'"
      echo "exec '$venv/bin/cargo-zigbuild' zig cc -- -target $t \"\$@\""
    } >"$w.tmp"
    chmod +x "$w.tmp"
    if cmp -s "$w.tmp" "$w"; then rm "$w.tmp"; else mv "$w.tmp" "$w"; fi
  done
}

# The linker script of a platform that zig links.
zig_linker() { echo "$zig_dir/cc-$(zig_target "$1")"; }

setup() {
  local platforms=("$@") missing=() p pkg
  [ ${#platforms[@]} -gt 0 ] || platforms=("${PLATFORMS[@]}")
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
  local need_rust=0 need_zig=0
  for p in "${platforms[@]}"; do
    [ "$p" = linux64 ] || need_rust=1
    [ -z "$(zig_target "$p")" ] || need_zig=1
  done
  if [ "$need_zig" = 1 ]; then
    zig_setup
    echo "linker: zig $("$zig_dir/venv/bin/python" -m ziglang version), $("$zig_dir/venv/bin/cargo-zigbuild" --version); Linux binaries for glibc $GLIBC and newer" >&2
  fi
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
    case "$p" in
      linux64) ;;
      darwin64 | aarch64-darwin)
        echo "  $p: checked with $("$LLVM_BIN/llvm-objdump" --version | sed -n 's/.*LLVM version /LLVM /p')" >&2
        ;;
      *)
        echo "  $p: $(cc_of "$p") $("$(cc_of "$p")" -dumpfullversion) ($(dpkg-query -W -f='${Version}' "$(cc_pkg "$p")"))" >&2
        ;;
    esac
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
  local t up
  t="$(triple "$p")"
  up="$(echo "$t" | tr 'a-z-' 'A-Z_')"
  # Subcommand first, then the target (and the standard library's build).
  local sub="$1"
  shift
  if [ "$p" = linux64 ]; then
    # rustup's toolchain and its prebuilt standard library; zig links.
    (cd "$root" && exec env -u RUSTFLAGS CARGO_TARGET_DIR="$cross_dir" \
      "CARGO_TARGET_${up}_LINKER=$(zig_linker "$p")" cargo "$sub" --target "$t" "$@")
    return
  fi
  local -a env=(
    RUSTC="$DEB_RUSTC"
    RUSTDOC=/usr/bin/rustdoc
    # Only for -Zbuild-std (see the header).
    RUSTC_BOOTSTRAP=1
    CARGO_TARGET_DIR="$cross_dir"
  )
  case "$p" in
    win64)
      env+=("CARGO_TARGET_${up}_LINKER=$(cc_of "$p")"
        "CARGO_TARGET_${up}_RUSTFLAGS=-C target-feature=+crt-static -C link-arg=-static-libgcc"
        "CARGO_TARGET_${up}_RUNNER=$root/scripts/cross.sh run win64"
        "CC_x86_64_pc_windows_gnu=x86_64-w64-mingw32-gcc")
      ;;
    aarch64-linux)
      env+=("CARGO_TARGET_${up}_LINKER=$(zig_linker "$p")"
        "CARGO_TARGET_${up}_RUNNER=$root/scripts/cross.sh run aarch64-linux"
        "CC_aarch64_unknown_linux_gnu=aarch64-linux-gnu-gcc")
      ;;
    darwin64)
      env+=("CARGO_TARGET_${up}_LINKER=$(zig_linker "$p")" CARGO_PROFILE_RELEASE_STRIP=none
        "MACOSX_DEPLOYMENT_TARGET=$MACOS_X86_64")
      ;;
    aarch64-darwin)
      env+=("CARGO_TARGET_${up}_LINKER=$(zig_linker "$p")" CARGO_PROFILE_RELEASE_STRIP=none
        "MACOSX_DEPLOYMENT_TARGET=$MACOS_ARM64")
      ;;
  esac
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
    darwin64 | aarch64-darwin)
      echo "cannot run $p here: the macOS binaries are built and checked, not run" >&2
      return 1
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
  outdir) echo "$cross_dir/$(triple "$1")/release" ;;
  lib)
    case "$1" in
      win64) file=pcr_fmu.dll ;;
      darwin64 | aarch64-darwin) file=libpcr_fmu.dylib ;;
      *) file=libpcr_fmu.so ;;
    esac
    echo "$cross_dir/$(triple "$1")/release/$file"
    ;;
  cc) cc_of "$1" ;;
  run) run_on "$@" ;;
  llvm)
    tool="$1"
    shift
    exec "$LLVM_BIN/$tool" "$@"
    ;;
  llvm-dir) echo "$LLVM_BIN" ;;
  *)
    sed -n '2,29p' "$0" >&2
    exit 2
    ;;
esac
