"""No false "unreachable" in the workspace study (pcr_studies.workspace).

The paper's whole sampling (16 levels of 250 points) is solved as the study
solves it. A seeded sample of SAMPLE of the points it calls unreachable (bar
the proofs that no rod spans the pose, "out_of_reach") is then walked to
independently, through the `pcr` CLI rather than the FMU: batches that start
cold at the ROUTES points of the level nearest the target that the study
reached (on the study's branch there: the same motor angles), and at the home
pose, and step to the target in straight steps of at most STEP, each row warm
from the last. No walk may end at a converged, stable solution within the
motor limits with the study's residual bound. The sampling holds points that
a single solve from a neighbour puts on another branch beyond 90 deg,
(-0.115, -0.347, 0.40) and (-0.247, -0.027, 0.56): the study reaches them,
from a start other than the neighbour, and records it.
"""

from __future__ import annotations

import csv
import io
import os
import subprocess

import numpy as np
import pytest

os.environ.setdefault("PCR_NO_PROGRESS", "1")

from pcr_studies import workspace
from pcr_studies.geometry import HOME_POSITION, within_limits

#: Points called unreachable that are walked to.
SAMPLE = 150
#: Largest step of an independent walk, m.
STEP = 0.002
#: Walks from this many nearest reachable points of the target's level.
ROUTES = 3
#: Motor angles (rad) within which a walk's first row is the study's solution.
SAME_BRANCH = 1e-6
#: Points that one solve from a neighbour puts beyond the motor limits.
BRANCH_JUMPS = [(-0.115, -0.347, 0.40), (-0.247, -0.027, 0.56)]


@pytest.fixture(scope="module")
def study(pcr_fmus):
    return workspace.solve_levels(range(len(workspace.HEIGHTS)))


def _walk(cli: str, tmp_path, start, target) -> list[dict]:
    """The rows of `pcr ik --poses` from `start` to `target` (m, zero orientation)
    in straight steps of at most STEP; the first row is solved cold."""
    start, target = np.asarray(start, float), np.asarray(target, float)
    n = max(1, int(np.ceil(np.linalg.norm(target - start) / STEP)))
    path = start + np.outer(np.arange(n + 1) / n, target - start)
    poses = tmp_path / "walk.csv"
    lines = ["x,y,z,roll,pitch,yaw"] + [",".join(repr(float(v)) for v in p) + ",0,0,0" for p in path]
    poses.write_text("\n".join(lines) + "\n")
    out = subprocess.run([cli, "ik", "--poses", str(poses), "--jobs", "1",
                          "--columns", "q,residual_norm,converged,stable"],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode in (0, 1), out.stderr  # 1: some row did not converge
    rows = list(csv.DictReader(io.StringIO(out.stdout)))
    assert len(rows) == n + 1
    return rows


def _q(row: dict) -> np.ndarray:
    return np.array([float(row[f"q[{i}]"] or "nan") for i in range(1, 7)])


def _reached(row: dict) -> bool:
    """The study's definition of a reachable point, for one CLI row."""
    return (row["converged"] == "1" and row["stable"] == "1"
            and float(row["residual_norm"]) <= workspace.ACCEPT and within_limits(_q(row)))


def test_a_point_beyond_a_branch_jump_is_reached_and_its_start_recorded(study):
    rows, results = study
    for point in BRANCH_JUMPS:
        k = int(np.argmin(np.linalg.norm(rows[:, 1:] - point, axis=1)))
        assert np.linalg.norm(rows[k, 1:] - point) < 1e-3, rows[k]
        cls, retried, start = results[k][0], results[k][6], results[k][7]
        assert cls == "reachable", (point, cls)
        assert retried and 0 < start < len(workspace.STARTS), (point, start)
    for (cls, *_, start) in results:
        assert (start >= 0) == (cls == "reachable"), (cls, start)


def test_no_sampled_point_called_unreachable_is_reached_by_an_independent_walk(study, fresh_pcr_cli,
                                                                               tmp_path):
    rows, results = study
    classes = np.array([r[0] for r in results])
    q = np.array([r[2] for r in results])
    called = np.flatnonzero(~np.isin(classes, ["reachable", "out_of_reach"]))
    assert len(called) >= SAMPLE, f"only {len(called)} points called unreachable"
    sample = np.random.default_rng(31).choice(called, SAMPLE, replace=False)
    false, off_branch = [], 0
    for k in sample:
        target = rows[k, 1:]
        reach = np.flatnonzero((rows[:, 0] == rows[k, 0]) & (classes == "reachable"))
        d = np.linalg.norm(rows[reach, 1:3] - target[:2], axis=1)
        for j in reach[np.argsort(d)[:ROUTES]]:
            walk = _walk(fresh_pcr_cli, tmp_path, rows[j, 1:], target)
            if not np.abs(_q(walk[0]) - q[j]).max() <= SAME_BRANCH:
                off_branch += 1  # the cold start found another branch: no test of the study's
            elif _reached(walk[-1]):
                false.append((tuple(target), classes[k], "from", tuple(rows[j, 1:])))
        walk = _walk(fresh_pcr_cli, tmp_path, HOME_POSITION, target)
        assert _reached(walk[0]), "the home pose"
        if _reached(walk[-1]):
            false.append((tuple(target), classes[k], "from home"))
    assert not false, f"points called unreachable that a walk reaches: {false}"
    assert off_branch <= SAMPLE * ROUTES // 10, f"{off_branch} walks started off the study's branch"
