#!/usr/bin/env bash
# Create (once) and print the path of the project's Python venv: the package
# pcr_studies (pyproject.toml, installed editable with its PyBullet extra:
# fmpy, numpy, matplotlib, dask, ...) and the tools of scripts/requirements.txt
# (pytest, pythonfmu), from PyPI. A change of either file reinstalls.
# Usage: PY=$(scripts/venv.sh)   # then "$PY" -m pytest ...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="${PCR_VENV:-$root/.venv}"
stamp="$venv/.pcr-requirements"
req="$root/scripts/requirements.txt"
want="$(cat "$root/pyproject.toml" "$req"; echo "$root")"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv" >&2
fi
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  "$venv/bin/python" -m pip install --quiet --no-cache-dir --upgrade pip >&2
  "$venv/bin/python" -m pip install --quiet --no-cache-dir -r "$req" -e "$root[pybullet]" >&2
  printf '%s\n' "$want" > "$stamp"
fi
echo "$venv/bin/python"
