"""Study 6: the poster's rigid 6-RUS in PyBullet, driven by the closed-form IK (AIK).

The URDF comes from `pcr urdf` (src/rigid/urdf/): a tree from the base
through the six cranks and universal joints to the six straight legs (the
chords of the stress-free rods), with the platform on leg 1's chain behind
a ball joint. The five other legs close on the platform through
point-to-point constraints (`createConstraint(JOINT_POINT2POINT)`) between
the frames `leg{i}_end` and `platform_joint{i}`, as the URDF's comment says.

For each pose of the poster's circles (R = 0.15 m and 0.2 m at z = 0.5 m,
zero orientation; a straight lead-in from home first), the motors are
driven to the AIK angles (geometry.rigid_ik) by PyBullet's position
control, the passive joints move freely, gravity is off (the AIK is pure
kinematics: no load), and the simulation steps until every joint has come
to rest. The platform pose PyBullet reaches is compared with the AIK pose.
The mechanism starts once, at home, with every joint set consistently
(`joint_positions`); from there on only the motor targets change.

Cross-check of pcr's rigid FK (`pcr rigid-fk`, Newton on the leg lengths):
the same AIK angles give pcr's pose, and PyBullet's reached motor angles
give the pose the rigid model predicts for what PyBullet's motors did; the
rest of the PyBullet error is its loop constraints. Two sweeps say what
that is: without load, settling left unfinished (the rest criterion against
the solver iterations, `settle_sweep`); under gravity, the compliance of
the constraints (home pose at several time steps, `gravity_sweep`).
"""

from __future__ import annotations

import csv
import io
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pybullet as pb
import yourdfpy

from .geometry import HOME_POSITION, Layout, lead_in, rigid_ik, rpy_to_matrix, rx, ry
from . import reference
from .output import StudyOutput
from .paths import cli_path

#: The poster's circles (reference_paths.json): radius and height, m.
CIRCLES = ("rigid_circle_150mm", "rigid_circle_200mm")
RADII = tuple(reference.spec(c)["radius"] for c in CIRCLES)
HEIGHT = reference.spec(CIRCLES[0])["z_start"]
LEGS = 6
#: PyBullet time step (s), solver iterations per step, motor gains and effort (N m).
TIME_STEP = 1.0 / 1000.0
SOLVER_ITERATIONS = 50
POSITION_GAIN = 0.3
VELOCITY_GAIN = 1.0
MOTOR_FORCE = 50.0
#: A pose is settled when every joint moves slower than this (rad/s) ...
REST_SPEED = 1e-8
#: ... or after this many steps.
MAX_STEPS = 3000
#: Settling settings compared by the study: (rest speed rad/s, solver iterations).
SWEEP = ((1e-6, 50), (1e-7, 50), (1e-8, 50), (1e-8, 10), (1e-8, 200))
#: Time steps (s) of the home test under gravity (the constraints then carry load).
GRAVITY_TIME_STEPS = (2e-3, 1e-3, 5e-4, 2.5e-4)
GRAVITY = (0.0, 0.0, -9.81)


def circle(radius: float, n: int) -> np.ndarray:
    """n positions (n, 3) m on the poster's circle of `radius` (reference_paths.json), one turn."""
    name = CIRCLES[RADII.index(radius)]
    s = np.arange(n) / n
    return reference.at(name, s)


def rotation_angle(r: np.ndarray) -> float:
    """Angle of the rotation matrix r, rad (atan2 of sine and cosine: accurate near zero)."""
    s = 0.5 * np.linalg.norm([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return float(np.arctan2(s, 0.5 * (np.trace(r) - 1.0)))


def pcr(args: list[str]) -> str:
    """Run the pcr CLI, return its stdout (RuntimeError with stderr on failure)."""
    exe = cli_path()
    if exe is None:
        raise FileNotFoundError("the pcr CLI is not built (cargo build --release --bin pcr)")
    proc = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=120)
    if proc.returncode != 0:
        raise RuntimeError(f"{exe} {' '.join(args)} failed ({proc.returncode}): {proc.stderr.strip()} "
                           "(an old build? cargo build --release --bin pcr)")
    return proc.stdout


def write_urdf(path: Path) -> Path:
    """`pcr urdf > path` (PACOMA defaults)."""
    path.write_text(pcr(["urdf"]))
    return path


def rigid_fk(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """pcr rigid-fk --qs of the rows of q (n, 6), rad: positions (n, 3) m and rotations (n, 3, 3)."""
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "q.csv"
        f.write_text("q1,q2,q3,q4,q5,q6\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in q) + "\n")
        text = pcr(["rigid-fk", "--qs", str(f)])
    rows = list(csv.DictReader(io.StringIO(text)))
    p = np.array([[float(r[f"p[{k}]"]) for k in (1, 2, 3)] for r in rows])
    rot = np.array([rpy_to_matrix([float(r[f"rpy[{k}]"]) for k in (1, 2, 3)]) for r in rows])
    return p, rot


def joint_positions(layout: Layout, position, rpy=(0.0, 0.0, 0.0)) -> dict:
    """URDF joint positions (rad, by name) that put the platform at the pose (closes every loop).

    Motor angles from the AIK; U-joint angles in the crank frame
    (Ry(a) Rx(b) e_z = Rx(-q1) Ry(q2) Rx(q3) e_z); leg 1's ball joint
    Rx Ry Rz = R_leg1^T R_e. The same as pcr_fmu::rigid::urdf::joint_positions.
    """
    q1, q2, q3 = rigid_ik(layout, position, rpy)
    out = {}
    for i in range(LEGS):
        d = rx(-q1[i]) @ ry(q2[i]) @ rx(q3[i]) @ np.array([0.0, 0.0, 1.0])
        a, b = np.arctan2(d[0], d[2]), np.arcsin(np.clip(-d[1], -1.0, 1.0))
        out[f"motor{i + 1}"], out[f"ujoint{i + 1}_y"], out[f"ujoint{i + 1}_x"] = q1[i], a, b
        if i == 0:
            r = (layout.motor_rot[0] @ rx(q1[0]) @ ry(a) @ rx(b)).T @ rpy_to_matrix(rpy)
            out["leg1_ball_x"] = np.arctan2(-r[1, 2], r[2, 2])
            out["leg1_ball_y"] = np.arcsin(np.clip(r[0, 2], -1.0, 1.0))
            out["leg1_ball_z"] = np.arctan2(-r[0, 1], r[0, 0])
    return out


@dataclass
class Settled:
    """What PyBullet reached for one motor target."""

    position: np.ndarray  # platform origin, m (world)
    rotation: np.ndarray  # platform -> world
    q: np.ndarray  # motor angles reached, rad
    steps: int
    seconds: float
    closure_gap: float  # largest distance between a leg end and its platform joint, m


class BulletRobot:
    """The URDF in a PyBullet DIRECT client with its five loops closed.

    PyBullet's state is the joint coordinates (double precision); it reports
    link frames (getLinkState) in single precision only, about 3e-8 m at
    0.5 m. Poses are therefore the forward kinematics of the URDF tree
    (yourdfpy, double precision) at PyBullet's joint coordinates;
    `link_origin` gives PyBullet's own, rounded, link frames.
    """

    def __init__(self, urdf: Path, rest_speed: float = REST_SPEED, solver_iterations: int = SOLVER_ITERATIONS,
                 time_step: float = TIME_STEP, gravity=(0.0, 0.0, 0.0)):
        self.rest_speed = rest_speed
        self.tree = yourdfpy.URDF.load(str(urdf), load_meshes=False, build_collision_scene_graph=False)
        self.client = pb.connect(pb.DIRECT)
        c = self.client
        pb.setGravity(*gravity, physicsClientId=c)
        pb.setTimeStep(time_step, physicsClientId=c)
        pb.setPhysicsEngineParameter(numSolverIterations=solver_iterations, physicsClientId=c)
        self.body = pb.loadURDF(str(urdf), useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE,
                                physicsClientId=c)
        self.joint = {}
        self.link = {}
        for j in range(pb.getNumJoints(self.body, physicsClientId=c)):
            info = pb.getJointInfo(self.body, j, physicsClientId=c)
            self.joint[info[1].decode()] = j
            self.link[info[12].decode()] = j  # link j is the child of joint j
        self.motors = [self.joint[f"motor{i + 1}"] for i in range(LEGS)]
        self.movable = [j for n, j in self.joint.items()
                        if pb.getJointInfo(self.body, j, physicsClientId=c)[2] == pb.JOINT_REVOLUTE]
        for j in self.movable:
            pb.changeDynamics(self.body, j, linearDamping=0.0, angularDamping=0.0, physicsClientId=c)
            if j not in self.motors:
                # PyBullet drives every joint by a velocity motor by default: free the passive ones
                pb.setJointMotorControl2(self.body, j, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=c)
        self.pairs = [(self.link[f"leg{i}_end"], self.link[f"platform_joint{i}"]) for i in range(2, LEGS + 1)]
        for a, b in self.pairs:
            cid = pb.createConstraint(self.body, a, self.body, b, pb.JOINT_POINT2POINT, [0.0, 0.0, 0.0],
                                      [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=c)
            pb.changeConstraint(cid, maxForce=1e4, physicsClientId=c)
        self.platform = self.link["platform"]

    def close(self):
        pb.disconnect(self.client)

    def reset(self, positions: dict):
        """Set joints (rad, by name) at rest; the motor targets follow."""
        for name, value in positions.items():
            pb.resetJointState(self.body, self.joint[name], float(value), 0.0, physicsClientId=self.client)
        self._command([positions[f"motor{i + 1}"] for i in range(LEGS)])

    def _command(self, q):
        pb.setJointMotorControlArray(self.body, self.motors, pb.POSITION_CONTROL, targetPositions=list(q),
                                     forces=[MOTOR_FORCE] * LEGS, positionGains=[POSITION_GAIN] * LEGS,
                                     velocityGains=[VELOCITY_GAIN] * LEGS, physicsClientId=self.client)

    def link_origin(self, link: int):
        """PyBullet's frame of link index `link`: position (m), rotation (single precision)."""
        s = pb.getLinkState(self.body, link, computeForwardKinematics=True, physicsClientId=self.client)
        return np.array(s[4]), np.array(pb.getMatrixFromQuaternion(s[5])).reshape(3, 3)

    def joint_coordinates(self) -> dict:
        """PyBullet's joint positions (rad, by joint name) of every movable joint."""
        states = pb.getJointStates(self.body, self.movable, physicsClientId=self.client)
        names = {j: n for n, j in self.joint.items()}
        return {names[j]: s[0] for j, s in zip(self.movable, states)}

    def frames(self, names) -> list[np.ndarray]:
        """4x4 world frames of the named links at PyBullet's joint coordinates (double precision)."""
        self.tree.update_cfg(self.joint_coordinates())
        return [self.tree.get_transform(n) for n in names]

    def closure_gap(self) -> float:
        """Largest distance between a leg end and its platform joint (the five constraints), m."""
        ends = [f"leg{i}_end" for i in range(2, LEGS + 1)]
        joints = [f"platform_joint{i}" for i in range(2, LEGS + 1)]
        f = self.frames(ends + joints)
        return max(np.linalg.norm(f[k][:3, 3] - f[k + 5][:3, 3]) for k in range(5))

    def drive(self, q) -> Settled:
        """Position-control the motors to q (rad) and step until every joint is at rest."""
        c = self.client
        self._command(q)
        t0 = time.perf_counter()
        steps = 0
        while steps < MAX_STEPS:
            pb.stepSimulation(physicsClientId=c)
            steps += 1
            if steps >= 10 and steps % 5 == 0:
                states = pb.getJointStates(self.body, self.movable, physicsClientId=c)
                if max(abs(s[1]) for s in states) < self.rest_speed:
                    break
        seconds = time.perf_counter() - t0
        (frame,) = self.frames(["platform"])
        p, r = frame[:3, 3], frame[:3, :3]
        q_now = np.array([s[0] for s in pb.getJointStates(self.body, self.motors, physicsClientId=c)])
        return Settled(p, r, q_now, steps, seconds, self.closure_gap())


def render(sim: BulletRobot, out: StudyOutput, title: str):
    """PyBullet's own picture of the robot as it stands (TinyRenderer, works in DIRECT mode)."""
    view = pb.computeViewMatrix([0.9, -0.9, 0.7], [0.0, 0.0, 0.25], [0.0, 0.0, 1.0])
    proj = pb.computeProjectionMatrixFOV(40.0, 1.0, 0.1, 5.0)
    w, h, rgb, _, _ = pb.getCameraImage(480, 480, view, proj, renderer=pb.ER_TINY_RENDERER,
                                        physicsClientId=sim.client)
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.imshow(np.reshape(np.asarray(rgb, dtype=np.uint8), (h, w, 4))[:, :, :3])
    ax.set_axis_off()
    ax.set_title(title, fontsize=9)
    out.figure("robot", fig)


def drive_path(sim: BulletRobot, layout: Layout, positions: np.ndarray) -> tuple[np.ndarray, list[Settled]]:
    """AIK angles of each position (zero orientation) and what PyBullet reached with them."""
    q_aik = np.array([rigid_ik(layout, p)[0] for p in positions])
    return q_aik, [sim.drive(q) for q in q_aik]


def home_settles(sim: BulletRobot, layout: Layout, offset=(0.01, -0.005, -0.01)) -> dict:
    """Start at home + offset (m), drive the motors to the home AIK angles: PyBullet must return home."""
    sim.reset(joint_positions(layout, HOME_POSITION + np.asarray(offset)))
    start_gap = sim.closure_gap()
    q_home = rigid_ik(layout, HOME_POSITION)[0]
    s = sim.drive(q_home)
    return {"start_offset_m": list(offset), "start_closure_gap_m": start_gap,
            "position_error_m": float(np.linalg.norm(s.position - HOME_POSITION)),
            "orientation_error_rad": rotation_angle(s.rotation), "steps": s.steps,
            "closure_gap_m": s.closure_gap, "motor_error_rad": float(np.abs(s.q - q_home).max())}


def compare_circle(sim: BulletRobot, layout: Layout, radius: float, n: int, lead: int, out: StudyOutput) -> dict:
    """Drive PyBullet along the circle with the AIK angles; errors against AIK and against pcr rigid-fk."""
    ref = circle(radius, n)
    drive_path(sim, layout, lead_in(ref[0], lead))
    q_aik, runs = drive_path(sim, layout, ref)
    p_pb = np.array([r.position for r in runs])
    r_pb = np.array([r.rotation for r in runs])
    q_pb = np.array([r.q for r in runs])
    pos_err = np.linalg.norm(p_pb - ref, axis=1)
    rot_err = np.array([rotation_angle(r) for r in r_pb])  # AIK orientation is the identity
    # pcr's rigid FK of the same (AIK) angles, and of the angles PyBullet's motors reached
    p_fk, r_fk = rigid_fk(q_aik)
    p_fk_pb, r_fk_pb = rigid_fk(q_pb)
    fk_vs_aik = np.linalg.norm(p_fk - ref, axis=1)
    fk_rot_vs_aik = np.array([rotation_angle(r) for r in r_fk])
    pb_vs_fk = np.linalg.norm(p_pb - p_fk, axis=1)
    pb_rot_vs_fk = np.array([rotation_angle(a.T @ b) for a, b in zip(r_fk, r_pb)])
    pb_vs_fk_reached = np.linalg.norm(p_pb - p_fk_pb, axis=1)
    pb_rot_vs_fk_reached = np.array([rotation_angle(a.T @ b) for a, b in zip(r_fk_pb, r_pb)])
    motor_err = np.abs(q_pb - q_aik).max(axis=1)
    gaps = np.array([r.closure_gap for r in runs])
    steps = np.array([r.steps for r in runs])
    seconds = np.array([r.seconds for r in runs])

    tag = f"circle_{int(round(radius * 1000))}mm"
    header = (["sample", "x_aik", "y_aik", "z_aik", "x_pybullet", "y_pybullet", "z_pybullet",
               "x_pcr_rigid_fk", "y_pcr_rigid_fk", "z_pcr_rigid_fk"]
              + [f"q{i}_aik" for i in range(1, 7)] + [f"q{i}_pybullet" for i in range(1, 7)]
              + ["position_error_m", "orientation_error_rad", "closure_gap_m", "steps", "seconds"])
    out.csv(tag, header, np.column_stack([np.arange(n), ref, p_pb, p_fk, q_aik, q_pb, pos_err, rot_err,
                                          gaps, steps, seconds]))
    return {
        "radius_m": radius, "samples": n, "lead_in_samples": lead,
        "max_position_error_m": pos_err.max(), "mean_position_error_m": pos_err.mean(),
        "max_orientation_error_rad": rot_err.max(),
        "max_motor_tracking_error_rad": motor_err.max(), "max_closure_gap_m": gaps.max(),
        "pcr_rigid_fk_vs_aik_max_position_m": fk_vs_aik.max(),
        "pcr_rigid_fk_vs_aik_max_orientation_rad": fk_rot_vs_aik.max(),
        "pybullet_vs_pcr_rigid_fk_max_position_m": pb_vs_fk.max(),
        "pybullet_vs_pcr_rigid_fk_max_orientation_rad": pb_rot_vs_fk.max(),
        "pybullet_vs_pcr_rigid_fk_of_reached_q_max_position_m": pb_vs_fk_reached.max(),
        "pybullet_vs_pcr_rigid_fk_of_reached_q_max_orientation_rad": pb_rot_vs_fk_reached.max(),
        "steps_per_pose_mean": steps.mean(), "steps_per_pose_max": int(steps.max()),
        "unsettled_poses": int(np.sum(steps >= MAX_STEPS)),
        "time_per_pose_s": seconds.mean(), "time_per_step_s": seconds.sum() / steps.sum(),
        "_path": (ref, p_pb, pos_err, rot_err),
    }


def figure(results: list[dict], out: StudyOutput):
    """The poster's figure: each circle, AIK vs PyBullet, with the error along it."""
    fig, ax = plt.subplots(2, len(results), figsize=(5.2 * len(results), 8.4),
                           gridspec_kw={"height_ratios": [3, 1.3]}, squeeze=False)
    for k, res in enumerate(results):
        ref, p_pb, pos_err, rot_err = res["_path"]
        a = ax[0, k]
        a.plot(*np.vstack([ref, ref[:1]])[:, :2].T, color="C0", lw=3, alpha=0.5, label="AIK (reference)")
        a.plot(*np.vstack([p_pb, p_pb[:1]])[:, :2].T, "o", ms=2.5, color="C3", label="PyBullet FK of the AIK angles")
        a.set_aspect("equal")
        a.set_xlabel("x [m]")
        a.set_ylabel("y [m]")
        a.set_title(f"({'ab'[k]}) circle R = {res['radius_m']} m at z = {HEIGHT} m")
        a.legend(fontsize=8, loc="center")
        b = ax[1, k]
        b.semilogy(pos_err, color="C3", label="position error [m]")
        b.semilogy(rot_err, color="C4", label="orientation error [rad]")
        b.set_xlabel("sample")
        b.set_ylabel("PyBullet - AIK")
        b.legend(fontsize=8)
    fig.tight_layout()
    out.figure("circles", fig)


def settle_sweep(urdf: Path, layout: Layout, n: int, lead: int) -> list[dict]:
    """The R = 0.2 m circle again for each (rest speed, solver iterations) of SWEEP."""
    rows = []
    for rest, iterations in SWEEP:
        sim = BulletRobot(urdf, rest_speed=rest, solver_iterations=iterations)
        try:
            sim.reset(joint_positions(layout, HOME_POSITION))
            ref = circle(RADII[-1], n)
            drive_path(sim, layout, lead_in(ref[0], lead))
            _, runs = drive_path(sim, layout, ref)
        finally:
            sim.close()
        rows.append({"rest_speed_rad_s": rest, "solver_iterations": iterations, "samples": n,
                     "max_position_error_m": max(np.linalg.norm(r.position - p) for r, p in zip(runs, ref)),
                     "max_orientation_error_rad": max(rotation_angle(r.rotation) for r in runs),
                     "max_closure_gap_m": max(r.closure_gap for r in runs),
                     "steps_per_pose_mean": float(np.mean([r.steps for r in runs])),
                     "time_per_pose_s": float(np.mean([r.seconds for r in runs]))})
    return rows


def gravity_sweep(urdf: Path, layout: Layout) -> list[dict]:
    """Home from a displaced start with gravity on, for each of GRAVITY_TIME_STEPS.

    The rigid model's pose does not depend on the load (rigid legs, motors
    held): whatever PyBullet's pose then misses is the compliance of its
    motors and loop constraints under the weight of the links.
    """
    rows = []
    for dt in GRAVITY_TIME_STEPS:
        sim = BulletRobot(urdf, time_step=dt, gravity=GRAVITY)
        try:
            rows.append({"time_step_s": dt, **home_settles(sim, layout)})
        finally:
            sim.close()
    return rows


def error_figure(sweep: list[dict], loaded: list[dict], out: StudyOutput):
    """Where PyBullet's error comes from: settling (no load) and constraint compliance (gravity)."""
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for iterations, marker in ((50, "o-"), (10, "s"), (200, "^")):
        rows = [r for r in sweep if r["solver_iterations"] == iterations]
        ax[0].loglog([r["rest_speed_rad_s"] for r in rows], [r["max_position_error_m"] for r in rows], marker,
                     label=f"{iterations} solver iterations")
    ax[0].set_xlabel("rest speed at which stepping stops [rad/s]")
    ax[0].set_ylabel("max position error vs AIK [m]")
    ax[0].set_title(f"no load, circle R = {RADII[-1]} m")
    ax[0].legend(fontsize=8)
    dts = [r["time_step_s"] for r in loaded]
    ax[1].loglog(dts, [r["closure_gap_m"] for r in loaded], "o-", label="loop-closure gap [m]")
    ax[1].loglog(dts, [r["position_error_m"] for r in loaded], "s--", label="position error vs AIK [m]")
    ax[1].set_xticks(dts, [f"{dt * 1e3:g} ms" for dt in dts])
    ax[1].xaxis.set_minor_formatter(plt.NullFormatter())
    ax[1].set_xlabel("time step")
    ax[1].set_title("gravity on, home pose")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    out.figure("error_sources", fig)


def run(out_dir, fast: bool = False) -> dict:
    """Run the PyBullet study; return the summary (also in summary.json)."""
    out = StudyOutput(out_dir, "pybullet")
    n, lead = (16, 6) if fast else (200, 20)
    layout = Layout()
    urdf = write_urdf(out.folder / "pcr_rigid.urdf")
    sim = BulletRobot(urdf)
    try:
        home = home_settles(sim, layout)
        results = []
        for radius in RADII:
            sim.reset(joint_positions(layout, HOME_POSITION))
            results.append(compare_circle(sim, layout, radius, n, lead, out))
        render(sim, out, f"PyBullet, URDF of pcr urdf, at the last pose of the R = {RADII[-1]} m circle")
    finally:
        sim.close()
    figure(results, out)
    for res in results:
        res.pop("_path")
    sweep = settle_sweep(urdf, layout, *((8, 4) if fast else (40, 10)))
    out.csv("settle_sweep", list(sweep[0]), [list(r.values()) for r in sweep])
    loaded = gravity_sweep(urdf, layout)
    error_figure(sweep, loaded, out)
    keys = ("max_position_error_m", "max_orientation_error_rad", "pybullet_vs_pcr_rigid_fk_max_position_m",
            "pybullet_vs_pcr_rigid_fk_max_orientation_rad", "pcr_rigid_fk_vs_aik_max_position_m")
    summary = {"fast": fast, "height_m": HEIGHT, "rigid_leg_length_m": layout.chord_length(),
               **{k: max(r[k] for r in results) for k in keys},
               "time_per_pose_s": float(np.mean([r["time_per_pose_s"] for r in results])),
               "settings": {"time_step_s": TIME_STEP, "solver_iterations": SOLVER_ITERATIONS,
                            "position_gain": POSITION_GAIN, "velocity_gain": VELOCITY_GAIN,
                            "motor_force_Nm": MOTOR_FORCE, "rest_speed_rad_s": REST_SPEED,
                            "max_steps": MAX_STEPS, "gravity_m_s2": [0.0, 0.0, 0.0],
                            "pybullet_api_version": pb.getAPIVersion()},
               "home": home, "circles": results, "settle_sweep": sweep,
               "gravity": {"gravity_m_s2": list(GRAVITY), "home": loaded}, "urdf": urdf.name}
    out.files.append(urdf)
    out.summary(summary)
    print(out.report())
    return summary
