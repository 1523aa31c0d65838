"""Drawing the robot in 3D: base, motors, cranks, rods (centre lines), platform."""

from __future__ import annotations

import numpy as np

from . import cli
from .geometry import Layout, rpy_to_matrix, straight_legs


def robot_lines(layout: Layout, sol: dict, position, rpy, kind: str, inputs, force=(0, 0, 0),
                moment=(0, 0, 0), params: dict | None = None):
    """Everything needed to draw one FMU solution `sol` (with q, q_u, f_leg).

    Rods: the centre lines the crate's integrator computes (`pcr ...
    --centerlines`) when the CLI is built and its (cold) solve lands on the
    FMU's branch; else straight crank-tip-to-joint lines. Returns a dict with
    motors, tips, joints (world, m), rods (6, N, 3) and 'rods_from'.
    """
    rot = rpy_to_matrix(rpy)
    q = np.asarray(sol["q"])
    rods, source = cli.centerlines(kind, inputs, force, moment, params, expect=sol), "cli"
    if rods is None:
        rods, source = straight_legs(layout, q, position, rot, n=2), "straight"
    return {
        "motors": layout.motors,
        "tips": layout.crank_tips(q),
        "joints": layout.joints_world(position, rot),
        "rods": rods,
        "rods_from": source,
    }


def draw_robot(ax, lines: dict, color="C0", alpha=1.0, label=None, base=True):
    """Draw a configuration from robot_lines() into a 3D axes."""
    m, tips, joints, rods = lines["motors"], lines["tips"], lines["joints"], lines["rods"]
    if base:
        ring = np.vstack([m, m[:1]])
        ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="0.3", lw=1.0)
        ax.scatter(m[:, 0], m[:, 1], m[:, 2], color="0.3", s=8)
    for i in range(6):
        ax.plot([m[i, 0], tips[i, 0]], [m[i, 1], tips[i, 1]], [m[i, 2], tips[i, 2]],
                color="0.15", lw=2.0, alpha=alpha)
        ax.plot(rods[i, :, 0], rods[i, :, 1], rods[i, :, 2], color=color, lw=1.2, alpha=alpha,
                label=label if i == 0 else None)
    # platform: joints in their cyclic order around the triangle
    order = [3, 4, 5, 0, 1, 2, 3]  # C4, C5, C6, C1, C2, C3 counter-clockwise (0-based)
    poly = joints[order]
    ax.plot(poly[:, 0], poly[:, 1], poly[:, 2], color=color, lw=1.8, alpha=alpha)


def equal_axes(ax, points: np.ndarray):
    """Same scale on x, y, z around the given points (N, 3)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2.0, (hi - lo).max() / 2.0 + 1e-3
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(max(0.0, centre[2] - half) if lo[2] >= 0 else centre[2] - half, centre[2] + half)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
