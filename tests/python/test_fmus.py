"""PcrForward.fmu and PcrInverse.fmu through fmpy 0.3.32.

Validation and model description against the interface spec, the paper's
helix through simulate_fmu (inverse, then forward fed with its motor angles),
agreement with the Rust library (the `pcr` CLI), FMU state round trips,
directional derivatives against finite differences, failure and recovery.

fmpy conventions used here:
- fmpy's FMU2Slave (here in pcr_studies.fmi.Fmu, as `.raw`) raises FMICallException (fmpy.fmi1) for a status above
  fmi2Warning: e.status == fmi2Discard (2) or fmi2Error (3); warnings pass
  silently, so the tests that need a warning status call the raw C function
  (`slave.raw.dll.fmi2...`, whose ctypes signature fmpy has set).
- simulate_fmu applies the inputs of time t, calls doStep(t, h) and records
  at t + h: a recorded row holds the outputs of the inputs applied one step
  earlier, and recording the inputs too gives the consistent pairs.

Run: "$(scripts/venv.sh)" -m pytest tests/python/test_fmus.py
"""
import csv
import io
import json
import os
import subprocess
import sys
import zipfile
import shutil
from ctypes import c_double, c_uint

import numpy as np
import pytest
from fmpy import dump, extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    fmi2Discard,
    fmi2Error,
    fmi2LastSuccessfulTime,
    fmi2OK,
    fmi2Terminated,
    fmi2Warning,
)
from fmpy.validation import validate_fmu

from pcr_studies import reference
from pcr_studies.fmi import Fmu, ModelDescription

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = ("PcrForward", "PcrInverse")

POSE = ["p[1]", "p[2]", "p[3]", "rpy[1]", "rpy[2]", "rpy[3]"]
Q = [f"q[{i}]" for i in range(1, 7)]
WRENCH = ["F[1]", "F[2]", "F[3]", "M[1]", "M[2]", "M[3]"]
TAU = [f"tau[{i}]" for i in range(1, 7)]
F_LEG = [f"f_leg[{i},{k}]" for i in range(1, 7) for k in range(1, 4)]
Q_U = [f"q_u[{i},{k}]" for i in range(1, 7) for k in range(1, 3)]
QUAT = [f"quat[{k}]" for k in range(1, 5)]
OUTPUTS = {"PcrInverse": Q + TAU + F_LEG + Q_U, "PcrForward": POSE + QUAT + TAU + F_LEG + Q_U}
INPUTS = {"PcrInverse": POSE + WRENCH, "PcrForward": Q + WRENCH}
LOAD = (0.3, -0.2, -2.0, 0.01, -0.02, 0.005)  # F (N), M (N.m), world frame

# model.md: geometry and material of PACOMA, with units.
PACOMA = {
    "b": (0.21841, "m"), "D": (0.0675, "m"), "t": (0.29711, "m"), "d": (0.05374, "m"),
    "l1": (0.23164, "m"), "L": (0.53, "m"), "r": (0.002, "m"), "E": (110.3e9, "Pa"),
    "nu": (0.31, None), "rho": (4428.8, "kg/m3"), "kappa": (1 / 0.3, "1/m"),
    "m_platform": (0.0, "kg"),
}


def spec_variables(model):
    """(name, causality, type, unit) of every variable the interface spec fixes."""
    v = [(n, "input", "Real", "N") for n in WRENCH[:3]] + [(n, "input", "Real", "N.m") for n in WRENCH[3:]]
    v += [(n, "output", "Real", "N.m") for n in TAU] + [(n, "output", "Real", "N") for n in F_LEG]
    v += [(n, "output", "Real", "rad") for n in Q_U]
    v += [("converged", "output", "Boolean", None), ("iterations", "output", "Integer", None),
          ("residual_norm", "output", "Real", None), ("legacy_bcs", "parameter", "Boolean", None),
          ("tolerance", "parameter", "Real", None), ("max_iterations", "parameter", "Integer", None),
          ("rod_steps", "parameter", "Integer", None)]
    v += [("stable", "output", "Boolean", None), ("stability_margin", "output", "Real", "N/m"),
          ("error_estimate", "output", "Real", None), ("branch_changed", "output", "Boolean", None),
          ("continue_on_failure", "parameter", "Boolean", None),
          ("discard_unstable", "parameter", "Boolean", None)]
    units = [["N/m", "N/rad"], ["N.m/m", "N.m/rad"]]
    v += [(f"K[{i},{j}]", "output", "Real", units[(i - 1) // 3][(j - 1) // 3])
          for i in range(1, 7) for j in range(1, 7)]
    v += [(f"n0[{i},{k}]", "output", "Real", "N") for i in range(1, 7) for k in (1, 2, 3)]
    v += [(f"mz[{i}]", "output", "Real", "N.m") for i in range(1, 7)]
    v += [(n, "parameter", "Real", u) for n, (_, u) in PACOMA.items()]
    v += [(f"gravity[{k}]", "parameter", "Real", "m/s2") for k in (1, 2, 3)]
    pose = "output" if model == "PcrForward" else "input"
    motors = "input" if model == "PcrForward" else "output"
    v += [(n, pose, "Real", "m") for n in POSE[:3]] + [(n, pose, "Real", "rad") for n in POSE[3:]]
    v += [(n, motors, "Real", "rad") for n in Q]
    if model == "PcrForward":
        v += [(n, "output", "Real", None) for n in QUAT]
    return v


def helix_table(n=400, duration=2.0, load=LOAD):
    """The paper's helix (reference_paths.json: R = 0.25 m, z 0.40 -> 0.55 m, one
    turn, zero orientation) as fmpy's structured input array, n steps over
    `duration` s (n + 1 rows, the last closing the turn), with a constant load."""
    u = np.zeros(n + 1, dtype=[("time", np.float64)] + [(name, np.float64) for name in POSE + WRENCH])
    u["time"] = np.linspace(0.0, duration, n + 1)
    xyz = reference.closed("helix", n)
    u["p[1]"], u["p[2]"], u["p[3]"] = xyz.T
    for name, value in zip(WRENCH, load):
        u[name] = value
    return u


def columns(table, names):
    return np.column_stack([table[n] for n in names])


# --------------------------------------------------------------------------
# fixtures and helpers
# --------------------------------------------------------------------------
@pytest.fixture(scope="session")
def unpacked(pcr_fmus, tmp_path_factory):
    """{model: (model description, unzip directory)}."""
    return {m: (read_model_description(p), str(extract(p, unzipdir=str(tmp_path_factory.mktemp(m)))))
            for m, p in pcr_fmus.items()}


@pytest.fixture(scope="session")
def pcr_cli():
    """The `pcr` CLI of this checkout: $PCR_CLI (scripts/test.sh builds it and sets it), else
    target/release/pcr (cargo rebuilds it if stale)."""
    exe = os.environ.get("PCR_CLI")
    if not exe:
        subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "pcr"], cwd=ROOT, check=True)
        exe = os.path.join(ROOT, "target", "release", "pcr")

    def run(*args):
        out = subprocess.run([exe, *args], cwd=ROOT, check=True, capture_output=True, text=True)
        return out.stdout

    return run


H = 0.01  # communication step of the tests, s


def vr(s, name):
    """The value reference of an FMI 2.0 scalar."""
    return s.info.signal(name).refs[0]


def make_slave(unpacked, model, logging_on=False, params=None, inputs=None, init=True):
    """A Co-Simulation instance (pcr_studies.fmi.Fmu) of the unzipped model: parameters
    set when instantiated, inputs in initialization mode; its log in `.log`."""
    md, unzipdir = unpacked[model]
    return Fmu(unzipdir, model, start_values=params, inputs=inputs, logging=logging_on, init=init,
               description=ModelDescription(md))


def raw_get_real(s, names):
    """fmi2GetReal's status and values (fmpy would hide a warning)."""
    vrs = (c_uint * len(names))(*[vr(s, n) for n in names])
    out = (c_double * len(names))()
    status = s.raw.dll.fmi2GetReal(s.raw.component, vrs, len(names), out)
    return status, np.array(out[:])


def raw_step(s, h=H):
    """fmi2DoStep's status (fmpy would hide a warning)."""
    status = s.raw.dll.fmi2DoStep(s.raw.component, s.time, h, 1)
    if status <= fmi2Warning:
        s.time += h
    return status


@pytest.fixture
def slaves(unpacked):
    """Factory of Slaves, freed at the end of the test."""
    made = []

    def make(model, **kw):
        s = make_slave(unpacked, model, **kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()


# --------------------------------------------------------------------------
# the archives and their model descriptions
# --------------------------------------------------------------------------
@pytest.mark.parametrize("model", MODELS)
def test_fmpy_validation_reports_no_problems(pcr_fmus, model):
    assert validate_fmu(pcr_fmus[model]) == []


@pytest.mark.parametrize("model", MODELS)
def test_archive_holds_the_binary_docs_and_license_and_needs_only_system_libraries(pcr_fmus, model, tmp_path):
    with zipfile.ZipFile(pcr_fmus[model]) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", f"binaries/linux64/{model}.so", "documentation/index.html"} <= names
        assert any(n.startswith("licenses/") for n in names)
        doc = z.read("documentation/index.html").decode()
        z.extract(f"binaries/linux64/{model}.so", tmp_path)
    for name, *_ in spec_variables(model):
        assert name in doc, f"documentation/index.html does not describe {name}"
    if not shutil.which("readelf"):
        pytest.skip("no readelf")
    so = tmp_path / "binaries" / "linux64" / f"{model}.so"
    dyn = subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True, check=True).stdout
    needed = {line.split("[")[1].split("]")[0] for line in dyn.splitlines() if "(NEEDED)" in line}
    # glibc's libraries, plus libgcc_s (the unwinder of Rust's catch_unwind).
    system = {"libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0", "librt.so.1",
              "ld-linux-x86-64.so.2", "libgcc_s.so.1"}
    assert needed and needed <= system, needed


@pytest.mark.parametrize("model", MODELS)
def test_model_description_has_every_spec_variable_with_causality_type_and_unit(pcr_fmus, model, capsys):
    md = read_model_description(pcr_fmus[model])
    assert md.coSimulation.modelIdentifier == model
    cs = md.coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate and cs.providesDirectionalDerivative
    assert cs.canNotUseMemoryManagementFunctions and not cs.canBeInstantiatedOnlyOncePerProcess
    by_name = {v.name: v for v in md.modelVariables}
    for name, causality, kind, unit in spec_variables(model):
        v = by_name.get(name)
        assert v is not None, f"{model} lacks {name}"
        assert (v.causality, v.type, v.unit) == (causality, kind, unit), name
        assert v.description, f"{name} has no description"
    for name, (value, _) in PACOMA.items():
        assert float(by_name[name].start) == pytest.approx(value, rel=1e-15), name
    assert [float(by_name[f"gravity[{k}]"].start) for k in (1, 2, 3)] == [0.0, 0.0, -9.81]
    assert by_name["legacy_bcs"].start == "false"
    assert by_name["discard_unstable"].start == "false"
    assert int(by_name["rod_steps"].start) == 0  # automatic grid
    # Every output is in ModelStructure and depends on every input
    # (direct feedthrough of a quasi-static model).
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    listed = {u.variable.name: {d.name for d in u.dependencies} for u in md.outputs}
    assert set(listed) == {v.name for v in md.modelVariables if v.causality == "output"}
    for name in OUTPUTS[model]:
        assert listed[name] == inputs, name
    # fmpy.dump lists every input and output with its causality and unit.
    dump(pcr_fmus[model])
    lines = capsys.readouterr().out.splitlines()
    for name, causality, _, unit in spec_variables(model):
        if causality == "parameter":
            continue
        row = [line.split() for line in lines if line.split()[:1] == [name]]
        assert row, f"fmpy.dump does not show {name}"
        assert row[0][1] == causality and (unit is None or unit in row[0]), row[0]


def test_start_values_are_the_home_pose_and_its_motor_angles(pcr_fmus, pcr_cli):
    inv = {v.name: v for v in read_model_description(pcr_fmus["PcrInverse"]).modelVariables}
    fwd = {v.name: v for v in read_model_description(pcr_fmus["PcrForward"]).modelVariables}
    assert [float(inv[n].start) for n in POSE] == [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]
    q_home = json.loads(pcr_cli("ik", "--pose", "0,0,0.5,0,0,0"))["q"]
    assert np.allclose([float(fwd[n].start) for n in Q], q_home, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------
# the helix through simulate_fmu, and the library's numbers
# --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def helix_runs(pcr_fmus):
    u = helix_table()
    h = u["time"][1] - u["time"][0]
    stop = u["time"][-1]
    inv = simulate_fmu(pcr_fmus["PcrInverse"], input=u, stop_time=stop, output_interval=h,
                       output=INPUTS["PcrInverse"] + OUTPUTS["PcrInverse"] + ["converged"])
    uq = np.zeros(len(inv), dtype=[("time", np.float64)] + [(n, np.float64) for n in Q + WRENCH])
    uq["time"] = inv["time"]
    for n in Q + WRENCH:
        uq[n] = inv[n]
    fwd = simulate_fmu(pcr_fmus["PcrForward"], input=uq, stop_time=stop, output_interval=h,
                       output=INPUTS["PcrForward"] + OUTPUTS["PcrForward"] + ["converged"])
    return u, inv, fwd


def test_helix_inverse_then_forward_gives_the_pose_back(helix_runs):
    u, inv, fwd = helix_runs
    assert len(inv) == len(u) and len(fwd) == len(u)
    assert inv["converged"].all() and fwd["converged"].all()
    # The inverse FMU saw the helix (row k holds the inputs of t_{k-1}) ...
    assert np.array_equal(columns(inv, POSE)[1:], columns(u, POSE)[:-1])
    assert np.array_equal(columns(inv, POSE)[0], columns(u, POSE)[0])
    assert np.ptp(inv["p[3]"]) == pytest.approx(0.15 * 399 / 400)  # all but the last point
    # ... and the forward FMU its motor angles, one step later.
    assert np.array_equal(columns(fwd, Q)[1:], columns(inv, Q)[:-1])
    err = np.abs(columns(fwd, POSE)[1:] - columns(inv, POSE)[:-1])
    assert err[:, :3].max() < 1e-8  # m
    assert err[:, 3:].max() < 1e-8  # rad
    # Both FMUs agree on the statics (same load, same configuration).
    for names in (TAU, F_LEG, Q_U):
        assert np.abs(columns(fwd, names)[1:] - columns(inv, names)[:-1]).max() < 1e-7
    # And the legs balance the load: sum f_leg + F = 0.
    f_sum = columns(inv, F_LEG).reshape(-1, 6, 3).sum(axis=1)
    assert np.abs(f_sum + columns(inv, WRENCH[:3])).max() < 1e-9


def read_cli_csv(text):
    """The numeric columns of the CLI's CSV (empty fields, the outputs of a
    failed row, as NaN; the message column left out)."""
    rows = list(csv.DictReader(io.StringIO(text)))
    number = lambda x: float(x) if x != "" else float("nan")
    return {k: np.array([number(r[k]) for r in rows]) for k in rows[0] if k != "message"}


def distinct_rows(table, names):
    """The input rows the FMU solved, in order: consecutive repeats dropped."""
    x = columns(table, names)
    keep = np.r_[True, np.any(x[1:] != x[:-1], axis=1)]
    return x[keep], keep


def test_helix_outputs_equal_the_rust_library_to_1e_12(helix_runs, pcr_cli, tmp_path):
    _, inv, fwd = helix_runs
    for problem, run, inputs, flag, names in (
        ("ik", inv, POSE, "--poses", OUTPUTS["PcrInverse"]),
        ("fk", fwd, Q, "--qs", OUTPUTS["PcrForward"]),
    ):
        x, keep = distinct_rows(run, inputs + WRENCH)
        assert len(x) > 300
        path = tmp_path / f"{problem}.csv"
        head = ["x", "y", "z", "roll", "pitch", "yaw"] if problem == "ik" else [f"q{i}" for i in range(1, 7)]
        np.savetxt(path, x, delimiter=",", header=",".join(head + ["fx", "fy", "fz", "mx", "my", "mz"]),
                   comments="", fmt="%.17g")
        # --jobs 1: the serial run, the same warm sequence as the FMU's, bit
        # for bit (threads agree with it only to 1e-9)
        lib = read_cli_csv(pcr_cli(problem, flag, str(path), "--jobs", "1"))
        assert lib["converged"].all()
        for n in names:
            assert np.abs(run[n][keep] - lib[n]).max() <= 1e-12, (problem, n)


@pytest.mark.parametrize("pose, m_platform", [((0.0, 0.0, 0.5, 0.1745, 0.0, 0.0), 0.0),
                                              ((0.05, -0.03, 0.45, 0.05, -0.1, 0.2), 0.5)])
def test_single_solve_equals_the_cli_json_to_1e_12(slaves, pcr_cli, pose, m_platform):
    arg = lambda v: ",".join(repr(float(x)) for x in v)  # noqa: E731
    ik = json.loads(pcr_cli("ik", "--pose", arg(pose), f"--force={arg(LOAD[:3])}",
                            f"--moment={arg(LOAD[3:])}", "--platform-mass", repr(m_platform)))
    inv = slaves("PcrInverse", params={"m_platform": m_platform},
                 inputs=dict(zip(POSE + WRENCH, pose + LOAD)))
    assert np.abs(inv.get_many(Q) - ik["q"]).max() <= 1e-12
    assert np.abs(inv.get_many(TAU) - ik["tau"]).max() <= 1e-12
    assert np.abs(inv.get_many(F_LEG) - np.ravel(ik["f_leg"])).max() <= 1e-12
    assert np.abs(inv.get_many(Q_U) - np.ravel(ik["q_u"])).max() <= 1e-12
    fk = json.loads(pcr_cli("fk", "--q", arg(ik["q"]), f"--force={arg(LOAD[:3])}",
                            f"--moment={arg(LOAD[3:])}", "--platform-mass", repr(m_platform)))
    fwd = slaves("PcrForward", params={"m_platform": m_platform}, inputs=dict(zip(Q + WRENCH, ik["q"] + list(LOAD))))
    for names, key in ((POSE[:3], "p"), (POSE[3:], "rpy"), (QUAT, "quat"), (TAU, "tau"), (F_LEG, "f_leg")):
        assert np.abs(fwd.get_many(names) - np.ravel(fk[key])).max() <= 1e-12, key
    assert np.abs(fwd.get_many(POSE) - pose).max() < 1e-8


# --------------------------------------------------------------------------
# FMU state
# --------------------------------------------------------------------------
# the start values of PcrForward's q[1..6] (rad): the motor angles of the home pose
HOME_Q = ModelDescription.read(os.path.join(ROOT, "modelDescription", "fmi2", "PcrForward.xml")).start("q").tolist()


def inputs_near_home(model, k):
    """Input k (0, 1, 2, ...) of a short loaded path near the home pose."""
    if model == "PcrInverse":
        x = [0.02 * k, -0.01 * k, 0.5 - 0.01 * k, 0.02 * k, -0.01 * k, 0.03 * k]
        return dict(zip(POSE + WRENCH, x + list(LOAD)))
    x = [q + 0.02 * k * c for q, c in zip(HOME_Q, (1.0, -0.5, 0.8, -1.0, 0.3, 0.6))]
    return dict(zip(Q + WRENCH, x + list(LOAD)))


@pytest.mark.parametrize("model", MODELS)
def test_fmu_state_get_set_reproduces_outputs_and_the_next_step_bit_for_bit(slaves, model):
    s = slaves(model)
    s.set(inputs_near_home(model, 1))
    s.step(H)
    y1 = s.get_many(OUTPUTS[model])
    saved = s.raw.getFMUstate()
    s.set(inputs_near_home(model, 2))
    s.step(H)
    y2 = s.get_many(OUTPUTS[model])
    s.set(inputs_near_home(model, 3))
    s.step(H)
    assert s.get_many(OUTPUTS[model]).tobytes() != y2.tobytes()
    s.raw.setFMUstate(saved)
    s.time = 0.01  # the FMU's time is rolled back too: doStep checks it
    assert s.get_many(OUTPUTS[model]).tobytes() == y1.tobytes()
    s.set(inputs_near_home(model, 2))
    s.step(H)
    assert s.get_many(OUTPUTS[model]).tobytes() == y2.tobytes()
    s.raw.freeFMUstate(saved)


@pytest.mark.parametrize("model", MODELS)
def test_serialized_state_restores_in_another_instance_and_another_process(slaves, unpacked, model, tmp_path):
    a = slaves(model)
    a.set(inputs_near_home(model, 1))
    a.step(H)
    state = a.raw.getFMUstate()
    blob = a.raw.serializeFMUstate(state)
    a.raw.freeFMUstate(state)
    y1 = a.get_many(OUTPUTS[model])
    a.set(inputs_near_home(model, 2))
    a.step(H)
    y2 = a.get_many(OUTPUTS[model])
    # Another instance with another platform mass: the state carries it all.
    b = slaves(model, params={"m_platform": 0.3})
    restored = b.raw.deSerializeFMUstate(blob)
    b.raw.setFMUstate(restored)
    b.raw.freeFMUstate(restored)
    b.time = 0.01
    assert b.get_many(OUTPUTS[model]).tobytes() == y1.tobytes()
    assert b.get_many(["m_platform"])[0] == 0.0
    b.set(inputs_near_home(model, 2))
    b.step(H)
    assert b.get_many(OUTPUTS[model]).tobytes() == y2.tobytes()
    # Another process: the serialized state holds no pointers.
    (tmp_path / "state.bin").write_bytes(blob)
    script = f"""
import sys
from pcr_studies.fmi import Fmu
unzipdir = {unpacked[model][1]!r}
s = Fmu(unzipdir, {model!r})
st = s.deserialize(open({str(tmp_path / "state.bin")!r}, "rb").read(), 0.01)
s.set_state(st)
s.set({inputs_near_home(model, 2)!r})
s.step({H!r})
sys.stdout.write(s.get_many({OUTPUTS[model]!r}).tobytes().hex())
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout
    assert bytes.fromhex(out) == y2.tobytes()


# --------------------------------------------------------------------------
# directional derivatives
# --------------------------------------------------------------------------
FD_STEP = {"m": 1e-5, "rad": 1e-5, "N": 1e-3, "N.m": 1e-4}


def input_unit(name):
    return {"p": "m", "rpy": "rad", "q": "rad", "F": "N", "M": "N.m"}[name.split("[")[0]]


def directional_jacobian(s, unknowns, knowns):
    """Columns J[:, j] = getDirectionalDerivative(unknowns, [known j], [1])."""
    vu = [vr(s, n) for n in unknowns]
    return np.column_stack([s.raw.getDirectionalDerivative(vu, [vr(s, k)], [1.0]) for k in knowns])


def central_differences(s, unknowns, knowns):
    """(y(x + h e_j) - y(x - h e_j)) / 2h, every solve from the same
    converged state (rolled back with fmi2SetFMUstate)."""
    base = s.raw.getFMUstate()
    cols = []
    for k in knowns:
        x0, h = s.get_many([k])[0], FD_STEP[input_unit(k)]
        ys = []
        for x in (x0 + h, x0 - h):
            s.raw.setFMUstate(base)
            s.set({k: x})
            ys.append(s.get_many(unknowns))
            assert s.get("converged")
        cols.append((ys[0] - ys[1]) / (2 * h))
    s.raw.setFMUstate(base)
    s.raw.freeFMUstate(base)
    return np.column_stack(cols)


def assert_columns_close(j_fmu, j_fd, rel):
    """Per column: max |J - J_fd| <= rel * max |J_fd|."""
    scale = np.abs(j_fd).max(axis=0)
    err = np.abs(j_fmu - j_fd).max(axis=0)
    assert (scale > 0).all()
    assert (err <= rel * scale).all(), err / scale


@pytest.mark.parametrize("model", MODELS)
def test_directional_derivatives_match_central_differences(slaves, model):
    # tolerance 1e-12: every perturbed solve takes its Newton step to round-off
    # (with the default 1e-10 a solve may stop 1e-11 short, too coarse for 1e-5).
    s = slaves(model, params={"tolerance": 1e-12}, inputs=inputs_near_home(model, 2))
    unknowns, knowns = OUTPUTS[model], INPUTS[model]
    j = directional_jacobian(s, unknowns, knowns)
    assert_columns_close(j, central_differences(s, unknowns, knowns), 1e-5)
    # A seed over all knowns at once is the same linear combination.
    seed = np.linspace(-1.0, 1.0, len(knowns))
    combined = s.raw.getDirectionalDerivative([vr(s, n) for n in unknowns], [vr(s, k) for k in knowns], list(seed))
    assert np.allclose(combined, j @ seed, rtol=1e-12, atol=1e-15 * np.abs(j).max())
    assert s.raw.getDirectionalDerivative([vr(s, "residual_norm")], [vr(s, knowns[0])], [1.0]) == [0.0]


def test_forward_compliance_is_the_6x6_of_finite_differences_symmetric_and_positive(slaves):
    s = slaves("PcrForward", params={"tolerance": 1e-12})
    c = directional_jacobian(s, POSE, WRENCH)  # d(p, rpy)/d(F, M): m/N, m/(N.m), rad/N, rad/(N.m)
    assert_columns_close(c, central_differences(s, POSE, WRENCH), 1e-5)
    # At the home pose (rpy = 0, so d rpy is the world-frame small rotation)
    # the compliance of a conservative elastic structure is symmetric
    # (Maxwell-Betti) and positive definite (a stable equilibrium).
    assert np.abs(s.get_many(POSE[3:])).max() < 1e-9
    assert np.abs(c - c.T).max() < 1e-8 * np.abs(c).max()
    assert np.linalg.eigvalsh((c + c.T) / 2).min() > 0
    # Three-fold symmetry of the robot about z: equal lateral compliances.
    assert c[0, 0] == pytest.approx(c[1, 1], rel=1e-6)
    assert c[3, 3] == pytest.approx(c[4, 4], rel=1e-6)
    assert c[2, 2] < c[0, 0]  # stiffer along the axis than sideways


K_NAMES = [f"K[{i},{j}]" for i in range(1, 7) for j in range(1, 7)]


def test_stiffness_output_is_the_inverse_of_the_compliance_and_home_is_stable(slaves):
    s = slaves("PcrForward", params={"tolerance": 1e-12})
    c = directional_jacobian(s, POSE, WRENCH)  # at rpy = 0: d(p, theta)/d(F, M)
    k = s.get_many(K_NAMES).reshape(6, 6)
    assert np.abs(k @ c - np.eye(6)).max() < 1e-5
    assert s.get("stable") and not s.get("branch_changed")
    rho = 0.29711 / np.sqrt(3.0)
    d = np.diag([1, 1, 1, 1 / rho, 1 / rho, 1 / rho])
    margin = np.linalg.eigvalsh(d @ ((k + k.T) / 2) @ d).min()
    assert s.get_many(["stability_margin"])[0] == pytest.approx(margin, rel=1e-9)
    assert 0 < s.get_many(["error_estimate"])[0] <= 1e-9


def test_a_load_beyond_buckling_warns_and_discard_unstable_discards(slaves):
    for discard in (False, True):
        s = slaves("PcrForward", params={"discard_unstable": discard}, logging_on=True)
        for fz in np.linspace(-5.0, -45.0, 9):
            s.set({"F[3]": fz})
            assert raw_step(s) == fmi2OK
        s.set({"F[3]": -55.0})
        status = raw_step(s)
        assert status == (fmi2Discard if discard else fmi2Warning)
        text = "refused (discard_unstable = true)" if discard else "returned with stable = false"
        assert s.logged(status, "unstable with the motors held") and s.logged(status, text), s.log
        assert s.get("stable") == discard  # a discarded step keeps the last stable outputs


# --------------------------------------------------------------------------
# failure, recovery, bad input
# --------------------------------------------------------------------------
UNREACHABLE = {"p[3]": 1.6}  # rods 0.53 m and cranks 0.23 m reach ~0.75 m


#: Unreachable poses with the `failure` code and words of the log that say why: beyond
#: the rods' reach, and within it but beyond the workspace boundary (a fold of the branch).
UNREACHABLE_CASES = [(UNREACHABLE, 3, ("unreachable", "reach")),
                     ({"p[1]": 0.1, "p[3]": 0.72}, 2, ("unreachable", "folds back"))]


@pytest.mark.parametrize("bad,code,words", UNREACHABLE_CASES, ids=["out_of_reach", "fold"])
def test_unreachable_pose_discards_keeps_the_outputs_and_a_rollback_recovers(slaves, bad, code, words):
    s = slaves("PcrInverse", logging_on=True)
    names = OUTPUTS["PcrInverse"]
    s.set({"p[3]": 0.48})
    s.step(H)
    good = s.get_many(names)
    assert s.raw.getInteger([vr(s, "failure")])[0] == 0
    saved = s.raw.getFMUstate()
    s.set(bad)
    assert raw_step(s) == fmi2Discard
    assert not s.get("converged")
    assert s.get_many(names).tobytes() == good.tobytes()
    assert s.raw.getBooleanStatus(fmi2Terminated)
    assert s.raw.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.01)
    # the log and the `failure` output give the reason
    assert any(st == fmi2Discard and all(w in m for w in words) for st, _, m in s.log), s.log
    assert s.raw.getInteger([vr(s, "failure")])[0] == code
    # stepFailed: no inputs, no steps (the standard's state table) ...
    with pytest.raises(FMICallException) as e:
        s.set({"p[3]": 0.49})
    assert e.value.status == fmi2Error
    # ... but a rollback to the last good state recovers, leaving no trace of the failure.
    s.raw.setFMUstate(saved)
    s.raw.freeFMUstate(saved)
    s.set({"p[1]": 0.0, "p[3]": 0.49})
    s.step(H)
    assert s.get("converged")
    assert s.raw.getInteger([vr(s, "failure")])[0] == 0
    ref = slaves("PcrInverse")
    for z in (0.48, 0.49):
        ref.set({"p[3]": z})
        ref.step(H)
    assert s.get_many(names).tobytes() == ref.get_many(names).tobytes()


def test_with_continue_on_failure_an_unreachable_pose_warns_holds_and_recovers(slaves):
    s = slaves("PcrInverse")
    s.set({"continue_on_failure": True})  # tunable: allowed in step mode
    s.set({"p[3]": 0.48})
    assert raw_step(s) == fmi2OK
    good = s.get_many(OUTPUTS["PcrInverse"])
    s.set(UNREACHABLE)
    assert raw_step(s) == fmi2Warning
    assert not s.get("converged")
    assert s.get_many(OUTPUTS["PcrInverse"]).tobytes() == good.tobytes()
    assert not s.raw.getBooleanStatus(fmi2Terminated)
    assert s.raw.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.02)
    s.set({"p[3]": 0.49})
    assert raw_step(s) == fmi2OK
    assert s.get("converged")
    assert s.get_many(["q[1]"])[0] != good[0]


def test_in_step_mode_a_failing_read_warns_and_the_next_reachable_input_recovers(slaves):
    s = slaves("PcrInverse")
    q_good = s.get_many(Q)
    s.set({"p[3]": 1.5})  # far above what the rods can reach
    status, held = raw_get_real(s, Q)
    assert status == fmi2Warning and held.tobytes() == q_good.tobytes()
    assert not s.get("converged")
    s.set({"p[3]": 0.49})
    status, q = raw_get_real(s, Q)
    assert status == fmi2OK and s.get("converged")
    assert 0 < np.abs(q - q_good).max() < 0.1


def test_simulate_fmu_ends_cleanly_at_the_last_successful_time(pcr_fmus):
    t = np.linspace(0.0, 1.0, 101)
    u = np.zeros(len(t), dtype=[("time", np.float64), ("p[3]", np.float64)])
    u["time"], u["p[3]"] = t, 0.5 + 1.1 * t  # rises out of reach
    r = simulate_fmu(pcr_fmus["PcrInverse"], input=u, stop_time=1.0, output_interval=0.01,
                     output=["p[3]", "q[1]", "converged"])
    assert 0.05 < r["time"][-1] < 1.0
    assert r["converged"][:-1].all() and not r["converged"][-1]
    assert r["q[1]"][-1] == r["q[1]"][-2]


@pytest.mark.parametrize("model, name", [("PcrInverse", "p[1]"), ("PcrInverse", "M[2]"), ("PcrForward", "q[4]")])
@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_non_finite_input_is_an_error_naming_the_variable(slaves, model, name, value):
    s = slaves(model)  # logging off: errors are logged all the same
    before = s.get_many([name])
    with pytest.raises(FMICallException) as e:
        s.set({name: value})
    assert e.value.status == fmi2Error
    assert s.logged(fmi2Error, name), s.log
    assert s.get_many([name]).tobytes() == before.tobytes()
    s.step(H)  # the instance stays usable
    assert s.get("converged")


@pytest.mark.parametrize("name, bad", [("L", -0.1), ("E", 0.0), ("nu", 0.7), ("max_iterations", -1)])
def test_bad_parameter_is_an_error_at_exit_initialization_mode(slaves, name, bad):
    s = slaves("PcrInverse", init=False)
    s.raw.setupExperiment(startTime=0.0)
    s.set({name: bad})  # accepted here: the robot is checked as a whole
    s.raw.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        s.raw.exitInitializationMode()
    assert e.value.status == fmi2Error
    assert any(st == fmi2Error and "fmi2ExitInitializationMode" in m and name in m for st, _, m in s.log), s.log
    # Still in initialization mode: a good value lets it finish.
    s.set({name: {"L": 0.53, "E": 110.3e9, "nu": 0.31, "max_iterations": 50}[name]})
    s.raw.exitInitializationMode()
    assert s.get("converged")


def test_simulate_fmu_with_a_bad_parameter_raises(pcr_fmus):
    with pytest.raises(FMICallException) as e:
        simulate_fmu(pcr_fmus["PcrForward"], start_values={"r": -0.002}, stop_time=0.1)
    assert e.value.status == fmi2Error


def test_motor_angle_outside_the_limits_warns_and_still_solves(slaves):
    s = slaves("PcrForward", logging_on=True)
    status = s.raw.dll.fmi2SetReal(s.raw.component, (c_uint * 1)(vr(s, "q[3]")), 1, (c_double * 1)(-0.4))
    assert status == fmi2Warning
    assert s.logged(fmi2Warning, "outside")
    s.step(H)
    assert s.get("converged")
