"""Maths shared by the coupling FMUs, the co-simulation master and the tests.

Pure numpy, no FMI. Units SI: V, A, Ohm, H, N.m, rad, rad/s, kg.m^2, s.

* :class:`MotorParams`, :func:`motor_matrices`, :func:`zoh` -- a DC motor with
  an ideal gearbox, referred to the output shaft (the crank), and its exact
  zero-order-hold discretisation.
* :class:`PidParams`, :func:`pid_gains` -- a PID position controller (voltage
  out, D part on the measured speed) and its pole placement.
* :class:`HelixParams`, :func:`helix_pose` -- the reference pose trajectory
  of the paper (helix R = 0.25 m, z 0.40 .. 0.55 m, one turn).
* :func:`predicted_error` -- the quasi-steady tracking error that the gains
  imply for a given reference and load torque.

Sign convention (model.md): ``tau[i]`` of the PCR FMUs is the torque that
motor i *applies* about its axis ``a_i = Rm_i e_x`` to hold the crank. Seen by
the motor it is a load torque: at rest ``N k_t i = tau`` (plus friction).
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, asdict

import numpy as np

N_MOTORS = 6


# --------------------------------------------------------------------------
# DC motor with gearbox
# --------------------------------------------------------------------------
@dataclass
class MotorParams:
    """A small ironless brushed DC servo (20 W, 24 V, 25 mm class) with a
    100:1 planetary gearhead; see docs/coupling.md for the reasoning.

    Motor-side values (at the rotor) except ``J_load`` (at the output shaft).
    """

    R: float = 2.3  # armature (terminal) resistance, Ohm
    L: float = 0.24e-3  # armature inductance, H
    k_t: float = 0.0234  # torque constant, N.m/A (= back-EMF constant, V.s/rad)
    J_rotor: float = 1.1e-6  # rotor inertia, kg.m^2 (gearhead input inertia included)
    b_rotor: float = 1.0e-6  # viscous friction at the rotor, N.m.s/rad
    N: float = 100.0  # gear ratio (rotor angle / output angle)
    J_load: float = 5.0e-3  # crank inertia about the motor axis, kg.m^2 (output side)

    def as_dict(self):
        return asdict(self)

    # Derived quantities, referred to the output shaft.
    @property
    def J_eq(self) -> float:
        """Total inertia at the output shaft, kg.m^2."""
        return self.N**2 * self.J_rotor + self.J_load

    @property
    def b_eq(self) -> float:
        """Viscous friction at the output shaft, N.m.s/rad."""
        return self.N**2 * self.b_rotor

    @property
    def K_vel(self) -> float:
        """Steady output speed per volt, (rad/s)/V."""
        return self.N * self.k_t / (self.R * self.b_eq + self.N**2 * self.k_t**2)

    @property
    def tau_mech(self) -> float:
        """Mechanical time constant at the output, s."""
        return self.J_eq * self.R / (self.R * self.b_eq + self.N**2 * self.k_t**2)


def motor_matrices(p: MotorParams):
    """Continuous state space of one motor, referred to the output shaft.

    State x = (i [A], w [rad/s], q [rad]), input v = (u [V], tau_load [N.m]):

        L di/dt     = u - R i - k_t N w
        J_eq dw/dt  = N k_t i - b_eq w - tau_load
        dq/dt       = w
    """
    A = np.array(
        [
            [-p.R / p.L, -p.k_t * p.N / p.L, 0.0],
            [p.N * p.k_t / p.J_eq, -p.b_eq / p.J_eq, 0.0],
            [0.0, 1.0, 0.0],
        ]
    )
    B = np.array([[1.0 / p.L, 0.0], [0.0, -1.0 / p.J_eq], [0.0, 0.0]])
    return A, B


def expm(M: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring with a Taylor series
    (small, well-scaled matrices only; accurate to rounding)."""
    norm = np.linalg.norm(M, 1)
    s = max(0, int(math.ceil(math.log2(norm / 0.25))) if norm > 0.25 else 0)
    X = M / (2.0**s)
    E = np.eye(M.shape[0])
    term = np.eye(M.shape[0])
    for k in range(1, 20):
        term = term @ X / k
        E = E + term
    for _ in range(s):
        E = E @ E
    return E


def zoh(A: np.ndarray, B: np.ndarray, h: float):
    """Exact discretisation with inputs held over the step:
    x(t+h) = Ad x(t) + Bd v(t)."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n] = A * h
    M[:n, n:] = B * h
    E = expm(M)
    return E[:n, :n], E[:n, n:]


# --------------------------------------------------------------------------
# PID position controller
# --------------------------------------------------------------------------
@dataclass
class PidParams:
    """u = sat(Kp e + Ki int(e) dt - Kd w), e = q_ref - q, w = dq/dt.

    The D part acts on the measured speed (derivative on the measurement,
    taken from the drive's speed signal): no derivative kick on set-point
    steps and no filter state."""

    Kp: float = 170.0  # V/rad
    Ki: float = 3400.0  # V/(rad.s)
    Kd: float = 0.48  # V.s/rad
    u_max: float = 24.0  # supply voltage (saturation), V

    def as_dict(self):
        return asdict(self)


def pid_gains(m: MotorParams, omega: float, u_max: float = 24.0) -> PidParams:
    """Gains that put the three closed-loop poles of the reduced plant
    K_vel / (s (tau_mech s + 1)) (inductance neglected) at s = -omega:
    tau s^3 + (1 + K Kd) s^2 + K Kp s + K Ki = tau (s + omega)^3."""
    K, tau = m.K_vel, m.tau_mech
    return PidParams(
        Kp=3 * omega**2 * tau / K,
        Ki=omega**3 * tau / K,
        Kd=(3 * omega * tau - 1) / K,
        u_max=u_max,
    )


class DiscretePid:
    """Six discrete PID channels, sampled at the communication points.

    The output is an algebraic function of the current inputs and the state
    (direct feedthrough): ``output(q_ref, q, w)``; ``advance(...)`` moves the
    integral over one step with the inputs held (forward Euler, conditional
    integration as anti-windup).
    """

    def __init__(self, p: PidParams, n: int = N_MOTORS):
        self.p = p
        self.integral = np.zeros(n)

    def parts(self, q_ref, q, w):
        e = np.asarray(q_ref, float) - np.asarray(q, float)
        v = self.p.Kp * e + self.integral - self.p.Kd * np.asarray(w, float)
        return e, v

    def output(self, q_ref, q, w):
        _, v = self.parts(q_ref, q, w)
        return np.clip(v, -self.p.u_max, self.p.u_max)

    def advance(self, q_ref, q, w, h: float):
        e, v = self.parts(q_ref, q, w)
        # Freeze where saturated and the error would drive further into it.
        sat = (np.abs(v) >= self.p.u_max) & (np.sign(e) == np.sign(v))
        self.integral = self.integral + np.where(sat, 0.0, self.p.Ki * h * e)


# --------------------------------------------------------------------------
# Reference trajectory
# --------------------------------------------------------------------------
def _paper_helix() -> dict:
    """The paper's helix of reference_paths.json: beside this file in an FMU's
    resources, one folder up in the pcr_studies package."""
    here = os.path.dirname(os.path.abspath(__file__))
    for folder in (here, os.path.dirname(here)):
        path = os.path.join(folder, "reference_paths.json")
        if os.path.exists(path):
            with open(path, encoding="utf-8") as fh:
                return json.load(fh)["paths"]["helix"]
    raise FileNotFoundError(f"reference_paths.json is neither in {here} nor in its parent")


_HELIX = _paper_helix()


@dataclass
class HelixParams:
    """Home -> helix start (quintic blend), one turn of the paper's helix
    (reference_paths.json) with a quintic time law (zero speed and
    acceleration at both ends), then a hold."""

    radius: float = _HELIX["radius"]  # m
    z_start: float = _HELIX["z_start"]  # m
    z_end: float = _HELIX["z_end"]  # m
    z_home: float = 0.50  # m
    t_approach: float = 1.5  # s
    t_helix: float = 4.0  # s
    t_hold: float = 1.0  # s

    @property
    def t_end(self) -> float:
        return self.t_approach + self.t_helix + self.t_hold

    def as_dict(self):
        return asdict(self)


def _quintic(s):
    """Smooth 0 -> 1 (zero 1st and 2nd derivative at the ends)."""
    s = min(max(s, 0.0), 1.0)
    return s**3 * (10 - 15 * s + 6 * s**2)


def helix_pose(hp: HelixParams, t: float):
    """Reference platform position (m) and roll-pitch-yaw (rad) at time t."""
    start = np.array([hp.radius, 0.0, hp.z_start])
    home = np.array([0.0, 0.0, hp.z_home])
    if t < hp.t_approach:
        s = _quintic(t / hp.t_approach)
        p = home + s * (start - home)
    else:
        s = _quintic((t - hp.t_approach) / hp.t_helix)
        th = 2 * math.pi * s
        p = np.array(
            [
                hp.radius * math.cos(th),
                hp.radius * math.sin(th),
                hp.z_start + (hp.z_end - hp.z_start) * s,
            ]
        )
    return p, np.zeros(3)


# --------------------------------------------------------------------------
# Predicted tracking error
# --------------------------------------------------------------------------
def predicted_error(m: MotorParams, c: PidParams, t, q_ref, tau_load, h: float = 0.0):
    """Quasi-steady joint tracking error e = q_ref - q implied by the gains.

    Plant K/(s (T s + 1)) from voltage to angle (K = K_vel, T = tau_mech plus
    h/2 for the hold of a sampled controller, inductance neglected), control
    u = Kp e + Ki/s e - Kd s q. The load torque acts as an input voltage
    d = R tau_load/(N k_t). With P(s) = s^2 (T s + 1 + K Kd) + K Kp s + K Ki:

        e = s^2 (T s + 1 + K Kd)/P r + s K/P d

    The loop is of type 2: a ramp is followed without error, a constant load
    costs none. Expanded in s (slow references), to the first two orders:

        e = a2 r2 + a3 r3 + (d1 - (Kp/Ki) d2) / Ki
        a2 = (1 + K Kd)/(K Ki),  a3 = T/(K Ki) - (1 + K Kd) Kp/(K Ki^2)

    with r2, r3 the 2nd and 3rd time derivatives of q_ref and d1, d2 the 1st
    and 2nd of d. Arrays: t (n,), q_ref and tau_load (n, 6); derivatives by
    finite differences. Valid once the start transient has died out.
    """
    t = np.asarray(t)
    K, Ki, Kp = m.K_vel, c.Ki, c.Kp
    T = m.tau_mech + h / 2

    def der(x):
        return np.gradient(x, t, axis=0)

    r2 = der(der(q_ref))
    r3 = der(r2)
    d = m.R * np.asarray(tau_load) / (m.N * m.k_t)
    a2 = (1 + K * c.Kd) / (K * Ki)
    a3 = T / (K * Ki) - (1 + K * c.Kd) * Kp / (K * Ki**2)
    return a2 * r2 + a3 * r3 + (der(d) - Kp / Ki * der(der(d))) / Ki
