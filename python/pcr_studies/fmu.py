"""Driving PcrForward.fmu / PcrInverse.fmu through fmpy.

Two ways, both by the variable names of fmu-interface.md:

* `PcrFmu`: one FMU2Slave instance for studies that need a loop (set
  inputs, doStep, read outputs; FMU state save/restore; directional
  derivatives).
* `simulate_table`: fmpy's `simulate_fmu` with an input table (a numpy
  structured array) for studies that are a plain time series.

Parameters are passed as a dict keyed by the model.md symbols (b, D, t, d,
l1, L, r, E, nu, rho, kappa, m_platform, legacy_bcs, tolerance,
max_iterations, rod_steps) plus `gravity` as a 3-vector.
"""

from __future__ import annotations

import atexit
import collections
import ctypes
import ctypes.util
import shutil
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Discard)

from .paths import fmu_path

_EXTRACTED: dict[str, str] = {}


def _cleanup():
    for d in _EXTRACTED.values():
        shutil.rmtree(d, ignore_errors=True)


atexit.register(_cleanup)


def _unzipped(path: Path) -> str:
    key = str(Path(path).resolve())
    if key not in _EXTRACTED:
        _EXTRACTED[key] = extract(key)
    return _EXTRACTED[key]


def names(base: str, *shape: int) -> list[str]:
    """FMI structured names, 1-based: names('q', 6) -> q[1]..q[6]; names('f_leg', 6, 3) -> f_leg[1,1]..."""
    if len(shape) == 1:
        return [f"{base}[{i + 1}]" for i in range(shape[0])]
    rows, cols = shape
    return [f"{base}[{i + 1},{j + 1}]" for i in range(rows) for j in range(cols)]


def start_values(params: dict | None) -> dict:
    """Flatten a parameter dict to FMU start values (gravity -> gravity[1..3])."""
    out = {}
    for key, value in (params or {}).items():
        if key == "gravity":
            for name, v in zip(names("gravity", 3), value):
                out[name] = float(v)
        else:
            out[key] = value
    return out


#: Output arrays of both FMUs with their shapes.
COMMON_OUTPUTS = {"tau": (6,), "f_leg": (6, 3), "q_u": (6, 2)}
#: Quality outputs (docs/model.md): platform stiffness K (6x6, rows F, M;
#: columns p, theta), rod base forces n0 (N) and moments mz (N.m), and the
#: scalars stable, stability_margin (N/m), error_estimate (rad or m),
#: branch_changed.
QUALITY_ARRAYS = {"K": (6, 6), "n0": (6, 3), "mz": (6,)}
QUALITY_REALS = ("stability_margin", "error_estimate")
QUALITY_BOOLEANS = ("stable", "branch_changed")
#: Kind-specific arrays: inputs and pose/angle outputs.
KIND_ARRAYS = {
    "forward": {"inputs": {"q": (6,)}, "outputs": {"p": (3,), "rpy": (3,), "quat": (4,)}},
    "inverse": {"inputs": {"p": (3,), "rpy": (3,)}, "outputs": {"q": (6,)}},
}


_LIBC = ctypes.CDLL(ctypes.util.find_library("c"))
_LIBC.calloc.restype = ctypes.c_void_p
_LIBC.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
_LIBC.free.argtypes = [ctypes.c_void_p]
_LIBC.free.restype = None
_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


def _quiet_callbacks(log: collections.deque):
    """fmi2CallbackFunctions whose logger stores the FMU's messages in `log` instead of printing."""

    def logger(_env, _name, status, category, message):
        label = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
        log.append(f"[{label}] {(category or b'').decode()}: {(message or b'').decode(errors='replace')}")

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(_LIBC.calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(_LIBC.free)
    try:  # fmpy's proxy formats the printf-style message before it reaches Python
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(ctypes.byref(cb))
    except Exception:  # noqa: BLE001 - without the proxy, the raw format string is logged
        pass
    return cb


#: The FMUs' `failure` codes (docs/fmu.md).
FAILURES = {1: "not converged, no proof of unreachability", 2: "fold of the solution branch",
            3: "out of the rods' reach", 4: "unstable, refused", 5: "singular Jacobian or no initial guess"}


class SolveFailed(RuntimeError):
    """The FMU did not converge (fmi2Discard / converged = false). From simulate_table,
    `samples_solved` is the number of table rows solved before the first failure,
    `failure` the FMU's `failure` code of that solve (FAILURES), where known."""

    samples_solved: int | None = None


class InitFailed(RuntimeError):
    """fmi2ExitInitializationMode failed: the FMU refused a parameter, or found no
    equilibrium at its start inputs. The message carries the FMU's own log lines."""


class PcrFmu:
    """One instance of PcrForward ("forward") or PcrInverse ("inverse") in fmpy's FMU2Slave.

    Quasi-static use: `solve(...)` sets the inputs, does one communication
    step and returns the outputs (dict of numpy arrays, SI units, world
    frame) with `converged`, `iterations`, `residual_norm`. A failed solve
    keeps the FMU's last converged state; `solve` then returns converged =
    False (or raises SolveFailed with strict=True).
    """

    def __init__(self, kind: str, params: dict | None = None, path: Path | None = None,
                 instance_name: str | None = None, logging: bool = False, recover: bool = True):
        if kind not in KIND_ARRAYS:
            raise ValueError(f"kind must be 'forward' or 'inverse', not {kind!r}")
        self.kind = kind
        self.path = Path(path) if path else fmu_path(kind)
        self.md = read_model_description(str(self.path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        self._check_names()
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=_unzipped(self.path),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name or f"pcr_{kind}",
        )
        #: The FMU's last log messages (it logs through the callback, never to stdout).
        self.log: collections.deque = collections.deque(maxlen=200)
        self._callbacks = _quiet_callbacks(self.log)
        self.slave.instantiate(loggingOn=logging, callbacks=self._callbacks)
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        values = start_values(params)
        # After fmi2Discard the FMI 2.0 state machine only allows getters,
        # fmi2SetFMUstate, reset and terminate. For loops that go on after a
        # failed point, either the FMU holds its last good outputs and warns
        # (its continue_on_failure parameter), or we restore the last good
        # FMU state ourselves.
        self._snapshot = None
        self._keep_snapshots = False
        if recover:
            if "continue_on_failure" in self.vars:
                values.setdefault("continue_on_failure", True)
            else:
                self._keep_snapshots = True
        try:
            self.set_values(values)
            self.slave.exitInitializationMode()
        except FMICallException as exc:
            said = " ".join(list(self.log)[-3:]) or str(exc)
            self.slave.freeInstance()
            self.slave = None
            raise InitFailed(f"{self.path.name} did not initialise: {said}") from None
        self.time = 0.0
        self.params = dict(params or {})

    # -- names and values ------------------------------------------------

    def _check_names(self):
        arrays = {**COMMON_OUTPUTS, **KIND_ARRAYS[self.kind]["inputs"], **KIND_ARRAYS[self.kind]["outputs"],
                  "F": (3,), "M": (3,)}
        missing = [n for base, shape in arrays.items() for n in names(base, *shape) if n not in self.vr]
        missing += [n for n in ("converged", "iterations", "residual_norm") if n not in self.vr]
        if missing:
            raise KeyError(f"{self.path.name} lacks the variables {missing[:6]}... of fmu-interface.md")

    def set_values(self, values: dict):
        """Set variables by name, each by its FMI type (Real, Integer, Boolean)."""
        groups: dict[str, tuple[list, list]] = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], [])}
        for name, value in values.items():
            if name not in self.vars:
                raise KeyError(f"{self.path.name} has no variable {name!r}")
            vtype = self.vars[name].type
            refs, vals = groups[vtype]
            refs.append(self.vr[name])
            vals.append(float(value) if vtype == "Real" else int(value) if vtype == "Integer" else bool(value))
        if groups["Real"][0]:
            self.slave.setReal(*groups["Real"])
        if groups["Integer"][0]:
            self.slave.setInteger(*groups["Integer"])
        if groups["Boolean"][0]:
            self.slave.setBoolean(*groups["Boolean"])

    def set_array(self, base: str, values):
        """Set q[1..6], p[1..3], rpy[1..3], F[1..3] or M[1..3] from a sequence."""
        values = np.asarray(values, dtype=float).ravel()
        self.slave.setReal([self.vr[n] for n in names(base, len(values))], list(values))

    def get_real(self, var_names: list[str]) -> np.ndarray:
        """Real values by name."""
        return np.array(self.slave.getReal([self.vr[n] for n in var_names]))

    def get_array(self, base: str, *shape: int) -> np.ndarray:
        """A Real array output such as q (6,) or f_leg (6, 3)."""
        return self.get_real(names(base, *shape)).reshape(shape)

    # -- solving ---------------------------------------------------------

    def step(self, h: float = 1.0) -> bool:
        """One fmi2DoStep; False if the FMU discarded it (no convergence)."""
        try:
            self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        except FMICallException as exc:
            if exc.status != fmi2Discard:
                raise
            if self._keep_snapshots and self._snapshot is not None:
                self.set_state(self._snapshot)  # back to the last good step
            return False
        self.time += h
        if self._keep_snapshots:
            if self._snapshot is not None:
                self.free_state(self._snapshot)
            self._snapshot = self.get_state()
        return True

    def outputs(self) -> dict:
        """All outputs of fmu-interface.md as numpy arrays, plus converged/iterations/residual_norm."""
        out = {base: self.get_array(base, *shape) for base, shape in COMMON_OUTPUTS.items()}
        for base, shape in KIND_ARRAYS[self.kind]["outputs"].items():
            out[base] = self.get_array(base, *shape)
        out["converged"] = bool(self.slave.getBoolean([self.vr["converged"]])[0])
        out["iterations"] = int(self.slave.getInteger([self.vr["iterations"]])[0])
        out["residual_norm"] = float(self.get_real(["residual_norm"])[0])
        if "stable" in self.vr:
            for base, shape in QUALITY_ARRAYS.items():
                out[base] = self.get_array(base, *shape)
            for name, value in zip(QUALITY_REALS, self.get_real(list(QUALITY_REALS))):
                out[name] = float(value)
            flags = self.slave.getBoolean([self.vr[n] for n in QUALITY_BOOLEANS])
            out.update({n: bool(v) for n, v in zip(QUALITY_BOOLEANS, flags)})
        return out

    def solve(self, inputs: dict, strict: bool = False) -> dict:
        """Set inputs {'q'|'p'|'rpy'|'F'|'M': values}, step, and return outputs()."""
        for base, values in inputs.items():
            self.set_array(base, values)
        ok = self.step()
        out = self.outputs()
        out["converged"] = out["converged"] and ok
        if strict and not out["converged"]:
            raise SolveFailed(f"{self.md.modelName}: no convergence for {inputs} "
                              f"(residual {out['residual_norm']:.3g})")
        return out

    # -- derivatives and state -------------------------------------------

    def directional_jacobian(self, unknowns: list[str], knowns: list[str]) -> np.ndarray:
        """d unknowns / d knowns from fmi2GetDirectionalDerivative, one seed per known."""
        ru = [self.vr[n] for n in unknowns]
        rk = [self.vr[n] for n in knowns]
        cols = []
        for j in range(len(rk)):
            seed = [0.0] * len(rk)
            seed[j] = 1.0
            cols.append(self.slave.getDirectionalDerivative(ru, rk, seed))
        return np.array(cols, dtype=float).T

    def get_state(self):
        """fmi2GetFMUstate with the communication time it belongs to (free it with free_state)."""
        return (self.slave.getFMUstate(), self.time)

    def set_state(self, state):
        """fmi2SetFMUstate: restore a saved state (inputs, warm start and time)."""
        self.slave.setFMUstate(state[0])
        self.time = state[1]

    def free_state(self, state):
        """fmi2FreeFMUstate."""
        self.slave.freeFMUstate(state[0])

    def close(self):
        """Terminate and free the instance."""
        if self.slave is not None:
            try:
                self.slave.terminate()
            finally:
                self.slave.freeInstance()
                self.slave = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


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
    all inputs and outputs of fmu-interface.md) and 'converged'.
    """
    path = Path(path) if path else fmu_path(kind)
    n = len(table)
    arrays = {**KIND_ARRAYS[kind]["inputs"], "F": (3,), "M": (3,),
              **KIND_ARRAYS[kind]["outputs"], **COMMON_OUTPUTS}
    if record is None:
        record = [v for base, shape in arrays.items() for v in names(base, *shape)]
        record += ["converged", "iterations", "residual_norm", "failure"]
        record += list(QUALITY_REALS) + list(QUALITY_BOOLEANS)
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
        why = f": {FAILURES.get(code, 'failure ' + str(code))}" if code is not None else ""
        exc = SolveFailed(f"{path.name} stopped after {solved} of {n} samples "
                          f"(no equilibrium on the way{why})")
        exc.samples_solved = solved
        exc.failure = code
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
