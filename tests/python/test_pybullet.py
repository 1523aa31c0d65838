"""The poster's rigid 6-RUS in PyBullet: the URDF of `pcr urdf`, its loops, and the circle study.

Needs the `pcr` CLI (conftest.fresh_pcr_cli builds it when stale), pybullet
and yourdfpy (pyproject.toml, the pybullet extra). Tolerances: PyBullet steps each pose
until every joint moves slower than 1e-8 rad/s (pybullet.REST_SPEED); it then
sits at the AIK pose to about 1e-9 m and 2e-9 rad, so the tests allow 1e-8.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("PCR_NO_PROGRESS", "1")
ROOT = Path(__file__).resolve().parents[2]

import yourdfpy

from pcr_studies import geometry
from pcr_studies import pybullet as study

#: PyBullet at rest vs the AIK pose: position (m) and orientation (rad).
POSITION_TOL = 1e-8
ORIENTATION_TOL = 1e-8


@pytest.fixture(scope="module")
def urdf_file(tmp_path_factory, fresh_pcr_cli):
    path = tmp_path_factory.mktemp("urdf") / "pcr_rigid.urdf"
    path.write_text(subprocess.run([fresh_pcr_cli, "urdf"], check=True, capture_output=True,
                                   text=True).stdout)
    return path


@pytest.fixture(scope="module")
def fast_run(tmp_path_factory, fresh_pcr_cli):
    return study.run(tmp_path_factory.mktemp("pybullet"), fast=True)


def test_urdf_parses_with_the_expected_joints_limits_and_masses(urdf_file):
    robot = yourdfpy.URDF.load(str(urdf_file), load_meshes=False, build_collision_scene_graph=False)
    kinds = [j.type for j in robot.robot.joints]
    assert (kinds.count("revolute"), kinds.count("continuous"), kinds.count("fixed")) == (6, 15, 11)
    assert len(robot.robot.links) == 33
    assert len(robot.actuated_joint_names) == 21
    for i in range(1, 7):
        j = robot.joint_map[f"motor{i}"]
        assert j.type == "revolute"
        np.testing.assert_allclose(j.axis, [1.0, 0.0, 0.0])
        assert np.isclose(np.rad2deg(j.limit.lower), -20.0) and np.isclose(np.rad2deg(j.limit.upper), 90.0)
        np.testing.assert_allclose(j.origin[:3, 3], geometry.Layout().motors[i - 1], atol=1e-15)
    p = geometry.default_params()
    rod = p["rho"] * np.pi * p["r"] ** 2 * p["L"]
    assert np.isclose(robot.link_map["leg5"].inertial.mass, rod, rtol=1e-12)
    assert robot.link_map["platform"].inertial.mass == 0.05  # the floor for m_platform = 0
    for i in range(2, 7):
        assert f"leg{i}_end" in robot.link_map and f"platform_joint{i}" in robot.link_map


@pytest.mark.parametrize("position,rpy", [(geometry.HOME_POSITION, (0.0, 0.0, 0.0)),
                                          ((0.1, -0.05, 0.45), (0.05, -0.03, 0.2))])
def test_urdf_kinematics_at_the_aik_joint_positions_closes_every_loop(urdf_file, position, rpy):
    robot = yourdfpy.URDF.load(str(urdf_file), load_meshes=False, build_collision_scene_graph=False)
    layout = geometry.Layout()
    robot.update_cfg(study.joint_positions(layout, position, rpy))
    plat = robot.get_transform("platform")
    np.testing.assert_allclose(plat[:3, 3], position, atol=1e-12)
    np.testing.assert_allclose(plat[:3, :3], geometry.rpy_to_matrix(rpy), atol=1e-12)
    joints = layout.joints_world(position, geometry.rpy_to_matrix(rpy))
    for i in range(2, 7):
        end = robot.get_transform(f"leg{i}_end")[:3, 3]
        np.testing.assert_allclose(end, robot.get_transform(f"platform_joint{i}")[:3, 3], atol=1e-12)
        np.testing.assert_allclose(end, joints[i - 1], atol=1e-12)


def test_pybullet_settles_at_home_from_a_displaced_start(urdf_file):
    layout = geometry.Layout()
    sim = study.BulletRobot(urdf_file)
    try:
        home = study.home_settles(sim, layout, offset=(0.01, -0.005, -0.01))
        # PyBullet's own (single-precision) platform frame agrees with the double-precision FK
        p_bullet, r_bullet = sim.link_origin(sim.platform)
        (frame,) = sim.frames(["platform"])
    finally:
        sim.close()
    assert home["start_closure_gap_m"] < 1e-12  # the start is a closed, consistent configuration
    assert home["steps"] < study.MAX_STEPS
    assert home["position_error_m"] < POSITION_TOL
    assert home["orientation_error_rad"] < ORIENTATION_TOL
    assert home["closure_gap_m"] < POSITION_TOL
    np.testing.assert_allclose(p_bullet, frame[:3, 3], atol=1e-6)
    np.testing.assert_allclose(r_bullet, frame[:3, :3], atol=1e-6)


def test_fast_circles_stay_on_the_aik_poses(fast_run):
    s = fast_run
    assert s["fast"] is True
    assert s["max_position_error_m"] < POSITION_TOL
    assert s["max_orientation_error_rad"] < ORIENTATION_TOL
    # pcr's rigid FK (Newton) gives back the AIK poses; PyBullet agrees with it as with the AIK
    assert s["pcr_rigid_fk_vs_aik_max_position_m"] < 1e-12
    assert s["pybullet_vs_pcr_rigid_fk_max_position_m"] < POSITION_TOL
    for c in s["circles"]:
        assert c["unsettled_poses"] == 0
        assert c["max_motor_tracking_error_rad"] < 1e-8
        assert 0.0 < c["time_per_pose_s"] < 5.0
    # a lazier rest criterion leaves PyBullet further from the pose: the error is settling, not a bias
    sweep = {(r["rest_speed_rad_s"], r["solver_iterations"]): r for r in s["settle_sweep"]}
    assert sweep[(1e-6, 50)]["max_position_error_m"] > 10.0 * sweep[(1e-8, 50)]["max_position_error_m"]


def test_under_gravity_the_loop_error_is_the_constraints_compliance(fast_run):
    # the rigid model's pose does not depend on the load; PyBullet's loops give a little under it
    rows = fast_run["gravity"]["home"]
    dts = [r["time_step_s"] for r in rows]
    gaps = [r["closure_gap_m"] for r in rows]
    assert dts == sorted(dts, reverse=True)
    assert all(a > b for a, b in zip(gaps, gaps[1:]))  # smaller steps, stiffer loops
    assert 1e-8 < rows[1]["closure_gap_m"] < 1e-4  # at 1 ms: micrometres, far above the unloaded 1e-10
    assert all(r["position_error_m"] < 1e-4 and r["steps"] < study.MAX_STEPS for r in rows)
