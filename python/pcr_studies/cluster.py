"""The one way the studies run in parallel: Dask, on a LocalCluster or an existing cluster.

`client(scheduler=None, workers=None)` yields a dask.distributed Client:

* without a scheduler address, on a LocalCluster of `workers` worker
  processes (default: one per core), one thread each, so that each worker
  holds its own FMU instances and no two solves share a process;
* with one (``tcp://host:8786``), on that cluster. The workers there need
  the package's dependencies (pyproject.toml: fmpy, numpy, scipy, pyarrow,
  dask[distributed], ...), not the package itself: on connecting, the
  client uploads this package as a zip archive that the scheduler and each
  worker put on their sys.path (distributed's upload plugins, also for
  workers that join later), and a
  worker plugin writes the two FMUs' bytes into each worker's local
  directory and gives it the default robot parameters the client read from
  `pcr params --json`. A worker needs no checkout, no `pcr` and no path of
  the client's machine (docs/design.md: starting a scheduler and workers).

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

from distributed.diagnostics.plugin import SchedulerUploadFile, UploadFile, WorkerPlugin

from .paths import FMU_NAMES, fmu_path

PACKAGE = Path(__file__).resolve().parent

_CACHE = threading.local()


def worker_cache() -> dict:
    """A dict private to the calling worker thread (FMU instances kept between tasks)."""
    if not hasattr(_CACHE, "d"):
        _CACHE.d = {}
    return _CACHE.d


def _worker_environment():
    """What spawned LocalCluster workers (this interpreter, with this package installed)
    inherit: the FMU folder, no progress bars, one BLAS thread per worker."""
    os.environ["PCR_FMU_DIR"] = str(fmu_path("forward").parent)
    os.environ["PCR_NO_PROGRESS"] = "1"  # the client shows the progress, not each worker
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def package_zip() -> bytes:
    """This package (its modules and data files, as imported) as a zip archive with the
    folder pcr_studies/ at its top: importable from sys.path (zipimport)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for f in sorted(PACKAGE.rglob("*")):
            if f.is_file() and f.suffix in (".py", ".json") and "__pycache__" not in f.parts:
                zf.write(f, f"pcr_studies/{f.relative_to(PACKAGE).as_posix()}")
    return buf.getvalue()


def _fmu_blobs() -> dict[str, bytes]:
    return {name: fmu_path(kind).read_bytes() for kind, name in FMU_NAMES.items()}


def install_fmus(blobs: dict[str, bytes], defaults: dict | None = None, dask_worker=None) -> str:
    """On a worker: write the FMUs into its local directory and point PCR_FMU_DIR there;
    take `defaults` as the default robot parameters (geometry.use_defaults)."""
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
    os.environ["PCR_NO_PROGRESS"] = "1"
    if defaults is not None:
        from .geometry import use_defaults

        use_defaults(defaults)
    worker_cache().clear()
    return str(folder)


class InstallFmus(WorkerPlugin):
    """Worker plugin: install_fmus on every worker, those that join later included."""

    name = "pcr-fmus"

    def __init__(self, blobs: dict[str, bytes], defaults: dict):
        self.blobs, self.defaults = blobs, defaults

    def setup(self, worker):
        install_fmus(self.blobs, self.defaults, dask_worker=worker)


def ship(c) -> None:
    """Make pcr_studies, the FMUs and the default parameters available on every worker of client `c`."""
    import tempfile

    from .geometry import default_params

    with tempfile.TemporaryDirectory() as tmp:
        archive = Path(tmp) / "pcr_studies.zip"
        archive.write_bytes(package_zip())
        # into each worker's local directory, on its sys.path and imported; the same on
        # the scheduler (it unpickles the tasks), unless it runs in this very process
        # (a LocalCluster's does), which has the package
        name = "pcr-studies-package"
        if c.run_on_scheduler(os.getpid) != os.getpid():
            c.register_plugin(SchedulerUploadFile(str(archive), load=True), name=name)
        c.register_plugin(UploadFile(str(archive), load=True), name=name)
    c.register_plugin(InstallFmus(_fmu_blobs(), default_params()))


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
