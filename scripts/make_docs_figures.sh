#!/usr/bin/env bash
# Regenerate the study figures under docs/figures/ (one small PNG per study,
# shown in the README and docs/studies.md) from full runs of the seven studies,
# docs/figures/numbers.json with the summaries they came from, and the table
# of docs/studies.md rendered from it (python -m pcr_studies.docs_table).
#   scripts/make_docs_figures.sh [--fast]
# Needs the FMUs (built here) and uses the pcr CLI for the rod centre lines.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build_fmus.sh --host
cargo build --release --quiet --bin pcr
PY="$(scripts/venv.sh)"
export PCR_CLI="$PWD/target/release/pcr"
run_dir="out/docs-run"
"$PY" scripts/run_studies.py all --out "$run_dir" "$@"
"$PY" - "$run_dir" <<'PYEOF'
import json, sys
from pathlib import Path
from PIL import Image

run = Path(sys.argv[1])
dest = Path("docs/figures")
dest.mkdir(parents=True, exist_ok=True)
picks = {
    "trajectories": "helix_path3d.png",
    "stiffness": "kz.png",
    "rotation": "stability_margin.png",
    "workspace": "workspace_3d.png",
    "rigid": "circle_200mm.png",
    "pybullet": "circles.png",
    "wrench": "wrench_error.png",
}
numbers = {}
for study, fig in picks.items():
    img = Image.open(run / study / fig).convert("RGB")
    img.thumbnail((720, 720))
    out = dest / f"{study}.png"
    img = img.quantize(colors=128, method=Image.Quantize.MEDIANCUT)  # small palette PNG
    img.save(out, optimize=True)
    numbers[study] = json.loads((run / study / "summary.json").read_text())
    print(f"{out}  ({img.size[0]}x{img.size[1]}, {out.stat().st_size // 1024} KiB)")
(dest / "numbers.json").write_text(json.dumps(numbers, indent=1) + "\n")
print(f"{dest / 'numbers.json'}")
PYEOF
"$PY" -m pcr_studies.docs_table
