"""The three interfaces of the PCR FMUs, through fmpy and, where the
environment variable PCR_FMI_TOOLS names a folder holding them, the FMU
Compliance Checker (fmuCheck.linux64) and fmusim:

- FMI 2.0 archives (target/fmu/): Co-Simulation and Model Exchange (zero
  continuous states, zero event indicators);
- FMI 3.0 Co-Simulation archives (target/fmu/fmi3/): arrays with
  <Dimension>, adjoint derivatives, FMU states.

Run: "$(scripts/venv.sh)" -m pytest tests/python/test_interfaces.py
"""
import os
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from pcr_studies.fmi import Fmu

from conftest import assert_fmucheck_accepts, assert_fmusim_validates
from test_fmus import HOME_Q, LOAD, MODELS, POSE, Q, WRENCH, helix_table

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="session")
def fmi3_fmus(pcr_fmus):
    """{model: path} of the FMI 3.0 archives (built with the FMI 2.0 ones)."""
    fmus = {m: os.path.join(ROOT, "target", "fmu", "fmi3", f"{m}.fmu") for m in MODELS}
    assert all(os.path.exists(p) for p in fmus.values()), fmus
    return fmus


def all_fmus(pcr_fmus, fmi3_fmus):
    return [("fmi2", m, pcr_fmus[m]) for m in MODELS] + [("fmi3", m, fmi3_fmus[m]) for m in MODELS]


def test_every_fmu_validates_without_problems(pcr_fmus, fmi3_fmus):
    for kind, model, path in all_fmus(pcr_fmus, fmi3_fmus):
        assert validate_fmu(path) == [], (kind, model)


@pytest.mark.parametrize("kind", ["fmi2-cs", "fmi2-me", "fmi3-cs"])
@pytest.mark.parametrize("model", MODELS)
def test_fmpy_simulates_every_fmu_at_its_start_values(pcr_fmus, fmi3_fmus, model, kind):
    path = fmi3_fmus[model] if kind == "fmi3-cs" else pcr_fmus[model]
    fmi_type = "ModelExchange" if kind == "fmi2-me" else "CoSimulation"
    out = "p[3]" if model == "PcrForward" else "q[1]"
    if kind == "fmi3-cs":
        out = "p" if model == "PcrForward" else "q"
    res = simulate_fmu(path, fmi_type=fmi_type, stop_time=0.1, output_interval=0.01,
                       output=[out, "converged"])
    assert len(res) >= 10 and res["converged"].all()
    y = np.asarray(res[out])
    want = 0.5 if model == "PcrForward" else HOME_Q[0]  # the home pose and its angles
    first = y[:, 2] if y.ndim == 2 else y  # FMI 3.0 records the array p[3] as one column of rows
    assert np.allclose(first, want, atol=1e-9), first[:3]


@pytest.mark.parametrize("model", MODELS)
def test_fmi2_archive_declares_co_simulation_and_model_exchange_without_states(pcr_fmus, model):
    md = read_model_description(pcr_fmus[model])
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.coSimulation.modelIdentifier == md.modelExchange.modelIdentifier == model
    assert md.numberOfEventIndicators == 0
    assert md.derivatives == [] and md.numberOfContinuousStates == 0


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_archive_has_the_arrays_with_their_dimensions(fmi3_fmus, model):
    md = read_model_description(fmi3_fmus[model])
    assert md.fmiVersion == "3.0" and md.coSimulation is not None and md.modelExchange is None
    v = {x.name: x for x in md.modelVariables}
    assert [int(d.start) for d in v["f_leg"].dimensions] == [6, 3]
    assert [int(d.start) for d in v["q_u"].dimensions] == [6, 2]
    assert [int(d.start) for d in v["q"].dimensions] == [6]
    assert v["q"].type == "Float64" and v["iterations"].type == "Int32" and v["converged"].type == "Boolean"
    assert v["q"].causality == ("input" if model == "PcrForward" else "output")
    with zipfile.ZipFile(fmi3_fmus[model]) as z:
        xml = z.read("modelDescription.xml").decode()
        assert f"binaries/x86_64-linux/{model}.so" in z.namelist()
    for attr in ("providesDirectionalDerivatives", "providesAdjointDerivatives", "canSerializeFMUState"):
        assert f'{attr}="true"' in xml, attr
    assert 'hasEventMode="false"' in xml


def test_simulate_as_model_exchange_gives_the_pose_back_through_fmi3_forward(pcr_fmus, fmi3_fmus):
    """fmpy runs the FMI 2.0 PcrInverse as Model Exchange with its own solver
    (outputs computed on fmi2GetReal after fmi2SetReal); an FMI 3.0 PcrForward
    slave fed with those motor angles gives the recorded pose back."""
    u = helix_table(n=40, duration=1.0)
    res = simulate_fmu(pcr_fmus["PcrInverse"], fmi_type="ModelExchange", input=u,
                       output=POSE + Q + ["converged"], stop_time=1.0, output_interval=0.025)
    assert len(res) >= 40 and res["converged"].all()
    fwd, vr = slave(fmi3_fmus["PcrForward"], "PcrForward")
    fwd.setFloat64([vr["F"], vr["M"]], list(LOAD))
    err = 0.0
    for k, row in enumerate(res):
        fwd.setFloat64([vr["q"]], [row[n] for n in Q])
        fwd.doStep(k * 0.025, 0.025)
        p = fwd.getFloat64([vr["p"], vr["rpy"]], 6)
        err = max(err, float(np.max(np.abs(np.array(p) - np.array([row[n] for n in POSE])))))
    fwd.terminate()
    fwd.freeInstance()
    assert err < 1e-8, err


def slave(path, model):
    """fmpy's FMU2Slave or FMU3Slave of an initialised pcr_studies.fmi.Fmu, and the value references."""
    f = Fmu(path, model)
    return f.raw, {v.name: v.valueReference for v in f.md.modelVariables}


def test_fmi3_slaves_drive_the_helix_and_the_round_trip_like_fmi2(pcr_fmus, fmi3_fmus):
    inv3, v3 = slave(fmi3_fmus["PcrInverse"], "PcrInverse")
    fwd3, w3 = slave(fmi3_fmus["PcrForward"], "PcrForward")
    inv2, v2 = slave(pcr_fmus["PcrInverse"], "PcrInverse")
    u = helix_table(n=100, duration=1.0)
    h = 0.01
    inv3.setFloat64([v3["F"], v3["M"]], list(LOAD))
    fwd3.setFloat64([w3["F"], w3["M"]], list(LOAD))
    inv2.setReal([v2[n] for n in WRENCH], list(LOAD))
    trip, vs2 = 0.0, 0.0
    for k, row in enumerate(u[:-1]):
        pose = [float(row[n]) for n in POSE]
        inv3.setFloat64([v3["p"], v3["rpy"]], pose)
        event, terminate, early, last = inv3.doStep(k * h, h)
        assert not (event or terminate or early) and abs(last - (k + 1) * h) < 1e-12
        q = inv3.getFloat64([v3["q"]], 6)
        inv2.setReal([v2[n] for n in POSE], pose)
        inv2.doStep(k * h, h)
        vs2 = max(vs2, float(np.max(np.abs(np.array(q) - np.array(inv2.getReal([v2[n] for n in Q]))))))
        fwd3.setFloat64([w3["q"]], q)
        fwd3.doStep(k * h, h)
        back = fwd3.getFloat64([w3["p"], w3["rpy"]], 6)
        trip = max(trip, float(np.max(np.abs(np.array(back) - np.array(pose)))))
        f_leg = inv3.getFloat64([v3["f_leg"]], 18)
        assert abs(sum(f_leg[2::3]) + LOAD[2]) < 1e-6  # sum of leg forces balances F (z)
    for s in (inv3, fwd3, inv2):
        s.terminate()
        s.freeInstance()
    assert vs2 == 0.0, vs2  # one instance core: FMI 3 and FMI 2 agree bit for bit
    assert trip < 1e-9, trip


def test_fmi3_adjoint_is_the_transpose_of_the_directional_derivative(fmi3_fmus):
    for model in MODELS:
        s, vr = slave(fmi3_fmus[model], model)
        outs = ["p", "rpy", "tau", "f_leg"] if model == "PcrForward" else ["q", "tau", "f_leg"]
        ins = ["q", "F", "M"] if model == "PcrForward" else ["p", "rpy", "F", "M"]
        md = read_model_description(fmi3_fmus[model])
        size = {v.name: int(np.prod([int(d.start) for d in v.dimensions])) if v.dimensions else 1
                for v in md.modelVariables}
        n_out, n_in = sum(size[n] for n in outs), sum(size[n] for n in ins)
        rng = np.random.default_rng(11)
        seed_in, seed_out = rng.normal(size=n_in), rng.normal(size=n_out)
        unknowns, knowns = [vr[n] for n in outs], [vr[n] for n in ins]
        jv = np.array(s.getDirectionalDerivative(unknowns, knowns, list(seed_in), n_out))
        jtw = np.array(s.getAdjointDerivative(unknowns, knowns, list(seed_out), n_in))
        assert np.linalg.norm(jv) > 0 and np.linalg.norm(jtw) > 0
        lhs, rhs = float(seed_out @ jv), float(jtw @ seed_in)
        assert abs(lhs - rhs) <= 1e-9 * max(1.0, abs(lhs)), (model, lhs, rhs)
        s.terminate()
        s.freeInstance()


def test_fmi3_serialized_state_restores_outputs_and_the_next_step(fmi3_fmus):
    s, vr = slave(fmi3_fmus["PcrInverse"], "PcrInverse")
    s.setFloat64([vr["p"]], [0.02, -0.01, 0.48])
    s.doStep(0.0, 0.1)
    state = s.getFMUState()
    blob = s.serializeFMUState(state)
    s.freeFMUState(state)
    runs = []
    for _ in range(2):
        restored = s.deserializeFMUState(blob)
        s.setFMUState(restored)
        s.freeFMUState(restored)
        s.setFloat64([vr["p"]], [0.05, 0.01, 0.47])
        s.doStep(0.1, 0.1)
        runs.append(s.getFloat64([vr["q"], vr["tau"]], 12))
    assert runs[0] == runs[1]
    s.terminate()
    s.freeInstance()


def test_fmi3_event_mode_is_refused_at_instantiation(fmi3_fmus):
    md = read_model_description(fmi3_fmus["PcrForward"])
    s = FMU3Slave(guid=md.guid, unzipDirectory=extract(fmi3_fmus["PcrForward"]), modelIdentifier="PcrForward")
    with pytest.raises(Exception):
        s.instantiate(eventModeUsed=True)
    s.instantiate(earlyReturnAllowed=True)  # accepted: a step never returns early
    s.freeInstance()




@pytest.mark.parametrize("kind", ["cs", "me"])
@pytest.mark.parametrize("model", MODELS)
def test_fmu_compliance_checker_reports_nothing(pcr_fmus, model, kind, tmp_path):
    assert_fmucheck_accepts(pcr_fmus[model], kind, tmp_path)


def test_fmusim_validates_every_fmu(pcr_fmus, fmi3_fmus):
    for kind, model, path in all_fmus(pcr_fmus, fmi3_fmus):
        assert_fmusim_validates(path, (kind, model))
