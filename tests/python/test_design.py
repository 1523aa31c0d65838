"""The design-space study on Dask (pcr_studies.design), in fast mode through the FMUs.

One 2-worker LocalCluster sweep of four designs (PACOMA and three of the
hypercube) is the reference; the other tests disturb it (a worker killed
in the middle), extend it (a re-run on an existing cluster skips what is
done) or check it (PACOMA's row against the single-robot studies).
"""

from __future__ import annotations

import os
import shutil
import signal
from pathlib import Path

import numpy as np
import pyarrow.csv as pacsv
import pyarrow.parquet as pq
import pytest

os.environ.setdefault("PCR_NO_PROGRESS", "1")
ROOT = Path(__file__).resolve().parents[2]

from pcr_studies import design, design_space
from pcr_studies.design_table import COLUMNS, RUN_COLUMNS
from pcr_studies.geometry import default_params

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
DESIGNS = [design_space.pacoma(), *design_space.latin_hypercube(3)]


def _comparable(folder: Path) -> list[dict]:
    rows = pq.read_table(folder / "designs.parquet").to_pylist()
    return [{k: v for k, v in r.items() if k not in RUN_COLUMNS} for r in rows]


def _assert_same_tables(a: list[dict], b: list[dict]):
    """Row by row, column by column equal (NaN equals NaN)."""
    assert [r["design"] for r in a] == [r["design"] for r in b]
    for ra, rb in zip(a, b):
        for k in ra:
            if COLUMNS[k] == "float" and np.isnan(ra[k]):
                assert np.isnan(rb[k]), (ra["design"], k)
            else:
                assert ra[k] == rb[k], (ra["design"], k, ra[k], rb[k])


def _failed_metrics(row: dict) -> set[str]:
    """Metrics named in a row's reason as failed (an FMU error, not a note on a result)."""
    parts = [p for p in row["reason"].split("; ") if ": " in p and p.split(": ")[1].endswith(("Failed", "Error"))]
    return {p.split(":")[0] for p in parts}


@pytest.fixture(scope="module")
def reference(pcr_fmus, tmp_path_factory):
    """The undisturbed sweep: four designs on a 2-worker LocalCluster."""
    folder = tmp_path_factory.mktemp("design_ref")
    res = design.sweep(DESIGNS, folder, fast=True, workers=2)
    return res, folder


def test_four_designs_on_two_workers(reference):
    res, folder = reference
    assert res["evaluated"] == 4 and res["skipped"] == 0 and res["workers"] == 2
    rows = pq.read_table(folder / "designs.parquet").to_pylist()
    assert sorted(r["design"] for r in rows) == sorted(d["design"] for d in DESIGNS)
    assert len({r["worker"] for r in rows}) == 2  # both workers took designs
    status = {r["design"]: r["status"] for r in rows}
    assert status["pacoma"] == "ok"
    for r in rows:
        # a metric whose FMU run failed is named in the reason; the others are all there
        failed = _failed_metrics(r)
        assert (r["status"] == "failed") == bool(failed), (r["design"], r["reason"])
        if "workspace" not in failed:
            assert 0.0 < r["workspace_reachable_fraction"] < 1.0
            assert r["workspace_volume_m3"] > 0.0 and r["workspace_points"] == 16 * 12
        if "stiffness" not in failed:
            eig = [r[f"k_eig{i}_N_per_m"] for i in range(1, 7)]
            assert np.all(np.diff(eig) >= 0.0) and eig[0] > 0.0  # stable at home
        if "buckling" not in failed:
            assert 0.0 < r["buckling_load_N"] <= r["branch_end_load_N"]
        if "yaw" not in failed:
            assert r["yaw_min_deg"] < 0.0 < r["yaw_max_deg"]
        if "helix" not in failed:
            assert 0.0 <= r["helix_followed"] <= 1.0
            # the peak torque is that of the whole helix, or none
            assert (r["helix_followed"] == 1.0) == (r["helix_tau_peak_Nm"] > 0.0)
            assert (r["helix_followed"] < 1.0) == ("helix: no equilibrium after" in r["reason"])
    # the designs differ, and so do their figures
    assert len({round(r["workspace_volume_m3"], 9) for r in rows}) == 4
    # the CSV twin holds the same rows
    twin = pacsv.read_csv(folder / "designs.csv").to_pylist()
    assert [r["key"] for r in twin] == [r["key"] for r in rows]
    np.testing.assert_allclose([r["buckling_load_N"] for r in twin], [r["buckling_load_N"] for r in rows],
                               rtol=1e-12)
    for name in ("pareto", "sensitivity"):
        data = (folder / f"{name}.png").read_bytes()
        assert data[:8] == PNG_SIGNATURE and len(data) > 5000


def test_a_killed_worker_costs_no_design(reference):
    _, ref_folder = reference
    folder = ref_folder.parent / "design_killed"
    killed = []

    def kill_one(client, row):
        if killed:
            return
        busy = [addr for addr, keys in client.processing().items() if keys]
        assert busy, "no worker was busy after the first result"
        pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
        os.kill(pid, signal.SIGKILL)  # a worker process of this test's own LocalCluster
        killed.append(pid)

    res = design.sweep(DESIGNS, folder, fast=True, workers=2, figures=False, on_result=kill_one)
    assert killed and res["evaluated"] == 4
    _assert_same_tables(_comparable(folder), _comparable(ref_folder))


def test_rerun_on_an_existing_cluster_skips_the_designs_done(reference):
    from dask.distributed import LocalCluster

    _, ref_folder = reference
    folder = ref_folder.parent / "design_rerun"
    shutil.copytree(ref_folder, folder)
    before = pq.read_table(folder / "designs.parquet").to_pylist()
    extra = design_space.latin_hypercube(4)[3]
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as lc:
        res = design.sweep([*DESIGNS, extra], folder, fast=True, scheduler=lc.scheduler_address,
                           figures=False)
    assert res["evaluated"] == 1 and res["skipped"] == 4
    after = {r["design"]: r for r in pq.read_table(folder / "designs.parquet").to_pylist()}
    assert len(after) == 5 and after[extra["design"]]["status"] == "ok"
    # untouched, down to the time they took and the worker that ran them
    _assert_same_tables(before, [after[r["design"]] for r in before])
    assert design.sweep(DESIGNS, folder, fast=True, figures=False)["evaluated"] == 0


def test_bad_designs_get_a_row_with_the_reason(pcr_fmus):
    arc = design.evaluate({"design": "arc", "kappa": 13.0, "L": 0.53}, fast=True)
    assert arc["status"] == "refused" and "kappa L" in arc["reason"]
    # a parameter only the FMU checks: its own refusal ends up in the row
    nu = design.evaluate({"design": "nu", "nu": 0.7}, fast=True)
    assert nu["status"] == "refused" and "parameter `nu`" in nu["reason"] and "outside the range" in nu["reason"]
    # one Newton iteration cannot reach home from the FMU's start: a discarded solve
    stuck = design.evaluate({"design": "stuck", "r": 0.0025, "max_iterations": 1}, fast=True)
    assert stuck["status"] == "unreachable" and "home pose" in stuck["reason"]
    for row in (arc, nu, stuck):
        assert np.isnan(row["workspace_volume_m3"]) and np.isnan(row["buckling_load_N"])


def test_pacoma_design_matches_the_single_robot_studies(reference, tmp_path):
    from pcr_studies import rotation, stiffness, trajectories, workspace

    _, folder = reference
    row = next(r for r in pq.read_table(folder / "designs.parquet").to_pylist() if r["design"] == "pacoma")
    assert row["scale"] == 1.0 and row["home_z_m"] == 0.5
    st = stiffness.run(tmp_path / "stiffness", fast=True)
    assert row["buckling_load_N"] == pytest.approx(st["corrected_bcs"]["buckling_load_from_stable_output_N"],
                                                   rel=1e-9)
    eig = design.scaled_eigenvalues(np.array(st["K_home_directional"]), default_params()["t"])
    np.testing.assert_allclose([row[f"k_eig{i}_N_per_m"] for i in range(1, 7)], eig, rtol=1e-6)
    ro = rotation.run(tmp_path / "rotation", fast=True)
    lo = ro["yaw_min_deg"] if ro["stable_yaw_min_deg"] is None else ro["stable_yaw_min_deg"]
    hi = ro["yaw_max_deg"] if ro["stable_yaw_max_deg"] is None else ro["stable_yaw_max_deg"]
    assert row["yaw_min_deg"] == pytest.approx(lo, abs=1e-9)
    assert row["yaw_max_deg"] == pytest.approx(hi, abs=1e-9)
    tr = trajectories.run(tmp_path / "trajectories", fast=True, paths=("helix",))
    assert row["helix_followed"] == 1.0
    assert row["helix_tau_peak_Nm"] == pytest.approx(tr["helix"]["tau_loaded_max_abs_Nm"], rel=1e-9)
    # the FMU's own stability outputs: K at home, the margin along the helix
    margin = tr["helix"]["stability_margin_loaded_min_N_per_m"]
    assert row["stability_from"] == "fmu"
    assert margin > 0.0 and row["helix_margin_min_N_per_m"] == pytest.approx(margin, rel=1e-9)
    ws = workspace.run(tmp_path / "workspace", fast=True)
    assert row["workspace_reachable_fraction"] == ws["reachable_fraction"]
    assert row["workspace_points"] == ws["points"]
