"""The coupling's ServoMotors FMU starts where PcrForward starts: its default
initial angles q0 are the start values of PcrForward's q, which it reads from
the model description in its resources, both when it is built (its model
description's start values) and when it is instantiated (its first outputs).
Run: "$(scripts/venv.sh)" -m pytest tests/python/test_coupling_start.py
"""
import os

import numpy as np
from fmpy import read_model_description, simulate_fmu

from test_coupling import fmu_dir  # noqa: F401  (the fixture that builds the coupling FMUs)
from test_fmus import HOME_Q


def test_servo_motors_start_at_the_start_angles_of_pcr_forward(fmu_dir):  # noqa: F811
    path = os.path.join(fmu_dir, "ServoMotors.fmu")
    start = {v.name: v.start for v in read_model_description(path).modelVariables}
    q0 = [float(start[f"q0[{k + 1}]"]) for k in range(6)]
    assert q0 == HOME_Q
    q = [f"q[{k + 1}]" for k in range(6)]
    res = simulate_fmu(path, stop_time=0.01, output_interval=0.005, output=q)
    first = np.array([res[name][0] for name in q])
    assert np.array_equal(first, HOME_Q), first
