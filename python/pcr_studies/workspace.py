"""Study 4: reachable workspace (ARK 2024 slides, "Reachable workspace evaluation").

The paper's sampling: heights 0.40 .. 0.70 m in 0.02 m steps (16 levels),
250 uniformly random points per level inside a disc of radius
[0.4, 0.4, 0.35 x7, 0.3, 0.3, 0.2 x3, 0.1, 0.05] m, zero orientation, no
load: 4000 points. A point is reachable when the IK converges with every
residual <= 5e-10, every motor angle lies within -20 deg .. 90 deg, and the
equilibrium is stable with the motors held (the FMU's `stable` output,
docs/model.md). Every other point is counted with its reason
(`CLASSES`): converged but unstable, converged but outside the motor
limits, a fold of the solution branch followed from a reachable neighbour
(the FMU's `failure` output 2: out of reach along that branch), or out of
the rods' reach (`failure` 3: a platform joint farther from its crank circle
than a rod spans). "gave_up" counts points the solver could neither reach
nor prove out of reach.

Each level is one Dask task (cluster.client: a LocalCluster of two worker
processes by default, or an existing cluster's scheduler); a worker keeps
its PcrInverse instance between levels, and each level starts from the
FMU state of the home pose. Within a level the points are visited in
nearest-neighbour order, and each solve starts from the FMU state of the
nearest point solved within the motor limits so far, so the continuation
path is short. No point is called unreachable on one solve: every point
that is not reachable, but for a proof that no rod spans it, is solved
again from the other STARTS until one reaches it: a second, different
neighbour; a cold solve from the rigid model's guess; walks in steps of at
most WALK_STEP from the nearest reachable points. points.csv records which
start reached each point (`start`, an index in STARTS). The time per point
is the wall time of its set-state/set-inputs/doStep/get-outputs in the
worker (a reset and initialisation for the cold solve), retries included.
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


_HOME = None  # FMU state at the home pose


def _init_worker(params, home=HOME_POSITION):
    """This process's PcrInverse for `params`, solved at `home` (SolveFailed if it cannot be)."""
    global _FMU, _HOME
    if _FMU is not None:
        _FMU.close()
        _FMU = None
    fmu = PcrFmu("inverse", params, instance_name="workspace")
    fmu.solve({"p": home, "rpy": [0.0, 0.0, 0.0]}, strict=True)
    global _LEAN
    _FMU = fmu
    _LEAN = _Lean(fmu)
    _HOME = _FMU.get_state()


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


#: Classes of a point. Every point that is not reachable has a reason:
#: a fold of the solution branch followed from a reachable neighbour (FMU
#: output failure = 2), out of the rods' reach (failure = 3), converged but
#: outside the motor limits, or converged but unstable; "gave_up" counts the
#: points the solver could neither reach nor prove out of reach (failure = 1
#: or 5), which should stay at zero.
CLASSES = ("reachable", "unstable", "outside_motor_limits", "fold", "out_of_reach", "gave_up")
#: The classes that are the names of the FMU's failure items.
_FAILURE_CLASSES = ("fold", "out_of_reach")


class _Lean:
    """The few variables a workspace point needs, read in three fmpy calls."""

    def __init__(self, fmu: PcrFmu):
        if fmu.fmi3:
            raise ValueError("the workspace study runs the FMI 2.0 PcrInverse")
        refs = {n: list(fmu.info.signal(n).refs) for n in ("p", "q", "residual_norm", "stability_margin",
                                                            "converged", "stable", "failure")}
        self.p = refs["p"]
        self.reals = refs["q"] + refs["residual_norm"] + refs["stability_margin"]
        self.bools = refs["converged"] + refs["stable"]
        self.ints = refs["failure"]


_LEAN: _Lean | None = None


def solve_point(xyz, cold: bool = False) -> tuple:
    """IK of one point in this worker's FMU, from the FMU's current state (with
    `cold`: afresh, from the rigid model's guess, PcrFmu.restart):
    (class, residual, q[6], seconds, stable, stability margin). A cold solve
    that fails leaves the FMU readable only after a set_state, and says no
    reason: "gave_up"."""
    t0 = time.perf_counter()
    slave = _FMU.raw
    try:
        if cold and not _FMU.restart({"p": [float(v) for v in xyz], "rpy": [0.0, 0.0, 0.0]}):
            return "gave_up", np.nan, np.full(6, np.nan), time.perf_counter() - t0, False, np.nan
        if not cold:
            slave.setReal(_LEAN.p, [float(v) for v in xyz])
            _FMU.step()
        reals = slave.getReal(_LEAN.reals)
        converged, stable = slave.getBoolean(_LEAN.bools)
        failure = slave.getInteger(_LEAN.ints)[0]
    except Exception as exc:  # FMI errors do not pickle: report, never hang the pool
        raise RuntimeError(f"workspace point {list(xyz)}: {exc}") from None
    q = np.array(reals[:6])
    residual, margin = reals[6], reals[7]
    if converged and residual <= ACCEPT:
        if not (np.all(q >= Q_MIN) and np.all(q <= Q_MAX)):
            cls = "outside_motor_limits"
        else:
            cls = "reachable" if stable else "unstable"
    else:
        item = _FMU.info.enumeration("failure").get(int(failure), ("", ""))[0]
        cls = item if item in _FAILURE_CLASSES else "gave_up"
    return cls, residual, q, time.perf_counter() - t0, bool(stable), margin


def _warm_from_limits(cls: str) -> bool:
    """Warm starts come from points within the motor limits only: a converged
    solution outside them may lie on another branch (a crank turned over), and
    continuing from it would lose the home branch. An unstable point within the
    limits is on the same branch."""
    return cls in ("reachable", "unstable")


#: The starts a point is solved from, in the order they are tried; the
#: `start` column of points.csv is the index of the one that reached the
#: point (-1: none did).
#:
#: - "neighbour": the FMU state of the nearest point solved within the motor
#:   limits so far (in the level's nearest-neighbour order);
#: - "second_neighbour": that of the nearest such point other than the first,
#:   among all the level's solved points;
#: - "rigid": a cold solve from the rigid model's guess at the point (the FMU
#:   reset and initialised there: closed-form IK of straight rigid legs, each
#:   crank on the branch of the home pose, below its leg), where a warm solve
#:   has ended beyond 90 deg near the rigid model's other branch of a crank;
#: - "walk": walks in steps of at most WALK_STEP from the WALKS nearest
#:   reachable points, each step warm from the last.
STARTS = ("neighbour", "second_neighbour", "rigid", "walk")
#: Largest step of a walk, m.
WALK_STEP = 0.005
#: Walks from this many nearest reachable points.
WALKS = 2
#: Every class but a proof that no rod spans the pose is retried from the
#: other starts before the point is called unreachable: a solve that
#: converged outside the motor limits or unstable may have landed on another
#: branch, a fold holds for the branch followed from one neighbour only.
RETRIED = ("unstable", "outside_motor_limits", "fold", "gave_up")


class _Level:
    """The points of one level solved so far within the motor limits: their
    positions, classes and FMU states (the warm starts of the level), the
    first the level's centre (or the home pose, class "home", where the
    centre is not solved within the limits); room for `capacity` of them."""

    def __init__(self, xyz, state, cls, capacity: int):
        self.xyz = np.empty((capacity, 3))
        self.reachable = np.zeros(capacity, dtype=bool)
        self.states = []
        self._keep(xyz, state, cls)

    def _keep(self, xyz, state, cls):
        n = len(self.states)
        self.xyz[n], self.reachable[n] = xyz, cls == "reachable"
        self.states.append(state)

    def add(self, xyz, cls):
        """Keep the FMU's current state as the solution at `xyz` of class `cls`."""
        self._keep(xyz, _FMU.get_state(), cls)

    def nearest(self, xyz, exclude=(), reachable_only=False, count=1) -> list[int]:
        """Indices of the `count` solved points nearest `xyz` (horizontally: a
        level is one height), not in `exclude`, reachable ones only if asked."""
        n = len(self.states)
        d = np.linalg.norm(self.xyz[:n, :2] - np.asarray(xyz)[:2], axis=1)
        d[list(exclude)] = np.inf
        if reachable_only:
            d[~self.reachable[:n]] = np.inf
        order = np.argsort(d, kind="stable")[:count]
        return [int(i) for i in order if np.isfinite(d[i])]

    def free(self):
        for st in self.states:
            _FMU.free_state(st)


def _walk(level: _Level, i: int, target) -> tuple | None:
    """Solve `target` by a walk from the solved point `i` of `level` in equal
    steps of at most WALK_STEP, each warm from the last; the result of
    solve_point at the target, or None where a step on the way does not
    converge within the motor limits (the walk says nothing about the target)."""
    _FMU.set_state(level.states[i])
    start, target = level.xyz[i], np.asarray(target, float)
    n = max(1, int(np.ceil(np.linalg.norm(target - start) / WALK_STEP)))
    for k in range(1, n + 1):
        r = solve_point(start + (target - start) * (k / n))
        if k == n:
            return r
        if not _warm_from_limits(r[0]):
            return None
    return None


def _retry(level: _Level, xyz, first: int):
    """The other starts of STARTS for the point `xyz`, whose first solve came
    from the solved point `first` of `level`, until one reaches it: (result of
    solve_point, index in STARTS), or the results of those that arrived with no
    reach (a list of results) and None."""
    arrived = []
    second = level.nearest(xyz, exclude=[first])
    if second:
        _FMU.set_state(level.states[second[0]])
        r = solve_point(xyz)
        if r[0] == "reachable":
            return r, STARTS.index("second_neighbour")
        arrived.append(r)
    r = solve_point(xyz, cold=True)
    if r[0] == "reachable":
        return r, STARTS.index("rigid")
    arrived.append(r)
    for i in level.nearest(xyz, reachable_only=True, count=WALKS):
        r = _walk(level, i, xyz)
        if r is not None and r[0] == "reachable":
            return r, STARTS.index("walk")
        if r is not None:
            arrived.append(r)
    return arrived, None


def _solve_level(chunk: np.ndarray):
    """One level: from home straight up/down to the level's centre (a stepping
    stone, not a sample), then the points in their nearest-neighbour order, each
    from the FMU state of its nearest point solved within the motor limits so
    far. Then every point of a class in RETRIED is solved again from the other
    STARTS, in order, until one reaches it (the point then joins the level's
    solved points); its class stays that of the first solve unless a retry
    reaches it, or the first solve gave up and a retry proves a reason.

    Returns one (class, residual, q, seconds, stable, margin, retried, start)
    per point: `start` the index in STARTS of the start that reached the point
    (-1 if none did); seconds include the retries."""
    _FMU.set_state(_HOME)
    centre = np.array([0.0, 0.0, chunk[0, 3]])
    cls = solve_point(centre)[0]
    if not _warm_from_limits(cls):  # out of reach, or another branch: start from home
        _FMU.set_state(_HOME)
        centre, cls = np.asarray(HOME_POSITION, float), "home"
    # every point may join the level's solved points twice: on its first
    # solve (unstable) and on a retry (reachable)
    level = _Level(centre, _FMU.get_state(), cls, capacity=2 * len(chunk) + 1)
    neighbour = np.zeros(len(chunk), dtype=int)
    out = []
    try:
        for k, row in enumerate(chunk):
            t0 = time.perf_counter()
            neighbour[k] = level.nearest(row[1:])[0]
            _FMU.set_state(level.states[neighbour[k]])
            r = solve_point(row[1:])
            if _warm_from_limits(r[0]):
                level.add(row[1:], r[0])
            start = STARTS.index("neighbour") if r[0] == "reachable" else -1
            out.append([*r[:3], time.perf_counter() - t0, *r[4:], False, start])
        for k, row in enumerate(chunk):
            if out[k][0] not in RETRIED:
                continue
            t0 = time.perf_counter()
            r, start = _retry(level, row[1:], neighbour[k])
            if start is not None:
                level.add(row[1:], r[0])
                result = r
            else:
                proofs = [a for a in r if a[0] != "gave_up"]
                result = proofs[0] if out[k][0] == "gave_up" and proofs else out[k]
                start = -1
            out[k] = [*result[:3], out[k][3] + time.perf_counter() - t0, *result[4:6], True, start]
    finally:
        level.free()
    return out


def solve_levels(levels, per_level: int = 250, params: dict | None = None):
    """The points of `levels` of the paper's sampling with `per_level` points per
    level, solved in this process as run() solves each level: the rows (level, x,
    y, z) and one (class, residual, q, seconds, stable, margin, retried, start)
    per row (_solve_level)."""
    pts = sample_points(per_level)
    cluster.worker_cache().pop("workspace", None)  # a fresh FMU
    _init_worker({**SOLVER, **(params or {})})
    chunks = [pts[pts[:, 0] == lev] for lev in levels]
    return np.vstack(chunks), [r for chunk in chunks for r in _solve_level(chunk)]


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
    t_start = time.perf_counter()
    with cluster.client(scheduler, processes) as client:
        # Every worker (one thread each) instantiates its FMU and solves the
        # home pose first, so that the wall time below is the solving alone.
        client.gather([client.submit(_on_worker, SOLVER, workers=[w], pure=False)
                       for w in client.scheduler_info()["workers"]])
        started = time.perf_counter() - t_start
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
    cls = np.array([r[0] for r in flat])
    reach = cls == "reachable"
    resid = np.array([r[1] for r in flat])
    q = np.array([r[2] for r in flat])
    dt = np.array([r[3] for r in flat])
    stable = np.array([r[4] for r in flat])
    margin = np.array([r[5] for r in flat])
    retried = np.array([r[6] for r in flat])
    start = np.array([r[7] for r in flat])
    classes = {c: int((cls == c).sum()) for c in CLASSES}
    code = np.array([CLASSES.index(c) for c in cls])

    header = ["level", "x", "y", "z", "reachable", "class", "residual_norm"] + \
             [f"q{i}" for i in range(1, 7)] + ["seconds", "stable", "stability_margin", "retried", "start"]
    out.csv("points", header, np.column_stack([pts, reach, code, resid, q, dt, stable, margin, retried, start]))
    per_level_rows = []
    for lev, (z, r) in enumerate(zip(HEIGHTS, RADII)):
        sel = pts[:, 0] == lev
        per_level_rows.append([lev, z, r, int(sel.sum()), int(reach[sel].sum()), reach[sel].mean()])
    out.csv("levels", ["level", "z", "disc_radius", "points", "reachable", "fraction"], per_level_rows)

    _figures(out, pts, cls, q)
    summary = {
        "fast": fast,
        "points": len(pts),
        "points_per_level": per_level,
        "reachable": classes["reachable"],
        "reachable_fraction": reach.mean(),
        "classes": classes,
        "class_codes": {c: i for i, c in enumerate(CLASSES)},
        "unreachable_reasons": {c: classes[c] for c in CLASSES if c != "reachable"},
        "starts": list(STARTS),
        "retried": int(retried.sum()),
        "reached_on_retry": int((retried & reach).sum()),
        "reached_from": {name: int((start == i).sum()) for i, name in enumerate(STARTS)},
        "time_per_point_mean_s": dt.mean(),
        "time_per_point_std_s": dt.std(),
        "time_per_point_median_s": float(np.median(dt)),
        "time_per_point_max_s": dt.max(),
        "time_per_reachable_point_mean_s": dt[reach].mean() if reach.any() else None,
        "time_per_unreachable_point_mean_s": dt[~reach].mean() if (~reach).any() else None,
        "wall_time_s": wall,
        "cluster_start_s": started,
        "processes": processes,
        "paper": PAPER_TIME,
        "speedup_vs_paper_scripts": PAPER_TIME["scripts_s_per_point"][0] / dt.mean(),
        "home_reachable": probes["home"],
        "far_point": FAR_POINT,
        "far_point_reachable": probes["far"],
        "far_point_class": probes["far_class"],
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
    return {"home": home == "reachable", "far": far == "reachable", "far_class": far}


#: Colours of the classes in the figures.
_COLOURS = {"reachable": "C2", "unstable": "C3", "outside_motor_limits": "C1", "fold": "0.72",
            "out_of_reach": "0.88", "gave_up": "k"}


def _figures(out: StudyOutput, pts, cls, q):
    reach = cls == "reachable"
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    sc = ax.scatter(pts[reach, 1], pts[reach, 2], pts[reach, 3], c=pts[reach, 3], s=4, cmap="viridis")
    for c in CLASSES[1:]:
        sel = cls == c
        ax.scatter(pts[sel, 1], pts[sel, 2], pts[sel, 3], color=_COLOURS[c], s=1 if c in ("fold", "out_of_reach") else 3,
                   alpha=0.3 if c in ("fold", "out_of_reach") else 1.0, label=f"{c} ({sel.sum()})")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(f"reachable workspace: {reach.sum()} of {len(pts)} points")
    ax.legend(fontsize=7, markerscale=3, loc="upper left")
    fig.colorbar(sc, ax=ax, shrink=0.6, label="z [m]")
    out.figure("workspace_3d", fig)

    fig, axes = plt.subplots(4, 4, figsize=(11, 11), sharex=True, sharey=True)
    for lev, ax in enumerate(axes.flat):
        sel = pts[:, 0] == lev
        for c in reversed(CLASSES):
            pick = sel & (cls == c)
            ax.scatter(pts[pick, 1], pts[pick, 2], s=3, color=_COLOURS[c])
        ax.add_patch(plt.Circle((0, 0), RADII[lev], fill=False, color="0.4", lw=0.6))
        ax.set_title(f"z = {HEIGHTS[lev]:.2f} m: {(sel & reach).sum()}/{sel.sum()}", fontsize=8)
        ax.set_aspect("equal")
    fig.suptitle("slices: reachable (green), unstable (red), outside the motor limits (orange), fold of the "
                 "branch (grey), out of the rods' reach (light grey), solver gave up (black)", fontsize=9)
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
    reach = np.array([r[0] == "reachable" for lev in range(len(HEIGHTS)) for r in _solve_level(pts[pts[:, 0] == lev])])
    fraction = np.array([reach[pts[:, 0] == lev].mean() for lev in range(len(HEIGHTS))])
    slab = 0.02 * scale * np.pi * (RADII * scale) ** 2
    return {"volume_m3": float(np.sum(fraction * slab)), "reachable_fraction": float(reach.mean()),
            "points": len(pts), "level_fractions": fraction}
