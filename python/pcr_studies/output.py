"""One output folder per study: PNG figures, CSV numbers, a JSON summary."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

#: Progress bars are shown unless PCR_NO_PROGRESS is set (the tests set it).
SHOW_PROGRESS = not os.environ.get("PCR_NO_PROGRESS")


class StudyOutput:
    """Writes the files of one study into `folder` and remembers them."""

    def __init__(self, folder: Path, study: str):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.study = study
        self.files: list[Path] = []

    def figure(self, name: str, fig, dpi: int = 110) -> Path:
        """Save a matplotlib figure as <name>.png and close it."""
        path = self.folder / f"{name}.png"
        fig.savefig(path, dpi=dpi, bbox_inches="tight")
        plt.close(fig)
        self.files.append(path)
        return path

    def csv(self, name: str, header: list[str], rows) -> Path:
        """Write rows (an (N, k) array or a list of sequences) as <name>.csv with a header."""
        path = self.folder / f"{name}.csv"
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            for row in rows:
                w.writerow([_cell(v) for v in row])
        self.files.append(path)
        return path

    def summary(self, data: dict) -> Path:
        """Write summary.json (numbers made JSON-safe) and return its path."""
        path = self.folder / "summary.json"
        data = {"study": self.study, **data, "files": [p.name for p in self.files] + ["summary.json"]}
        path.write_text(json.dumps(_jsonable(data), indent=2) + "\n")
        self.files.append(path)
        return path

    def report(self) -> str:
        """One line saying where the files went."""
        return f"[{self.study}] {len(self.files)} files in {self.folder}"


def _cell(v):
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return v


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.bool_, bool)):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if np.isfinite(x) else None
    return x
