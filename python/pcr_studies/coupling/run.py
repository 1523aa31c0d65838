"""Run the coupled system and write the figures and a summary.

    python -m pcr_studies.coupling.run [--fast] [--fmu-dir target/fmu] [--out target/coupling]
                                   [--c-program target/coupling/coupled_loop]

Runs: the Python Gauss-Seidel master without and with the 5 N payload
F = (0, 0, -5) N, the SSP file with fmpy.ssp.simulate_ssp (no payload, and the
Jacobi master that reproduces it), and, if given, the C program. Writes
target/coupling/{path.png, tracking_error.png, motors.png, summary.json,
PcrClosedLoop.ssp, PcrClosedLoop_5N.ssp}.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
import time
import zipfile

import numpy as np

from ..paths import ROOT
from .cosim import LoopConfig, run_loop
from .drive_math import HelixParams, predicted_error
from .ssp import run_ssp, write_ssp

PAYLOAD = (0.0, 0.0, -5.0)


def fast_config(fmu_dir, **kw):
    """The fast mode of the tests: 4 ms steps, helix in 3 s."""
    return LoopConfig(fmu_dir=fmu_dir, h=4e-3, helix=HelixParams(t_approach=1.0, t_helix=3.0, t_hold=0.5), **kw)


def full_config(fmu_dir, **kw):
    return LoopConfig(fmu_dir=fmu_dir, h=2e-3, helix=HelixParams(), **kw)


def path_error(r):
    return np.linalg.norm(r["p"] - r["p_ref"], axis=1)


def ssp_positions(res):
    return np.stack([res[f"forward.p[{k}]"] for k in (1, 2, 3)], axis=1)


def c_parameters(cfg, fz):
    """The C program's NAME=VALUE arguments: step, payload force Fz [N] and
    the fields of the run's helix, motor and PID parameters."""
    values = {"h": cfg.h, "Fz": fz, **cfg.helix.as_dict(), **cfg.motor.as_dict(), **cfg.pid.as_dict()}
    return {k: float(v) for k, v in values.items()}


def run_c(program, fmu_dir, cfg, fz):
    """Run the C program on unzipped copies of the PCR FMUs; returns the CSV as
    a dict of arrays and the program's output line."""
    with tempfile.TemporaryDirectory() as tmp:
        dirs = []
        for m in ("PcrForward", "PcrInverse"):
            d = os.path.join(tmp, m)
            with zipfile.ZipFile(os.path.join(fmu_dir, f"{m}.fmu")) as z:
                z.extractall(d)
            dirs.append(d)
        csv = os.path.join(tmp, "c.csv")
        cmd = [program, *dirs, csv] + [f"{k}={v!r}" for k, v in c_parameters(cfg, fz).items()]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        data = np.genfromtxt(csv, delimiter=",", names=True) if os.path.exists(csv) else None
    return proc, data


def c_columns(data, base, n):
    return np.stack([data[f"{base}{k}"] for k in range(1, n + 1)], axis=1)


def figures(out, runs, cfg):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r0, r5 = runs["no load"], runs["5 N payload"]
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(*r0["p_ref"].T, "k--", lw=1, label="reference")
    ax.plot(*r0["p"].T, lw=1.2, label="reached, no load")
    ax.plot(*r5["p"].T, lw=1.2, label="reached, 5 N payload")
    ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]"), ax.set_zlabel("z [m]")
    ax.set_title("platform path (PcrForward of the motor angles)")
    ax.legend(fontsize=8)
    ax2 = fig.add_subplot(1, 2, 2)
    ax2.plot(r0["p_ref"][:, 0], r0["p_ref"][:, 1], "k--", lw=1, label="reference")
    for name, r in (("no load", r0), ("5 N payload", r5)):
        mag = r["p_ref"] + 50 * (r["p"] - r["p_ref"])
        ax2.plot(mag[:, 0], mag[:, 1], lw=1, label=f"{name}, error x 50")
    ax2.set_aspect("equal"), ax2.set_xlabel("x [m]"), ax2.set_ylabel("y [m]")
    ax2.set_title("top view, deviation from the reference magnified 50 x")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "path.png"), dpi=130)
    plt.close(fig)

    fig, axs = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for name, r in runs.items():
        axs[0].plot(r["t"], 1e3 * path_error(r), label=name)
    axs[0].set_ylabel("|p - p_ref| [mm]")
    axs[0].set_title(f"tracking error (Gauss-Seidel master, h = {1e3 * cfg.h:g} ms)")
    axs[0].legend()
    e = r0["q_ref"] - r0["q"]
    ep = predicted_error(cfg.motor, cfg.pid, r0["t"], r0["q_ref"], r0["tau"], h=cfg.h)
    for k in range(6):
        axs[1].plot(r0["t"], 1e3 * e[:, k], lw=1, color=f"C{k}")
        axs[1].plot(r0["t"], 1e3 * ep[:, k], "--", lw=0.8, color=f"C{k}")
    axs[1].set_ylabel("q_ref - q [mrad]")
    axs[1].set_xlabel("t [s]")
    axs[1].set_title("joint errors, no load (solid) and the error the PID gains imply (dashed)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "tracking_error.png"), dpi=130)
    plt.close(fig)

    fig, axs = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for col, (name, r) in enumerate(runs.items()):
        for k in range(6):
            axs[0, col].plot(r["t"], r["i_a"][:, k], lw=1, label=f"motor {k + 1}")
            axs[1, col].plot(r["t"], r["tau_m"][:, k], lw=1, color=f"C{k}")
            axs[1, col].plot(r["t"], r["tau"][:, k], ":", lw=0.8, color=f"C{k}")
        axs[0, col].set_title(f"armature currents, {name}")
        axs[1, col].set_title(f"N k_t i_a (solid), PcrForward tau (dotted), {name}", fontsize=10)
        axs[0, col].set_ylabel("i_a [A]"), axs[1, col].set_ylabel("torque [N.m]")
        axs[1, col].set_xlabel("t [s]")
    axs[0, 0].legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "motors.png"), dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = str(ROOT)
    ap.add_argument("--fast", action="store_true", help="4 ms steps, helix in 3 s")
    ap.add_argument("--fmu-dir", default=os.path.join(root, "target", "fmu"))
    ap.add_argument("--out", default=os.path.join(root, "target", "coupling"))
    ap.add_argument("--c-program", default=None)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    make = fast_config if args.fast else full_config
    summary = {}

    runs = {}
    for name, F in (("no load", (0.0, 0.0, 0.0)), ("5 N payload", PAYLOAD)):
        cfg = make(args.fmu_dir, payload=F)
        t0 = time.time()
        r = run_loop(cfg)
        runs[name] = r
        e = r["q_ref"] - r["q"]
        summary[name] = dict(
            wall_s=round(time.time() - t0, 2),
            steps=len(r["t"]) - 1,
            max_path_error_mm=1e3 * float(path_error(r).max()),
            max_joint_error_mrad=1e3 * float(np.abs(e).max()),
            final_joint_error_rad=float(np.abs(e[-1]).max()),
            max_current_A=float(np.abs(r["i_a"]).max()),
            max_voltage_V=float(np.abs(r["u"]).max()),
            final_tau_m=r["tau_m"][-1].tolist(),
            all_converged=bool(r["converged"].all()),
        )
        print(f"{name:12s}: {summary[name]}")
    cfg = make(args.fmu_dir)
    r0, r5 = runs["no load"], runs["5 N payload"]
    summary["torque_rise_end"] = (r5["tau_m"][-1] - r0["tau_m"][-1]).tolist()
    summary["torque_rise_statics_end"] = (r5["tau_ref"][-1] - r0["tau_ref"][-1]).tolist()

    for label, F in (("PcrClosedLoop", (0.0, 0.0, 0.0)), ("PcrClosedLoop_5N", PAYLOAD)):
        write_ssp(os.path.join(args.out, f"{label}.ssp"), make(args.fmu_dir, payload=F))
    t0 = time.time()
    res = run_ssp(os.path.join(args.out, "PcrClosedLoop.ssp"), cfg.h)
    n = min(len(res), len(r0["t"]))
    d = np.linalg.norm(ssp_positions(res)[1:n] - r0["p"][1:n], axis=1)
    summary["ssp"] = dict(wall_s=round(time.time() - t0, 2), rows=len(res),
                          max_position_difference_to_gauss_seidel_mm=1e3 * float(d.max()),
                          max_path_error_mm=1e3 * float(np.linalg.norm(ssp_positions(res)[1:n] - r0["p_ref"][1:n], axis=1).max()))
    print(f"{'SSP':12s}: {summary['ssp']}")

    if args.c_program:
        for name, F in (("no load", 0.0), ("5 N payload", PAYLOAD[2])):
            proc, data = run_c(args.c_program, args.fmu_dir, cfg, F)
            r = runs[name]
            diff = float(np.abs(c_columns(data, "p", 3) - r["p"]).max()) if data is not None else None
            summary[f"C {name}"] = dict(returncode=proc.returncode, output=proc.stdout.strip(),
                                        max_position_difference_to_python_m=diff)
            print(f"C {name:10s}: {summary[f'C {name}']}")

    figures(args.out, runs, cfg)
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print("figures and summary in", args.out)


if __name__ == "__main__":
    main()
