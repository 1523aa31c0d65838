"""FMUs that `pcr fmu` makes for a described robot (docs/robots.md), here
Till's continuum Stewart-Gough benchmark robot `csg_benchmark`: FMI 2.0
(Co-Simulation and Model Exchange) and FMI 3.0 Co-Simulation, with the
binaries of the shipped FMUs in target/fmu/. They pass fmpy's validation,
the FMU Compliance Checker and fmusim (where PCR_FMI_TOOLS names their
folder), fmpy and pcr_studies.fmi.Fmu simulate them to the CLI's answer,
their model descriptions carry the actuators' units, and an FMU whose
robot resource was edited is refused.

Run: "$(scripts/venv.sh)" -m pytest tests/python/test_robot_fmus.py
"""
import json
import os
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from pcr_studies.fmi import Fmu

from conftest import FMU_DIR, MODELS, assert_fmucheck_accepts, assert_fmusim_validates

ROBOT = "csg_benchmark"
#: The benchmark's start pose: x, y, z (m), roll, pitch, yaw (rad).
START = [0.0, 0.02, 0.48, 0.0, 0.0, 0.0]
KINDS = [("fmi2", "2"), ("fmi3", "3")]


def pcr(*args):
    out = subprocess.run([os.environ["PCR_CLI"], *args], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


@pytest.fixture(scope="session")
def csg_fmus(pcr_fmus, tmp_path_factory):
    """{(kind, model): path} of the generated CSG FMUs."""
    d = tmp_path_factory.mktemp("csg_fmus")
    fmus = {}
    for kind, fmi in KINDS:
        for model in MODELS:
            path = d / f"{ROBOT}_{model}_{kind}.fmu"
            problem = "inverse" if model == "PcrInverse" else "forward"
            pcr("--robot", ROBOT, "fmu", "--model", problem, "--fmi", fmi, "--out", str(path),
                "--from", FMU_DIR)
            fmus[(kind, model)] = str(path)
    return fmus


@pytest.fixture(scope="session")
def cli_answer():
    """The CLI's inverse solution at the benchmark's start pose."""
    return json.loads(pcr("--robot", ROBOT, "ik", "--pose", ",".join(map(str, START))))


def test_generated_fmus_validate_in_fmpy(csg_fmus):
    for key, path in csg_fmus.items():
        assert validate_fmu(path) == [], key


def test_generated_fmus_carry_the_robot_and_the_actuators_units(csg_fmus):
    for (kind, model), path in csg_fmus.items():
        md = read_model_description(path)
        assert ROBOT in md.modelName
        assert md.coSimulation.modelIdentifier == model
        names = {v.name: v for v in md.modelVariables}
        # The PACOMA geometry is not a parameter of a described robot.
        assert "E" not in names and "L" not in names and "l1" not in names
        assert "m_platform" in names and "tolerance" in names
        q = names["q"] if kind == "fmi3" else names["q[1]"]
        tau = names["tau"] if kind == "fmi3" else names["tau[1]"]
        assert (q.unit, tau.unit) == ("m", "N"), (kind, model)
        with zipfile.ZipFile(path) as z:
            robot = json.loads(z.read("resources/robot.json"))
        assert [leg["base"]["joint"] for leg in robot["legs"]] == ["prismatic_free_twist"] * 6


@pytest.mark.parametrize("kind", ["fmi2-cs", "fmi2-me", "fmi3-cs"])
def test_fmpy_simulates_the_inverse_fmu_to_the_cli_answer(csg_fmus, cli_answer, kind):
    path = csg_fmus[("fmi3" if kind == "fmi3-cs" else "fmi2", "PcrInverse")]
    fmi_type = "ModelExchange" if kind == "fmi2-me" else "CoSimulation"
    out = ["q"] if kind == "fmi3-cs" else [f"q[{i}]" for i in range(1, 7)]
    res = simulate_fmu(path, fmi_type=fmi_type, stop_time=0.05, output_interval=0.01,
                       output=out + ["converged"])
    assert res["converged"].all()
    q = np.asarray(res["q"][-1]) if kind == "fmi3-cs" else np.array([res[n][-1] for n in out])
    assert np.allclose(q, cli_answer["q"], rtol=0, atol=1e-12), (q, cli_answer["q"])


def test_the_wrapper_drives_both_generated_fmus_round_trip(csg_fmus, cli_answer):
    for kind, _ in KINDS:
        with Fmu(csg_fmus[(kind, "PcrInverse")]) as inv, Fmu(csg_fmus[(kind, "PcrForward")]) as fwd:
            pose = [0.004, 0.018, 0.47, 0.02, -0.01, 0.03]
            inv.set({"p": pose[:3], "rpy": pose[3:], "F": [0.05, 0.0, -0.1]})
            inv.step(0.01)
            q = inv.get("q")
            assert inv.get("converged") and inv.get("stable")
            fwd.set({"q": q, "F": [0.05, 0.0, -0.1]})
            fwd.step(0.01)
            p = np.concatenate([fwd.get("p"), fwd.get("rpy")])
            assert np.max(np.abs(p - pose)) < 1e-8, (kind, p - pose)
            # The forward FMU starts at the home pose's insertion lengths.
            assert np.allclose(fwd.start("q"), cli_answer["q"], atol=1e-12)


def test_an_edited_robot_resource_is_refused(csg_fmus, tmp_path):
    d = extract(csg_fmus[("fmi2", "PcrInverse")], unzipdir=str(tmp_path / "fmu"))
    robot_file = os.path.join(d, "resources", "robot.json")
    robot = json.load(open(robot_file))
    robot["legs"][0]["rod"]["E"] = 100e9
    json.dump(robot, open(robot_file, "w"))
    with pytest.raises(Exception):
        simulate_fmu(d, stop_time=0.01)
    shutil.rmtree(d, ignore_errors=True)




@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("kind", ["cs", "me"])
def test_fmucheck_accepts_the_generated_fmi2_fmus(csg_fmus, tmp_path, model, kind):
    assert_fmucheck_accepts(csg_fmus[("fmi2", model)], kind, tmp_path)


def test_fmusim_validates_the_generated_fmus(csg_fmus):
    for key, path in csg_fmus.items():
        assert_fmusim_validates(path, key)
