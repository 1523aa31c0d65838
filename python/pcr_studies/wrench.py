"""Study: wrench sensing along the paper's helix under a varying load (PcrWrench).

The helix of reference_paths.json (R = 0.25 m, z from 0.4 to 0.55 m over one
turn), zero orientation, with an external load that varies along it: a force
turning in the horizontal plane (2 N) on top of a vertical force between
-1 and -5 N, and a moment of up to 0.05 N.m about each axis.

1. PcrInverse with the load gives the motor angles q and torques tau along
   the path (what encoders and motor currents would read);
2. PcrWrench with q and tau gives the wrench back: its error against the
   known load is the round trip of the sensing (the solver's accuracy);
3. PcrWrench with q and tau plus Gaussian noise of standard deviation
   sigma (the parameter tau_std) gives the noisy estimate, its error, the
   propagated standard deviations F_std, M_std and the fraction of samples
   whose error lies within the +-2 sigma band (about 95 % if the propagated
   covariance is right).

All runs are fmpy `simulate_fmu` runs over input tables, one sample per
step, warm-started from the previous step; a lead-in from the home pose to
the helix's start keeps the home branch and is not analysed.
"""

from __future__ import annotations

import time

import matplotlib.pyplot as plt
import numpy as np

from .fmu import input_table, simulate_table, stack
from .geometry import HOME_POSITION
from .output import StudyOutput
from .trajectories import path_points

#: Standard deviation of the measured motor torques, N.m.
SIGMA = 0.01
#: Seed of the torque noise.
SEED = 7


def load(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Force (N) and moment (N.m), (n, 3) each, world frame, at path fraction s in [0, 1]."""
    a = 2 * np.pi * s
    force = np.stack([2.0 * np.cos(a), 2.0 * np.sin(a), -3.0 - 2.0 * np.sin(2 * a)], axis=1)
    moment = np.stack([0.05 * np.sin(a), -0.05 * np.cos(a), 0.03 * np.sin(3 * a)], axis=1)
    return force, moment


def sense(q: np.ndarray, tau: np.ndarray, sigma: float) -> dict:
    """PcrWrench over the samples (q, tau), tau_std = sigma for every motor."""
    t = np.arange(len(q), dtype=float)
    table = input_table(t, {"q": q, "tau": tau})
    params = {"tau_std": [sigma] * 6}
    return simulate_table("wrench", table, params=params)


def run(folder, fast: bool = False) -> dict:
    """Run the study into `folder`; returns the summary (also summary.json)."""
    out = StudyOutput(folder, "wrench")
    samples, lead_in = (40, 5) if fast else (400, 20)
    ref = path_points("helix", samples)
    home = np.asarray(HOME_POSITION, dtype=float)
    lead = home + np.linspace(0.0, 1.0, lead_in, endpoint=False)[:, None] * (ref[0] - home)
    p_all = np.vstack([lead, ref])
    n_all = len(p_all)
    s_all = np.concatenate([np.zeros(lead_in), np.arange(samples) / samples])
    ramp = np.concatenate([np.linspace(0.0, 1.0, lead_in, endpoint=False), np.ones(samples)])
    force, moment = load(s_all)
    force, moment = force * ramp[:, None], moment * ramp[:, None]
    t = np.arange(n_all, dtype=float)

    ik = simulate_table("inverse", input_table(t, {"p": p_all, "rpy": np.zeros((n_all, 3)),
                                                   "F": force, "M": moment}))
    q, tau = stack(ik, "q", 6), stack(ik, "tau", 6)
    assert np.all(ik["converged"]), "the inverse solves converge along the helix"

    t0 = time.perf_counter()
    exact = sense(q, tau, SIGMA)
    t_sense = time.perf_counter() - t0
    rng = np.random.default_rng(SEED)
    noisy = sense(q, tau + SIGMA * rng.standard_normal(tau.shape), SIGMA)

    sl = slice(lead_in, None)
    truth = np.hstack([force, moment])[sl]
    got = {k: np.hstack([stack(r, "F", 3), stack(r, "M", 3)])[sl] for k, r in
           (("exact", exact), ("noisy", noisy))}
    std = np.hstack([stack(noisy, "F_std", 3), stack(noisy, "M_std", 3)])[sl]
    err_exact = got["exact"] - truth
    err_noisy = got["noisy"] - truth
    inside = np.abs(err_noisy) <= 2 * std
    converged = bool(np.all(exact["converged"][sl]) and np.all(noisy["converged"][sl]))

    s = s_all[sl]
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    labels = ["x", "y", "z"]
    colors = ["tab:red", "tab:green", "tab:blue"]
    for ax, block, unit, what in ((axes[0], slice(0, 3), "N", "F"), (axes[1], slice(3, 6), "N·m", "M")):
        for k, (lab, c) in enumerate(zip(labels, colors)):
            j = block.start + k
            ax.fill_between(s, -2 * std[:, j], 2 * std[:, j], color=c, alpha=0.12, lw=0)
            ax.plot(s, err_noisy[:, j], color=c, lw=0.9, label=f"{what}_{lab} error")
        ax.set_ylabel(f"{what} error ({unit})")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=3)
    axes[0].set_title(f"Wrench sensed from motor torques along the helix (σ_tau = {SIGMA} N·m), "
                      f"±2σ bands; {inside.mean() * 100:.0f} % inside")
    axes[1].set_xlabel("fraction of the helix")
    out.figure("wrench_error", fig)

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, block, unit, what in ((axes[0], slice(0, 3), "N", "F"), (axes[1], slice(3, 6), "N·m", "M")):
        for k, (lab, c) in enumerate(zip(labels, colors)):
            j = block.start + k
            ax.plot(s, truth[:, j], color=c, lw=1.2, label=f"{what}_{lab} applied")
            ax.plot(s, got["noisy"][:, j], color=c, lw=0.6, ls="--", label=f"{what}_{lab} sensed")
        ax.set_ylabel(f"{what} ({unit})")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    axes[1].set_xlabel("fraction of the helix")
    out.figure("wrench_load", fig)

    out.csv("wrench", ["s"] + [f"{n}_{w}" for w in ("applied", "sensed", "std")
                                for n in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")],
            np.column_stack([s, truth, got["noisy"], std]))
    summary = {
        "path": "helix",
        "samples": samples,
        "sigma_tau_N_m": SIGMA,
        "converged": converged,
        "round_trip_error_max_force_N": float(np.max(np.abs(err_exact[:, :3]))),
        "round_trip_error_max_moment_N_m": float(np.max(np.abs(err_exact[:, 3:]))),
        "noisy_error_rms_force_N": float(np.sqrt(np.mean(err_noisy[:, :3] ** 2))),
        "noisy_error_rms_moment_N_m": float(np.sqrt(np.mean(err_noisy[:, 3:] ** 2))),
        "std_mean_force_N": float(np.mean(std[:, :3])),
        "std_mean_moment_N_m": float(np.mean(std[:, 3:])),
        "fraction_within_2_sigma": float(inside.mean()),
        "condition_min": float(np.min(exact["condition"][sl])),
        "condition_max": float(np.max(exact["condition"][sl])),
        "sensing_iterations_max": int(np.max(exact["sensing_iterations"][sl])),
        "time_per_sample_s": t_sense / n_all,
        "fast": fast,
    }
    out.summary(summary)
    return summary
