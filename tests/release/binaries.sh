#!/usr/bin/env bash
# What can be checked of the shipped binaries without running them, in every
# file under the given folders and in every FMU there (unpacked):
#
#   FMUs    the binaries/ folders are those of every platform: linux64, win64,
#           aarch64-linux, darwin64, aarch64-darwin (FMI 2.0); x86_64-linux,
#           x86_64-windows, aarch64-linux, x86_64-darwin, aarch64-darwin (FMI 3.0)
#   ELF     (Linux) the newest GLIBC_ symbol version it needs (objdump -T) is
#           at most 2.17, and it needs only glibc's libraries (and libgcc_s)
#   Mach-O  (macOS, which nothing here runs)
#           - 64-bit Mach-O of the CPU type its folder names (darwin64 and
#             x86_64-darwin: x86_64, aarch64-darwin: arm64, an FMI 2.0 FMU's
#             darwin64: universal, x86_64 and arm64), a dylib under lib/ and
#             binaries/, a program under bin/
#           - a dylib exports exactly the fmi2*, fmi3* and pcr_* functions
#             that LINUX_LIB (the Linux x86-64 library) exports
#           - it loads on macOS 10.12 (x86_64) and 11.0 (arm64) and newer
#             (LC_BUILD_VERSION minos, LC_VERSION_MIN_MACOSX), and an arm64
#             slice is signed (LC_CODE_SIGNATURE: Apple silicon runs only
#             signed code, an ad-hoc signature is enough)
#           - it loads no library but libSystem (LC_LOAD_DYLIB)
#           - a dylib's install name (LC_ID_DYLIB) is @rpath/...
#           - every undefined symbol is bound to libSystem (nm -m)
#
# The tools are LLVM's (scripts/cross.sh llvm-dir), whose objdump and nm read
# every architecture. Usage: tests/release/binaries.sh LINUX_LIB PATH...
# Last line: "Binaries: N passed, M failed".
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 2 ] || { sed -n '2,24p' "$0" >&2; exit 2; }
linux_lib="$1"
shift
GLIBC_MAX=2.17
MACOS_X86_64=10.12
MACOS_ARM64=11.0
llvm="$(scripts/cross.sh llvm-dir)"
if [ ! -x "$llvm/llvm-objdump" ]; then
  scripts/cross.sh setup darwin64 >/dev/null
fi
PY="$(scripts/venv.sh)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

TALLY=Binaries
source tests/tally.sh

# The FMI and C API functions of the Linux library, the reference list.
api() { grep -E '^(fmi2|fmi3|pcr_)' | sort -u; }
"$llvm/llvm-nm" -D --defined-only --format=just-symbols "$linux_lib" | api >"$tmp/linux.api"
run "$(basename "$linux_lib") (Linux x86-64) exports FMI 2.0, FMI 3.0 and pcr_ functions: $(grep -c '^fmi2' "$tmp/linux.api") + $(grep -c '^fmi3' "$tmp/linux.api") + $(grep -c '^pcr_' "$tmp/linux.api")" \
  bash -c "grep -q '^fmi2' '$tmp/linux.api' && grep -q '^fmi3' '$tmp/linux.api' && grep -q '^pcr_' '$tmp/linux.api'"

# --- the FMUs' platforms ------------------------------------------------------
roots=()
n=0
while IFS= read -r -d '' fmu; do
  n=$((n + 1))
  d="$tmp/fmu$n"
  "$PY" -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])' "$fmu" "$d"
  version="$(sed -n 's/.*fmiVersion="\([0-9]\).*/\1/p' "$d/modelDescription.xml" | head -n 1)"
  case "$version" in
    2) want="aarch64-darwin aarch64-linux darwin64 linux64 win64" ;;
    *) want="aarch64-darwin aarch64-linux x86_64-darwin x86_64-linux x86_64-windows" ;;
  esac
  have="$(find "$d/binaries" -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | sort | tr '\n' ' ' | sed 's/ $//')"
  run "${fmu#"$PWD"/} (FMI $version): binaries/ $have" test "$have" = "$want"
  echo "$fmu" >"$d/.source"
  roots+=("$d")
done < <(find "$@" -name '*.fmu' -print0 | sort -z)

# --- ELF: glibc -----------------------------------------------------------------
newer_than() { [ "$1" != "$2" ] && [ "$(printf '%s\n%s\n' "$1" "$2" | sort -V | tail -n 1)" = "$1" ]; }
check_elf() { # FILE
  local newest needed lib
  newest="$("$llvm/llvm-objdump" -T "$1" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -n 1)"
  needed="$("$llvm/llvm-readobj" --needed-libs "$1" | sed -n 's/^ *\([^ ]*\.so[^ ]*\)$/\1/p' | sort -u)"
  echo "    newest glibc symbol version $newest; needs $(echo $needed)"
  [ -n "$newest" ] && ! newer_than "$newest" "$GLIBC_MAX" || return 1
  for lib in $needed; do
    case "$lib" in
      libc.so.6 | libm.so.6 | libdl.so.2 | libpthread.so.0 | librt.so.1 | libgcc_s.so.1 | \
        ld-linux-x86-64.so.2 | ld-linux-aarch64.so.1) ;;
      *)
        echo "    not a glibc library: $lib" >&2
        return 1
        ;;
    esac
  done
}

# --- Mach-O -------------------------------------------------------------------
# The architectures (llvm-lipo's names) that a file's place asks for.
macho_archs() { # FILE
  local dir
  dir="$(basename "$(dirname "$1")")"
  case "$dir" in
    darwin64)
      if [ -f "$(dirname "$(dirname "$(dirname "$1")")")/.source" ]; then
        echo "x86_64 arm64" # an FMI 2.0 FMU's: universal
      else
        echo x86_64
      fi
      ;;
    x86_64-darwin) echo x86_64 ;;
    aarch64-darwin) echo arm64 ;;
    *) echo "a Mach-O file outside a macOS folder: $1" >&2 ;;
  esac
}
check_macho() { # FILE KIND (DYLIB or EXECUTE)
  local f="$1" kind="$2" want have a
  want="$(macho_archs "$f")"
  have="$("$llvm/llvm-lipo" -archs "$f" | xargs)"
  echo "    architectures: $have"
  [ -n "$want" ] && [ "$have" = "$want" ] || return 1
  for a in $have; do
    local header cpu loads id undef
    # magic cputype cpusubtype caps filetype ...
    header="$("$llvm/llvm-objdump" --macho --private-header --arch="$a" "$f" | awk '$1 ~ /^MH_MAGIC/ {print $1, $2, $5}')"
    case "$a" in x86_64) cpu=X86_64 ;; arm64) cpu=ARM64 ;; esac
    echo "    $a: header $header"
    [ "$header" = "MH_MAGIC_64 $cpu $kind" ] || return 1
    "$llvm/llvm-objdump" --macho --private-headers --arch="$a" "$f" >"$tmp/headers"
    local minos oldest
    minos="$(awk '/cmd LC_BUILD_VERSION$/ {b = 1} b && $1 == "minos" {print $2; exit}
      /cmd LC_VERSION_MIN_MACOSX$/ {v = 1} v && $1 == "version" {print $2; exit}' "$tmp/headers")"
    case "$a" in x86_64) oldest=$MACOS_X86_64 ;; arm64) oldest=$MACOS_ARM64 ;; esac
    echo "    $a: macOS $minos and newer"
    [ -n "$minos" ] && ! newer_than "$minos" "$oldest" || return 1
    if [ "$a" = arm64 ] && ! grep -q 'cmd LC_CODE_SIGNATURE$' "$tmp/headers"; then
      echo "    $a: not signed (no LC_CODE_SIGNATURE)" >&2
      return 1
    fi
    loads="$(awk '/cmd LC_(LOAD|LOAD_WEAK|REEXPORT|LAZY_LOAD|LOAD_UPWARD)_DYLIB$/ {getline; getline; print $2}' "$tmp/headers" | sort -u)"
    echo "    $a: loads $(echo $loads)"
    [ "$loads" = /usr/lib/libSystem.B.dylib ] || return 1
    "$llvm/llvm-nm" -m --undefined-only --arch="$a" "$f" | grep '(undefined)' >"$tmp/undefined" || true
    undef="$(grep -vc '(from libSystem)$' "$tmp/undefined" || true)"
    echo "    $a: $(wc -l <"$tmp/undefined") undefined symbols, $undef not from libSystem"
    [ -s "$tmp/undefined" ] || return 1
    [ "$undef" = 0 ] || return 1
    if [ "$kind" = DYLIB ]; then
      id="$(awk '/cmd LC_ID_DYLIB$/ {getline; getline; print $2}' "$tmp/headers")"
      echo "    $a: install name $id"
      case "$id" in @rpath/*) ;; *) return 1 ;; esac
      "$llvm/llvm-nm" --extern-only --defined-only --format=just-symbols --arch="$a" "$f" |
        sed 's/^_//' | api >"$tmp/macho.api"
      if ! diff "$tmp/linux.api" "$tmp/macho.api" >"$tmp/api.diff"; then
        echo "    $a: FMI / pcr_ exports differ from the Linux library's (< Linux, > macOS):" >&2
        head -n 20 "$tmp/api.diff" >&2
        return 1
      fi
      echo "    $a: exports the $(wc -l <"$tmp/linux.api") FMI and pcr_ functions of the Linux library"
    fi
  done
}

elves=0
machos=0
while IFS= read -r -d '' f; do
  magic="$(head -c 4 "$f" | od -An -tx1 | tr -d ' \n')"
  name="$f"
  for r in "${roots[@]}"; do
    case "$f" in "$r"/*) name="$(sed "s|^$PWD/||" "$r/.source"):${f#"$r"/}" ;; esac
  done
  name="${name#"$PWD"/}"
  case "$magic" in
    7f454c46)
      elves=$((elves + 1))
      run "$name: glibc <= $GLIBC_MAX, glibc's libraries only" check_elf "$f"
      ;;
    cffaedfe | cafebabe)
      machos=$((machos + 1))
      case "$f" in
        */bin/*) kind=EXECUTE what="program" ;;
        *) kind=DYLIB what="dylib, @rpath, API of the Linux library" ;;
      esac
      run "$name: Mach-O for $(macho_archs "$f" | sed 's/ / + /'), $what, libSystem only" \
        check_macho "$f" "$kind"
      ;;
  esac
done < <(find "$@" "${roots[@]}" -type f ! -name '*.fmu' -print0 | sort -z)
run "ELF files found: $elves" test "$elves" -gt 0
run "Mach-O files found: $machos" test "$machos" -gt 0

tally
