"""ServoMotors: six DC motors with gearbox as an FMI 2.0 Co-Simulation FMU
(exported with pythonfmu). Each motor drives one crank of the PCR.

Inputs   u[i]        V     armature voltage (from the controller)
         tau_load[i] N.m   load torque at the output shaft: connect PcrForward.tau[i]
                           (the torque the motor must apply to hold the crank)
Outputs  q[i]        rad   output shaft angle = crank angle: connect to PcrForward.q[i]
         w[i]        rad/s output shaft speed
         i_a[i]      A     armature current
         tau_m[i]    N.m   electromagnetic torque referred to the output, N k_t i_a
Parameters: R, L, k_t, J_rotor, b_rotor, N, J_load, q0[i] (initial angles).

The outputs are states (no direct feedthrough). A step integrates the linear
motor exactly with the inputs held over the step (zero-order hold).
"""
import os
import xml.etree.ElementTree as ET

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from drive_math import N_MOTORS, MotorParams, motor_matrices, zoh


def home_angles(resources) -> list:
    """The start values of PcrForward's q[1..6] (rad), the motor angles of the home pose
    p = (0, 0, 0.5) m, no rotation, no load (PACOMA defaults): read from its model
    description in the FMU's resources (folder `resources`)."""
    path = os.path.join(resources, "PcrForward.xml")
    var = {sv.get("name"): sv for sv in ET.parse(path).getroot().iter("ScalarVariable")}
    return [float(var[f"q[{k + 1}]"].find("Real").get("start")) for k in range(N_MOTORS)]


class ServoMotors(Fmi2Slave):
    author = "pcr-fmu"
    description = "Six DC servo motors with 100:1 gearbox, referred to the crank (output) shaft"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.p = MotorParams()
        # default start: the home pose's angles; a master sets q0 from PcrInverse
        self.q0 = np.array(home_angles(self.resources), float)
        self.u = np.zeros(N_MOTORS)
        self.tau_load = np.zeros(N_MOTORS)
        self.x = None  # (3, 6): i, w, q; built at the end of initialization
        self._disc = None

        par = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed)
        units = dict(R="Ohm", L="H", k_t="N.m/A", J_rotor="kg.m2", b_rotor="N.m.s/rad", N="1", J_load="kg.m2")
        for name in units:
            self.register_variable(
                Real(
                    name,
                    description=f"motor parameter {name} [{units[name]}]",
                    getter=lambda n=name: getattr(self.p, n),
                    setter=lambda v, n=name: setattr(self.p, n, float(v)),
                    **par,
                )
            )
        for k in range(N_MOTORS):
            self.register_variable(
                Real(f"q0[{k + 1}]", description="initial output angle [rad]",
                     getter=lambda k=k: self.q0[k],
                     setter=lambda v, k=k: self.q0.__setitem__(k, float(v)), **par)
            )
        for k in range(N_MOTORS):
            self.register_variable(
                Real(f"u[{k + 1}]", description="armature voltage [V]", causality=Fmi2Causality.input,
                     getter=lambda k=k: self.u[k], setter=lambda v, k=k: self.u.__setitem__(k, float(v)))
            )
        for k in range(N_MOTORS):
            self.register_variable(
                Real(f"tau_load[{k + 1}]", description="load torque at the output shaft, = PcrForward.tau [N.m]",
                     causality=Fmi2Causality.input, getter=lambda k=k: self.tau_load[k],
                     setter=lambda v, k=k: self.tau_load.__setitem__(k, float(v)))
            )
        out = dict(causality=Fmi2Causality.output, variability=Fmi2Variability.continuous)
        for k in range(N_MOTORS):
            self.register_variable(Real(f"q[{k + 1}]", description="output shaft (crank) angle [rad]",
                                        getter=lambda k=k: self._state()[2, k], **out))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"w[{k + 1}]", description="output shaft speed [rad/s]",
                                        getter=lambda k=k: self._state()[1, k], **out))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"i_a[{k + 1}]", description="armature current [A]",
                                        getter=lambda k=k: self._state()[0, k], **out))
        for k in range(N_MOTORS):
            self.register_variable(Real(f"tau_m[{k + 1}]", description="motor torque at the output shaft, N k_t i_a [N.m]",
                                        getter=lambda k=k: self.p.N * self.p.k_t * self._state()[0, k], **out))

    def _state(self):
        if self.x is None:  # before initialization ends: at rest at q0
            x = np.zeros((3, N_MOTORS))
            x[2] = self.q0
            return x
        return self.x

    def exit_initialization_mode(self):
        self.x = np.zeros((3, N_MOTORS))
        self.x[2] = self.q0

    def do_step(self, current_time, step_size):
        if self.x is None:
            self.exit_initialization_mode()
        if self._disc is None or self._disc[0] != step_size:
            A, B = motor_matrices(self.p)
            self._disc = (step_size,) + zoh(A, B, step_size)
        _, Ad, Bd = self._disc
        v = np.vstack([self.u, self.tau_load])
        self.x = Ad @ self.x + Bd @ v
        return True
