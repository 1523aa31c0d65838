"""The one way the studies run in parallel: Dask, on a LocalCluster or an existing cluster.

`client(scheduler=None, workers=None)` yields a dask.distributed Client:

* without a scheduler address, on a LocalCluster of `workers` worker
  processes (default: one per core), one thread each, so that each worker
  holds its own FMU instances and no two solves share a process;
* with one (``tcp://host:8786``), on that cluster. The workers there need
  the Python packages of scripts/requirements.txt; this package
  (pcr_studies) and the two FMUs are shipped to them on connecting, so
  they need no checkout of the project.

Tasks that keep an FMU between calls (the workspace levels) cache it per
worker process (`worker_cache`).
"""

from __future__ import annotations

import contextlib
import io
import logging
import os
import threading
import zipfile
from pathlib import Path

from .paths import FMU_NAMES, fmu_path

PACKAGE = Path(__file__).resolve().parent

_CACHE = threading.local()


def worker_cache() -> dict:
    """A dict private to the calling worker thread (FMU instances kept between tasks)."""
    if not hasattr(_CACHE, "d"):
        _CACHE.d = {}
    return _CACHE.d


def _worker_environment():
    """What spawned LocalCluster workers inherit: the import path of this package, the
    FMU folder, no progress bars, one BLAS thread per worker."""
    scripts = str(PACKAGE.parent)
    path = os.environ.get("PYTHONPATH", "")
    if scripts not in path.split(os.pathsep):
        os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (scripts, path) if p)
    os.environ["PCR_FMU_DIR"] = str(fmu_path("forward").parent)
    os.environ["PCR_NO_PROGRESS"] = "1"  # the client shows the progress, not each worker
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def package_zip() -> bytes:
    """scripts/pcr_studies as a zip archive (for Client.upload_file on remote workers)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for f in sorted(PACKAGE.glob("*.py")):
            zf.write(f, f"pcr_studies/{f.name}")
    return buf.getvalue()


def _fmu_blobs() -> dict[str, bytes]:
    return {name: fmu_path(kind).read_bytes() for kind, name in FMU_NAMES.items()}


def install_fmus(blobs: dict[str, bytes], dask_worker=None) -> str:
    """On a worker: write the FMUs into its local directory and point PCR_FMU_DIR there."""
    base = Path(dask_worker.local_directory) if dask_worker is not None else Path.cwd()
    folder = base / "pcr_fmus"
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in blobs.items():
        target = folder / name
        if not target.is_file() or target.read_bytes() != data:
            tmp = folder / f".{name}.{os.getpid()}"
            tmp.write_bytes(data)
            tmp.replace(target)
    os.environ["PCR_FMU_DIR"] = str(folder)
    worker_cache().clear()
    return str(folder)


def ship(c) -> None:
    """Make pcr_studies and the FMUs available on every worker of client `c`."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        archive = Path(tmp) / "pcr_studies.zip"
        archive.write_bytes(package_zip())
        c.upload_file(str(archive), load=False)
    c.run(install_fmus, _fmu_blobs())


@contextlib.contextmanager
def client(scheduler: str | None = None, workers: int | None = None):
    """A Dask Client on a LocalCluster (`workers` processes, default one per core) or on
    the cluster whose scheduler listens at `scheduler`."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        with Client(scheduler) as c:
            ship(c)
            yield c
        return
    _worker_environment()
    n = workers or os.cpu_count() or 1
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as lc, Client(lc) as c:
        yield c
