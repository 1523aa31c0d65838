"""A fixed-step SSP 1.0 master that reads the file as the standard says,
with Gauss-Seidel evaluation of the feedthrough at each communication point.

    from pcr_studies.coupling.ssp_master import simulate_ssp_gauss_seidel
    res = simulate_ssp_gauss_seidel("target/coupling/PcrClosedLoop.ssp", step_size=4e-3)

What it reads from SystemStructure.ssd (and nothing else):

* every ``ssd:Component`` (FMI 2.0 Co-Simulation FMU under ``source``), its
  ``ssd:Connectors``;
* every ``ssd:ParameterBinding`` of a component, applied before
  initialization: inline ``ssd:ParameterValues`` or an ``.ssv`` file named by
  ``source``, with its ``prefix``; ``ssv:Real``, ``ssv:Integer`` and
  ``ssv:Boolean`` (``"true"``/``"false"``) values. All parameter sets of a
  binding are applied, whatever their names;
* every ``ssd:Connection``, with its ``ssc:LinearTransformation``
  (factor, offset) if given;
* ``ssd:DefaultExperiment`` for start and stop time.

The algorithm, at every communication point t_k: inputs are set from their
connections in dependency order: an output is read as soon as every input it
depends on (the FMU's ``ModelStructure/Outputs``; no ``dependencies``
attribute means all inputs) and that is connected has been set at t_k
(unconnected inputs keep their bound or start values). Outputs without feedthrough
(states) are thus read first, algebraic outputs after their inputs, and no
connection is delayed; an algebraic loop is an error. Then every FMU steps
from t_k to t_k + h. Row k holds the connector values at t_k. The order is
:func:`.wiring.gauss_seidel_stages` of the file's connections, the one the
Python master derives from its own.

fmpy.ssp.simulate_ssp (0.3.32) is the odd one out: a Jacobi master whose
connections all delay by one step (see ssp.py).
"""
from __future__ import annotations

import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

from ..fmi import Fmu
from .wiring import Connection, evaluate, gauss_seidel_stages, output_dependencies

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}


def _parameters(pset):
    """(name, value) of every parameter of an ssv:ParameterSet element."""
    out = []
    for par in pset.findall("ssv:Parameters/ssv:Parameter", NS):
        name = par.get("name")
        for tag, conv in (("Real", float), ("Integer", int), ("Boolean", lambda s: s.strip() in ("true", "1"))):
            el = par.find(f"ssv:{tag}", NS)
            if el is not None:
                out.append((name, conv(el.get("value"))))
    return out


def read_system(root_dir):
    """Components, bindings, connections and the experiment of the SSD."""
    root = ET.parse(os.path.join(root_dir, "SystemStructure.ssd")).getroot()
    system = root.find("ssd:System", NS)
    comps = {}
    for c in system.findall("ssd:Elements/ssd:Component", NS):
        params = []
        for b in c.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            prefix = b.get("prefix", "")
            if b.get("source"):
                psets = [ET.parse(os.path.join(root_dir, b.get("source"))).getroot()]
            else:
                psets = b.findall("ssd:ParameterValues/ssv:ParameterSet", NS)
            for pset in psets:
                params += [(prefix + n, v) for n, v in _parameters(pset)]
        comps[c.get("name")] = {
            "source": os.path.join(root_dir, c.get("source")),
            "connectors": {k.get("name"): k.get("kind") for k in c.findall("ssd:Connectors/ssd:Connector", NS)},
            "parameters": params,
        }
    conns = []
    for k in system.findall("ssd:Connections/ssd:Connection", NS):
        lt = k.find("ssc:LinearTransformation", NS)
        factor, offset = (1.0, 0.0) if lt is None else (float(lt.get("factor", 1)), float(lt.get("offset", 0)))
        conns.append(Connection((k.get("startElement"), k.get("startConnector")),
                                (k.get("endElement"), k.get("endConnector")), factor, offset))
    exp = root.find("ssd:DefaultExperiment", NS)
    start = float(exp.get("startTime", 0)) if exp is not None else 0.0
    stop = float(exp.get("stopTime")) if exp is not None and exp.get("stopTime") else None
    return comps, conns, start, stop


def simulate_ssp_gauss_seidel(ssp_path, step_size, stop_time=None):
    """Run the SSP file; returns a structured array with 'time' and
    'component.connector' for every connector of every component."""
    tmp = tempfile.mkdtemp()
    try:
        with zipfile.ZipFile(ssp_path) as z:
            z.extractall(tmp)
        specs, conns, start, stop = read_system(tmp)
        stop = stop_time if stop_time is not None else stop
        comps = {name: Fmu(spec["source"], name, start_values=dict(spec["parameters"]), start_time=start)
                 for name, spec in specs.items()}
        n = int(round((stop - start) / step_size))
        fields = [(c, k) for c, s in specs.items() for k in s["connectors"]]
        out = np.zeros(n + 1, dtype=[("time", np.float64)] + [(f"{c}.{k}", np.float64) for c, k in fields])
        try:
            stages = gauss_seidel_stages(conns, {name: output_dependencies(c.md) for name, c in comps.items()})
            for step in range(n + 1):
                t = start + step * step_size
                evaluate(comps, stages)
                out["time"][step] = t
                for c, k in fields:
                    out[f"{c}.{k}"][step] = comps[c].get(k)
                if step < n:
                    for comp in comps.values():
                        comp.step(step_size, at=t)
        finally:
            for comp in comps.values():
                comp.close()
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
