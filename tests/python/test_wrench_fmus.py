"""PcrWrench.fmu (wrench sensing) through fmpy 0.3.32, the FMU Compliance
Checker and fmusim: the shipped FMUs for PACOMA and those `pcr fmu --model
wrench` makes for `csg_benchmark`, FMI 2.0 (Co-Simulation and Model
Exchange) and FMI 3.0 Co-Simulation. They validate; fmpy simulates them to
the wrench of an inverse solve (1e-6 N, 1e-7 N.m) and to the answer of
`pcr wrench`; efforts no wrench explains make a step discard with the last
estimate kept.

Run: PCR_FMI_TOOLS=DIR "$(scripts/venv.sh)" -m pytest tests/python/test_wrench_fmus.py
"""
import json
import os
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2Discard
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, assert_fmucheck_accepts, assert_fmusim_validates

KINDS = [("fmi2", "2"), ("fmi3", "3")]
#: robot: (pose x,y,z,roll,pitch,yaw (m, rad), force (N), moment (N.m), tau_std)
CASES = {
    "pacoma": ([0.02, -0.01, 0.48, 0.05, -0.03, 0.08], [1.0, -0.5, -3.0], [0.05, 0.02, -0.03], 0.01),
    "csg_benchmark": ([0.01, 0.03, 0.47, 0.0, 0.0, 0.0], [0.3, -0.2, -0.5], [0.01, -0.02, 0.005], 0.002),
}
F = [f"F[{k}]" for k in range(1, 4)]
M = [f"M[{k}]" for k in range(1, 4)]
COV = [f"W_cov[{i},{j}]" for i in range(1, 7) for j in range(1, 7)]


def pcr(*args, check=True):
    out = subprocess.run([os.environ["PCR_CLI"], *args], capture_output=True, text=True, timeout=300)
    if check:
        assert out.returncode == 0, out.stderr
    return out


def nums(v):
    return ",".join(repr(float(x)) for x in v)


@pytest.fixture(scope="session")
def wrench_fmus(pcr_fmus, tmp_path_factory):
    """{(robot, kind): path}: the shipped PACOMA FMUs and the generated CSG ones."""
    d = tmp_path_factory.mktemp("wrench_fmus")
    fmus = {("pacoma", "fmi2"): os.path.join(FMU_DIR, "PcrWrench.fmu"),
            ("pacoma", "fmi3"): os.path.join(FMU_DIR, "fmi3", "PcrWrench.fmu")}
    for kind, fmi in KINDS:
        path = d / f"csg_benchmark_PcrWrench_{kind}.fmu"
        pcr("--robot", "csg_benchmark", "fmu", "--model", "wrench", "--fmi", fmi, "--out", str(path),
            "--from", FMU_DIR)
        fmus[("csg_benchmark", kind)] = str(path)
    for p in fmus.values():
        assert os.path.exists(p), p
    return fmus


@pytest.fixture(scope="session")
def samples():
    """{robot: (q, tau, load, tau_std)} from `pcr ik` under the case's load."""
    out = {}
    for robot, (pose, force, moment, std) in CASES.items():
        ik = json.loads(pcr("--robot", robot, "ik", "--pose", nums(pose), f"--force={nums(force)}",
                            f"--moment={nums(moment)}").stdout)
        out[robot] = (ik["q"], ik["tau"], force + moment, [std] * 6)
    return out




def test_fmpy_validates_every_wrench_fmu(wrench_fmus):
    for key, path in wrench_fmus.items():
        assert validate_fmu(path) == [], key
        md = read_model_description(path)
        names = {v.name: v for v in md.modelVariables}
        if key[1] == "fmi2":
            assert names["tau[1]"].causality == "input"
            assert names["F[1]"].causality == "output"
            assert names["W_cov[6,6]"].causality == "output"
            assert names["tau_std[1]"].causality == "parameter"
        else:
            assert names["tau"].causality == "input" and names["W_cov"].causality == "output"


@pytest.mark.parametrize("robot", list(CASES))
@pytest.mark.parametrize("kind", ["cs", "me"])
def test_fmucheck_accepts_the_fmi2_wrench_fmus(wrench_fmus, tmp_path, robot, kind):
    assert_fmucheck_accepts(wrench_fmus[(robot, "fmi2")], kind, tmp_path)


def test_fmusim_validates_every_wrench_fmu(wrench_fmus):
    for key, path in wrench_fmus.items():
        assert_fmusim_validates(path, key)


def start_values(kind, q, tau, std):
    if kind == "fmi2":
        s = {f"q[{i + 1}]": q[i] for i in range(6)}
        s.update({f"tau[{i + 1}]": tau[i] for i in range(6)})
        s.update({f"tau_std[{i + 1}]": std[i] for i in range(6)})
        return s
    return {"q": q, "tau": tau, "tau_std": std}


def outputs(kind):
    """The outputs to record: scalars in FMI 2.0, whole arrays in FMI 3.0."""
    if kind == "fmi2":
        return F + M + COV + ["converged"]
    return ["F", "M", "W_cov", "converged"]


def column(result, name, kind):
    """The recorded values of scalar `name` (`F[2]`) of a result of either version."""
    if kind == "fmi2" or "[" not in name:
        return np.asarray(result[name])
    base, index = name[:-1].split("[")
    idx = tuple(int(i) - 1 for i in index.split(","))
    return np.asarray(result[base])[(slice(None),) + idx]


@pytest.mark.parametrize("robot", list(CASES))
@pytest.mark.parametrize("kind", ["fmi2", "fmi3"])
def test_fmpy_simulates_the_wrench_of_ik_and_of_the_cli(wrench_fmus, samples, robot, kind):
    q, tau, load, std = samples[robot]
    path = wrench_fmus[(robot, kind)]
    result = simulate_fmu(path, fmi_type="CoSimulation", stop_time=0.02, output_interval=0.01,
                          start_values=start_values(kind, q, tau, std), output=outputs(kind))
    sensed = np.array([column(result, n, kind)[-1] for n in F + M])
    assert np.all(column(result, "converged", kind))
    assert np.max(np.abs(sensed[:3] - load[:3])) < 1e-6, sensed
    assert np.max(np.abs(sensed[3:] - load[3:])) < 1e-7, sensed
    cli = json.loads(pcr("--robot", robot, "wrench", "--q", nums(q), "--tau", nums(tau),
                         "--tau-std", nums(std)).stdout)
    assert np.max(np.abs(sensed - np.array(cli["F"] + cli["M"]))) < 1e-9
    cov = np.array([column(result, n, kind)[-1] for n in COV]).reshape(6, 6)
    want = np.array(cli["W_cov"])
    assert np.max(np.abs(cov - want)) <= 1e-9 * np.max(np.abs(want))
    assert np.all(np.diag(cov) > 0)


def test_efforts_no_wrench_explains_discard_the_step_and_keep_the_estimate(wrench_fmus, samples, tmp_path):
    q, tau, load, std = samples["pacoma"]
    path = wrench_fmus[("pacoma", "fmi2")]
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(path, unzipdir=str(tmp_path / "fmu"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="PcrWrench",
                  instanceName="wrench")
    s.instantiate()
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr[f"q[{i}]"] for i in range(1, 7)], q)
        s.setReal([vr[f"tau[{i}]"] for i in range(1, 7)], tau)
        s.exitInitializationMode()
        s.doStep(0.0, 0.01)
        good = s.getReal([vr[n] for n in F + M])
        assert np.max(np.abs(np.array(good) - load)) < 1e-6
        s.setReal([vr[f"tau[{i}]"] for i in range(1, 7)], [1e3] * 6)
        with pytest.raises(FMICallException) as e:
            s.doStep(0.01, 0.01)
        assert e.value.status == fmi2Discard
        assert s.getBoolean([vr["converged"]]) == [False]
        assert s.getInteger([vr["failure"]])[0] in (1, 2)
        assert s.getReal([vr[n] for n in F + M]) == good
    finally:
        s.terminate()
        s.freeInstance()
