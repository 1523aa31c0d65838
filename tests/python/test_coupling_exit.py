"""The exit of a process that ran the coupled system: no abort, and no write
into freed memory on the way out.

pythonfmu's export library resets its interpreter state in a library
destructor after the C++ static destructors have freed it, which writes into
a freed heap block at every exit (pcr_studies/pythonfmu_exit.py, where the
release that prevents it lives; docs/coupling.md). The tests run the coupling
in child processes:

* freed_writes.c keeps every block freed on the way out, poisoned, and
  reports the ones written afterwards: deterministic, whatever glibc would
  have done with the block;
* twenty plain runs (two at a time, the machine busy) exit with status 0 and
  no glibc heap message.

Run: "$(scripts/venv.sh)" -m pytest tests/python/test_coupling_exit.py
"""
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from pcr_studies.coupling.cosim import LoopConfig
from pcr_studies.coupling.drive_math import HelixParams
from pcr_studies.coupling.ssp import write_ssp
from pcr_studies.fmi import Fmu
from pcr_studies.pythonfmu_exit import release_interpreter_states

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = 20

# One CI-sized coupling in a child process: the Gauss-Seidel master on all
# five FMUs and the SSP file through fmpy.ssp.simulate_ssp (0.7 s of the
# helix, 4 ms steps).
CHILD = r"""
import atexit, ctypes, json, sys
from pcr_studies import pythonfmu_exit
from pcr_studies.coupling.cosim import LoopConfig, run_loop
from pcr_studies.coupling.drive_math import HelixParams
from pcr_studies.coupling.ssp import run_ssp

fmu_dir, ssp_path, what, end_lib, config = sys.argv[1:6]
config = json.loads(config)
cfg = LoopConfig(fmu_dir=fmu_dir, h=config["h"], helix=HelixParams(**config["helix"]))
if what == "pcr-only":
    from pcr_studies.fmi import Fmu
    for model in ("PcrInverse", "PcrForward"):
        with Fmu(f"{fmu_dir}/{model}.fmu") as fmu:
            fmu.step(cfg.h)
else:
    r = run_loop(cfg)
    assert r["converged"].all()
    res = run_ssp(ssp_path, cfg.h)
    assert len(res) == len(r["t"]) - 1, (len(res), len(r["t"]))
if what == "without-release":
    atexit.unregister(pythonfmu_exit.release_interpreter_states)
if end_lib:
    ctypes.CDLL(None).freed_writes_start()
    ctypes.CDLL(end_lib)
print("coupling ran")
"""


SHORT = {"h": 4e-3, "helix": {"t_approach": 0.2, "t_helix": 0.4, "t_hold": 0.1}}


def short_config(fmu_dir):
    return LoopConfig(fmu_dir=fmu_dir, h=SHORT["h"], helix=HelixParams(**SHORT["helix"]))


@pytest.fixture(scope="module")
def ssp_path(coupling_fmu_dir, tmp_path_factory):
    return write_ssp(str(tmp_path_factory.mktemp("exit") / "loop.ssp"), short_config(coupling_fmu_dir))


@pytest.fixture(scope="module")
def freed_writes(tmp_path_factory):
    """(preloaded library, end library) built from freed_writes.c."""
    gcc = shutil.which("gcc") or shutil.which("cc")
    assert gcc, "a C compiler is needed"
    out = tmp_path_factory.mktemp("freed_writes")
    src = os.path.join(HERE, "freed_writes.c")
    libs = (str(out / "freed_writes.so"), str(out / "freed_writes_end.so"))
    flags = ["-std=c11", "-O1", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC"]
    subprocess.run([gcc, *flags, "-o", libs[0], src], check=True)
    subprocess.run([gcc, *flags, "-DFREED_WRITES_END", "-o", libs[1], src, "-ldl"], check=True)
    return libs


def run_child(fmu_dir, ssp_path, what="coupling", freed_writes=None):
    env = dict(os.environ)
    if freed_writes:
        env["LD_PRELOAD"] = freed_writes[0]
    end_lib = freed_writes[1] if freed_writes else ""
    return subprocess.run([sys.executable, "-c", CHILD, fmu_dir, ssp_path, what, end_lib, json.dumps(SHORT)],
                          capture_output=True, text=True, env=env, timeout=300)


def kept_and_written(proc):
    """(blocks kept, blocks written after free) from freed_writes' last line."""
    line = [ln for ln in proc.stderr.splitlines() if ln.startswith("freed_writes: ") and "kept" in ln]
    assert line, proc.stderr
    words = line[-1].split()
    return int(words[1]), int(words[4])


def test_the_coupling_writes_no_freed_memory_on_exit(coupling_fmu_dir, ssp_path, freed_writes):
    proc = run_child(coupling_fmu_dir, ssp_path, freed_writes=freed_writes)
    assert "coupling ran" in proc.stdout, proc.stderr
    kept, written = kept_and_written(proc)
    assert kept > 1000  # the interpreter's and the FMUs' frees on the way out were kept
    assert written == 0 and proc.returncode == 0, proc.stderr


def test_the_pcr_fmus_alone_write_no_freed_memory_on_exit(coupling_fmu_dir, ssp_path, freed_writes):
    proc = run_child(coupling_fmu_dir, ssp_path, what="pcr-only", freed_writes=freed_writes)
    assert "coupling ran" in proc.stdout, proc.stderr
    kept, written = kept_and_written(proc)
    assert kept > 1000
    assert written == 0 and proc.returncode == 0, proc.stderr


def test_without_the_release_pythonfmu_writes_into_a_freed_block_on_exit(coupling_fmu_dir, ssp_path, freed_writes):
    """The check sees the write that the release prevents: the reference
    count at offset 8 of pythonfmu's freed 128-byte control block."""
    import pythonfmu

    proc = run_child(coupling_fmu_dir, ssp_path, what="without-release", freed_writes=freed_writes)
    assert "coupling ran" in proc.stdout, proc.stderr
    _, written = kept_and_written(proc)
    if written == 0:
        pytest.skip(f"pythonfmu {pythonfmu.__version__} writes no freed memory on exit: the release is not needed")
    assert proc.returncode == 86
    assert "written at offset 8" in proc.stderr, proc.stderr


def test_twenty_coupling_runs_exit_cleanly(coupling_fmu_dir, ssp_path):
    with ThreadPoolExecutor(max_workers=2) as pool:
        procs = list(pool.map(lambda _: run_child(coupling_fmu_dir, ssp_path), range(RUNS)))
    failed = [(p.returncode, p.stderr[-500:]) for p in procs
              if p.returncode != 0 or "coupling ran" not in p.stdout or "corrupted" in p.stderr]
    assert not failed, failed


def test_a_pythonfmu_fmu_runs_again_after_the_release(coupling_fmu_dir):
    """The release is safe before the exit too: the next instance makes a new state."""
    path = os.path.join(coupling_fmu_dir, "HelixReference.fmu")
    with Fmu(path) as fmu:
        fmu.step(0.5)
        p = fmu.get("p")
    assert any(lib.endswith("HelixReference.so") for lib in release_interpreter_states())
    with Fmu(path) as fmu:
        fmu.step(0.5)
        assert np.array_equal(fmu.get("p"), p)
