#!/usr/bin/env bash
# Create (once) and print the path of the project's Python venv with fmpy,
# numpy, matplotlib, tqdm, pytest and pythonfmu from PyPI.
# Usage: PY=$(scripts/venv.sh)   # then "$PY" -m pytest ...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="${PCR_VENV:-$root/.venv}"
stamp="$venv/.pcr-requirements"
req="$root/scripts/requirements.txt"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv" >&2
fi
if [ ! -f "$stamp" ] || ! cmp -s "$req" "$stamp"; then
  "$venv/bin/python" -m pip install --quiet --upgrade pip >&2
  "$venv/bin/python" -m pip install --quiet -r "$req" >&2
  cp "$req" "$stamp"
fi
echo "$venv/bin/python"
