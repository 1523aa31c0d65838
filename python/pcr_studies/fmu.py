"""Driving PcrForward.fmu / PcrInverse.fmu through fmpy.

Two ways, both by the variable names of the model description (docs/fmu.md):

* `PcrFmu`: one instance (pcr_studies.fmi.Fmu) for studies that need a loop
  (set inputs, doStep, read outputs; FMU state save/restore; directional
  derivatives).
* `simulate_table`: fmpy's `simulate_fmu` with an input table (a numpy
  structured array) for studies that are a plain time series.

Parameters are passed as a dict keyed by the FMU parameter names (the
model.md symbols b, D, t, d, l1, L, r, E, nu, rho, kappa, m_platform,
legacy_bcs, tolerance, max_iterations, rod_steps, accuracy) plus `gravity` as a
3-vector. What a `failure` code means is read from the model description
(the items of the variable's declared enumeration type).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from .fmi import Fmu, ModelDescription
from .paths import fmu_path

#: The two FMUs: PcrForward ("forward") and PcrInverse ("inverse").
KINDS = ("forward", "inverse")


def names(base: str, *shape: int) -> list[str]:
    """FMI 2.0 element names, 1-based: names('q', 6) -> q[1]..q[6]; names('f_leg', 6, 3) -> f_leg[1,1]..."""
    if len(shape) == 1:
        return [f"{base}[{i + 1}]" for i in range(shape[0])]
    rows, cols = shape
    return [f"{base}[{i + 1},{j + 1}]" for i in range(rows) for j in range(cols)]


def start_values(params: dict | None) -> dict:
    """A parameter dict as FMI 2.0 start values: arrays (gravity) as their element names."""
    out = {}
    for key, value in (params or {}).items():
        if np.ndim(value) > 0:
            shape = np.shape(value)
            for name, v in zip(names(key, *shape), np.ravel(value)):
                out[name] = float(v)
        else:
            out[key] = value
    return out


def failure_text(info: ModelDescription, code) -> str:
    """What the FMU's `failure` output `code` means, from its model description."""
    if code is None:
        return "no equilibrium"
    return info.describe("failure", code) or f"failure code {int(code)}"


class SolveFailed(RuntimeError):
    """The FMU did not converge (fmi2Discard / converged = false). From simulate_table,
    `samples_solved` is the number of table rows solved before the first failure,
    `failure` the FMU's `failure` code of that solve and `why` its meaning, where known."""

    samples_solved: int | None = None
    failure: int | None = None
    why: str | None = None


class InitFailed(RuntimeError):
    """Exit from initialization mode failed: the FMU refused a parameter, or found no
    equilibrium at its start inputs. The message carries the FMU's own log lines."""


class PcrFmu(Fmu):
    """One instance of PcrForward ("forward") or PcrInverse ("inverse").

    Quasi-static use: `solve(...)` sets the inputs, does one communication
    step and returns the outputs (dict: numpy arrays of the variables'
    shapes and scalars, SI units, world frame) with `converged`,
    `iterations`, `residual_norm`. A failed solve keeps the FMU's last
    converged state; `solve` then returns converged = False (or raises
    SolveFailed with strict=True).
    """

    def __init__(self, kind: str, params: dict | None = None, path: Path | None = None,
                 instance_name: str | None = None, logging: bool = False, recover: bool = True):
        if kind not in KINDS:
            raise ValueError(f"kind must be 'forward' or 'inverse', not {kind!r}")
        self.kind = kind
        path = Path(path) if path else fmu_path(kind)
        info = ModelDescription.read(path)
        values = dict(params or {})
        # After a discarded step the FMI 2.0 state machine only allows getters,
        # setting an FMU state, reset and terminate. For loops that go on after
        # a failed point, either the FMU holds its last good outputs and warns
        # (its continue_on_failure parameter), or the last good FMU state is
        # restored here.
        self._snapshot = None
        self._keep_snapshots = False
        if recover:
            if "continue_on_failure" in info.variables:
                values.setdefault("continue_on_failure", True)
            else:
                self._keep_snapshots = True
        super().__init__(path, instance_name or f"pcr_{kind}", logging=logging, init=False,
                         description=info)
        self._start_values = values
        try:
            self.enter_initialization_mode(0.0)
            self.set(values)
            self.raw.exitInitializationMode()
        except FMICallException:
            said = self.last_messages() or "no message"
            self.raw.freeInstance()
            self._freed = True
            raise InitFailed(f"{self.path.name} did not initialise: {said}") from None
        self.params = dict(params or {})
        outs = self.info.names("output")
        self._outputs = [self.info.signal(n) for n in outs]

    def restart(self, inputs: dict) -> bool:
        """Reset the instance and initialise it again with its parameters and the
        start inputs `inputs` ({'q'|'p'|'rpy'|'F'|'M': values}): the FMU solves them
        afresh, from the rigid model's guess, ignoring every earlier solution.
        True if it converged; if not, the instance stays in initialization mode
        until a set_state. The FMU states taken before stay valid."""
        self.raw.reset()
        self.time = 0.0
        self.enter_initialization_mode(0.0)
        self.set({**self._start_values, **inputs})
        try:
            self.raw.exitInitializationMode()
        except FMICallException:
            return False
        return True

    def step(self, h: float = 1.0) -> bool:
        """One doStep; False if the FMU discarded it (no convergence), its last good state kept."""
        if not super().step(h):
            if self._keep_snapshots and self._snapshot is not None:
                self.set_state(self._snapshot)  # back to the last good step
            return False
        if self._keep_snapshots:
            if self._snapshot is not None:
                self.free_state(self._snapshot)
            self._snapshot = self.get_state()
        return True

    def outputs(self) -> dict:
        """Every output of the model description: arrays in their shapes, scalars as Python values."""
        return self.get_all(self._outputs)

    def solve(self, inputs: dict, strict: bool = False) -> dict:
        """Set inputs {'q'|'p'|'rpy'|'F'|'M': values}, step, and return outputs()."""
        self.set(inputs)
        ok = self.step()
        out = self.outputs()
        out["converged"] = bool(out["converged"]) and ok
        if strict and not out["converged"]:
            exc = SolveFailed(f"{self.md.modelName}: no convergence for {inputs} "
                              f"(residual {out['residual_norm']:.3g}; "
                              f"{failure_text(self.info, out.get('failure'))})")
            exc.failure = out.get("failure")
            exc.why = failure_text(self.info, exc.failure)
            raise exc
        return out


def input_table(times, arrays: dict) -> np.ndarray:
    """Structured array for simulate_fmu: a 'time' column plus one per array element.

    arrays maps a base name to an (N, k) array, e.g. {'p': xyz, 'rpy': zeros}.
    """
    times = np.asarray(times, dtype=float)
    cols = [("time", times)]
    for base, values in arrays.items():
        values = np.asarray(values, dtype=float).reshape(len(times), -1)
        for j, name in enumerate(names(base, values.shape[1])):
            cols.append((name, values[:, j]))
    table = np.zeros(len(times), dtype=[(n, float) for n, _ in cols])
    for n, v in cols:
        table[n] = v
    return table


def simulate_table(kind: str, table: np.ndarray, params: dict | None = None,
                   record: list[str] | None = None, path: Path | None = None) -> dict:
    """Run an FMU over an input table with fmpy.simulate_fmu, one sample per communication step.

    The table holds samples at t = 0, 1, ..., N-1 (its 'time' column). fmpy
    applies the inputs of time t before doStep(t) and records after it, so
    the row recorded at t + 1 holds the outputs for the inputs of t; this
    returns the N rows aligned with the table (the recorded inputs are
    checked against it). Returns {name: array (N,)} for `record` (default:
    every input and output of the model description).
    """
    path = Path(path) if path else fmu_path(kind)
    info = ModelDescription.read(path)
    n = len(table)
    if record is None:
        record = [v for c in ("input", "output") for base in info.names(c) for v in info.scalar_names(base)]
    res = simulate_fmu(
        str(path),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=float(n),
        output_interval=1.0,
        start_values=start_values(params),
        input=table,
        output=record,
    )
    # After fmi2Discard fmpy records the failed step's outputs once more, at
    # the same time (converged = false, and the FMU's `failure` code saying why).
    names_ = res.dtype.names
    failed = (len(res) >= 2 and res["time"][-1] == res["time"][-2]
              and "converged" in names_ and not res["converged"][-1])
    rows = res[1: len(res) - 1] if failed else res[1:]
    if failed or len(rows) < n:
        solved = min(len(rows), n)
        code = int(res["failure"][-1]) if failed and "failure" in names_ else None
        why = f": {failure_text(info, code)}" if code is not None else ""
        exc = SolveFailed(f"{path.name} stopped after {solved} of {n} samples "
                          f"(no equilibrium on the way{why})")
        exc.samples_solved = solved
        exc.failure = code
        exc.why = failure_text(info, code)
        exc.fmu = path.stem
        raise exc
    rows = rows[:n]
    inputs = [nm for nm in table.dtype.names if nm != "time" and nm in record]
    for nm in inputs:
        gap = np.max(np.abs(rows[nm] - table[nm]))
        if gap > 1e-12 * (1.0 + np.max(np.abs(table[nm]))):
            raise RuntimeError(f"recorded input {nm} does not match the table (gap {gap:.3g})")
    return {nm: np.asarray(rows[nm]) for nm in rows.dtype.names}


def stack(result: dict, base: str, *shape: int) -> np.ndarray:
    """Gather the columns base[...] of a simulate_table result into an (N, *shape) array."""
    cols = [result[n] for n in names(base, *shape)]
    return np.stack(cols, axis=-1).reshape(len(cols[0]), *shape)
