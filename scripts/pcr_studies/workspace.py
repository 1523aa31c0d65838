"""Study 4: reachable workspace (ARK 2024 slides, "Reachable workspace evaluation").

The paper's sampling: heights 0.40 .. 0.70 m in 0.02 m steps (16 levels),
250 uniformly random points per level inside a disc of radius
[0.4, 0.4, 0.35 x7, 0.3, 0.3, 0.2 x3, 0.1, 0.05] m, zero orientation, no
load: 4000 points. A point is reachable when the IK converges with every
residual <= 5e-10, every motor angle lies within -20 deg .. 90 deg, and the
equilibrium is stable with the motors held (the FMU's `stable` output,
docs/model.md). Every other point is counted by its class: not converged,
outside the motor limits, or unstable.

Each level is one Dask task (cluster.client: a LocalCluster of two worker
processes by default, or an existing cluster's scheduler); a worker keeps
its PcrInverse instance between levels, and each level starts from the
FMU state of the home pose. Within a level the points are visited in
nearest-neighbour order so that each solve warm-starts from a close
neighbour (the FMU walks from the last converged pose by continuation when
the step is large, and keeps its last good state when a point is not
reachable). The time per point is the wall time of its set-inputs/doStep/
get-outputs in the worker.
"""

from __future__ import annotations

import time

import matplotlib.pyplot as plt
import numpy as np
from tqdm import tqdm

from . import cluster
from .fmu import PcrFmu
from .geometry import HOME_POSITION, Q_MAX, Q_MIN
from .output import SHOW_PROGRESS, StudyOutput

HEIGHTS = 0.40 + 0.02 * np.arange(16)
RADII = np.array([0.4, 0.4] + [0.35] * 7 + [0.3, 0.3] + [0.2] * 3 + [0.1, 0.05])
ACCEPT = 5e-10  # residual bound of the slides
PAPER_TIME = {"scripts_s_per_point": [3.82, 1.15], "slides_s_per_point": [2.7, 2.1]}
#: Solver settings of the workspace run: a warm start from a neighbour
#: converges in a few Newton iterations; a point outside the workspace fails
#: through the FMU's whole continuation cascade, whose cost scales with the
#: iteration limit.
SOLVER = {"max_iterations": 50}
#: Extra probes: the home pose must be reachable, a point far outside must not.
FAR_POINT = np.array([0.9, 0.0, 0.5])

_FMU: PcrFmu | None = None


def sample_points(per_level: int, seed: int = 2024, scale: float = 1.0) -> np.ndarray:
    """(16 * per_level, 4) rows (level, x, y, z), uniform in each level's disc.

    `scale` stretches heights and radii (a design study's robot of another size).
    """
    rng = np.random.default_rng(seed)
    rows = []
    for lev, (z, r) in enumerate(zip(HEIGHTS * scale, RADII * scale)):
        rad = r * np.sqrt(rng.random(per_level))
        th = 2.0 * np.pi * rng.random(per_level)
        pts = np.column_stack([np.full(per_level, lev), rad * np.cos(th), rad * np.sin(th), np.full(per_level, z)])
        rows.append(pts[nearest_neighbour_order(pts[:, 1:3])])
    return np.vstack(rows)


def nearest_neighbour_order(xy: np.ndarray) -> np.ndarray:
    """Greedy tour from the point nearest the centre, always to the nearest unvisited point."""
    left = list(range(len(xy)))
    cur = int(np.argmin(np.linalg.norm(xy, axis=1)))
    order = [cur]
    left.remove(cur)
    while left:
        d = np.linalg.norm(xy[left] - xy[cur], axis=1)
        cur = left.pop(int(np.argmin(d)))
        order.append(cur)
    return np.array(order)


_GOOD = None  # FMU state after the last reachable point of this worker
_HOME = None  # FMU state at the home pose


def _init_worker(params, home=HOME_POSITION):
    """This process's PcrInverse for `params`, solved at `home` (SolveFailed if it cannot be)."""
    global _FMU, _GOOD, _HOME
    if _FMU is not None:
        _FMU.close()
        _FMU = None
    fmu = PcrFmu("inverse", params, instance_name="workspace")
    fmu.solve({"p": home, "rpy": [0.0, 0.0, 0.0]}, strict=True)
    _FMU = fmu
    _HOME = _FMU.get_state()
    _GOOD = _FMU.get_state()


def _on_worker(params, home=HOME_POSITION):
    """Set up this worker's FMU once per parameter set (kept between the tasks of a run)."""
    key = ("workspace", repr(sorted(params.items())), tuple(np.asarray(home, float)))
    cache = cluster.worker_cache()
    if cache.get("workspace") != key or _FMU is None:
        _init_worker(params, home)
        cache["workspace"] = key


def _level_task(params, chunk):
    """Dask task: one level of points in this worker's FMU."""
    _on_worker(params)
    return _solve_level(chunk)


def _probe_task(params):
    """Dask task: the home and far-point probes."""
    _on_worker(params)
    return _probe()


def solve_point(xyz) -> tuple:
    """IK of one point in this worker's FMU:
    (reachable, converged, residual, q[6], seconds, stable, stability margin)."""
    t0 = time.perf_counter()
    try:
        out = _FMU.solve({"p": xyz, "rpy": [0.0, 0.0, 0.0]})
    except Exception as exc:  # FMI errors do not pickle: report, never hang the pool
        raise RuntimeError(f"workspace point {list(xyz)}: {exc}") from None
    q = out["q"]
    ok = bool(out["converged"] and out["residual_norm"] <= ACCEPT)
    within = ok and bool(np.all(q >= Q_MIN) and np.all(q <= Q_MAX))
    stable = bool(out.get("stable", True))
    reach = within and stable
    # Warm starts come from the last point within the motor limits only: a
    # converged solution outside them may lie on another branch (a crank
    # turned over), and continuing from it would lose the home branch. An
    # unstable point within the limits is on the same branch.
    global _GOOD
    if within:
        _FMU.free_state(_GOOD)
        _GOOD = _FMU.get_state()
    else:
        _FMU.set_state(_GOOD)
    dt = time.perf_counter() - t0
    return reach, ok, out["residual_norm"], q, dt, stable, out.get("stability_margin", np.nan)


def _solve_level(chunk: np.ndarray):
    """One level: from home straight up/down to the level's centre (a stepping stone, not a
    sample), then the points in their nearest-neighbour order."""
    global _GOOD
    _FMU.set_state(_HOME)
    _FMU.free_state(_GOOD)
    _GOOD = _FMU.get_state()
    solve_point(np.array([0.0, 0.0, chunk[0, 3]]))
    return [solve_point(row[1:]) for row in chunk]


def run(out_dir, fast: bool = False, processes: int = 2, scheduler: str | None = None) -> dict:
    """Run the workspace study on Dask (a LocalCluster of `processes` workers, or the
    cluster at `scheduler`); return the summary (also in summary.json)."""
    from dask.distributed import as_completed

    out = StudyOutput(out_dir, "workspace")
    per_level = 12 if fast else 250
    pts = sample_points(per_level)
    # one task per level, so the bar moves
    chunks = [pts[pts[:, 0] == lev] for lev in range(len(HEIGHTS))]
    results = [None] * len(chunks)
    with cluster.client(scheduler, processes) as client:
        t0 = time.perf_counter()
        jobs = {client.submit(_level_task, SOLVER, chunks[lev], pure=False, retries=2): lev
                for lev in range(len(chunks))}
        with tqdm(total=len(pts), desc="workspace", unit="pt", disable=not SHOW_PROGRESS) as bar:
            for job in as_completed(jobs):
                lev = jobs[job]
                results[lev] = job.result()
                bar.update(len(chunks[lev]))
        probes = client.submit(_probe_task, SOLVER, pure=False).result()
        wall = time.perf_counter() - t0
        processes = len(client.scheduler_info()["workers"])
    flat = [r for lev in range(len(chunks)) for r in results[lev]]
    reach = np.array([r[0] for r in flat])
    conv = np.array([r[1] for r in flat])
    resid = np.array([r[2] for r in flat])
    q = np.array([r[3] for r in flat])
    dt = np.array([r[4] for r in flat])
    stable = np.array([r[5] for r in flat])
    margin = np.array([r[6] for r in flat])
    within = conv & np.all(q >= Q_MIN, axis=1) & np.all(q <= Q_MAX, axis=1)
    unstable = within & ~stable

    header = ["level", "x", "y", "z", "reachable", "converged", "residual_norm"] + \
             [f"q{i}" for i in range(1, 7)] + ["seconds", "stable", "stability_margin"]
    out.csv("points", header, np.column_stack([pts, reach, conv, resid, q, dt, stable, margin]))
    per_level_rows = []
    for lev, (z, r) in enumerate(zip(HEIGHTS, RADII)):
        sel = pts[:, 0] == lev
        per_level_rows.append([lev, z, r, int(sel.sum()), int(reach[sel].sum()), reach[sel].mean()])
    out.csv("levels", ["level", "z", "disc_radius", "points", "reachable", "fraction"], per_level_rows)

    _figures(out, pts, reach, q, unstable)
    summary = {
        "fast": fast,
        "points": len(pts),
        "points_per_level": per_level,
        "reachable": int(reach.sum()),
        "reachable_fraction": reach.mean(),
        "converged_but_outside_motor_limits": int((conv & ~within).sum()),
        "unstable_within_motor_limits": int(unstable.sum()),
        "not_converged": int((~conv).sum()),
        "classes": {"reachable": int(reach.sum()), "unstable": int(unstable.sum()),
                    "outside_motor_limits": int((conv & ~within).sum()), "not_converged": int((~conv).sum())},
        "time_per_point_mean_s": dt.mean(),
        "time_per_point_std_s": dt.std(),
        "time_per_point_median_s": float(np.median(dt)),
        "time_per_point_max_s": dt.max(),
        "time_per_reachable_point_mean_s": dt[reach].mean() if reach.any() else None,
        "wall_time_s": wall,
        "processes": processes,
        "paper": PAPER_TIME,
        "speedup_vs_paper_scripts": PAPER_TIME["scripts_s_per_point"][0] / dt.mean(),
        "home_reachable": probes["home"],
        "far_point": FAR_POINT,
        "far_point_reachable": probes["far"],
        "levels": per_level_rows,
    }
    out.summary(summary)
    print(out.report())
    return summary


def _probe() -> dict:
    """Home pose and a point far outside, solved fresh in a worker (after the home pose)."""
    _FMU.set_state(_HOME)
    far = solve_point(FAR_POINT)[0]
    _FMU.set_state(_HOME)
    _FMU.solve({"p": [0.1, 0.1, 0.45], "rpy": [0.0, 0.0, 0.0]})  # away from home, then back
    home = solve_point(HOME_POSITION)[0]
    return {"home": home, "far": far}


def _figures(out: StudyOutput, pts, reach, q, unstable):
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    sc = ax.scatter(pts[reach, 1], pts[reach, 2], pts[reach, 3], c=pts[reach, 3], s=4, cmap="viridis")
    other = ~reach & ~unstable
    ax.scatter(pts[other, 1], pts[other, 2], pts[other, 3], color="0.7", s=1, alpha=0.3)
    ax.scatter(pts[unstable, 1], pts[unstable, 2], pts[unstable, 3], color="C3", s=3, label="unstable")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(f"reachable workspace: {reach.sum()} of {len(pts)} points ({unstable.sum()} unstable)")
    fig.colorbar(sc, ax=ax, shrink=0.6, label="z [m]")
    out.figure("workspace_3d", fig)

    fig, axes = plt.subplots(4, 4, figsize=(11, 11), sharex=True, sharey=True)
    for lev, ax in enumerate(axes.flat):
        sel = pts[:, 0] == lev
        ok = sel & reach
        bad = sel & ~reach & ~unstable
        shaky = sel & unstable
        ax.scatter(pts[bad, 1], pts[bad, 2], s=3, color="0.75")
        ax.scatter(pts[shaky, 1], pts[shaky, 2], s=3, color="C3")
        ax.scatter(pts[ok, 1], pts[ok, 2], s=3, color="C2")
        ax.add_patch(plt.Circle((0, 0), RADII[lev], fill=False, color="0.4", lw=0.6))
        ax.set_title(f"z = {HEIGHTS[lev]:.2f} m: {ok.sum()}/{sel.sum()}", fontsize=8)
        ax.set_aspect("equal")
    fig.suptitle("slices: reachable (green), unstable (red), not converged or outside the motor limits (grey)")
    out.figure("workspace_slices", fig)

    fig, ax = plt.subplots(figsize=(9, 4))
    idx = np.flatnonzero(reach)
    for i in range(6):
        ax.plot(np.arange(len(idx)), np.rad2deg(q[idx, i]), ".", ms=1.5, color=f"C{i}", label=f"q{i + 1}")
    ax.axhline(np.rad2deg(Q_MIN), color="0.4", ls=":")
    ax.axhline(np.rad2deg(Q_MAX), color="0.4", ls=":")
    ax.set_xlabel("reachable point (ordered by level)")
    ax.set_ylabel("motor angle [deg]")
    ax.legend(ncol=6, fontsize=7, markerscale=6)
    ax.set_title("motor-angle pattern over the workspace")
    out.figure("motor_angles", fig)


def volume(params: dict, per_level: int, scale: float = 1.0, home=HOME_POSITION) -> dict:
    """Reachable volume of one robot, solved in this process (a design study's task).

    The paper's sampling stretched by `scale`; each level is a slab of
    thickness 0.02 scale m: volume = sum over levels of the reachable
    fraction times the disc area times the thickness, m^3. Raises
    SolveFailed if the FMU finds no equilibrium at `home`.
    """
    pts = sample_points(per_level, scale=scale)
    cluster.worker_cache().pop("workspace", None)  # a fresh FMU: the result is the task's alone
    _init_worker({**SOLVER, **params}, home)
    reach = np.array([r[0] for lev in range(len(HEIGHTS)) for r in _solve_level(pts[pts[:, 0] == lev])])
    fraction = np.array([reach[pts[:, 0] == lev].mean() for lev in range(len(HEIGHTS))])
    slab = 0.02 * scale * np.pi * (RADII * scale) ** 2
    return {"volume_m3": float(np.sum(fraction * slab)), "reachable_fraction": float(reach.mean()),
            "points": len(pts), "level_fractions": fraction}
