"""A small fixed-step co-simulation master on fmpy's FMU2Slave for the closed
loop  HelixReference -> PcrInverse -> PidControllers -> ServoMotors ->
PcrForward -> (tau) -> ServoMotors.

Two schedules:

``gauss-seidel`` (default, the right one for this system). At each
communication point t_k, with every output read at t_k:

    1. HelixReference.get(p, rpy)                  (state output)
    2. PcrInverse.set(p, rpy) ; get(q, tau)        (algebraic: same step)
    3. ServoMotors.get(q, w)                       (state outputs, no feedthrough)
    4. PcrForward.set(q = motor q) ; get(p, tau)   (algebraic: same step)
    5. PidControllers.set(q_ref = PcrInverse.q, q, w = motor q, w) ; get(u)  (feedthrough)
    6. ServoMotors.set(u, tau_load = PcrForward.tau)
    7. doStep(t_k, h) on every FMU

The only loop, ServoMotors -> PcrForward -> ServoMotors, is not algebraic
because the motor outputs are states; the PCR and PID outputs are algebraic in
their inputs, so they are evaluated in dependency order inside the step and
nothing is delayed: no iteration is needed.

``jacobi`` reproduces fmpy.ssp.simulate_ssp (fmpy 0.3.32) exactly: every
connector starts at 0.0; at each step every FMU in turn gets its inputs from
the connector values of the previous step, steps, and its outputs are read
after the step; then the connections are copied. Each connection thus delays
by one step. It serves to check that the SSP file wires the same system.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from ..fmi import Fmu
from .drive_math import N_MOTORS, HelixParams, MotorParams, PidParams, helix_pose, pid_gains

LEGS = range(1, N_MOTORS + 1)


def names(base, n):
    return [f"{base}[{k}]" for k in range(1, n + 1)]


def _set(fmu: Fmu, keys, values):
    fmu.set(dict(zip(keys, (float(x) for x in values))))


@dataclass
class LoopConfig:
    """Everything that defines one closed-loop run."""

    fmu_dir: str
    h: float = 2e-3  # communication step, s
    payload: tuple = (0.0, 0.0, 0.0)  # F on the platform, N (world frame)
    helix: HelixParams = field(default_factory=HelixParams)
    motor: MotorParams = field(default_factory=MotorParams)
    pid: PidParams = None  # default: pid_gains(motor, omega=60)
    schedule: str = "gauss-seidel"

    def __post_init__(self):
        if self.pid is None:
            self.pid = pid_gains(self.motor, omega=60.0)

    @property
    def steps(self):
        return int(round(self.helix.t_end / self.h))


def initial_angles(fmu_dir, helix, payload):
    """Motor angles (and torques) of the reference pose at t = 0 under the
    payload, from PcrInverse: the motors start at rest there."""
    with Fmu(os.path.join(fmu_dir, "PcrInverse.fmu"), "init") as inv:
        p, rpy = helix_pose(helix, 0.0)
        _set(inv, names("p", 3) + names("rpy", 3) + names("F", 3), list(p) + list(rpy) + list(payload))
        q, tau = inv.get("q"), inv.get("tau")
    return q, tau


def component_parameters(cfg: LoopConfig, q0, tau0):
    """Parameters of every component (name -> value), shared with the SSP.

    With the Jacobi schedule (fmpy's SSP master) the PCR FMUs get
    ``continue_on_failure = true``: that master starts every connector at 0.0,
    so at t = 0 PcrInverse is asked for p = (0, 0, 0), which no leg reaches;
    the FMU then holds its start solution and returns fmi2Warning (instead of
    fmi2Discard, on which fmpy stops). From the second step on it gets the
    reference."""
    m, c = cfg.motor, cfg.pid
    # Bumpless start: the integral holds the voltage that carries the initial load.
    i0 = m.R * np.asarray(tau0) / (m.N * m.k_t)
    F = dict(zip(names("F", 3), cfg.payload))
    if cfg.schedule == "jacobi":
        F["continue_on_failure"] = True
    return {
        "reference": cfg.helix.as_dict(),
        "inverse": dict(F),
        "controllers": {**c.as_dict(), **dict(zip(names("I0", 6), i0))},
        "motors": {**m.as_dict(), **dict(zip(names("q0", 6), q0))},
        "forward": dict(F),
    }


FILES = {
    "reference": "HelixReference.fmu",
    "inverse": "PcrInverse.fmu",
    "controllers": "PidControllers.fmu",
    "motors": "ServoMotors.fmu",
    "forward": "PcrForward.fmu",
}

# (from component, from variable) -> (to component, to variable): the wiring
# of the closed loop, the same list the SSP file is written from.
CONNECTIONS = (
    [(("reference", f"p[{k}]"), ("inverse", f"p[{k}]")) for k in (1, 2, 3)]
    + [(("reference", f"rpy[{k}]"), ("inverse", f"rpy[{k}]")) for k in (1, 2, 3)]
    + [(("inverse", f"q[{k}]"), ("controllers", f"q_ref[{k}]")) for k in LEGS]
    + [(("motors", f"q[{k}]"), ("controllers", f"q[{k}]")) for k in LEGS]
    + [(("motors", f"w[{k}]"), ("controllers", f"w[{k}]")) for k in LEGS]
    + [(("controllers", f"u[{k}]"), ("motors", f"u[{k}]")) for k in LEGS]
    + [(("forward", f"tau[{k}]"), ("motors", f"tau_load[{k}]")) for k in LEGS]
    + [(("motors", f"q[{k}]"), ("forward", f"q[{k}]")) for k in LEGS]
)
ORDER = ["reference", "inverse", "controllers", "motors", "forward"]

# Signals recorded (component, variable base, count) -> result key.
RECORD = {
    "p_ref": ("reference", "p", 3),
    "q_ref": ("inverse", "q", 6),
    "tau_ref": ("inverse", "tau", 6),
    "q": ("motors", "q", 6),
    "w": ("motors", "w", 6),
    "i_a": ("motors", "i_a", 6),
    "tau_m": ("motors", "tau_m", 6),
    "u": ("controllers", "u", 6),
    "p": ("forward", "p", 3),
    "rpy": ("forward", "rpy", 3),
    "tau": ("forward", "tau", 6),
}


def run_loop(cfg: LoopConfig, progress=None):
    """Run the closed loop; returns a dict of arrays (t, and the RECORD keys,
    plus 'converged' of both PCR FMUs)."""
    q0, tau0 = initial_angles(cfg.fmu_dir, cfg.helix, cfg.payload)
    params = component_parameters(cfg, q0, tau0)
    fmus = {c: Fmu(os.path.join(cfg.fmu_dir, FILES[c]), c, start_values=params[c]) for c in ORDER}
    try:
        if cfg.schedule == "gauss-seidel":
            out = _gauss_seidel(cfg, fmus, progress)
        elif cfg.schedule == "jacobi":
            out = _jacobi(cfg, fmus, progress)
        else:
            raise ValueError(cfg.schedule)
    finally:
        for f in fmus.values():
            f.close()
    out["q0"], out["tau0"] = q0, tau0
    return out


def _gauss_seidel(cfg, fmus, progress):
    ref, inv, ctl, mot, fwd = (fmus[c] for c in ORDER)
    n = cfg.steps
    rec = {k: np.zeros((n + 1, c)) for k, (_, _, c) in RECORD.items()}
    conv = np.zeros((n + 1, 2), bool)
    t = np.arange(n + 1) * cfg.h
    P, RPY, Q, TAU = names("p", 3), names("rpy", 3), names("q", 6), names("tau", 6)
    for k in range(n + 1):
        pose = ref.get_many(P + RPY)  # 1
        _set(inv, P + RPY, pose)  # 2
        q_ref = inv.get_many(Q)
        q_mot = mot.get_many(Q)  # 3
        _set(fwd, Q, q_mot)  # 4
        tau = fwd.get_many(TAU)
        w_mot = mot.get_many(names("w", 6))
        _set(ctl, names("q_ref", 6) + names("q", 6) + names("w", 6), list(q_ref) + list(q_mot) + list(w_mot))  # 5
        u = ctl.get_many(names("u", 6))
        _set(mot, names("u", 6) + names("tau_load", 6), list(u) + list(tau))  # 6
        for key, (comp, base, cnt) in RECORD.items():
            rec[key][k] = fmus[comp].get_many([base])
        conv[k] = inv.get("converged"), fwd.get("converged")
        if k < n:  # 7
            for f in (ref, inv, ctl, mot, fwd):
                f.step(cfg.h, at=t[k])
        if progress:
            progress(k, n)
    rec["t"], rec["converged"] = t, conv
    return rec


def _jacobi(cfg, fmus, progress):
    """fmpy.ssp.simulate_ssp's algorithm (see module doc), row k = values
    after the step from t_k to t_k + h, labelled t_k as fmpy does."""
    n = cfg.steps
    value = {}  # (component, variable) -> connector value
    inputs = {c: [] for c in ORDER}
    outputs = {c: [] for c in ORDER}
    for (a, b) in CONNECTIONS:
        value[a] = value[b] = 0.0
        if a[1] not in outputs[a[0]]:
            outputs[a[0]].append(a[1])
        inputs[b[0]].append(b[1])
    rec = {k: np.zeros((n, c)) for k, (_, _, c) in RECORD.items()}
    conv = np.zeros((n, 2), bool)
    t = np.arange(n) * cfg.h
    for k in range(n):
        for c in ORDER:
            f = fmus[c]
            if inputs[c]:
                _set(f, inputs[c], [value[(c, v)] for v in inputs[c]])
            f.step(cfg.h, at=t[k])
            if outputs[c]:
                for v, x in zip(outputs[c], f.get_many(outputs[c])):
                    value[(c, v)] = x
        for a, b in CONNECTIONS:
            value[b] = value[a]
        for key, (comp, base, cnt) in RECORD.items():
            rec[key][k] = fmus[comp].get_many([base])
        conv[k] = fmus["inverse"].get("converged"), fmus["forward"].get("converged")
        if progress:
            progress(k, n)
    rec["t"], rec["converged"] = t, conv
    return rec
