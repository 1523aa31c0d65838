"""pcr_studies.fmi, the one FMU wrapper: FMI 2.0 and FMI 3.0 archives of the same model
read and driven by the same names, and enumeration texts taken from the model description.

Run: "$(scripts/venv.sh)" -m pytest tests/python/test_fmi.py
"""
import os
import re

import numpy as np
import pytest
from fmpy import read_model_description

from pcr_studies.fmi import Fmu, ModelDescription
from test_fmus import LOAD, MODELS, UNREACHABLE_CASES

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def both(pcr_fmus):
    """{model: (FMI 2.0 path, FMI 3.0 path)}."""
    out = {}
    for m in MODELS:
        fmi3 = os.path.join(ROOT, "target", "fmu", "fmi3", f"{m}.fmu")
        assert os.path.exists(fmi3), fmi3
        out[m] = (pcr_fmus[m], fmi3)
    return out


@pytest.mark.parametrize("model", MODELS)
def test_both_versions_have_the_same_names_shapes_units_and_start_values(both, model):
    two, three = (ModelDescription.read(p) for p in both[model])
    assert not two.fmi3 and three.fmi3
    for causality in ("input", "output", "parameter"):
        names = two.names(causality)
        assert names == three.names(causality), causality
        assert names, causality
        for n in names:
            assert two.shape(n) == three.shape(n), n
            if len({two.unit(e) for e in two.scalar_names(n)}) == 1:  # K's elements have units of their own
                assert two.unit(n) == three.unit(n), n
            if causality != "output":
                assert np.array_equal(two.start(n), three.start(n)), n
    assert two.shape("f_leg") == (6, 3) and two.shape("K") == (6, 6) and two.shape("converged") == ()
    # element names address the same scalar in both
    assert two.start("gravity[3]") == three.start("gravity[3]") == -9.81
    assert two.scalar_names("q_u")[:3] == ["q_u[1,1]", "q_u[1,2]", "q_u[2,1]"]
    with pytest.raises(KeyError):
        three.signal("f_leg[7,1]")
    with pytest.raises(KeyError):
        two.signal("no_such_variable")


@pytest.mark.parametrize("model", MODELS)
def test_both_versions_give_the_same_outputs_bit_for_bit(both, model):
    inputs = ({"p": [0.02, -0.01, 0.47], "rpy": [0.02, -0.01, 0.03]} if model == "PcrInverse"
              else {"q": [0.40, 0.38, 0.41, 0.39, 0.37, 0.42]})
    inputs.update({"F": LOAD[:3], "M": LOAD[3:]})
    got = []
    for path in both[model]:
        with Fmu(path, start_values={"m_platform": 0.3}) as fmu:
            fmu.set(inputs)
            assert fmu.step(0.1)
            outs = fmu.get_all(fmu.info.names("output"))
            one = {n: fmu.get(n) for n in fmu.info.names("output")}
            for n in one:  # one call per type reads what one call per name reads
                assert np.array_equal(outs[n], one[n]), n
            assert fmu.get("tau[4]") == outs["tau"][3]
            assert fmu.get("f_leg[2,3]") == outs["f_leg"][1, 2]
            fmu.set({"F[3]": LOAD[2] - 1.0})  # an element of an array, in either version
            assert np.array_equal(fmu.get("F"), [LOAD[0], LOAD[1], LOAD[2] - 1.0])
            got.append(outs)
    two, three = got
    assert set(two) == set(three)
    for n in two:
        assert np.array_equal(two[n], three[n]), n
    assert isinstance(two["converged"], bool) and two["converged"] is True
    assert two["f_leg"].shape == (6, 3)


def test_directional_jacobian_is_the_same_in_both_versions(both):
    jac = []
    for path in both["PcrForward"]:
        with Fmu(path) as fmu:
            fmu.set({"F": [0.0, 0.0, -2.0]})
            fmu.step(0.1)
            jac.append(fmu.directional_jacobian(["p", "rpy"], ["F", "M"]))
    assert jac[0].shape == (6, 6)
    assert np.allclose(jac[0], jac[1], rtol=0, atol=1e-15 * np.abs(jac[0]).max())


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_failure_texts_come_from_the_declared_enumeration_type(version, tmp_path):
    src = os.path.join(ROOT, "modelDescription", version, "PcrInverse.xml")
    info = ModelDescription(read_model_description(src, validate=False))
    items = info.enumeration("failure")
    assert items[0][0] == "converged" and items[2][0] == "fold" and items[3][0] == "out_of_reach"
    assert all(name and text for name, text in items.values())
    assert "turns back" in info.describe("failure", 2)
    assert info.describe("failure", 99) is None
    assert info.signal("failure").kind == "Integer"
    # without the declared type there is nothing to say
    with open(src, encoding="utf-8") as fh:
        xml = fh.read()
    xml = re.sub(r"<TypeDefinitions>.*?</TypeDefinitions>\s*", "", xml, flags=re.S)
    xml = re.sub(r'<Enumeration declaredType="Failure"/>', "<Integer/>", xml)
    xml = re.sub(r'<Enumeration (name="failure"[^>]*) declaredType="Failure"/>', r"<Int32 \1/>", xml)
    path = tmp_path / "modelDescription.xml"
    path.write_text(xml, encoding="utf-8")
    plain = ModelDescription(read_model_description(str(path), validate=False))
    assert plain.describe("failure", 2) is None
    assert plain.enumeration("failure") == {}


@pytest.mark.parametrize("model", MODELS)
def test_the_fmus_failure_codes_have_texts_when_the_output_is_an_enumeration(both, model):
    for path in both[model]:
        info = ModelDescription.read(path)
        declared = info.variable("failure").declaredType
        assert declared is not None, f"{os.path.basename(path)}: `failure` has no declared type"
        items = info.enumeration("failure")
        assert items and all(name for name, _ in items.values())
        for _, code, _ in UNREACHABLE_CASES:
            assert code in items and info.describe("failure", code), code
