"""Design-space exploration: every figure of the paper's studies for many robots, on Dask.

Usage (scripts/run_design.sh is a thin wrapper):
  python -m pcr_studies.design [--fast] [--designs N] [--csv FILE] [--workers N]
                               [--scheduler ADDRESS] [--out DIR] [--no-figures]

Each design (design_space: a Latin hypercube over r, kappa, L, t, b, l1
around PACOMA, or the rows of --csv; PACOMA itself is added as the
reference) is one Dask task that runs, through the FMUs with fmpy and with
the studies' own code, at the design's scale (design_space.scale_of):

* workspace.volume: the paper's 16-level sampling; reachable = converged,
  within the motor limits and stable (when the FMU has the `stable` output);
* the home 6 x 6 stiffness K with the motors held: its eigenvalues, the
  rotations scaled by the platform radius t / sqrt(3) (N/m, as the FMU's
  stability_margin);
* stiffness.load_sweep: the buckling load under compression at home with the
  motors held, and the load where the equilibrium branch ends;
* rotation.yaw_range: the stable yaw range at home;
* trajectories.follow: the peak motor torque and the smallest stability
  margin along the helix with the 0.5 kg platform (4.9 N).

A design whose parameters the FMU refuses, or whose home pose has no
equilibrium, gets a row with the reason; a metric whose FMU run fails is
NaN and its error is in the row's reason (status 'failed'); a helix the
robot cannot follow under the load is a result (helix_followed < 1, noted
in the reason), as an unreachable workspace point is. Rows go to DIR/designs.parquet
and DIR/designs.csv as they arrive; a re-run with the same DIR skips the
designs already there (same parameters, same mode). Figures: DIR/pareto.png
and DIR/sensitivity.png (design_plots).
"""

from __future__ import annotations

import argparse
import os
import socket
import sys
import time
from pathlib import Path

import numpy as np

from . import cluster, design_space, rotation, stiffness, trajectories, workspace
from .fmu import InitFailed, PcrFmu, SolveFailed, names
from .design_table import STATUSES, ResultTable, blank_row
from .geometry import default_params, within_limits
from .output import SHOW_PROGRESS
from .paths import ROOT

#: Load cap of the fast buckling sweep, N: the stiffness study's fast mode stops at 100 N,
#: below many designs' buckling load; its 20 N steps are kept, so PACOMA's is the same.
FAST_LOAD_CAP = 300.0


def settings(fast: bool) -> dict:
    """Sampling of each study: the single-robot studies' own settings (fast or full), but
    the fast buckling sweep goes on to FAST_LOAD_CAP."""
    samples, lead_in, _ = trajectories.settings(fast)
    step, resolution, cap = stiffness.settings(fast)
    return {"per_level": 12 if fast else 250,  # workspace.run's
            "stiffness": (step, resolution, max(cap, FAST_LOAD_CAP) if fast else cap),
            "rotation": rotation.settings(fast), "helix": (samples, lead_in)}


def scaled_eigenvalues(k: np.ndarray, t: float) -> np.ndarray:
    """Eigenvalues (ascending, N/m) of sym(K) with the rotations scaled by the platform radius
    t / sqrt(3): diag(1, 1, 1, 1/rho, 1/rho, 1/rho) K diag(...), as the FMU's stability_margin."""
    s = np.diag([1.0, 1.0, 1.0] + [np.sqrt(3.0) / t] * 3)
    ks = s @ np.asarray(k, dtype=float) @ s
    return np.linalg.eigvalsh(0.5 * (ks + ks.T))


def home_stiffness(params: dict, q_home) -> tuple[np.ndarray, str]:
    """The 6 x 6 K at home with the motors held: the FMU's K output, else C^-1 from its
    directional derivatives (rpy = rotation vector at zero rotation). Returns (K, source)."""
    with PcrFmu("forward", params) as fk:
        out = fk.solve({"q": q_home, "F": [0, 0, 0], "M": [0, 0, 0]}, strict=True)
        if "K" in out:
            return np.asarray(out["K"]), "fmu"
        return np.linalg.inv(stiffness.compliance(fk)), "eig(C^-1)"


def _empty_row(design: dict, fast: bool) -> dict:
    row = blank_row()
    row.update({"design": design["design"], "key": design_space.design_key(design, fast),
                "mode": "fast" if fast else "full", "status": "ok"})
    full = {**default_params(), **design_space.robot_params(design)}
    row.update({k: float(full[k]) for k in design_space.VARIED})
    return row


def evaluate(design: dict, fast: bool) -> dict:
    """All metrics of one design (a Dask task): the row of the result table."""
    t0, c0 = time.perf_counter(), time.process_time()
    row = _empty_row(design, fast)
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    try:
        _evaluate(design, fast, row)
    finally:
        row["seconds"] = time.perf_counter() - t0
        row["cpu_seconds"] = time.process_time() - c0
    return row


def _evaluate(design: dict, fast: bool, row: dict) -> None:
    params = design_space.robot_params(design)
    cfg = settings(fast)
    why = design_space.check_bounds(params)
    if why is not None:
        row.update(status="refused", reason=why)
        return
    scale = design_space.scale_of(params)
    home = design_space.home_of(params)
    row.update(scale=scale, home_z_m=float(home[2]))
    try:  # the home pose as the start inputs: the FMU solves it while initialising
        start = {**params, **dict(zip(names("p", 3), map(float, home)))}
        with PcrFmu("inverse", start) as ik:
            out = ik.solve({"p": home, "rpy": [0, 0, 0], "F": [0, 0, 0], "M": [0, 0, 0]})
    except InitFailed as exc:
        # the FMU says which: a parameter out of its range, or no equilibrium (a failed solve)
        refused = "parameter `" in str(exc)
        row.update(status="refused" if refused else "unreachable",
                   reason=str(exc) if refused else f"no equilibrium at the home pose: {exc}")
        return
    if not out["converged"]:
        row.update(status="unreachable", reason=f"no equilibrium at the home pose {home.round(4).tolist()} m "
                                                f"(residual {out['residual_norm']:.3g})")
        return
    if not within_limits(out["q"]):
        row.update(status="unreachable", reason="the home pose is outside the motor limits "
                                                f"(q1 = {np.rad2deg(out['q']).round(1).tolist()} deg)")
        return
    q_home = out["q"]
    errors, notes = [], []  # failed FMU runs; results worth a word

    def metric(name, fn):
        try:
            fn()
        except Exception as exc:  # noqa: BLE001 - any failure of an FMU run goes into the row
            errors.append(f"{name}: {type(exc).__name__}: {exc}")

    def ws():
        v = workspace.volume(params, cfg["per_level"], scale, home)
        row.update(workspace_volume_m3=v["volume_m3"], workspace_reachable_fraction=v["reachable_fraction"],
                   workspace_points=v["points"])

    def stiff():
        k, source = home_stiffness(params, q_home)
        ev = scaled_eigenvalues(k, {**default_params(), **params}["t"])
        row.update({f"k_eig{i + 1}_N_per_m": float(e) for i, e in enumerate(ev)})
        row.update(k_z_N_per_m=float(k[2, 2]), stability_from=source)

    def buckling():
        step, resolution, cap = cfg["stiffness"]
        rows, stop, _ = stiffness.load_sweep(q_home, params, step, resolution, cap, False)
        res = stiffness.analyse(rows, stop)
        # as stiffness.run: the FMU's `stable` output, bisected between the sweep's loads around it
        k, b = res["first_unstable_load_on_sweep_N"], float("nan")
        if k is not None and k > 0:
            prev = float(res["force"][np.flatnonzero(res["force"] < k)[-1]])
            b = stiffness.stability_crossing(q_home, params, prev, k)
        row.update(buckling_load_N=b, branch_end_load_N=res["branch_end_load_N"])

    def yaw():
        step, bisections = cfg["rotation"]
        home_out, pos, neg, (lo, _), (hi, _), _ = rotation.yaw_range(step, bisections, params, home)
        # as rotation.run: the stable range ends where the FMU's stability_margin crosses zero
        samples = neg + [(0.0, home_out)] + pos
        yaws = np.array([s[0] for s in samples])
        margin = np.array([s[1]["stability_margin"] for s in samples])
        st_lo, st_hi = rotation.stability_limit(yaws, margin, -1), rotation.stability_limit(yaws, margin, +1)
        lo = lo if st_lo is None else st_lo
        hi = hi if st_hi is None else st_hi
        row.update(yaw_min_deg=np.rad2deg(lo), yaw_max_deg=np.rad2deg(hi), yaw_range_deg=np.rad2deg(hi - lo))

    def helix():
        samples, lead_in = cfg["helix"]
        try:
            res = trajectories.follow("helix", samples, lead_in, params, scale, home, round_trip=False)
        except SolveFailed as exc:
            if exc.samples_solved is None:
                raise
            # a result, as an unreachable workspace point is: the robot cannot follow the path
            # (no equilibrium on the way); it is not an FMU failure
            done = max(0, exc.samples_solved - lead_in)
            row["helix_followed"] = done / samples
            why = exc.why or "no equilibrium"
            why = f"{getattr(exc, 'fmu', 'the FMU')}: {why}"
            notes.append(f"helix: no equilibrium after {done} of {samples} samples "
                         f"({exc.samples_solved} of {samples + lead_in} with the lead-in from home; {why})")
            return
        sl = res["slice"]
        if not (np.all(res["ik"]["converged"][sl]) and np.all(res["fk_load"]["converged"][sl])):
            raise SolveFailed("the helix did not converge at every sample")
        row["helix_followed"] = 1.0
        row["helix_tau_peak_Nm"] = float(np.abs(res["tau_load"]).max())
        row["helix_margin_min_N_per_m"] = float(res["margin_load"].min())

    for name, fn in (("workspace", ws), ("stiffness", stiff), ("buckling", buckling), ("yaw", yaw),
                     ("helix", helix)):
        metric(name, fn)
    row["status"] = "failed" if errors else "ok"
    row["reason"] = "; ".join(errors + notes)


def lost_row(design: dict, fast: bool, exc: BaseException) -> dict:
    """The row of a task Dask gave up on (e.g. KilledWorker): status 'lost', retried on a re-run."""
    row = _empty_row(design, fast)
    row.update(status="lost", reason=f"task lost: {type(exc).__name__}: {exc}")
    return row


def sweep(designs: list[dict], out_dir: Path, fast: bool, workers: int | None = None,
          scheduler: str | None = None, retries: int = 3, figures: bool = True,
          on_result=None) -> dict:
    """Evaluate the designs not yet in out_dir's table on Dask; write rows as they arrive.

    on_result(client, row), if given, is called after each new row is written
    (the tests use it to kill a worker in the middle of a sweep). Returns
    {'evaluated': n, 'skipped': n, 'wall_s': s (first submit to last row, without the
    cluster's start), 'workers': n, 'table': ResultTable}.
    """
    from dask.distributed import as_completed
    from tqdm import tqdm

    table = ResultTable(Path(out_dir))
    done = table.keys(exclude_status=("lost",))
    todo = [d for d in designs if design_space.design_key(d, fast) not in done]
    wall, n_workers = 0.0, 0
    if todo:
        with cluster.client(scheduler, workers) as client:
            n_workers = len(client.scheduler_info()["workers"])
            t0 = time.perf_counter()
            futures = {client.submit(evaluate, d, fast, pure=False, retries=retries,
                                     key=f"design-{d['design']}-{design_space.design_key(d, fast)}"): d
                       for d in todo}
            bar = tqdm(total=len(todo), desc="designs", unit="design", disable=not SHOW_PROGRESS)
            for fut in as_completed(futures):
                try:
                    row = fut.result()
                except Exception as exc:  # noqa: BLE001 - Dask gave up (KilledWorker, retries spent)
                    row = lost_row(futures[fut], fast, exc)
                table.add(row)
                bar.update()
                if on_result is not None:
                    on_result(client, row)
            bar.close()
            wall = time.perf_counter() - t0
    if figures and len(table):
        from . import design_plots

        design_plots.draw(table.frame(), Path(out_dir))
    return {"evaluated": len(todo), "skipped": len(designs) - len(todo), "wall_s": wall,
            "workers": n_workers, "table": table}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fast", action="store_true", help="the studies' fast sampling (test mode)")
    ap.add_argument("--designs", type=int, default=64, help="Latin-hypercube designs (default 64)")
    ap.add_argument("--csv", type=Path, help="read the designs from this CSV instead")
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (tcp://host:8786)")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "design", help="output folder")
    ap.add_argument("--no-figures", action="store_true", help="only the table")
    args = ap.parse_args(argv)
    designs = design_space.read_csv(args.csv) if args.csv else \
        [design_space.pacoma(), *design_space.latin_hypercube(args.designs)]
    res = sweep(designs, args.out, args.fast, args.workers, args.scheduler, figures=not args.no_figures)
    frame = res["table"].frame()
    counts = {s: int((frame["status"] == s).sum()) for s in STATUSES if (frame["status"] == s).any()}
    mine = np.isin(frame["key"], [design_space.design_key(d, args.fast) for d in designs])
    per = float(frame["seconds"][mine].mean()) if mine.any() else float("nan")
    print(f"[design] {res['evaluated']} designs evaluated, {res['skipped']} already done, "
          f"in {res['wall_s']:.1f} s on {res['workers']} workers; "
          f"{per:.1f} s per design in a worker; rows by status {counts}; table in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
