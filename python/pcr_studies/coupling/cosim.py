"""A small fixed-step co-simulation master on fmpy's FMU2Slave for the closed
loop  HelixReference -> PcrInverse -> PidControllers -> ServoMotors ->
PcrForward -> (tau) -> ServoMotors.

Both schedules run the wiring of :mod:`.wiring` (its components and
connections, one description for every master and the SSP file).

``gauss-seidel`` (default, the right one for this system). At each
communication point t_k the inputs are set in the stages that
:func:`.wiring.gauss_seidel_stages` derives from the connections and the
FMUs' declared output dependencies; for this loop they are

    1. the outputs without feedthrough: HelixReference p, rpy -> PcrInverse;
       ServoMotors q, w -> PidControllers and q -> PcrForward (states)
    2. PcrInverse q -> PidControllers q_ref; PcrForward tau -> ServoMotors
       tau_load (algebraic in the inputs of stage 1)
    3. PidControllers u -> ServoMotors u (feedthrough of q_ref, q, w)

then every FMU steps from t_k to t_k + h. The only loop, ServoMotors ->
PcrForward -> ServoMotors, is not algebraic because the motor outputs are
states; the PCR and PID outputs are evaluated after their inputs inside the
step and nothing is delayed: no iteration is needed.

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
from .drive_math import HelixParams, MotorParams, PidParams, helix_pose, pid_gains
from .wiring import COMPONENTS, CONNECTIONS, FILES, evaluate, gauss_seidel_stages, output_dependencies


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
    fmus = {c: Fmu(os.path.join(cfg.fmu_dir, FILES[c]), c, start_values=params[c]) for c in COMPONENTS}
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
    stages = gauss_seidel_stages(CONNECTIONS, {c: output_dependencies(f.md) for c, f in fmus.items()})
    n = cfg.steps
    rec = {k: np.zeros((n + 1, c)) for k, (_, _, c) in RECORD.items()}
    conv = np.zeros((n + 1, 2), bool)
    t = np.arange(n + 1) * cfg.h
    for k in range(n + 1):
        evaluate(fmus, stages)
        for key, (comp, base, cnt) in RECORD.items():
            rec[key][k] = fmus[comp].get_many([base])
        conv[k] = fmus["inverse"].get("converged"), fmus["forward"].get("converged")
        if k < n:
            for f in fmus.values():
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
    inputs = {c: [] for c in COMPONENTS}
    outputs = {c: [] for c in COMPONENTS}
    for con in CONNECTIONS:
        a, b = con.start, con.end
        value[a] = value[b] = 0.0
        if a[1] not in outputs[a[0]]:
            outputs[a[0]].append(a[1])
        inputs[b[0]].append(b[1])
    rec = {k: np.zeros((n, c)) for k, (_, _, c) in RECORD.items()}
    conv = np.zeros((n, 2), bool)
    t = np.arange(n) * cfg.h
    for k in range(n):
        for c in COMPONENTS:
            f = fmus[c]
            if inputs[c]:
                _set(f, inputs[c], [value[(c, v)] for v in inputs[c]])
            f.step(cfg.h, at=t[k])
            if outputs[c]:
                for v, x in zip(outputs[c], f.get_many(outputs[c])):
                    value[(c, v)] = x
        for con in CONNECTIONS:
            value[con.end] = con.value(value[con.start])
        for key, (comp, base, cnt) in RECORD.items():
            rec[key][k] = fmus[comp].get_many([base])
        conv[k] = fmus["inverse"].get("converged"), fmus["forward"].get("converged")
        if progress:
            progress(k, n)
    rec["t"], rec["converged"] = t, conv
    return rec
