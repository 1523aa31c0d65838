"""HelixReference: the reference platform pose of the paper's helix test as
an FMI 2.0 Co-Simulation FMU (exported with pythonfmu).

Outputs  p[1..3] m, rpy[1..3] rad: the pose at the current time (connect to
PcrInverse.p, PcrInverse.rpy). Home (0, 0, z_home) -> helix start (radius, 0,
z_start) by a quintic blend in t_approach, one helix turn in t_helix (quintic
time law), hold for t_hold.
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from drive_math import HelixParams, helix_pose


class HelixReference(Fmi2Slave):
    author = "pcr-fmu"
    description = "Helix reference pose (R 0.25 m, z 0.40..0.55 m, one turn)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.hp = HelixParams()
        self.time = 0.0
        par = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed)
        units = dict(radius="m", z_start="m", z_end="m", z_home="m", t_approach="s", t_helix="s", t_hold="s")
        for name, unit in units.items():
            self.register_variable(Real(name, description=f"{name} [{unit}]",
                                        getter=lambda n=name: getattr(self.hp, n),
                                        setter=lambda v, n=name: setattr(self.hp, n, float(v)), **par))
        out = dict(causality=Fmi2Causality.output, variability=Fmi2Variability.continuous)
        for k in range(3):
            self.register_variable(Real(f"p[{k + 1}]", description="reference position [m]",
                                        getter=lambda k=k: helix_pose(self.hp, self.time)[0][k], **out))
        for k in range(3):
            self.register_variable(Real(f"rpy[{k + 1}]", description="reference roll, pitch, yaw [rad]",
                                        getter=lambda k=k: helix_pose(self.hp, self.time)[1][k], **out))

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.time = start_time

    def do_step(self, current_time, step_size):
        self.time = current_time + step_size
        return True
