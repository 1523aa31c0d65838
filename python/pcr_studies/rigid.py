"""Study 5: rigid 6-RUS against the continuum robot (the poster's circle comparison).

Circles of radius 0.15 m and 0.2 m at the home height z = 0.5 m, zero
orientation. For each sample:

* rigid model: closed-form IK in Python (geometry.rigid_ik, legs = chords
  of the stress-free rods, L2 = 2 sin(kappa L / 2) / kappa);
* continuum model: PcrInverse (no load) through fmpy;
* the pose error if the rigid model's motor angles are sent to the
  continuum robot: PcrForward with the rigid angles.

Rigid-limit check: the continuum FMU with straight (kappa = 0), very stiff
(E = 1e15 Pa), nearly massless (rho = 1e-6 kg/m^3) rods, loaded with a
0.5 kg platform plus an extra force and moment, must reproduce the rigid
closed form with L2 = L: motor angles, universal-joint angles, leg forces
and motor torques (geometry.rigid_statics).
"""

from __future__ import annotations

import time

import matplotlib.pyplot as plt
import numpy as np

from .fmu import input_table, simulate_table, stack
from .geometry import Layout, lead_in, rigid_ik, rigid_statics, rpy_to_matrix
from . import reference
from .output import StudyOutput

#: The poster's circles (reference_paths.json): radius and height, m.
CIRCLES = ("rigid_circle_150mm", "rigid_circle_200mm")
RADII = tuple(reference.spec(c)["radius"] for c in CIRCLES)
HEIGHT = reference.spec(CIRCLES[0])["z_start"]
#: The rigid limit: straight, very stiff, nearly massless rods.
RIGID_LIMIT = {"E": 1e15, "kappa": 0.0, "rho": 1e-6, "m_platform": 0.5}
LIMIT_FORCE = np.array([1.0, 2.0, -5.0])
LIMIT_MOMENT = np.array([0.1, 0.0, 0.2])


def circle(radius: float, n: int) -> np.ndarray:
    """n positions (n, 3) m on the poster's circle of `radius` (reference_paths.json), one turn."""
    name = CIRCLES[RADII.index(radius)]
    s = np.arange(n) / n
    return reference.at(name, s)


def rotation_angle(rpy) -> float:
    """Angle of the rotation R(rpy) in rad (the orientation error from zero rotation)."""
    r = rpy_to_matrix(rpy)
    return float(np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)))


def compare_circle(radius: float, n: int, lead: int, layout: Layout, out: StudyOutput) -> dict:
    ref = circle(radius, n)
    p_all = np.vstack([lead_in(ref[0], lead), ref])
    t = np.arange(len(p_all), dtype=float)
    z3 = np.zeros((len(p_all), 3))
    t0 = time.perf_counter()
    ik = simulate_table("inverse", input_table(t, {"p": p_all, "rpy": z3, "F": z3, "M": z3}))
    t_ik = time.perf_counter() - t0
    q_cont = stack(ik, "q", 6)[lead:]
    q_rig_all = np.array([rigid_ik(layout, p)[0] for p in p_all])
    q_rig = q_rig_all[lead:]
    fk = simulate_table("forward", input_table(t, {"q": q_rig_all, "F": z3, "M": z3}))
    p_fk = stack(fk, "p", 3)[lead:]
    rpy_fk = stack(fk, "rpy", 3)[lead:]
    pos_err = np.linalg.norm(p_fk - ref, axis=1)
    rot_err = np.array([rotation_angle(r) for r in rpy_fk])
    dq = q_rig - q_cont

    tag = f"circle_{int(round(radius * 1000))}mm"
    header = (["sample", "x", "y", "z"] + [f"q{i}_continuum" for i in range(1, 7)]
              + [f"q{i}_rigid" for i in range(1, 7)]
              + ["x_fk_rigid_q", "y_fk_rigid_q", "z_fk_rigid_q", "position_error", "rotation_error"])
    out.csv(tag, header, np.column_stack([np.arange(n), ref, q_cont, q_rig, p_fk, pos_err, rot_err]))

    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for i in range(6):
        ax[0].plot(np.rad2deg(q_cont[:, i]), color=f"C{i}", label=f"q{i + 1}")
        ax[0].plot(np.rad2deg(q_rig[:, i]), color=f"C{i}", ls="--", lw=0.9)
        ax[1].plot(np.rad2deg(dq[:, i]), color=f"C{i}")
    ax[0].set_ylabel("motor angle [deg]")
    ax[0].set_title(f"circle R = {radius} m, z = {HEIGHT} m: continuum (solid) vs rigid (dashed)")
    ax[0].legend(ncol=6, fontsize=7)
    ax[1].set_ylabel("rigid - continuum [deg]")
    ax[2].plot(pos_err * 1e3, color="C3", label="position error [mm]")
    ax[2].plot(np.rad2deg(rot_err), color="C4", label="orientation error [deg]")
    ax[2].set_ylabel("continuum FK of rigid q1")
    ax[2].set_xlabel("sample")
    ax[2].legend(fontsize=8)
    out.figure(tag, fig)
    return {
        "radius_m": radius,
        "samples": n,
        "converged": bool(np.all(ik["converged"][lead:]) and np.all(fk["converged"][lead:])),
        "dq_max_abs_deg": np.rad2deg(np.abs(dq).max()),
        "dq_mean_abs_deg": np.rad2deg(np.abs(dq).mean()),
        "pose_error_max_m": pos_err.max(),
        "pose_error_mean_m": pos_err.mean(),
        "rotation_error_max_deg": np.rad2deg(rot_err.max()),
        "time_per_continuum_ik_s": t_ik / len(p_all),
        "p_fk_of_rigid": p_fk,
    }


def rigid_limit(n: int, lead: int) -> dict:
    """Continuum FMU in the rigid limit vs the rigid closed form with L2 = L (loaded)."""
    layout = Layout({"kappa": 0.0})
    ref = circle(0.15, n)
    # a tilted, turned platform so that no leg angle is trivially symmetric
    rpy = np.tile([0.05, -0.03, 0.1], (n, 1))
    p_all = np.vstack([lead_in(ref[0], lead), ref])
    rpy_all = np.vstack([np.linspace(0, 1, lead, endpoint=False)[:, None] * rpy[0], rpy])
    t = np.arange(len(p_all), dtype=float)
    f_all, m_all = np.tile(LIMIT_FORCE, (len(t), 1)), np.tile(LIMIT_MOMENT, (len(t), 1))
    ik = simulate_table("inverse", input_table(t, {"p": p_all, "rpy": rpy_all, "F": f_all, "M": m_all}),
                        params=RIGID_LIMIT)
    q_c, qu_c = stack(ik, "q", 6)[lead:], stack(ik, "q_u", 6, 2)[lead:]
    tau_c, f_c = stack(ik, "tau", 6)[lead:], stack(ik, "f_leg", 6, 3)[lead:]
    w = LIMIT_FORCE + RIGID_LIMIT["m_platform"] * np.array([0.0, 0.0, -9.81])
    dq, dqu, dtau, df = 0.0, 0.0, 0.0, 0.0
    for k in range(n):
        q1, q2, q3 = rigid_ik(layout, ref[k], rpy[k], leg_length=layout.params["L"])
        f_r, tau_r = rigid_statics(layout, ref[k], rpy[k], q1, w, LIMIT_MOMENT, leg_length=layout.params["L"])
        dq = max(dq, np.abs(q1 - q_c[k]).max())
        dqu = max(dqu, np.abs(np.column_stack([q2, q3]) - qu_c[k]).max())
        dtau = max(dtau, np.abs(tau_r - tau_c[k]).max())
        df = max(df, np.abs(f_r - f_c[k]).max())
    return {"params": RIGID_LIMIT, "force_N": LIMIT_FORCE, "moment_Nm": LIMIT_MOMENT, "samples": n,
            "converged": bool(np.all(ik["converged"][lead:])),
            "q1_max_abs_diff_rad": dq, "q_u_max_abs_diff_rad": dqu,
            "tau_max_abs_diff_Nm": dtau, "f_leg_max_abs_diff_N": df}


def run(out_dir, fast: bool = False) -> dict:
    """Run the rigid-vs-continuum study; return the summary (also in summary.json)."""
    out = StudyOutput(out_dir, "rigid")
    n, lead = (16, 6) if fast else (200, 20)
    layout = Layout()
    results = [compare_circle(r, n, lead, layout, out) for r in RADII]
    fig = plt.figure(figsize=(6.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    for k, res in enumerate(results):
        c = circle(res["radius_m"], n)
        ax.plot(*np.vstack([c, c[:1]]).T, color=f"C{k}", lw=2, label=f"reference R = {res['radius_m']} m")
        p = res.pop("p_fk_of_rigid")
        ax.plot(*np.vstack([p, p[:1]]).T, color=f"C{k}", ls="--", label="continuum robot, rigid-IK q1")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("rigid closed-form IK sent to the continuum robot")
    ax.legend(fontsize=8)
    out.figure("paths", fig)
    for res in results:
        res.pop("p_fk_of_rigid", None)
    limit = rigid_limit(6 if fast else 24, 6)
    summary = {"fast": fast, "height_m": HEIGHT, "rigid_leg_length_m": layout.chord_length(),
               "circles": results, "rigid_limit": limit}
    out.summary(summary)
    print(out.report())
    return summary
