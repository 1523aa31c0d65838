"""The design sweep on a real Dask cluster: `dask scheduler` and two `dask worker`
processes on loopback, started from a folder outside the checkout in an environment
where pcr_studies cannot be imported (the venv's site-packages without its .pth files:
python -S with PYTHONPATH = site-packages), then

    scripts/run_design.sh --fast --designs 3 --scheduler tcp://127.0.0.1:PORT

The client ships the package and the FMUs' bytes; the rows must come from the two
workers. Every process started here is stopped at the end, also on failure.

Run: "$(scripts/venv.sh)" -m pytest tests/python/test_dask_cluster.py
"""
import os
import signal
import socket
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

ROOT = Path(__file__).resolve().parents[2]
START_TIMEOUT = 60.0  # s, for the scheduler and the workers to come up
SWEEP_TIMEOUT = 900.0  # s, for the sweep of 4 designs in fast mode on 2 workers


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def bare_environment() -> dict:
    """The venv's packages without the .pth file of the editable install: no pcr_studies."""
    site = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PCR_", "PYTHON", "DASK_"))}
    env.update(PYTHONPATH=os.pathsep.join(sorted(site)), PYTHONNOUSERSITE="1")
    return env


def dask_cli(*args) -> list[str]:
    """`dask ARGS` run by this interpreter without its site initialisation."""
    return [sys.executable, "-S", "-c", "import sys; from dask.__main__ import main; sys.exit(main())", *args]


def wait_for_port(port: int, procs, timeout: float):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        for p in procs:
            if p.poll() is not None:
                raise RuntimeError(f"{p.args[-6:]} exited with {p.returncode}")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port} after {timeout} s")


def stop(procs):
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
    end = time.monotonic() + 15.0
    for p in procs:
        try:
            p.wait(timeout=max(0.1, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=10.0)


@pytest.fixture
def cluster(pcr_fmus):
    """(scheduler address, {worker pid}, their folder) of a scheduler and two workers."""
    env = bare_environment()
    probe = subprocess.run([sys.executable, "-S", "-c", "import pcr_studies"], env=env, cwd=tempfile.gettempdir(),
                           capture_output=True, text=True, timeout=60)
    assert probe.returncode != 0 and "No module named 'pcr_studies'" in probe.stderr, probe
    deps = subprocess.run([sys.executable, "-S", "-c", "import distributed, fmpy, numpy, scipy, pyarrow"],
                          env=env, capture_output=True, text=True, timeout=60)
    assert deps.returncode == 0, deps.stderr
    procs = []
    with tempfile.TemporaryDirectory(prefix="pcr-dask-") as tmp:
        assert not Path(tmp).resolve().is_relative_to(ROOT)
        logs = [open(Path(tmp) / f"{name}.log", "w") for name in ("scheduler", "worker1", "worker2")]
        try:
            port = free_port()
            address = f"tcp://127.0.0.1:{port}"
            procs.append(subprocess.Popen(
                dask_cli("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"),
                cwd=tmp, env=env, stdout=logs[0], stderr=subprocess.STDOUT))
            wait_for_port(port, procs, START_TIMEOUT)
            for k in (1, 2):
                folder = Path(tmp) / f"w{k}"
                folder.mkdir()
                procs.append(subprocess.Popen(
                    dask_cli("worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--no-nanny",
                             "--no-dashboard", "--local-directory", str(folder), "--name", f"w{k}"),
                    cwd=folder, env=env, stdout=logs[k], stderr=subprocess.STDOUT))
            from dask.distributed import Client

            with Client(address, timeout=START_TIMEOUT) as c:
                c.wait_for_workers(2, timeout=START_TIMEOUT)
            yield address, {p.pid for p in procs[1:]}, Path(tmp)
        finally:
            stop(procs)
            for f in logs:
                f.close()
            if any(p.returncode not in (0, -signal.SIGTERM) for p in procs):
                for name in ("scheduler", "worker1", "worker2"):
                    print(f"--- {name}.log\n{(Path(tmp) / f'{name}.log').read_text()[-3000:]}")


def test_design_sweep_runs_on_a_scheduler_and_two_workers_without_the_package(cluster, tmp_path):
    address, worker_pids, _ = cluster
    out = tmp_path / "design"
    run = subprocess.run([str(ROOT / "scripts" / "run_design.sh"), "--fast", "--designs", "3",
                          "--scheduler", address, "--out", str(out)],
                         capture_output=True, text=True, timeout=SWEEP_TIMEOUT)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    rows = pq.read_table(out / "designs.parquet").to_pylist()
    # PACOMA, the reference, and the three hypercube designs
    assert sorted(r["design"] for r in rows) == ["lhs-000", "lhs-001", "lhs-002", "pacoma"]
    for r in rows:
        assert r["status"] in ("ok", "refused", "unreachable"), r
        assert int(r["worker"].rsplit(":", 1)[1]) in worker_pids, r["worker"]
    pacoma = next(r for r in rows if r["design"] == "pacoma")
    assert pacoma["status"] == "ok", pacoma["reason"]
    assert pacoma["workspace_volume_m3"] > 0 and pacoma["helix_followed"] == 1.0
    assert (out / "pareto.png").is_file()
    assert "4 designs evaluated" in run.stdout and "on 2 workers" in run.stdout, run.stdout
