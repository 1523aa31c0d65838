"""Where the project's artefacts live: the FMUs, the `pcr` CLI, the output folders."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

#: Repository root of a checkout (python/pcr_studies/ is two levels below it).
ROOT = Path(__file__).resolve().parents[2]

#: FMU file names (docs/fmu.md), by kind.
FMU_NAMES = {"forward": "PcrForward.fmu", "inverse": "PcrInverse.fmu", "wrench": "PcrWrench.fmu"}


def fmu_dir() -> Path:
    """Folder of the built FMUs: $PCR_FMU_DIR or target/fmu/ (scripts/build_fmus.sh writes it)."""
    return Path(os.environ.get("PCR_FMU_DIR", ROOT / "target" / "fmu"))


def fmu_path(kind: str) -> Path:
    """Path of PcrForward.fmu ("forward"), PcrInverse.fmu ("inverse") or PcrWrench.fmu ("wrench");
    FileNotFoundError if missing."""
    path = fmu_dir() / FMU_NAMES[kind]
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: build the FMUs with scripts/build_fmus.sh")
    return path


def cli_path() -> Path | None:
    """The `pcr` CLI: $PCR_CLI, target/release/pcr, target/debug/pcr or `pcr` on PATH (None if none)."""
    env = os.environ.get("PCR_CLI")
    if env:
        return Path(env)
    for p in (ROOT / "target" / "release" / "pcr", ROOT / "target" / "debug" / "pcr"):
        if p.is_file() and os.access(p, os.X_OK):
            return p
    found = shutil.which("pcr")
    return Path(found) if found else None


def default_out(study: str) -> Path:
    """Default output folder of a study: out/studies/<study>/ under the repository root."""
    return ROOT / "out" / "studies" / study
