"""The closed loop as an SSP 1.0 system: write the .ssp archive, run it with
fmpy.ssp.simulate_ssp (fmpy 0.3.32).

Archive layout:

    SystemStructure.ssd          the system: 5 components, 42 connections,
                                 parameter bindings inline, units
    resources/HelixReference.fmu, PcrInverse.fmu, PidControllers.fmu,
    resources/ServoMotors.fmu, PcrForward.fmu

What fmpy 0.3.32's SSP support does (fmpy/ssp/simulation.py, read for this):

* It is a fixed-step Jacobi master: every connector starts at 0.0; at each
  step each component in turn gets its inputs from the connector values,
  steps, and its outputs are read *after* the step; then all connections are
  copied. Every connection therefore delays by one step; there is no
  initialization of connected inputs from start values, no iteration and no
  notion of algebraic loops (nor does it need one: every loop is broken by a
  delay). Rows are labelled with the time at the start of the step but hold
  the values after it.
* LinearTransformation on connections is parsed but not applied.
* ParameterBindings are parsed (read_ssd) but simulate_ssp applies only the
  ParameterSet passed as its ``parameter_set`` argument, with names prefixed
  by the component path. :func:`bound_parameters` collects the SSD's own
  bindings into such a set, so the bindings in the file are what is applied.
* Boolean parameter values are converted as ``value != 0.0`` on the string
  read from the XML, so "true" and "false" both become true: the file binds
  Booleans only to true.
* Every declared input connector must be connected (else get_connections
  fails), and a connector declared on a component is set/read each step.

How the system is made to work with that:

* Zero start. At t = 0 PcrInverse gets p = (0, 0, 0), which no leg reaches:
  the binding ``continue_on_failure = true`` makes it hold its start solution
  (the home pose) and return fmi2Warning instead of fmi2Discard (on which fmpy
  stops). PcrForward gets q = 0 (cranks horizontal), a valid configuration.
  The controller's D part uses the measured speed (0 at the start, truly), so
  the zero start costs no derivative kick; its integral starts at the voltage
  that carries the initial load (binding I0[i]).
* No algebraic loop exists: the motor outputs are states, so the loop
  motors -> PcrForward -> motors is broken by the motors; the PCR and PID
  outputs are algebraic in their inputs, and fmpy reads them after the step
  from the inputs set before it, which is a correct evaluation of the
  feedthrough at one-step delay.
* Payload: F[1..3] of both PCR FMUs are bound as parameters (unconnected
  inputs keep bound values).
* Portability: every component's ParameterSet has the one name
  ``PARAMETER_SET`` and the bindings are inline, so an engine that applies
  sets by name applies them all. ssp_master.py is a master that reads the
  file by the standard (all bindings, Booleans "true"/"false", dependencies
  from the FMUs' ModelStructure) and evaluates it Gauss-Seidel.
"""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

from .cosim import LoopConfig, component_parameters, initial_angles
from .wiring import COMPONENTS, CONNECTIONS, FILES

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
for _p, _u in NS.items():
    ET.register_namespace(_p, _u)

# One name for every component's ParameterSet: engines that apply parameter
# sets by name (as some SSP 1.0 engines do) then apply all of them.
PARAMETER_SET = "parameters"

UNITS = {  # name -> SI base-unit exponents
    "m": dict(m="1"),
    "rad": dict(),
    "rad/s": dict(s="-1"),
    "V": dict(kg="1", m="2", s="-3", A="-1"),
    "A": dict(A="1"),
    "N.m": dict(kg="1", m="2", s="-2"),
}

# Extra (unconnected) output connectors, recorded in the results.
RECORDED = {
    "controllers": [f"u[{k}]" for k in range(1, 7)],
    "motors": [f"{b}[{k}]" for b in ("i_a", "tau_m") for k in range(1, 7)],
    "forward": [f"{b}[{k}]" for b in ("p",) for k in range(1, 4)]
    + [f"rpy[{k}]" for k in range(1, 4)],
    "inverse": [f"tau[{k}]" for k in range(1, 7)],
}


def _unit(var):
    base = var.split("[")[0]
    return {
        "p": "m",
        "rpy": "rad",
        "q": "rad",
        "q_ref": "rad",
        "w": "rad/s",
        "u": "V",
        "i_a": "A",
        "tau": "N.m",
        "tau_m": "N.m",
        "tau_load": "N.m",
    }.get(base)


def q(tag):
    p, t = tag.split(":")
    return f"{{{NS[p]}}}{t}"


def write_ssp(path, cfg: LoopConfig, name="PcrClosedLoop"):
    """Write the .ssp for the run ``cfg`` (payload, helix, gains, step)."""
    cfg = LoopConfig(**{**cfg.__dict__, "schedule": "jacobi"})
    q0, tau0 = initial_angles(cfg.fmu_dir, cfg.helix, cfg.payload)
    params = component_parameters(cfg, q0, tau0)

    connectors = {c: {} for c in COMPONENTS}  # component -> {name: kind}
    for con in CONNECTIONS:
        connectors[con.start[0]].setdefault(con.start[1], "output")
        connectors[con.end[0]][con.end[1]] = "input"
    for c, vs in RECORDED.items():
        for v in vs:
            connectors[c].setdefault(v, "output")

    root = ET.Element(q("ssd:SystemStructureDescription"), {"version": "1.0", "name": name})
    system = ET.SubElement(root, q("ssd:System"), {"name": name, "description": (
        "PCR closed loop: helix reference -> PcrInverse -> PID -> DC motors -> PcrForward -> load torque")})
    elements = ET.SubElement(system, q("ssd:Elements"))
    for c in COMPONENTS:
        comp = ET.SubElement(elements, q("ssd:Component"), {
            "name": c, "type": "application/x-fmu-sharedlibrary", "source": f"resources/{FILES[c]}"})
        cons = ET.SubElement(comp, q("ssd:Connectors"))
        for v, kind in connectors[c].items():
            con = ET.SubElement(cons, q("ssd:Connector"), {"name": v, "kind": kind})
            unit = _unit(v)
            ET.SubElement(con, q("ssc:Real"), {"unit": unit} if unit else {})
        bindings = ET.SubElement(comp, q("ssd:ParameterBindings"))
        binding = ET.SubElement(bindings, q("ssd:ParameterBinding"))
        values = ET.SubElement(binding, q("ssd:ParameterValues"))
        pset = ET.SubElement(values, q("ssv:ParameterSet"), {"version": "1.0", "name": PARAMETER_SET})
        plist = ET.SubElement(pset, q("ssv:Parameters"))
        for pname, value in params[c].items():
            par = ET.SubElement(plist, q("ssv:Parameter"), {"name": pname})
            if isinstance(value, (bool, np.bool_)):
                if not value:
                    raise ValueError("fmpy 0.3.32 reads every Boolean binding as true")
                ET.SubElement(par, q("ssv:Boolean"), {"value": "true"})
            else:
                ET.SubElement(par, q("ssv:Real"), {"value": repr(float(value))})
    conns = ET.SubElement(system, q("ssd:Connections"))
    for con in CONNECTIONS:
        (a, av), (b, bv) = con.start, con.end
        el = ET.SubElement(conns, q("ssd:Connection"), {
            "startElement": a, "startConnector": av, "endElement": b, "endConnector": bv})
        if (con.factor, con.offset) != (1.0, 0.0):
            ET.SubElement(el, q("ssc:LinearTransformation"),
                          {"factor": repr(con.factor), "offset": repr(con.offset)})
    units = ET.SubElement(root, q("ssd:Units"))
    for u, exps in UNITS.items():
        unit = ET.SubElement(units, q("ssc:Unit"), {"name": u})
        ET.SubElement(unit, q("ssc:BaseUnit"), exps)
    ET.SubElement(root, q("ssd:DefaultExperiment"), {"startTime": "0", "stopTime": repr(cfg.helix.t_end)})
    ET.indent(root)
    ssd = b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8")

    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        for c in COMPONENTS:
            z.write(os.path.join(cfg.fmu_dir, FILES[c]), f"resources/{FILES[c]}")
    return path


def bound_parameters(ssp_path):
    """The SSD's own ParameterBindings as the prefixed ParameterSet that
    fmpy.ssp.simulate_ssp applies (it does not apply the file's bindings)."""
    from fmpy.ssp.ssd import ParameterSet, read_ssd, find_components

    ssd = read_ssd(ssp_path)
    out = ParameterSet(name="bindings")
    for comp in find_components(ssd.system):
        for binding in comp.parameterBindings:
            prefix = binding.prefix or ""
            for pset in binding.parameterValues:
                for par in pset.parameters:
                    par.name = f"{comp.name}.{prefix}{par.name}"
                    out.parameters.append(par)
    return out


def stop_time(ssp_path):
    with zipfile.ZipFile(ssp_path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    return float(root.find("ssd:DefaultExperiment", NS).get("stopTime"))


def run_ssp(ssp_path, step_size):
    """simulate_ssp with the file's parameter bindings; returns the structured
    array of fmpy (fields 'time' and 'component.connector')."""
    from fmpy.ssp.simulation import simulate_ssp

    return simulate_ssp(ssp_path, stop_time=stop_time(ssp_path), step_size=step_size,
                        parameter_set=bound_parameters(ssp_path))
