"""Study 2: axial stiffness and the load limit; the 6x6 Cartesian stiffness at home.

Paper (ARK 2024 slides, "Stiffness analysis at the end-effector"): increasing
compressive force along z at a fixed pose; k_z about 990 N/m over 10-300 N
and a limit near 267 N.

Here: the motor angles of the home pose (PcrInverse, no load) are held
fixed and PcrForward is loaded with F_z = 0, -dF, -2 dF, ... (continuation in
the load: each FMU solve warm-starts from the previous load). A step that
finds no equilibrium is halved until it is below the resolution: the end
of the equilibrium branch (a fold). Along the branch the tangent Cartesian
stiffness K (from the FMU's directional derivatives) is checked: the load
where it stops being positive definite is the buckling (stability) limit;
beyond it the symmetric branch goes on, but unstable.

k_z is reported three ways: the tangent k_z = 1 / (dz/dF_z) at zero load
from the directional derivative, the slope of a straight-line fit of F_z
against z over the paper's range 10-300 N (capped at the limit), and the
secant -F_z / dz per load (in the CSV).

The 6x6 Cartesian stiffness at home is K = C^-1 with C = d(p, rpy)/d(F, M)
from fmi2GetDirectionalDerivative, compared with central finite
differences of PcrForward solves.
"""

from __future__ import annotations

import time

import matplotlib.pyplot as plt
import numpy as np
from tqdm import tqdm

from . import draw
from .fmu import PcrFmu, names
from .geometry import HOME_POSITION, Layout
from .output import SHOW_PROGRESS, StudyOutput

PAPER_KZ = 990.0  # N/m, over 10-300 N
PAPER_LIMIT = 267.0  # N
_ARRAYS = ("force", "z", "dz_dfz", "min_eig", "stable", "stability_margin")
POSE_OUT = names("p", 3) + names("rpy", 3)
WRENCH_IN = names("F", 3) + names("M", 3)


def compliance(fk: PcrFmu) -> np.ndarray:
    """C = d(p, rpy)/d(F, M) at the current solution (m/N, m/(N m), rad/N, rad/(N m))."""
    return fk.directional_jacobian(POSE_OUT, WRENCH_IN)


def compliance_fd(fk: PcrFmu, wrench0: np.ndarray, h_force=0.05, h_moment=0.005) -> np.ndarray:
    """Central finite differences of PcrForward solves for the same C (state restored after)."""
    state = fk.get_state()
    cols = []
    for j in range(6):
        h = h_force if j < 3 else h_moment
        plus, minus = wrench0.copy(), wrench0.copy()
        plus[j] += h
        minus[j] -= h
        yp = _pose(fk.solve({"F": plus[:3], "M": plus[3:]}, strict=True))
        ym = _pose(fk.solve({"F": minus[:3], "M": minus[3:]}, strict=True))
        cols.append((yp - ym) / (2.0 * h))
    fk.set_state(state)
    fk.free_state(state)
    return np.array(cols).T


def _pose(out: dict) -> np.ndarray:
    return np.concatenate([out["p"], out["rpy"]])


def stable(c: np.ndarray) -> tuple[bool, float]:
    """Is the tangent stiffness K = C^-1 positive definite? Returns (stable, min eigenvalue of K's symmetric part)."""
    k = np.linalg.inv(c)
    ev = np.linalg.eigvalsh(0.5 * (k + k.T))
    return bool(ev.min() > 0.0), float(ev.min())


def settings(fast: bool) -> tuple[float, float, float]:
    """Load step, resolution of the branch's end and load cap (N) of the full study or its fast mode."""
    return (20.0, 20.0, 100.0) if fast else (2.0, 0.05, 1000.0)


def load_sweep(q_home, params: dict, step: float, resolution: float, cap: float, progress: bool):
    """Continuation in F_z from 0 to -cap along the equilibrium branch of the home pose.

    Every accepted load is kept with its outputs, its compliance C and the
    smallest eigenvalue of the symmetric part of K = C^-1 (its sign is
    independent of the mixed units, Sylvester's law of inertia). A load with
    no equilibrium halves the step until it is below `resolution`: the
    branch's end (a fold). Returns (rows, why it stopped, solve times).
    """
    fk = PcrFmu("forward", params)
    out = fk.solve({"q": q_home, "F": [0.0, 0.0, 0.0], "M": [0.0, 0.0, 0.0]}, strict=True)
    c = compliance(fk)
    rows = [(0.0, out, c, stable(c)[1])]
    load, stop, times = 0.0, f"load cap {cap:.0f} N reached", []
    state = fk.get_state()
    bar = tqdm(total=cap, desc="load sweep [N]", disable=not progress, leave=False,
               bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} N")
    while load < cap - 1e-12:
        trial = min(load + step, cap)
        t0 = time.perf_counter()
        out = fk.solve({"F": [0.0, 0.0, -trial]})
        times.append(time.perf_counter() - t0)
        if out["converged"]:
            c = compliance(fk)
            rows.append((trial, out, c, stable(c)[1]))
            bar.update(trial - load)
            load = trial
            fk.free_state(state)
            state = fk.get_state()
            continue
        fk.set_state(state)  # back to the last equilibrium
        stop = f"no equilibrium found beyond {load:.2f} N (the FMU's continuation failed)"
        if step <= resolution:
            break
        step = max(step / 2.0, resolution)
    bar.close()
    fk.free_state(state)
    fk.close()
    return rows, stop, np.array(times)


def stability_crossing(q_home, params: dict, lo: float, hi: float, tol: float = 0.01,
                       eigenvalue: bool = False) -> float:
    """The load (N) where the FMU's `stable` output turns false, by bisection between a stable
    load `lo` and an unstable one `hi` (compressive magnitudes), walking from zero load to `lo`
    first so that the symmetric branch is followed. With `eigenvalue`, the load where the
    smallest eigenvalue of the symmetric part of K = C^-1 (C from the directional derivatives)
    crosses zero instead: the independent check of the stability output."""
    with PcrFmu("forward", params) as fk:
        fk.solve({"q": q_home, "F": [0.0, 0.0, 0.0], "M": [0.0, 0.0, 0.0]}, strict=True)
        for f in np.linspace(0.0, lo, int(np.ceil(lo / 5.0)) + 1)[1:]:
            fk.solve({"F": [0.0, 0.0, -f]}, strict=True)
        state = fk.get_state()
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            fk.set_state(state)
            out = fk.solve({"F": [0.0, 0.0, -mid]}, strict=True)
            if (stable(compliance(fk))[0] if eigenvalue else out["stable"]):
                lo = mid
                fk.free_state(state)
                state = fk.get_state()
            else:
                hi = mid
        fk.free_state(state)
    return 0.5 * (lo + hi)


def fit_kz(force: np.ndarray, z: np.ndarray, lo: float, hi: float) -> float:
    """Slope -dF/dz of a straight-line fit over loads lo..hi N (NaN if fewer than 2 points)."""
    sel = (force >= lo - 1e-9) & (force <= hi + 1e-9)
    if sel.sum() < 2:
        return float("nan")
    # force is the compressive magnitude: it grows as z drops, k_z = -d(force)/dz
    return float(-np.polyfit(z[sel], force[sel], 1)[0])


def analyse(rows, stop: str) -> dict:
    force = np.array([r[0] for r in rows])  # compressive load magnitude, N
    z = np.array([r[1]["p"][2] for r in rows])
    cz = np.array([r[2][2, 2] for r in rows])  # dz/dF_z, m/N
    mineig = np.array([r[3] for r in rows])
    end = force.max()
    ks = [np.linalg.inv(r[2]) for r in rows]
    asym = max(np.abs(k - k.T).max() / np.abs(k).max() for k in ks)
    # stability limit: the first sign change of min eig(K_sym), interpolated
    # linearly. It is only meaningful for a symmetric (conservative) K: with
    # legacy_bcs the base moment (0, 0, mz) is not a conservative condition.
    bad = np.flatnonzero(mineig <= 0.0)
    note = None
    if asym > 1e-6:
        bad, note = [], f"K is not symmetric (relative asymmetry {asym:.2g}): no stability limit computed"
    if len(bad) and bad[0] > 0:
        k = bad[0]
        f0, f1, e0, e1 = force[k - 1], force[k], mineig[k - 1], mineig[k]
        buckling = float(f0 + (f1 - f0) * e0 / (e0 - e1))
    else:
        buckling = None
    kz_b = None if buckling is None else float(1.0 / np.interp(buckling, force, cz))
    stable_flag = np.array([r[1].get("stable", True) for r in rows])
    margin = np.array([r[1].get("stability_margin", np.nan) for r in rows])
    first_unstable = np.flatnonzero(~stable_flag)
    return {
        "stable": stable_flag, "stability_margin": margin,
        "first_unstable_load_on_sweep_N": float(force[first_unstable[0]]) if len(first_unstable) else None,
        "force": force, "z": z, "dz_dfz": cz, "min_eig": mineig,
        "kz_tangent_at_zero_N_per_m": 1.0 / cz[0],
        "kz_fit_10_300_N_per_m": fit_kz(force, z, 10.0, min(300.0, end)),
        "kz_fit_range_N": [10.0, min(300.0, end)],
        "buckling_load_N": buckling,
        "kz_tangent_at_buckling_N_per_m": kz_b,
        "z_drop_at_buckling_m": None if buckling is None else float(z[0] - np.interp(buckling, force, z)),
        "branch_end_load_N": end,
        "kz_tangent_at_branch_end_N_per_m": 1.0 / cz[-1],
        "z_drop_at_branch_end_m": z[0] - z[-1],
        "stopped_because": stop,
        "K_max_rel_asymmetry_on_branch": asym,
        "stability_note": note,
    }


def run(out_dir, fast: bool = False) -> dict:
    """Run the stiffness study; return the summary (also in summary.json)."""
    out = StudyOutput(out_dir, "stiffness")
    step, resolution, cap = settings(fast)
    with PcrFmu("inverse") as ik:
        q_home = ik.solve({"p": HOME_POSITION, "rpy": [0, 0, 0]}, strict=True)["q"]

    t0 = time.perf_counter()
    rows, stop, times = load_sweep(q_home, {}, step, resolution, cap, SHOW_PROGRESS)
    t_sweep = time.perf_counter() - t0
    res = analyse(rows, stop)
    # the same limit from the FMU's own stability output, by bisection
    k = res["first_unstable_load_on_sweep_N"]
    if k is not None and k > 0:
        prev = float(res["force"][np.flatnonzero(res["force"] < k)[-1]])
        res["buckling_load_from_stable_output_N"] = stability_crossing(q_home, {}, prev, k)
    if res["buckling_load_N"] is not None:
        # the eigenvalue crossing, refined by bisection between its sweep bracket
        bad = int(np.flatnonzero(res["min_eig"] <= 0.0)[0])
        res["buckling_load_interpolated_N"] = res["buckling_load_N"]
        res["buckling_load_N"] = stability_crossing(q_home, {}, float(res["force"][bad - 1]),
                                                    float(res["force"][bad]), eigenvalue=True)
        if res.get("buckling_load_from_stable_output_N") is not None:
            res["buckling_load_difference_N"] = abs(res["buckling_load_from_stable_output_N"]
                                                    - res["buckling_load_N"])
    legacy = None
    if not fast:
        rows_l, stop_l, _ = load_sweep(q_home, {"legacy_bcs": True}, step, resolution, cap, SHOW_PROGRESS)
        legacy = analyse(rows_l, stop_l)

    # 6x6 Cartesian stiffness at home, directional derivatives vs finite differences
    with PcrFmu("forward") as fk:
        fk.solve({"q": q_home, "F": [0, 0, 0], "M": [0, 0, 0]}, strict=True)
        c_dd = compliance(fk)
        c_fd = compliance_fd(fk, np.zeros(6))
    k_dd, k_fd = np.linalg.inv(c_dd), np.linalg.inv(c_fd)
    rel_c = np.abs(c_dd - c_fd).max() / np.abs(c_dd).max()
    rel_k = np.abs(k_dd - k_fd).max() / np.abs(k_dd).max()
    asym = np.abs(k_dd - k_dd.T).max() / np.abs(k_dd).max()

    # CSV
    header = ["load_N", "F_z_N", "z_m", "dz_m", "kz_secant_N_per_m", "kz_tangent_N_per_m",
              "min_eig_K_sym", "stable", "stability_margin_N_per_m", "stable_output"] + \
        [f"tau{i}_Nm" for i in range(1, 7)]
    table = []
    for (f, o, c, e) in rows:
        dz = res["z"][0] - o["p"][2]
        table.append([f, -f, o["p"][2], dz, f / dz if dz > 0 else np.nan, 1.0 / c[2, 2], e, e > 0,
                      o.get("stability_margin", np.nan), o.get("stable", True), *o["tau"]])
    out.csv("load_sweep", header, table)
    labels = ["x", "y", "z", "roll", "pitch", "yaw"]
    out.csv("stiffness_6x6_directional", ["row"] + labels, [[lab, *r] for lab, r in zip(labels, k_dd)])
    out.csv("stiffness_6x6_finite_diff", ["row"] + labels, [[lab, *r] for lab, r in zip(labels, k_fd)])

    # figures
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    st = (res["min_eig"] > 0) if res["buckling_load_N"] else np.ones(len(res["force"]), bool)
    ax[0].plot(res["force"][st], res["z"][st] * 1e3, "C0.-", ms=3, label="pcr-fmu, stable")
    ax[0].plot(res["force"][~st], res["z"][~st] * 1e3, "C0.", ms=2, alpha=0.4,
               label="same branch, unstable (K not positive definite)")
    if res["buckling_load_N"]:
        ax[0].axvline(res["buckling_load_N"], color="C3", ls="--", lw=1,
                      label=f"buckling {res['buckling_load_N']:.0f} N")
    if legacy:
        ax[0].plot(legacy["force"], legacy["z"] * 1e3, "C1--", lw=1, label="legacy_bcs (authors' scripts)")
    ax[0].axvline(PAPER_LIMIT, color="0.5", ls=":", label=f"paper's limit {PAPER_LIMIT:.0f} N")
    ax[0].set_xlabel("compressive load -F_z [N]")
    ax[0].set_ylabel("platform z [mm]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("home motor angles held fixed")
    ksec = np.array([r[4] for r in table])
    ax[1].plot(res["force"], 1.0 / res["dz_dfz"], "C0-", label="tangent k_z (directional derivative)")
    ax[1].plot(res["force"][1:], ksec[1:], "C2--", label="secant k_z = -F_z / dz")
    ax[1].axhline(PAPER_KZ, color="0.5", ls=":", label=f"paper {PAPER_KZ:.0f} N/m")
    ax[1].set_xlabel("compressive load -F_z [N]")
    ax[1].set_ylabel("k_z [N/m]")
    ax[1].set_ylim(bottom=0)
    ax[1].legend(fontsize=8)
    out.figure("kz", fig)

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(res["force"], res["stability_margin"], "C0.-", ms=3, label="stability_margin (FMU output)")
    ax.axhline(0.0, color="0.4", lw=0.8)
    if res.get("buckling_load_from_stable_output_N"):
        ax.axvline(res["buckling_load_from_stable_output_N"], color="C3", ls="--", lw=1,
                   label=f"stable -> unstable at {res['buckling_load_from_stable_output_N']:.2f} N")
    ax.set_xlabel("compressive load -F_z [N]")
    ax.set_ylabel("stability margin [N/m]")
    ax.set_title("home motor angles held: margin along the symmetric branch")
    ax.legend(fontsize=8)
    out.figure("stability_margin", fig)

    layout = Layout()
    picks = np.unique(np.linspace(0, len(rows) - 1, 4 if not fast else 2).astype(int))
    fig = plt.figure(figsize=(7, 6.5))
    ax3 = fig.add_subplot(projection="3d")
    pts = [layout.motors]
    for n, k in enumerate(picks):
        f, o, _, _ = rows[k]
        lines = draw.robot_lines(layout, {**o, "q": q_home}, o["p"], o["rpy"], "forward", q_home,
                                 force=(0, 0, -f))
        draw.draw_robot(ax3, lines, color=plt.cm.viridis(n / max(1, len(picks) - 1)), base=(n == 0),
                        label=f"{f:.0f} N")
        pts.append(lines["rods"].reshape(-1, 3))
    draw.equal_axes(ax3, np.vstack(pts))
    ax3.legend(fontsize=8)
    ax3.set_title("deformed robot under compressive load")
    out.figure("deformed", fig)

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for a, k, title in ((ax[0], k_dd, "directional derivatives"), (ax[1], (k_dd - k_fd), "minus finite differences")):
        lim = np.abs(k).max()
        im = a.imshow(k, cmap="RdBu_r", vmin=-lim, vmax=lim)
        a.set_xticks(range(6), labels)
        a.set_yticks(range(6), labels)
        a.set_title(f"K at home: {title}", fontsize=9)
        fig.colorbar(im, ax=a, shrink=0.8)
    out.figure("stiffness_6x6", fig)

    summary = {
        "fast": fast,
        "q_home_rad": q_home,
        "corrected_bcs": {k: v for k, v in res.items() if k not in _ARRAYS},
        "legacy_bcs": None if legacy is None else {k: v for k, v in legacy.items() if k not in _ARRAYS},
        "paper": {"kz_N_per_m": PAPER_KZ, "kz_range_N": [10, 300], "limit_N": PAPER_LIMIT},
        "sweep_points": len(rows),
        "sweep_time_s": t_sweep,
        "time_per_fk_solve_s": float(np.mean(times)) if len(times) else None,
        "K_home_directional": k_dd,
        "K_home_finite_diff": k_fd,
        "K_rel_diff_dd_vs_fd": rel_k,
        "C_rel_diff_dd_vs_fd": rel_c,
        "K_rel_asymmetry": asym,
        "K_home_diag": np.diag(k_dd),
    }
    out.summary(summary)
    print(out.report())
    return summary
