"""Study 3: rotation about z at the home position (ARK 2024 slides, "Rotation capability").

PcrInverse at p = (0, 0, 0.5) m, no load, yaw swept from 0 in steps in both
directions (each solve warm-started from the previous yaw) until a motor
angle leaves -20 deg .. 90 deg or the IK finds no equilibrium. The last step
is then bisected to locate the limit. The FMU state at yaw = 0
(fmi2GetFMUstate) is restored before the second direction.

Stability under rotation (the paper's "stability analysis of the PCR under
rotation about the z-axis"): at every IK solution of the sweep, the FMU's
`stability_margin` is that of the robot with its motors held at those
angles (docs/model.md). Where it crosses zero, linearly interpolated between
samples, the twisted pose can no longer be held; the stable yaw range ends
there, usually well before a motor reaches its limit.
"""

from __future__ import annotations

import time

import matplotlib.pyplot as plt
import numpy as np
from tqdm import tqdm

from . import draw
from .fmu import PcrFmu
from .geometry import HOME_POSITION, Q_MAX, Q_MIN, Layout, within_limits
from .output import SHOW_PROGRESS, StudyOutput

YAW_CAP = np.deg2rad(180.0)


def _check(out: dict) -> str | None:
    """None if the solve is acceptable, else why not."""
    if not out["converged"]:
        return "no convergence"
    if not within_limits(out["q"]):
        q = np.rad2deg(out["q"])
        leg = int(np.argmax(np.maximum(q - 90.0, -20.0 - q)))
        return f"motor limit (leg {leg + 1}: q1 = {q[leg]:.1f} deg)"
    return None


def sweep(ik: PcrFmu, direction: int, step: float, bisections: int, times: list):
    """Sweep yaw from 0 in `direction` (+1/-1); returns the accepted samples, the limit and why."""
    samples, yaw, why = [], 0.0, "yaw cap (180 deg) reached"
    bar = tqdm(desc=f"yaw {'+' if direction > 0 else '-'}", disable=not SHOW_PROGRESS, leave=False, unit="step")
    good_state = ik.get_state()
    while yaw < YAW_CAP - 1e-12:
        trial = min(yaw + step, YAW_CAP)
        t0 = time.perf_counter()
        out = ik.solve({"rpy": [0.0, 0.0, direction * trial]})
        times.append(time.perf_counter() - t0)
        why_not = _check(out)
        bar.update()
        if why_not is None:
            samples.append((direction * trial, out))
            yaw = trial
            ik.free_state(good_state)
            good_state = ik.get_state()
            continue
        why = why_not
        # bisect between the last acceptable yaw and the failed one
        lo, hi = yaw, trial
        for _ in range(bisections):
            ik.set_state(good_state)
            mid = 0.5 * (lo + hi)
            out = ik.solve({"rpy": [0.0, 0.0, direction * mid]})
            m_why = _check(out)
            if m_why is None:
                lo = mid
                samples.append((direction * mid, out))
                ik.free_state(good_state)
                good_state = ik.get_state()
            else:
                hi, why = mid, m_why
        yaw = lo
        break
    bar.close()
    ik.free_state(good_state)
    return samples, direction * yaw, why


def stability_limit(yaw: np.ndarray, margin: np.ndarray, direction: int):
    """First zero crossing of the margin going out from yaw = 0 in `direction`, interpolated
    linearly (rad), or None if the margin stays positive."""
    order = np.argsort(direction * yaw)
    y, m = yaw[order], margin[order]
    keep = direction * y >= 0.0
    y, m = y[keep], m[keep]
    bad = np.flatnonzero(~(m > 0.0))
    if not len(bad):
        return None
    k = int(bad[0])
    if k == 0:
        return float(y[0])
    return float(y[k - 1] + (y[k] - y[k - 1]) * m[k - 1] / (m[k - 1] - m[k]))


def yaw_range(step: float, bisections: int, params: dict | None = None, home=HOME_POSITION):
    """Yaw sweeps in both directions from the unloaded pose (home, zero rotation) of a robot.

    Returns (home outputs, positive samples, negative samples, (yaw_min rad,
    why), (yaw_max rad, why), solve times); raises SolveFailed if the home
    pose itself has no equilibrium.
    """
    times: list = []
    with PcrFmu("inverse", params) as ik:
        out = ik.solve({"p": home, "rpy": [0, 0, 0], "F": [0, 0, 0], "M": [0, 0, 0]}, strict=True)
        home_state = ik.get_state()
        pos, yaw_max, why_max = sweep(ik, +1, step, bisections, times)
        ik.set_state(home_state)
        neg, yaw_min, why_min = sweep(ik, -1, step, bisections, times)
        ik.free_state(home_state)
    return out, pos, neg, (yaw_min, why_min), (yaw_max, why_max), times


def settings(fast: bool) -> tuple[float, int]:
    """Yaw step (rad) and bisections of the limit, of the full study or its fast mode."""
    return (np.deg2rad(10.0), 4) if fast else (np.deg2rad(1.0), 10)


def run(out_dir, fast: bool = False) -> dict:
    """Run the rotation study; return the summary (also in summary.json)."""
    out = StudyOutput(out_dir, "rotation")
    step, bisections = settings(fast)
    t0 = time.perf_counter()
    home, pos, neg, (yaw_min, why_min), (yaw_max, why_max), times = yaw_range(step, bisections)
    wall = time.perf_counter() - t0
    samples = sorted(neg + [(0.0, home)] + pos, key=lambda s: s[0])
    yaw = np.array([s[0] for s in samples])
    q = np.array([s[1]["q"] for s in samples])
    tau = np.array([s[1]["tau"] for s in samples])
    margin = np.array([s[1]["stability_margin"] for s in samples])
    stable = np.array([s[1]["stable"] for s in samples])
    st_max, st_min = stability_limit(yaw, margin, +1), stability_limit(yaw, margin, -1)

    header = ["yaw_rad", "yaw_deg"] + [f"q{i}_rad" for i in range(1, 7)] + \
        [f"tau{i}_Nm" for i in range(1, 7)] + ["stability_margin_N_per_m", "stable"]
    out.csv("yaw_sweep", header, np.column_stack([yaw, np.rad2deg(yaw), q, tau, margin, stable]))

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(np.rad2deg(yaw), margin, "C0-", lw=1.2, label="stability margin, motors held")
    ax.plot(np.rad2deg(yaw[~stable]), margin[~stable], "C3.", ms=3, label="unstable")
    ax.axhline(0.0, color="0.3", lw=0.8)
    for y in (st_min, st_max):
        if y is not None:
            ax.axvline(np.rad2deg(y), color="C3", ls="--", lw=1)
    for y in (yaw_min, yaw_max):
        ax.axvline(np.rad2deg(y), color="0.5", ls=":", lw=1)
    ax.set_xlabel("platform yaw [deg]")
    ax.set_ylabel("stability margin [N/m]")
    fmt = lambda y: "-" if y is None else f"{np.rad2deg(y):.1f}"  # noqa: E731
    ax.set_title(f"stable yaw {fmt(st_min)} .. {fmt(st_max)} deg (red); "
                 f"motor limit {np.rad2deg(yaw_min):.1f} .. {np.rad2deg(yaw_max):.1f} deg (grey)", fontsize=9)
    ax.legend(fontsize=8)
    out.figure("stability_margin", fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i in range(6):
        ax.plot(np.rad2deg(yaw), np.rad2deg(q[:, i]), color=f"C{i}", label=f"q{i + 1}")
    for lim in (Q_MIN, Q_MAX):
        ax.axhline(np.rad2deg(lim), color="0.4", ls=":", lw=1)
    for y in (yaw_min, yaw_max):
        ax.axvline(np.rad2deg(y), color="C3", ls="--", lw=1)
    ax.set_xlabel("platform yaw [deg]")
    ax.set_ylabel("motor angle [deg]")
    ax.set_title(f"IK at p = (0, 0, 0.5) m: yaw {np.rad2deg(yaw_min):.1f} deg .. {np.rad2deg(yaw_max):.1f} deg")
    ax.legend(ncol=3, fontsize=8)
    out.figure("motor_angles", fig)

    layout = Layout()
    fig = plt.figure(figsize=(11, 5))
    for n, (y_ext, label) in enumerate(((yaw_min, "min"), (yaw_max, "max"))):
        k = int(np.argmin(np.abs(yaw - y_ext)))
        ax3 = fig.add_subplot(1, 2, n + 1, projection="3d")
        lines = draw.robot_lines(layout, samples[k][1], HOME_POSITION, (0, 0, yaw[k]), "inverse",
                                 [*HOME_POSITION, 0, 0, yaw[k]])
        draw.draw_robot(ax3, lines, color="C0")
        draw.equal_axes(ax3, np.vstack([layout.motors, lines["rods"].reshape(-1, 3)]))
        ax3.set_title(f"yaw {label} = {np.rad2deg(yaw[k]):.1f} deg")
    out.figure("extreme_rotations", fig)

    summary = {
        "fast": fast,
        "position_m": HOME_POSITION,
        "step_deg": np.rad2deg(step),
        "yaw_min_deg": np.rad2deg(yaw_min),
        "yaw_max_deg": np.rad2deg(yaw_max),
        "yaw_range_deg": np.rad2deg(yaw_max - yaw_min),
        "limited_min_by": why_min,
        "limited_max_by": why_max,
        "stable_yaw_min_deg": None if st_min is None else np.rad2deg(st_min),
        "stable_yaw_max_deg": None if st_max is None else np.rad2deg(st_max),
        "stable_yaw_range_deg": None if st_min is None or st_max is None else np.rad2deg(st_max - st_min),
        "stability_lost_before_motor_limit": bool(st_max is not None and st_max < yaw_max
                                                  and st_min is not None and st_min > yaw_min),
        "margin_at_home_N_per_m": float(margin[np.argmin(np.abs(yaw))]),
        "solves": len(times),
        "time_per_solve_s": float(np.mean(times)),
        "wall_time_s": wall,
    }
    out.summary(summary)
    print(out.report())
    return summary
