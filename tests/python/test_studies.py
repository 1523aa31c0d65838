"""The paper's studies in fast mode through the FMUs (fmpy): their numbers and their figures.

Needs target/fmu/PcrForward.fmu and PcrInverse.fmu (scripts/build_fmus.sh;
scripts/test.sh builds them before this runs). Rod centre lines come from
the `pcr` CLI when it is built, else the figures draw straight legs.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("PCR_NO_PROGRESS", "1")
ROOT = Path(__file__).resolve().parents[2]

from pcr_studies import STUDIES, geometry
from pcr_studies.paths import fmu_dir

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _need_fmus():
    missing = [n for n in ("PcrForward.fmu", "PcrInverse.fmu") if not (fmu_dir() / n).is_file()]
    if missing:
        pytest.fail(f"{missing} not in {fmu_dir()}: run scripts/build_fmus.sh first")


@pytest.fixture(scope="module")
def run_fast(tmp_path_factory):
    """Run a study in fast mode once per module; returns (summary, folder)."""
    done = {}

    def run(name: str):
        if name not in done:
            _need_fmus()
            import importlib

            mod = importlib.import_module(f"pcr_studies.{name}")
            folder = tmp_path_factory.mktemp(name)
            done[name] = (mod.run(folder, fast=True), folder)
        return done[name]

    return run


# --- the rigid closed form (no FMU needed) ----------------------------------

POSES = [((0.0, 0.0, 0.5), (0.0, 0.0, 0.0)), ((0.1, -0.05, 0.45), (0.05, -0.03, 0.2)),
         ((-0.2, 0.1, 0.55), (0.0, 0.1, -0.3))]


@pytest.mark.parametrize("position,rpy", POSES)
def test_rigid_ik_closes_every_leg(position, rpy):
    lay = geometry.Layout()
    q1, q2, q3 = geometry.rigid_ik(lay, position, rpy)
    tips = lay.crank_tips(q1)
    joints = lay.joints_world(position, geometry.rpy_to_matrix(rpy))
    l2 = lay.chord_length()
    np.testing.assert_allclose(np.linalg.norm(joints - tips, axis=1), l2, rtol=0, atol=1e-12)
    for i in range(6):
        # the leg direction in the motor frame is (sin q2 cos q3, -sin q3, cos q2 cos q3)
        u = lay.motor_rot[i].T @ (joints[i] - tips[i]) / l2
        expect = [np.sin(q2[i]) * np.cos(q3[i]), -np.sin(q3[i]), np.cos(q2[i]) * np.cos(q3[i])]
        np.testing.assert_allclose(u, expect, atol=1e-12)


def test_rigid_ik_home_is_symmetric_and_within_limits():
    q1, _, _ = geometry.rigid_ik(geometry.Layout(), geometry.HOME_POSITION)
    np.testing.assert_allclose(q1, q1[0], atol=1e-12)
    assert geometry.within_limits(q1)


def test_rigid_ik_refuses_an_unreachable_pose():
    with pytest.raises(ValueError, match="cannot reach"):
        geometry.rigid_ik(geometry.Layout(), (0.0, 0.0, 1.5))


def test_rigid_statics_balance_the_platform():
    lay = geometry.Layout()
    pos, rpy = np.array([0.05, 0.02, 0.48]), (0.02, 0.0, 0.1)
    q1, _, _ = geometry.rigid_ik(lay, pos, rpy)
    w, m = np.array([1.0, -2.0, -6.0]), np.array([0.1, 0.05, -0.2])
    f_leg, _ = geometry.rigid_statics(lay, pos, rpy, q1, w, m)
    s = lay.joints_world(pos, geometry.rpy_to_matrix(rpy))
    np.testing.assert_allclose(f_leg.sum(axis=0) + w, 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(s - pos, f_leg).sum(axis=0) + m, 0.0, atol=1e-12)


# --- the studies through the FMUs --------------------------------------------

def test_trajectories_round_trip_and_loaded_deviation(run_fast):
    s, _ = run_fast("trajectories")
    for path in ("circle", "helix"):
        r = s[path]
        assert r["converged"]
        assert r["round_trip_error_max_m"] < 1e-8
        assert r["round_trip_rotation_error_max_rad"] < 1e-8
        # 4.9 N on PACOMA: 12-30 mm (docs/studies.md: helix mean 20.4 mm, max 27.9 mm)
        assert 0.012 < r["deviation_min_m"] <= r["deviation_mean_m"] <= r["deviation_max_m"] < 0.030
        assert r["ik_residual_max"] <= 1e-10
        # stable all along under the 5 N load, with a margin well clear of zero
        assert r["stable_loaded_everywhere"]
        assert 10.0 < r["stability_margin_loaded_min_N_per_m"] < r["stability_margin_loaded_max_N_per_m"]
        assert 0.0 < r["error_estimate_loaded_max"] <= 1e-9
    assert abs(s["helix"]["deviation_mean_m"] - 0.0204) < 0.003


def test_trajectories_load_pushes_the_platform_down(run_fast):
    _, folder = run_fast("trajectories")
    with (folder / "helix.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    dz = np.array([float(r["z_loaded"]) - float(r["z_ref"]) for r in rows])
    assert np.all(dz < 0.0)


def test_stiffness_kz_and_the_6x6_matrix(run_fast):
    s, folder = run_fast("stiffness")
    c = s["corrected_bcs"]
    for key in ("kz_tangent_at_zero_N_per_m", "kz_fit_10_300_N_per_m"):
        assert np.isfinite(c[key]) and c[key] > 0.0
    with (folder / "load_sweep.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    tangent = np.array([float(r["kz_tangent_N_per_m"]) for r in rows])
    secant = np.array([float(r["kz_secant_N_per_m"]) for r in rows[1:]])
    # compression softens the robot: the tangent stiffness falls with the load, and
    # each secant lies between the tangent at zero and the tangent at its load
    assert len(tangent) >= 3 and np.all(np.diff(tangent) < 0.0)
    assert np.all(secant < tangent[0]) and np.all(secant > tangent[1:])
    assert 0.0 < c["buckling_load_N"] < c["branch_end_load_N"]
    # the FMU's own stability output loses stability where K's eigenvalue crosses zero
    assert abs(c["buckling_load_from_stable_output_N"] - c["buckling_load_N"]) < 0.5
    assert abs(c["buckling_load_from_stable_output_N"] - 49.2) < 0.5
    k = np.array(s["K_home_directional"])
    assert np.all(np.linalg.eigvalsh(0.5 * (k + k.T)) > 0.0)
    assert s["C_rel_diff_dd_vs_fd"] < 1e-4
    assert s["K_rel_diff_dd_vs_fd"] < 1e-3
    assert np.isclose(k[2, 2], c["kz_tangent_at_zero_N_per_m"], rtol=0.05)


def test_rotation_range_in_both_directions(run_fast):
    s, folder = run_fast("rotation")
    # docs/studies.md: +-113.6 deg to the motor limit; stability is lost near 78 deg
    assert 108.0 < s["yaw_max_deg"] < 118.0 and -118.0 < s["yaw_min_deg"] < -108.0
    assert 74.0 < s["stable_yaw_max_deg"] < 80.0 and -80.0 < s["stable_yaw_min_deg"] < -74.0
    assert s["stability_lost_before_motor_limit"]
    # the home pose is symmetric under the 120-degree turn and the mirror: so is the range
    assert abs(s["yaw_max_deg"] + s["yaw_min_deg"]) < 2.0
    with (folder / "yaw_sweep.csv").open() as fh:
        q = np.array([[float(r[f"q{i}_rad"]) for i in range(1, 7)] for r in csv.DictReader(fh)])
    assert np.all(q >= geometry.Q_MIN - 1e-12) and np.all(q <= geometry.Q_MAX + 1e-12)


def test_workspace_contains_home_and_excludes_a_far_point(run_fast):
    s, folder = run_fast("workspace")
    assert s["home_reachable"] is True
    assert s["far_point_reachable"] is False
    # docs/studies.md: 73 % of the paper's points (fast mode samples 12 per level)
    assert 0.55 < s["reachable_fraction"] < 0.9
    assert s["points"] == 16 * s["points_per_level"]
    c = s["classes"]
    assert sum(c.values()) == s["points"] and c["reachable"] == s["reachable"]
    # every point that is not reachable has a reason, none is a solver give-up
    reasons = s["unreachable_reasons"]
    assert sum(reasons.values()) == s["points"] - s["reachable"]
    assert reasons["gave_up"] == 0, reasons
    assert reasons["fold"] > 0
    assert s["far_point_class"] == "out_of_reach"
    # every point not reached on its first solve is retried from the other
    # starts; the start that reached each reachable point is recorded
    from pcr_studies.workspace import RETRIED, STARTS
    assert s["starts"] == list(STARTS)
    assert s["retried"] == sum(reasons[c] for c in RETRIED) + s["reached_on_retry"] > 0
    assert sum(s["reached_from"].values()) == s["reachable"]
    assert s["reached_from"]["neighbour"] == s["reachable"] - s["reached_on_retry"]
    with (folder / "points.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    # every reachable point is stable; the class codes agree with the counts; the
    # per-point times add up to the reported mean
    assert all(float(r["stable"]) == 1.0 for r in rows if float(r["reachable"]) == 1.0)
    assert all((float(r["start"]) >= 0) == (float(r["reachable"]) == 1.0) for r in rows)
    codes = s["class_codes"]
    for name, n in c.items():
        assert sum(int(float(r["class"])) == codes[name] for r in rows) == n, name
    seconds = np.array([float(r["seconds"]) for r in rows])
    assert np.isclose(seconds.mean(), s["time_per_point_mean_s"], rtol=1e-9)


def test_rigid_and_continuum_agree_in_the_rigid_limit(run_fast):
    s, _ = run_fast("rigid")
    lim = s["rigid_limit"]
    assert lim["converged"]
    assert lim["q1_max_abs_diff_rad"] < 1e-7
    assert lim["q_u_max_abs_diff_rad"] < 1e-7
    assert lim["tau_max_abs_diff_Nm"] < 1e-6
    assert lim["f_leg_max_abs_diff_N"] < 1e-6
    for c in s["circles"]:
        assert c["converged"]
        # PACOMA's rods are pre-curved and elastic: the chord model is close, not exact
        assert 1e-5 < c["pose_error_max_m"] < 5e-2
        assert 0.0 < c["dq_max_abs_deg"] < 10.0


@pytest.mark.parametrize("name", STUDIES)
def test_figures_are_png_and_summary_lists_the_files(run_fast, name):
    summary, folder = run_fast(name)
    pngs = sorted(folder.glob("*.png"))
    assert len(pngs) >= 2
    for p in pngs:
        data = p.read_bytes()
        assert len(data) > 1000 and data[:8] == PNG_SIGNATURE, p
    on_disk = json.loads((folder / "summary.json").read_text())
    assert on_disk["study"] == name and on_disk["fast"] is True
    for f in on_disk["files"]:
        assert (folder / f).stat().st_size > 0
    assert any(f.endswith(".csv") for f in on_disk["files"])


# --- the studies table and the README's headline figures come from numbers.json ---

def test_studies_table_is_the_rendering_of_numbers_json():
    from pcr_studies import docs_table

    numbers = json.loads(docs_table.NUMBERS.read_text())
    committed = docs_table.current(docs_table.STUDIES_MD.read_text())
    assert committed == docs_table.render(numbers), (
        "the table in docs/studies.md is not the rendering of docs/figures/numbers.json: "
        "run python -m pcr_studies.docs_table"
    )


def _readme_row(start: str) -> str:
    text = (ROOT / "README.md").read_text()
    rows = [line for line in text.splitlines() if line.startswith(f"| {start}")]
    assert rows, f"README has no row starting with {start!r}"
    return rows[0]


def test_readme_headline_figures_are_those_of_numbers_json():
    from pcr_studies.docs_table import sci

    numbers = json.loads((ROOT / "docs" / "figures" / "numbers.json").read_text())
    helix = numbers["trajectories"]["helix"]
    assert f"{sci(helix['round_trip_error_max_m'])} m" in _readme_row("FK(IK) round trip along the helix")
    ws = numbers["workspace"]
    row = _readme_row("reachable workspace")
    assert f"{ws['points']} points" in row
    assert f"{ws['reachable']} reachable ({ws['reachable_fraction'] * 100:.0f} %)" in row
    rot = numbers["rotation"]
    row = _readme_row("stable yaw range")
    assert f"±{rot['stable_yaw_max_deg']:.1f}°" in row and f"±{rot['yaw_max_deg']:.1f}°" in row
