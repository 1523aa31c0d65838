"""Study 1: trajectory following (ARK 2024 slides, "Trajectory following" / "under constant load").

The paper's circle (R = 0.25 m at z = 0.4 m) and helix (R = 0.25 m, z rising
from 0.4 to 0.55 m over one turn), 500 samples each, zero orientation, as
reference_paths.json defines them.

1. PcrInverse without load gives the motor angles along the path;
2. PcrForward with those angles and a 0.5 kg platform (4.9 N, the paper's
   5 N load) gives the pose the robot actually reaches: the deviation;
3. PcrForward with the same angles and no load gives the FK(IK) round trip,
   whose error must be at the solver's tolerance.

All three runs are fmpy `simulate_fmu` runs over input tables, one sample per
communication step (the FMUs warm-start each step from the previous one). A
short straight lead-in from the home pose to the path's start keeps the
solution branch of the home pose; it is not part of the analysed samples.
"""

from __future__ import annotations

import time

import matplotlib.pyplot as plt
import numpy as np

from . import draw, reference
from .fmu import input_table, simulate_table, stack
from .geometry import HOME_POSITION, Layout
from .output import StudyOutput

PLATFORM_MASS = 0.5  # kg: 4.905 N, the paper's "5 N load"
PAPER_ROUND_TRIP = 1e-7  # m, the order of the paper's FK(IK) error


def path_points(kind: str, n: int, scale: float = 1.0) -> np.ndarray:
    """Reference positions (n, 3) in m of the path 'circle' or 'helix' (reference_paths.json), one turn.

    `scale` stretches the path about the world origin (a design study's robot of another size).
    """
    if kind not in ("circle", "helix"):
        raise ValueError(f"unknown path {kind!r}")
    return reference.study(kind, n, scale)


def follow(kind: str, samples: int, lead_in: int, params: dict | None = None, scale: float = 1.0,
           home=HOME_POSITION, round_trip: bool = True) -> dict:
    """One path through the FMUs: IK without load, FK with the 0.5 kg platform (and without).

    params: robot parameters (model.md symbols) for all runs; `scale` and
    `home` place the path for a robot of another size (path_points). Returns
    the analysed samples (the lead-in cut off): ref, q, tau0, qu0, fl0 (IK);
    p_load, rpy_load, tau_load, qu_load, fl_load, margin_load (N/m),
    stable_load, error_load (FK loaded, the FMU's stability_margin, stable and
    error_estimate outputs); p_rt, rpy_rt (FK unloaded, if round_trip); the raw results ik,
    fk_load, fk_free; times t_ik, t_fk (s) and n_all (samples with lead-in).
    """
    params = dict(params or {})
    ref = path_points(kind, samples, scale)
    home = np.asarray(home, dtype=float)
    lead = home + np.linspace(0.0, 1.0, lead_in, endpoint=False)[:, None] * (ref[0] - home)
    p_all = np.vstack([lead, ref])
    n_all = len(p_all)
    t = np.arange(n_all, dtype=float)
    zeros3 = np.zeros((n_all, 3))

    # 1. IK, no load
    t0 = time.perf_counter()
    ik = simulate_table("inverse", input_table(t, {"p": p_all, "rpy": zeros3, "F": zeros3, "M": zeros3}),
                        params=params or None)
    t_ik = time.perf_counter() - t0
    q_all = stack(ik, "q", 6)
    sl = slice(lead_in, None)
    res = {"ref": ref, "q": q_all[sl], "tau0": stack(ik, "tau", 6)[sl],
           "qu0": stack(ik, "q_u", 6, 2)[sl], "fl0": stack(ik, "f_leg", 6, 3)[sl], "ik": ik,
           "t_ik": t_ik, "n_all": n_all, "slice": sl}

    # 2. FK with the 0.5 kg platform; 3. FK without load (round trip)
    fk_table = input_table(t, {"q": q_all, "F": zeros3, "M": zeros3})
    t0 = time.perf_counter()
    fk_load = simulate_table("forward", fk_table, params={**params, "m_platform": PLATFORM_MASS})
    res["t_fk"] = time.perf_counter() - t0
    res["fk_load"] = fk_load
    res["p_load"] = stack(fk_load, "p", 3)[sl]
    res["rpy_load"] = stack(fk_load, "rpy", 3)[sl]
    res["tau_load"] = stack(fk_load, "tau", 6)[sl]
    res["qu_load"], res["fl_load"] = stack(fk_load, "q_u", 6, 2)[sl], stack(fk_load, "f_leg", 6, 3)[sl]
    res["margin_load"] = np.asarray(fk_load["stability_margin"])[sl]
    res["stable_load"] = np.asarray(fk_load["stable"])[sl].astype(bool)
    res["error_load"] = np.asarray(fk_load["error_estimate"])[sl]
    res["fk_free"] = None
    if round_trip:
        fk_free = simulate_table("forward", fk_table, params=params or None)
        res["fk_free"] = fk_free
        res["p_rt"] = stack(fk_free, "p", 3)[sl]
        res["rpy_rt"] = stack(fk_free, "rpy", 3)[sl]
    return res


def run_path(kind: str, out: StudyOutput, samples: int, lead_in: int, n_robots: int) -> dict:
    """Run one path through both FMUs; write its CSV and figures; return its summary."""
    res = follow(kind, samples, lead_in)
    ref, q, tau0, qu0, fl0 = res["ref"], res["q"], res["tau0"], res["qu0"], res["fl0"]
    ik, fk_load, fk_free, sl = res["ik"], res["fk_load"], res["fk_free"], res["slice"]
    p_load, rpy_load, tau_load = res["p_load"], res["rpy_load"], res["tau_load"]
    qu_load, fl_load = res["qu_load"], res["fl_load"]
    p_rt, rpy_rt = res["p_rt"], res["rpy_rt"]
    t_ik, t_fk, n_all = res["t_ik"], res["t_fk"], res["n_all"]
    margin_load, stable_load, error_load = res["margin_load"], res["stable_load"], res["error_load"]

    dev = np.linalg.norm(p_load - ref, axis=1)
    rt = np.linalg.norm(p_rt - ref, axis=1)
    rt_rot = np.max(np.abs(rpy_rt), axis=1)
    converged = bool(np.all(ik["converged"][sl]) and np.all(fk_load["converged"][sl])
                     and np.all(fk_free["converged"][sl]))

    header = (["sample", "x_ref", "y_ref", "z_ref"] + [f"q{i}" for i in range(1, 7)]
              + [f"tau{i}_unloaded" for i in range(1, 7)]
              + ["x_loaded", "y_loaded", "z_loaded", "roll_loaded", "pitch_loaded", "yaw_loaded"]
              + [f"tau{i}_loaded" for i in range(1, 7)] + ["deviation", "round_trip_error"]
              + ["stability_margin_loaded", "stable_loaded", "error_estimate_loaded"])
    rows = np.column_stack([np.arange(samples), ref, q, tau0, p_load, rpy_load, tau_load, dev, rt,
                            margin_load, stable_load, error_load])
    out.csv(f"{kind}", header, rows)

    # figures
    layout = Layout()
    idx = np.linspace(0, samples - 1, n_robots, dtype=int) if n_robots else []
    fig = plt.figure(figsize=(7.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    sources = set()
    pts = [ref, p_load, layout.motors]
    for n, k in enumerate(idx):
        sol_ref = {"q": q[k], "q_u": qu0[k], "f_leg": fl0[k]}
        sol_load = {"q": q[k], "q_u": qu_load[k], "f_leg": fl_load[k]}
        ref_lines = draw.robot_lines(layout, sol_ref, ref[k], (0, 0, 0), "inverse", [*ref[k], 0, 0, 0])
        load_lines = draw.robot_lines(layout, sol_load, p_load[k], rpy_load[k], "forward", q[k],
                                      params={"m_platform": PLATFORM_MASS})
        pts.append(ref_lines["rods"].reshape(-1, 3))
        draw.draw_robot(ax, ref_lines, color="C0", alpha=0.35, base=(n == 0))
        draw.draw_robot(ax, load_lines, color="C3", alpha=0.8,
                        label="robot under load" if n == 0 else None, base=False)
        sources |= {ref_lines["rods_from"], load_lines["rods_from"]}
    ax.plot(*ref.T, color="C0", lw=2, label="reference (IK, no load)")
    ax.plot(*p_load.T, color="C3", lw=1.5, ls="--", label=f"FK with {PLATFORM_MASS} kg platform")
    draw.equal_axes(ax, np.vstack(pts))
    ax.set_title(f"{kind}: R = {reference.spec(kind)['radius']} m, {samples} samples")
    ax.legend(loc="upper left", fontsize=8)
    out.figure(f"{kind}_path3d", fig)

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(margin_load, color="C0")
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.set_xlabel("sample")
    ax.set_ylabel("stability margin [N/m]")
    ax.set_ylim(bottom=min(0.0, float(margin_load.min())))
    ax.set_title(f"{kind} with the {PLATFORM_MASS} kg platform: margin, motors held "
                 f"(min {margin_load.min():.1f} N/m)", fontsize=9)
    out.figure(f"{kind}_stability", fig)

    fig, ax = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    ax[0].plot(dev * 1e3, color="C3")
    ax[0].set_ylabel("deviation under load [mm]")
    ax[0].set_title(f"{kind}: Euclidean distance reference vs FK ({PLATFORM_MASS} kg platform)")
    ax[1].semilogy(np.maximum(rt, 1e-18), color="C2")
    ax[1].axhline(PAPER_ROUND_TRIP, color="0.5", ls=":", label="paper's order (1e-7 m)")
    ax[1].set_ylabel("FK(IK) error, no load [m]")
    ax[1].set_xlabel("sample")
    ax[1].legend(fontsize=8)
    out.figure(f"{kind}_deviation", fig)

    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for i in range(6):
        ax[0].plot(np.rad2deg(q[:, i]), color=f"C{i}", label=f"q{i + 1}")
        ax[1].plot(tau_load[:, i], color=f"C{i}", label=f"leg {i + 1}, {PLATFORM_MASS} kg")
        ax[1].plot(tau0[:, i], color=f"C{i}", ls=":", lw=0.9)
    ax[0].set_ylabel("motor angle [deg]")
    ax[0].legend(ncol=6, fontsize=7)
    ax[1].set_ylabel("motor torque [N m]")
    ax[1].set_xlabel("sample")
    ax[1].set_title("solid: with the platform load, dotted: no load", fontsize=9)
    out.figure(f"{kind}_motors", fig)

    return {
        "samples": samples,
        "lead_in_samples": lead_in,
        "converged": converged,
        "deviation_max_m": dev.max(),
        "deviation_mean_m": dev.mean(),
        "deviation_min_m": dev.min(),
        "round_trip_error_max_m": rt.max(),
        "round_trip_rotation_error_max_rad": rt_rot.max(),
        "ik_residual_max": float(np.max(ik["residual_norm"][sl])),
        "q_range_deg": [np.rad2deg(q.min()), np.rad2deg(q.max())],
        "tau_loaded_max_abs_Nm": np.abs(tau_load).max(),
        "stability_margin_loaded_min_N_per_m": float(margin_load.min()),
        "stability_margin_loaded_max_N_per_m": float(margin_load.max()),
        "stable_loaded_everywhere": bool(stable_load.all()),
        "error_estimate_loaded_max": float(error_load.max()),
        "time_per_sample_ik_s": t_ik / n_all,
        "time_per_sample_fk_s": t_fk / n_all,
        "rods_drawn_from": sorted(sources),
    }


def settings(fast: bool) -> tuple[int, int, int]:
    """Samples per path, lead-in samples from home and robots drawn, of the full study or its fast mode."""
    return (40, 8, 2) if fast else (500, 30, 4)


def run(out_dir, fast: bool = False, paths=("circle", "helix")) -> dict:
    """Run the trajectory study for the given paths; return the summary (also in summary.json)."""
    out = StudyOutput(out_dir, "trajectories")
    samples, lead_in, robots = settings(fast)
    summary = {"fast": fast, "platform_mass_kg": PLATFORM_MASS, "load_N": PLATFORM_MASS * 9.81,
               "paper_round_trip_m": PAPER_ROUND_TRIP}
    for kind in paths:
        summary[kind] = run_path(kind, out, samples, lead_in, robots)
    out.summary(summary)
    print(out.report())
    return summary
