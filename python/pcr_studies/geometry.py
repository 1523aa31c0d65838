"""Geometry of the 6-RUS robot (model.md) and the rigid 6-RUS closed-form IK.

Everything here is plain numpy and follows model.md to the letter: SI units
(m, rad), world frame with z up, orientation R = Rz(yaw) Ry(pitch) Rx(roll).
It serves three purposes: drawing the robot (motor frames, crank tips,
platform joints), the rigid baseline of the poster (study 5), and a fallback
for drawing legs as straight lines when no rod centre lines are at hand.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Motor limits of model.md, rad: -20 deg <= q1 <= 90 deg.
Q_MIN = np.deg2rad(-20.0)
Q_MAX = np.deg2rad(90.0)

#: Home pose of the robot: p = (0, 0, 0.5) m, no rotation.
HOME_POSITION = np.array([0.0, 0.0, 0.5])

_DEFAULTS: dict | None = None


def default_params() -> dict:
    """The default robot parameters (PACOMA), keyed by the FMU parameter names, as the
    crate defines them: `pcr params --json`, read once per process (a fresh copy per call)."""
    global _DEFAULTS
    if _DEFAULTS is None:
        from .cli import run_cli

        _DEFAULTS = run_cli(["params", "--json"])
    return dict(_DEFAULTS)


def use_defaults(params: dict) -> None:
    """Take `params` as the defaults of this process (pcr_studies.cluster gives Dask workers,
    which have no `pcr`, the defaults the client read)."""
    global _DEFAULTS
    _DEFAULTS = dict(params)


def rx(a: float) -> np.ndarray:
    """Rotation by `a` rad about x."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def ry(a: float) -> np.ndarray:
    """Rotation by `a` rad about y."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rz(a: float) -> np.ndarray:
    """Rotation by `a` rad about z."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_to_matrix(rpy) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) (ZYX convention of model.md), rpy in rad."""
    roll, pitch, yaw = rpy
    return rz(yaw) @ ry(pitch) @ rx(roll)


@dataclass
class Layout:
    """The derived layout of model.md for one parameter set.

    motors[i]    motor position M_i, world, m
    motor_rot[i] motor frame Rm_i (motor axis = local x)
    joints[i]    spherical joint C_i in the platform frame, m
    """

    params: dict = field(default_factory=default_params)

    def __post_init__(self):
        p = {**default_params(), **self.params}
        self.params = p
        r120 = rz(2.0 * np.pi / 3.0)
        s3 = np.sqrt(3.0)
        b = np.array([0.0, p["b"] / s3, 0.0])
        dv = np.array([p["D"], 0.0, 0.0])
        m1, m2 = b + dv, b - dv
        self.motors = np.array([m1, m2, r120 @ m1, r120 @ m2, r120.T @ m1, r120.T @ m2])
        eye = np.eye(3)
        self.motor_rot = np.array([eye, eye, r120, r120, r120.T, r120.T])
        t = np.array([0.0, -p["t"] / s3, 0.0])
        dj = np.array([p["d"], 0.0, 0.0])
        c5, c4 = t + dj, t - dj
        self.joints = np.array([r120 @ c5, r120.T @ c4, r120.T @ c5, c4, c5, r120 @ c4])

    @property
    def l1(self) -> float:
        """Crank length, m."""
        return self.params["l1"]

    def chord_length(self) -> float:
        """Chord of the stress-free arc, 2 sin(kappa L / 2) / kappa, m (L if kappa = 0)."""
        k, length = self.params["kappa"], self.params["L"]
        if k * length < 1e-8:
            return length
        return 2.0 * np.sin(k * length / 2.0) / k

    def crank_tips(self, q) -> np.ndarray:
        """Crank tips p_i(0) = M_i + Rm_i (0, l1 cos q1, l1 sin q1), world, m; shape (6, 3)."""
        q = np.asarray(q, dtype=float)
        local = np.stack([np.zeros(6), self.l1 * np.cos(q), self.l1 * np.sin(q)], axis=1)
        return self.motors + np.einsum("ijk,ik->ij", self.motor_rot, local)

    def joints_world(self, position, rotation) -> np.ndarray:
        """Spherical joints s_i = p_e + R_e C_i, world, m; shape (6, 3)."""
        return np.asarray(position) + self.joints @ np.asarray(rotation).T


def rigid_ik(layout: Layout, position, rpy=(0.0, 0.0, 0.0), leg_length: float | None = None):
    """Closed-form IK of the rigid 6-RUS (model.md, "Rigid 6-RUS"; poster eqs. 1-3).

    Legs are straight and rigid, of length `leg_length` (default: the chord of
    the stress-free rod). Returns (q1, q2, q3), each an array of 6 angles in
    rad, on the branch of the home pose (crank below the leg). Raises
    ValueError if a leg cannot reach its joint.
    """
    l1 = layout.l1
    l2 = layout.chord_length() if leg_length is None else leg_length
    s = layout.joints_world(position, rpy_to_matrix(rpy))
    q1, q2, q3 = np.zeros(6), np.zeros(6), np.zeros(6)
    for i in range(6):
        # 1. the joint in the motor frame
        w = layout.motor_rot[i].T @ (s[i] - layout.motors[i])
        # 2. w_y cos q1 + w_z sin q1 = (|w|^2 + l1^2 - L2^2) / (2 l1): cosine law
        k = (w @ w + l1 * l1 - l2 * l2) / (2.0 * l1)
        rho = np.hypot(w[1], w[2])
        ratio = k / rho
        if not np.isfinite(ratio) or abs(ratio) > 1.0:
            raise ValueError(f"rigid leg {i + 1} cannot reach its joint (cosine ratio {ratio:.4g})")
        q1[i] = np.arctan2(w[2], w[1]) - np.arccos(ratio)
        # 3. leg direction (sin q2 cos q3, -sin q3, cos q2 cos q3)
        u = (w - np.array([0.0, l1 * np.cos(q1[i]), l1 * np.sin(q1[i])])) / l2
        q3[i] = np.arcsin(np.clip(-u[1], -1.0, 1.0))
        q2[i] = np.arctan2(u[0], u[2])
    return q1, q2, q3


def straight_legs(layout: Layout, q, position, rotation, n: int = 2) -> np.ndarray:
    """Fallback centre lines: straight lines crank tip -> joint, shape (6, n, 3), m."""
    a = layout.crank_tips(q)
    b = layout.joints_world(position, rotation)
    s = np.linspace(0.0, 1.0, n)[None, :, None]
    return a[:, None, :] + s * (b - a)[:, None, :]


def within_limits(q) -> bool:
    """All motor angles within model.md's limits -20 deg .. 90 deg."""
    q = np.asarray(q)
    return bool(np.all(q >= Q_MIN) and np.all(q <= Q_MAX))


def lead_in(target, n: int, start=HOME_POSITION) -> np.ndarray:
    """n positions (n, 3) on the straight line from `start` (default home) towards `target`, excluding it."""
    s = np.linspace(0.0, 1.0, n, endpoint=False)[:, None]
    return np.asarray(start) + s * (np.asarray(target) - np.asarray(start))


def rigid_statics(layout: Layout, position, rpy, q1, force, moment, leg_length: float | None = None):
    """Statics of the rigid 6-RUS: each leg carries a force along itself only.

    Platform balance with the legs' forces f_i = c_i u_i on the platform (u_i
    from crank tip to joint): sum f_i + W = 0 and sum (s_i - p_e) x f_i + M = 0,
    W = `force` (N, already including the platform weight), M = `moment` (N m).
    Motor torque as in model.md: tau_i = -a_i . ((p_i(0) - M_i) x n_i(0)) with
    n_i(0) = n_i(L) = -f_i (massless rigid leg). Returns (f_leg (6, 3) N, tau (6,) N m).
    """
    rot = rpy_to_matrix(rpy)
    s = layout.joints_world(position, rot)
    tips = layout.crank_tips(q1)
    u = s - tips
    u /= np.linalg.norm(u, axis=1)[:, None]
    a = np.zeros((6, 6))
    a[:3] = u.T
    a[3:] = np.cross(s - np.asarray(position), u).T
    c = np.linalg.solve(a, -np.concatenate([force, moment]))
    f_leg = c[:, None] * u
    n0 = -f_leg
    axes = layout.motor_rot[:, :, 0]
    tau = -np.einsum("ij,ij->i", axes, np.cross(tips - layout.motors, n0))
    return f_leg, tau
