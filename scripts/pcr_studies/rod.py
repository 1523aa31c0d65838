"""Rod centre lines rebuilt from an FMU solution, for drawing (model.md, "Rod").

The FMUs output everything of a leg's base state but one number: the crank
tip p_i(0) (from q1), the base frame R_i(0) = Rm_i Ry(q2) Rx(q3) (from q_u),
the base force n_i(0) = n_i(L) + rho A g L = -f_leg_i + rho A g L. The
missing base moment m_i(0) = mz_i * dir_i is found here by a one-unknown
shooting (Gauss-Newton on p_i(L) = joint, m_i(L) = 0), then the Cosserat
equations are integrated with RK4. This draws exactly the solution the FMU
converged to, even where a cold CLI solve would find another branch.
"""

from __future__ import annotations

import numpy as np

from .geometry import PACOMA, Layout, rpy_to_matrix, rx, ry


def _hat(u):
    return np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])


def _constants(params: dict):
    p = {**PACOMA, "gravity": (0.0, 0.0, -9.81), **params}
    area = np.pi * p["r"] ** 2
    inertia = np.pi * p["r"] ** 4 / 4.0
    shear = p["E"] / (2.0 * (1.0 + p["nu"]))
    kse_inv = 1.0 / np.array([shear * area, shear * area, p["E"] * area])
    kbt_inv = 1.0 / np.array([p["E"] * inertia, p["E"] * inertia, shear * 2.0 * inertia])
    f = p["rho"] * area * np.asarray(p["gravity"], dtype=float)
    return p, kse_inv, kbt_inv, f


def integrate(p0, r0, n0, m0, params: dict, steps: int = 64):
    """RK4 of the Cosserat rod from s = 0 to L; returns (points (steps+1, 3), R(L), n(L), m(L))."""
    p, kse_inv, kbt_inv, f = _constants(params)
    kappa, length = p["kappa"], p["L"]
    h = length / steps

    def deriv(y):
        pos, rot, n, m = y
        v = kse_inv * (rot.T @ n) + np.array([0.0, 0.0, 1.0])
        u = kbt_inv * (rot.T @ m) + np.array([kappa, 0.0, 0.0])
        dp = rot @ v
        return dp, rot @ _hat(u), -f, -np.cross(dp, n)

    y = (np.asarray(p0, float), np.asarray(r0, float), np.asarray(n0, float), np.asarray(m0, float))
    pts = [y[0]]
    for _ in range(steps):
        k1 = deriv(y)
        k2 = deriv(tuple(a + 0.5 * h * b for a, b in zip(y, k1)))
        k3 = deriv(tuple(a + 0.5 * h * b for a, b in zip(y, k2)))
        k4 = deriv(tuple(a + h * b for a, b in zip(y, k3)))
        y = tuple(a + h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4))
        u, _, vt = np.linalg.svd(y[1])  # back onto SO(3)
        y = (y[0], u @ vt, y[2], y[3])
        pts.append(y[0])
    return np.array(pts), y[1], y[2], y[3]


def centerlines(layout: Layout, q, q_u, f_leg, position, rpy, params: dict | None = None,
                steps: int = 64, tol: float = 1e-4):
    """Centre lines (6, steps+1, 3) in m of the solution (q, q_u, f_leg, pose), or None if one rod does not close."""
    params = {**layout.params, **(params or {})}
    p, _, _, f = _constants(params)
    legacy = bool(params.get("legacy_bcs", False))
    joints = layout.joints_world(position, rpy_to_matrix(rpy))
    tips = layout.crank_tips(q)
    q_u = np.asarray(q_u).reshape(6, 2)
    out = []
    scale = p["E"] * np.pi * p["r"] ** 4 / 4.0 * max(p["kappa"], 1.0)  # N m: a typical rod moment
    for i in range(6):
        q2, q3 = q_u[i]
        r0 = layout.motor_rot[i] @ ry(q2) @ rx(q3)
        n0 = -np.asarray(f_leg[i]) + f * p["L"]
        direction = np.array([0.0, 0.0, 1.0]) if legacy else layout.motor_rot[i] @ np.array([np.sin(q2), 0.0, np.cos(q2)])

        def resid(mz):
            pts, _, _, m_end = integrate(tips[i], r0, n0, mz * direction, params, steps)
            return np.concatenate([(pts[-1] - joints[i]) / p["L"], m_end / scale]), pts

        mz = 0.0
        for _ in range(12):
            r, pts = resid(mz)
            if np.abs(r).max() * p["L"] < tol * 1e-3:
                break
            dm = 1e-6 * scale
            jac = (resid(mz + dm)[0] - r) / dm
            mz -= float(jac @ r) / float(jac @ jac)
        r, pts = resid(mz)
        if np.linalg.norm(pts[-1] - joints[i]) > tol:
            return None
        out.append(pts)
    return np.array(out)
