"""The closed loop's wiring, the one description every master and the SSP
file are made from, and the Gauss-Seidel order derived from it.

    HelixReference -> PcrInverse -> PidControllers -> ServoMotors -> PcrForward
                                          ^               |  ^            |
                                          '---- q, w -----'  '--- tau ----'

* :data:`FILES`: the components (name -> FMU file), in the order the SSP file
  lists them and a Jacobi master steps them.
* :data:`CONNECTIONS`: every connection, output of one component to input of
  another, with an optional linear transformation (none in this loop).
* :func:`output_dependencies`: which inputs each output of an FMU depends on
  (its ``ModelStructure/Outputs``), the only other fact the order needs.
* :func:`gauss_seidel_stages`: the connections in stages such that each
  connection's source output is read only after every connected input it
  depends on is set at the same communication point; an algebraic loop is an
  error. :func:`evaluate` sets the inputs of one communication point in that
  order.

The Python master (``cosim``, both schedules), the SSP writer (``ssp``) and
the SSP master (``ssp_master``, on the connections it reads from the file)
use these. The C program (scripts/coupling/c/coupled_loop.c) runs the stages
derived here, written out in C.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from .drive_math import N_MOTORS

LEGS = range(1, N_MOTORS + 1)

#: component -> FMU file, in the SSP file's (and the Jacobi master's) order.
FILES = {
    "reference": "HelixReference.fmu",
    "inverse": "PcrInverse.fmu",
    "controllers": "PidControllers.fmu",
    "motors": "ServoMotors.fmu",
    "forward": "PcrForward.fmu",
}
COMPONENTS = tuple(FILES)


@dataclass(frozen=True)
class Connection:
    """``end = factor * start + offset``; ``start`` and ``end`` are
    (component, variable)."""

    start: tuple
    end: tuple
    factor: float = 1.0
    offset: float = 0.0

    def value(self, x: float) -> float:
        return self.factor * x + self.offset


def _wire(start, end, variables):
    """One connection per (source variable, target variable) of `variables`."""
    return [Connection((start, a), (end, b)) for a, b in variables]


def _legs(base, target=None):
    return [(f"{base}[{k}]", f"{target or base}[{k}]") for k in LEGS]


CONNECTIONS = tuple(
    _wire("reference", "inverse", [(f"{b}[{k}]",) * 2 for b in ("p", "rpy") for k in (1, 2, 3)])
    + _wire("inverse", "controllers", _legs("q", "q_ref"))
    + _wire("motors", "controllers", _legs("q") + _legs("w"))
    + _wire("controllers", "motors", _legs("u"))
    + _wire("forward", "motors", _legs("tau", "tau_load"))
    + _wire("motors", "forward", _legs("q"))
)


def output_dependencies(md) -> dict:
    """{output: [inputs it depends on]} of an fmpy model description; an
    output without a ``dependencies`` attribute depends on every input."""
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    return {u.variable.name: (inputs if u.dependencies is None else
                              [d.name for d in u.dependencies if d.causality == "input"])
            for u in md.outputs}


def gauss_seidel_stages(connections, dependencies) -> list:
    """The connections in evaluation stages.

    `dependencies` is {component: output_dependencies(...)}. A connection is
    in the first stage after every stage that sets a connected input its
    source output depends on (unconnected inputs keep their bound values and
    do not count). Outputs without feedthrough (states) are thus read first,
    algebraic outputs after their inputs, and no connection is delayed.
    Raises ValueError naming the connections of an algebraic loop."""
    pending = list(connections)
    connected = {c.end for c in connections}
    done = set()  # (component, input) set by an earlier stage
    stages = []
    while pending:
        ready = [c for c in pending
                 if all((c.start[0], i) in done or (c.start[0], i) not in connected
                        for i in dependencies[c.start[0]].get(c.start[1], []))]
        if not ready:
            loop = ", ".join(f"{c.start[0]}.{c.start[1]} -> {c.end[0]}.{c.end[1]}" for c in pending)
            raise ValueError(f"algebraic loop among {loop}")
        stages.append(ready)
        done.update(c.end for c in ready)
        pending = [c for c in pending if c not in ready]
    return stages


def evaluate(fmus, stages):
    """Set every connected input at the current communication point, stage by
    stage: per stage one read of each source component's outputs, one write
    of each target component's inputs (``fmus``: component -> pcr_studies.fmi.Fmu)."""
    for stage in stages:
        reads = defaultdict(list)
        for c in stage:
            if c.start[1] not in reads[c.start[0]]:
                reads[c.start[0]].append(c.start[1])
        got = {}
        for comp, names in reads.items():
            got.update(((comp, n), x) for n, x in zip(names, fmus[comp].get_many(names)))
        writes = defaultdict(dict)
        for c in stage:
            writes[c.end[0]][c.end[1]] = c.value(float(got[c.start]))
        for comp, values in writes.items():
            fmus[comp].set(values)
