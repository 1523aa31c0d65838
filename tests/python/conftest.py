"""Shared pytest fixtures of tests/python: the PCR FMUs, built once per session.

`pcr_fmus` runs scripts/build_fmus.sh when target/fmu/PcrForward.fmu or
PcrInverse.fmu is missing or older than the sources (src/, modelDescription/,
Cargo.toml, Cargo.lock, the packager script), and returns {model: path}.
"""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU_DIR = os.path.join(ROOT, "target", "fmu")
MODELS = ("PcrForward", "PcrInverse")


def newest_source_mtime(root=ROOT):
    """Latest modification time (s) of the files the FMUs are built from."""
    paths = [os.path.join(root, f) for f in ("Cargo.toml", "Cargo.lock", "scripts/build_fmus.sh")]
    for sub in ("src", "modelDescription"):
        for d, _, files in os.walk(os.path.join(root, sub)):
            paths += [os.path.join(d, f) for f in files]
    return max(os.path.getmtime(p) for p in paths if os.path.exists(p))


@pytest.fixture(scope="session")
def pcr_fmus():
    fmus = {m: os.path.join(FMU_DIR, f"{m}.fmu") for m in MODELS}
    newest = newest_source_mtime()
    if any(not os.path.exists(p) or os.path.getmtime(p) < newest for p in fmus.values()):
        subprocess.run(["bash", os.path.join(ROOT, "scripts", "build_fmus.sh")], check=True,
                       stdout=subprocess.DEVNULL)
    return fmus
