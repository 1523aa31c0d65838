"""Shared pytest fixtures of tests/python: the PCR FMUs, built once per session.

`pcr_fmus` runs scripts/build_fmus.sh when target/fmu/PcrForward.fmu,
PcrInverse.fmu or PcrWrench.fmu is missing or older than the sources (src/, modelDescription/,
Cargo.toml, Cargo.lock, the packager script), and returns {model: path}.
`coupling_fmu_dir` is target/fmu with the PCR FMUs (built if missing) and the
coupling's pythonfmu FMUs (scripts/build_coupling_fmus.sh).
"""
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU_DIR = os.path.join(ROOT, "target", "fmu")
MODELS = ("PcrForward", "PcrInverse")
#: Every shipped FMU, the wrench sensing one too (tests/python/test_wrench_fmus.py).
ALL_MODELS = MODELS + ("PcrWrench",)


#: Folder of the validators fmuCheck.linux64 and fmusim (unset: their tests are skipped).
TOOLS = os.environ.get("PCR_FMI_TOOLS")


def tool(name):
    """The validator `name` in $PCR_FMI_TOOLS, or a skip that says why there is none."""
    if not TOOLS:
        pytest.skip(f"PCR_FMI_TOOLS is not set: no folder with {name}")
    path = os.path.join(TOOLS, name)
    if not os.access(path, os.X_OK):
        pytest.skip(f"{name} is not an executable in PCR_FMI_TOOLS={TOOLS}")
    return path


def assert_fmucheck_accepts(fmu, kind, tmp_path):
    """The FMU Compliance Checker simulates the FMI 2.0 `fmu` as `kind` (cs or me) with no
    warning or error of the FMU or of the checker."""
    exe = tool("fmuCheck.linux64")
    r = subprocess.run([exe, "-k", kind, "-h", "0.001", "-s", "0.01", "-o", str(tmp_path / "out.csv"),
                        fmu], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    assert "FMU reported:\n\t0 warning(s) and error(s)" in out, out[-3000:]
    assert "Checker reported:\n\t0 Warning(s)\n\t0 Error(s)" in out, out[-3000:]


def assert_fmusim_validates(fmu, label):
    """fmusim validates `fmu`; `label` names it in a failure."""
    r = subprocess.run([tool("fmusim"), "validate", fmu], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (label, r.stdout[-2000:], r.stderr[-2000:])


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
    shipped = [os.path.join(FMU_DIR, f"{m}.fmu") for m in ALL_MODELS]
    newest = newest_source_mtime()
    if any(not os.path.exists(p) or os.path.getmtime(p) < newest for p in shipped):
        subprocess.run(["bash", os.path.join(ROOT, "scripts", "build_fmus.sh")], check=True,
                       stdout=subprocess.DEVNULL)
    return fmus


@pytest.fixture(scope="session")
def coupling_fmu_dir():
    for m in MODELS:
        if not os.path.exists(os.path.join(FMU_DIR, f"{m}.fmu")):
            subprocess.run(["bash", os.path.join(ROOT, "scripts", "build_fmus.sh")], check=True)
    env = dict(os.environ, PY=sys.executable)
    subprocess.run(["bash", os.path.join(ROOT, "scripts", "build_coupling_fmus.sh")], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    return FMU_DIR


@pytest.fixture(scope="session", autouse=True)
def fresh_pcr_cli():
    """Point PCR_CLI at a `pcr` built from the current sources, unless PCR_CLI is set.

    The studies call the CLI (centre lines; `pcr urdf` and `pcr rigid-fk` for
    the PyBullet study), and a target/release/pcr left from an older build
    may lack a subcommand. Takes target/release/pcr or target/debug/pcr if
    newer than the sources, else builds the debug one (seconds where
    `cargo test` has compiled the crate). scripts/test.sh sets PCR_CLI.
    """
    if os.environ.get("PCR_CLI"):
        yield os.environ["PCR_CLI"]
        return
    newest = newest_source_mtime()
    fresh = [p for p in (os.path.join(ROOT, "target", k, "pcr") for k in ("release", "debug"))
             if os.path.exists(p) and os.path.getmtime(p) >= newest]
    if not fresh:
        subprocess.run(["cargo", "build", "--quiet", "--bin", "pcr"], cwd=ROOT, check=True)
        fresh = [os.path.join(ROOT, "target", "debug", "pcr")]
    os.environ["PCR_CLI"] = fresh[0]
    yield fresh[0]
    del os.environ["PCR_CLI"]
