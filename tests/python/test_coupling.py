"""The PCR FMUs in a closed loop with pythonfmu motor and PID FMUs,
in the fast mode (4 ms steps, helix in 3 s): Python master, SSP file run by
fmpy.ssp.simulate_ssp, and the C program.

Needs target/fmu/{PcrForward,PcrInverse}.fmu (scripts/build_fmus.sh) and
builds the coupling FMUs (scripts/build_coupling_fmus.sh) when missing.
Run: "$(scripts/venv.sh)" -m pytest tests/python/test_coupling.py
"""
import os
import shutil
import subprocess

import numpy as np
import pytest

from pcr_studies.coupling.cosim import LoopConfig, run_loop
from pcr_studies.coupling.drive_math import HelixParams, MotorParams, predicted_error, pid_gains
from pcr_studies.coupling.run import PAYLOAD, c_columns, fast_config, path_error, run_c, ssp_positions
from pcr_studies.coupling.ssp import NS, PARAMETER_SET, run_ssp, write_ssp
from pcr_studies.coupling.ssp_master import read_system, simulate_ssp_gauss_seidel
from pcr_studies.coupling.wiring import CONNECTIONS, FILES, gauss_seidel_stages, output_dependencies

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

FMU_DIR = os.path.join(ROOT, "target", "fmu")
COUPLING_FMUS = ("ServoMotors", "PidControllers", "HelixReference")


@pytest.fixture(scope="module")
def fmu_dir(coupling_fmu_dir):
    return coupling_fmu_dir


@pytest.fixture(scope="module")
def runs(fmu_dir):
    return {
        "no load": run_loop(fast_config(fmu_dir)),
        "payload": run_loop(fast_config(fmu_dir, payload=PAYLOAD)),
    }


def test_coupling_fmus_pass_fmpy_validation(fmu_dir):
    from fmpy.validation import validate_fmu

    for m in COUPLING_FMUS:
        assert validate_fmu(os.path.join(fmu_dir, f"{m}.fmu")) == [], m


def test_loop_tracks_the_helix_with_the_error_the_gains_imply(runs):
    r = runs["no load"]
    cfg = fast_config(FMU_DIR)
    assert r["converged"].all()
    e = r["q_ref"] - r["q"]
    ep = predicted_error(cfg.motor, cfg.pid, r["t"], r["q_ref"], r["tau"], h=cfg.h)
    moving = r["t"] > 0.2  # after the start transient
    # The error follows the quasi-steady value of the type-2 loop ...
    assert np.abs(e - ep)[moving].max() < 0.2 * np.abs(e).max()
    assert 0.8 < np.abs(e).max() / np.abs(ep).max() < 1.2
    # ... which is zero at rest: the integral takes the load.
    assert np.abs(e[-1]).max() < 1e-6
    # and the platform stays on the path to a few mm.
    assert path_error(r).max() < 6e-3
    assert path_error(r)[-1] < 1e-6


def test_payload_raises_motor_torques_by_the_statics(runs):
    r0, r5 = runs["no load"], runs["payload"]
    assert r5["converged"].all()
    rise_motor = r5["tau_m"] - r0["tau_m"]  # N k_t i_a
    rise_statics = r5["tau_ref"] - r0["tau_ref"]  # PcrInverse at the reference pose
    assert np.abs(rise_statics).max() > 0.3  # 5 N on 0.23 m cranks: a real rise
    # At rest (end of the hold) the motors carry exactly the static torque.
    hold = r0["t"] > r0["t"][-1] - 0.25
    assert np.abs(rise_motor - rise_statics)[hold].max() < 1e-6
    # While moving, inertia and tracking error change it by a few percent only.
    moving = r0["t"] > 0.2
    assert np.abs(rise_motor - rise_statics)[moving].max() < 0.05 * np.abs(rise_statics).max()


@pytest.fixture(scope="module")
def ssp_run(fmu_dir, tmp_path_factory):
    path = str(tmp_path_factory.mktemp("ssp") / "PcrClosedLoop.ssp")
    cfg = fast_config(fmu_dir)
    write_ssp(path, cfg)
    return path, run_ssp(path, cfg.h)


def test_ssp_is_a_valid_archive_that_fmpy_reads(ssp_run):
    from fmpy.ssp.ssd import find_components, read_ssd

    path, _ = ssp_run
    ssd = read_ssd(path, validate=True)  # schema validation
    names = [c.name for c in find_components(ssd.system)]
    assert names == ["reference", "inverse", "controllers", "motors", "forward"]
    assert len(ssd.system.connections) == 42  # 6 pose + 6 x 6 joint signals


def test_ssp_run_is_the_jacobi_master_and_agrees_with_gauss_seidel(fmu_dir, ssp_run, runs):
    _, res = ssp_run
    jac = run_loop(fast_config(fmu_dir, schedule="jacobi"))
    n = min(len(res), len(jac["t"]))
    # Same system, same schedule: equal to rounding and solver tolerance.
    assert np.abs(ssp_positions(res)[:n] - jac["p"][:n]).max() < 1e-8
    q_ssp = np.stack([res[f"motors.q[{k}]"] for k in range(1, 7)], axis=1)
    assert np.abs(q_ssp[:n] - jac["q"][:n]).max() < 1e-8
    # Against the Gauss-Seidel master: fmpy delays each connection by a step,
    # so the platform lags by about a step: bound 2 v_max h.
    gs = runs["no load"]
    h = fast_config(fmu_dir).h
    v_max = np.linalg.norm(np.gradient(gs["p_ref"], gs["t"], axis=0), axis=1).max()
    d = np.linalg.norm(ssp_positions(res)[1:n] - gs["p"][1:n], axis=1)
    assert d.max() < 2 * v_max * h
    assert d[-1] < 1e-6  # both at rest at the end point


def test_every_component_binds_one_parameter_set_name_inline(ssp_run):
    import xml.etree.ElementTree as ET
    import zipfile

    path, _ = ssp_run
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    comps = root.findall("ssd:System/ssd:Elements/ssd:Component", NS)
    sets = [c.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS) for c in comps]
    assert all(len(b) == 1 and b[0].get("source") is None for b in sets)  # inline
    names = {p.get("name") for c in comps for p in c.iter(f"{{{NS['ssv']}}}ParameterSet")}
    assert names == {PARAMETER_SET}


@pytest.mark.parametrize("load", ["no load", "payload"])
def test_a_standard_reading_gauss_seidel_engine_gives_the_python_masters_path(fmu_dir, runs, load, tmp_path):
    """The SSP file in another engine (ssp_master.py: every binding applied,
    dependencies from the FMUs, no delays) gives the Gauss-Seidel master's
    platform path: with the payload, the bound F of both PCR FMUs, the helix
    timing and the gains all reach their components."""
    cfg = fast_config(fmu_dir, payload=PAYLOAD if load == "payload" else (0.0, 0.0, 0.0))
    path = write_ssp(str(tmp_path / "loop.ssp"), cfg)
    res = simulate_ssp_gauss_seidel(path, cfg.h)
    gs = runs[load]
    n = min(len(res), len(gs["t"]))
    assert n == len(gs["t"])
    p = ssp_positions(res)[:n]
    d = np.linalg.norm(p - gs["p"][:n], axis=1)
    assert d[5:].max() < 1e-4, d.max()  # 0.1 mm after the first steps
    q = np.stack([res[f"motors.q[{k}]"] for k in range(1, 7)], axis=1)
    assert np.abs(q - gs["q"][:n]).max() < 1e-8


@pytest.fixture(scope="module")
def dependencies(fmu_dir):
    from fmpy import read_model_description

    return {c: output_dependencies(read_model_description(os.path.join(fmu_dir, f), validate=False))
            for c, f in FILES.items()}


def test_gauss_seidel_stages_set_every_input_before_the_outputs_that_depend_on_it(dependencies):
    stages = gauss_seidel_stages(CONNECTIONS, dependencies)
    assert sorted(map(repr, (c for s in stages for c in s))) == sorted(map(repr, CONNECTIONS))
    connected = {c.end for c in CONNECTIONS}
    set_before = set()
    for stage in stages:
        for c in stage:
            comp, out = c.start
            needs = {(comp, i) for i in dependencies[comp][out]} & connected
            assert needs <= set_before, (c, needs - set_before)
        set_before |= {c.end for c in stage}
    # Nothing is delayed: the PCR outputs are read after their inputs are set.
    first = {c.start for c in stages[0]}
    assert ("forward", "tau[1]") not in first and ("inverse", "q[1]") not in first


def test_an_algebraic_loop_is_refused(dependencies):
    # Motors whose angle depends on their load torque close the loop
    # motors -> PcrForward -> motors without a state in it.
    deps = dict(dependencies, motors={o: ["tau_load[1]"] for o in dependencies["motors"]})
    with pytest.raises(ValueError, match="algebraic loop"):
        gauss_seidel_stages(CONNECTIONS, deps)


def test_the_ssp_file_holds_the_wiring_the_masters_run(ssp_run, tmp_path):
    import zipfile

    path, _ = ssp_run
    with zipfile.ZipFile(path) as z:
        z.extractall(tmp_path)
    comps, conns, _, _ = read_system(str(tmp_path))
    assert list(comps) == list(FILES)
    assert conns == list(CONNECTIONS)


@pytest.fixture(scope="module")
def c_program(tmp_path_factory):
    import fmpy

    gcc = shutil.which("gcc") or shutil.which("cc")
    assert gcc, "a C compiler is needed"
    exe = str(tmp_path_factory.mktemp("c") / "coupled_loop")
    include = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
    src = os.path.join(ROOT, "scripts", "coupling", "c", "coupled_loop.c")
    subprocess.run([gcc, "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-I", include, src, "-ldl", "-lm",
                    "-o", exe], check=True)
    return exe


def test_c_program_runs_green_and_matches_the_python_master(fmu_dir, runs, c_program):
    cfg = fast_config(fmu_dir, payload=PAYLOAD)
    proc, data = run_c(c_program, fmu_dir, cfg, PAYLOAD[2])
    assert proc.returncode == 0, proc.stdout + proc.stderr
    r = runs["payload"]
    assert len(data) == len(r["t"])
    assert np.abs(c_columns(data, "p", 3) - r["p"]).max() < 1e-8
    assert np.abs(c_columns(data, "tau_m", 6) - r["tau_m"]).max() < 1e-6


def test_c_program_takes_every_model_number_from_its_arguments(fmu_dir, c_program):
    """Another motor, other gains and another helix, given to the Python
    master and the C program alike: the same path."""
    motor = MotorParams(J_load=8e-3, R=2.0, k_t=0.03)
    helix = HelixParams(radius=0.2, z_start=0.42, z_end=0.5, z_home=0.48, t_approach=0.4, t_helix=0.8,
                        t_hold=0.2)
    cfg = LoopConfig(fmu_dir=fmu_dir, h=5e-3, helix=helix, motor=motor, pid=pid_gains(motor, omega=45.0),
                     payload=(0.0, 0.0, -3.0))
    r = run_loop(cfg)
    proc, data = run_c(c_program, fmu_dir, cfg, -3.0)
    assert data is not None and len(data) == len(r["t"]), proc.stderr
    assert np.abs(c_columns(data, "p_ref", 3) - r["p_ref"]).max() < 1e-12
    assert np.abs(c_columns(data, "p", 3) - r["p"]).max() < 1e-8
    assert np.abs(c_columns(data, "u", 6) - r["u"]).max() < 1e-6


def test_c_program_refuses_a_missing_or_unknown_argument(fmu_dir, c_program, tmp_path):
    from pcr_studies.coupling.run import c_parameters

    args = [f"{k}={v!r}" for k, v in c_parameters(fast_config(fmu_dir), 0.0).items()]
    fwd, inv, csv = (str(tmp_path / n) for n in ("fwd", "inv", "out.csv"))
    for bad, message in ((args[1:], "missing parameter h=VALUE"), (args + ["J=1"], 'unknown parameter "J"'),
                         (args[:-1] + ["u_max=volts"], "u_max")):
        proc = subprocess.run([c_program, fwd, inv, csv, *bad], capture_output=True, text=True)
        assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert not os.path.exists(csv)
