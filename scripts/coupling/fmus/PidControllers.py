"""PidControllers: six PID position controllers as an FMI 2.0 Co-Simulation
FMU (exported with pythonfmu), sampled at the communication points.

Inputs   q_ref[i]  rad  set-point (connect PcrInverse.q[i])
         q[i]      rad  measured angle (connect ServoMotors.q[i])
         w[i]      rad/s measured speed (connect ServoMotors.w[i])
Outputs  u[i]      V    armature voltage (connect ServoMotors.u[i])
         e[i]      rad  error q_ref - q
Parameters Kp [V/rad], Ki [V/(rad.s)], Kd [V.s/rad], u_max [V],
I0[i] [V] (initial integral: the voltage that holds the initial load).

u = sat(Kp e + Ki int e dt - Kd w): the D part acts on the measured speed
(derivative on the measurement); conditional integration (anti-windup).
u is an algebraic function of the current inputs (direct feedthrough);
a step advances the integral and the filter with the inputs held.
"""
import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from drive_math import N_MOTORS, DiscretePid, PidParams, MotorParams, pid_gains

DEFAULT = pid_gains(MotorParams(), omega=60.0)


class PidControllers(Fmi2Slave):
    author = "pcr-fmu"
    description = "Six PID position controllers (voltage output), derivative on measurement"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.par = PidParams(**DEFAULT.as_dict())
        self.pid = DiscretePid(self.par)
        self.q_ref = np.zeros(N_MOTORS)
        self.q = np.zeros(N_MOTORS)
        self.w = np.zeros(N_MOTORS)
        self.I0 = np.zeros(N_MOTORS)
        par = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed)
        units = dict(Kp="V/rad", Ki="V/(rad.s)", Kd="V.s/rad", u_max="V")
        for name, unit in units.items():
            self.register_variable(Real(name, description=f"controller parameter {name} [{unit}]",
                                        getter=lambda n=name: getattr(self.par, n),
                                        setter=lambda v, n=name: setattr(self.par, n, float(v)), **par))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"I0[{k + 1}]", description="initial integral term [V]",
                                        getter=lambda k=k: self.I0[k],
                                        setter=lambda v, k=k: self.I0.__setitem__(k, float(v)), **par))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"q_ref[{k + 1}]", description="angle set-point [rad]",
                                        causality=Fmi2Causality.input, getter=lambda k=k: self.q_ref[k],
                                        setter=lambda v, k=k: self.q_ref.__setitem__(k, float(v))))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"q[{k + 1}]", description="measured angle [rad]",
                                        causality=Fmi2Causality.input, getter=lambda k=k: self.q[k],
                                        setter=lambda v, k=k: self.q.__setitem__(k, float(v))))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"w[{k + 1}]", description="measured speed [rad/s]",
                                        causality=Fmi2Causality.input, getter=lambda k=k: self.w[k],
                                        setter=lambda v, k=k: self.w.__setitem__(k, float(v))))
        out = dict(causality=Fmi2Causality.output, variability=Fmi2Variability.continuous)
        for k in range(N_MOTORS):
            self.register_variable(Real(f"u[{k + 1}]", description="armature voltage [V]",
                                        getter=lambda k=k: self.pid.output(self.q_ref, self.q, self.w)[k], **out))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"e[{k + 1}]", description="error q_ref - q [rad]",
                                        getter=lambda k=k: self.q_ref[k] - self.q[k], **out))

    def exit_initialization_mode(self):
        self.pid = DiscretePid(self.par)
        self.pid.integral = self.I0.copy()

    def do_step(self, current_time, step_size):
        self.pid.advance(self.q_ref, self.q, self.w, step_size)
        return True
