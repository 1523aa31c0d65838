"""One FMU instance in fmpy, FMI 2.0 or FMI 3.0 Co-Simulation, addressed by name.

Everything about a variable comes from the model description
(fmpy.read_model_description): its value reference, type, causality, unit
(its own or its declared type's), start value, shape and, for an
enumeration, the names and descriptions of its items. Nothing is written
here about any particular FMU.

Names. An FMI 3.0 array is one variable (`f_leg`, dimensions 6 x 3); FMI 2.0
has one scalar per element (`f_leg[1,1]` ... `f_leg[6,3]`). Both are
addressed the same way here: by the base name (`get("f_leg")` -> a (6, 3)
array) or by an element name with 1-based indices (`get("f_leg[2,3]")` ->
a scalar), in either version.

    with Fmu("target/fmu/PcrInverse.fmu", start_values={"m_platform": 0.5}) as fmu:
        fmu.set({"p": [0.0, 0.0, 0.45], "F": [0, 0, -5]})
        fmu.step(1.0)
        q, tau = fmu.get("q"), fmu.get("tau")
        fmu.describe("failure", fmu.get("failure"))  # the item's description, or None
"""

from __future__ import annotations

import atexit
import collections
import ctypes
import ctypes.util
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from .pythonfmu_exit import release_interpreter_states

_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]
_DISCARD = 2
_ELEMENT = re.compile(r"^(?P<base>[^\[\]]+)\[(?P<index>[0-9, ]+)\]$")

#: FMI 3.0 type -> the FMI 2.0 type of the same kind; getters and setters per kind.
_KIND = {"Real": "Real", "Float64": "Real", "Float32": "Real", "Integer": "Integer",
         "Enumeration": "Integer", "Int8": "Integer", "UInt8": "Integer", "Int16": "Integer",
         "UInt16": "Integer", "Int32": "Integer", "UInt32": "Integer", "Int64": "Integer",
         "UInt64": "Integer", "Boolean": "Boolean", "String": "String"}
_CAST = {"Real": float, "Integer": int, "Boolean": bool, "String": str}

_EXTRACTED: dict[str, str] = {}


def _cleanup():
    for d in _EXTRACTED.values():
        shutil.rmtree(d, ignore_errors=True)


atexit.register(_cleanup)
# Runs before _cleanup (atexit is last in, first out): pythonfmu FMUs' state
# is released while the interpreter runs, so their exit path writes no freed
# memory (pythonfmu_exit.py).
atexit.register(release_interpreter_states)


def unzipped(path) -> str:
    """The FMU at `path` extracted once per process (removed at exit); a directory is used as is."""
    path = Path(path)
    if path.is_dir():
        return str(path)
    st = path.stat()
    key = f"{path.resolve()}:{st.st_mtime_ns}:{st.st_size}"
    if key not in _EXTRACTED:
        _EXTRACTED[key] = extract(str(path))
    return _EXTRACTED[key]


def parse_start(text, fmi_type: str):
    """A start attribute as Python values: a list for an FMI 3.0 array (space-separated)."""
    if text is None:
        return None
    kind = _KIND.get(fmi_type, fmi_type)
    parts = str(text).split()
    if kind == "Boolean":
        vals = [p in ("true", "1") for p in parts]
    elif kind == "Real":
        vals = [float(p) for p in parts]
    elif kind == "Integer":
        vals = [int(p) for p in parts]
    else:
        return text
    return vals[0] if len(vals) == 1 else vals


@dataclass(frozen=True)
class Signal:
    """A name as the model description has it: one variable (a scalar or an FMI 3.0 array),
    the FMI 2.0 scalars of an array, or one element of an FMI 3.0 array."""

    name: str
    kind: str  # Real, Integer, Boolean, String
    refs: tuple  # value references, in row-major order
    shape: tuple  # () for a scalar
    offset: int | None = None  # element of an FMI 3.0 array: its row-major index

    @property
    def size(self) -> int:
        return int(np.prod(self.shape)) if self.shape else 1


class ModelDescription:
    """Names, shapes, units, start values and enumerations of one model description."""

    def __init__(self, md):
        self.md = md
        self.fmi3 = md.fmiVersion.startswith("3")
        self.variables = {v.name: v for v in md.modelVariables}
        self._signals: dict[str, Signal] = {}
        # FMI 2.0 arrays: base name -> {index tuple: variable}
        self._elements: dict[str, dict[tuple, object]] = collections.defaultdict(dict)
        if not self.fmi3:
            for v in md.modelVariables:
                m = _ELEMENT.match(v.name)
                if m:
                    idx = tuple(int(i) for i in m["index"].split(","))
                    self._elements[m["base"]][idx] = v

    @classmethod
    def read(cls, path) -> "ModelDescription":
        return cls(read_model_description(str(path), validate=False))

    # -- names -------------------------------------------------------------

    def shape(self, base: str) -> tuple:
        """Shape of a variable or array: () for a scalar, (6,), (6, 3), ..."""
        return self.signal(base).shape

    def signal(self, name: str) -> Signal:
        """The value references, kind and shape behind a name (KeyError if the FMU has none)."""
        if name in self._signals:
            return self._signals[name]
        sig = self._resolve(name)
        self._signals[name] = sig
        return sig

    def _resolve(self, name: str) -> Signal:
        v = self.variables.get(name)
        if v is not None:
            shape = tuple(self._dimension(d) for d in (getattr(v, "dimensions", None) or []))
            n = int(np.prod(shape)) if shape else 1
            return Signal(name, _KIND[v.type], (v.valueReference,) * (1 if self.fmi3 else n), shape)
        if name in self._elements:  # FMI 2.0 array by its base name
            elems = self._elements[name]
            shape = tuple(max(i[k] for i in elems) for k in range(len(next(iter(elems)))))
            order = sorted(elems)
            if len(order) != int(np.prod(shape)):
                raise KeyError(f"{name}: the elements {order} do not fill a {shape} array")
            first = elems[order[0]]
            return Signal(name, _KIND[first.type], tuple(elems[i].valueReference for i in order), shape)
        m = _ELEMENT.match(name)
        if m and self.fmi3 and m["base"] in self.variables:  # FMI 3.0 element by its index
            base = self._resolve(m["base"])
            idx = [int(i) - 1 for i in m["index"].split(",")]
            if len(idx) != len(base.shape) or any(not 0 <= i < n for i, n in zip(idx, base.shape)):
                raise KeyError(f"{name}: index out of the shape {base.shape} of {m['base']}")
            return Signal(name, base.kind, base.refs, (), int(np.ravel_multi_index(idx, base.shape)))
        raise KeyError(f"{self.md.modelName} has no variable {name!r}")

    def _dimension(self, d) -> int:
        if d.start is not None:
            return int(d.start)
        ref = next(v for v in self.md.modelVariables if v.valueReference == d.valueReference)
        return int(ref.start)

    def names(self, causality: str) -> list[str]:
        """Base names of the variables of a causality ('input', 'output', 'parameter'), in file order."""
        out = []
        for v in self.md.modelVariables:
            if v.causality != causality:
                continue
            m = None if self.fmi3 else _ELEMENT.match(v.name)
            base = m["base"] if m else v.name
            if base not in out:
                out.append(base)
        return out

    def scalar_names(self, base: str) -> list[str]:
        """The FMI 2.0 element names of an array in row-major order (the name itself for a scalar)."""
        sig = self.signal(base)
        if not sig.shape:
            return [base]
        return [f"{base}[{','.join(str(i + 1) for i in idx)}]" for idx in np.ndindex(*sig.shape)]

    # -- what the file says about a variable --------------------------------

    def variable(self, name: str):
        """The fmpy ModelVariable of a name (for an element: of its array or its first scalar)."""
        if name in self.variables:
            return self.variables[name]
        if name in self._elements:
            return self._elements[name][min(self._elements[name])]
        m = _ELEMENT.match(name)
        if m and m["base"] in self.variables:
            return self.variables[m["base"]]
        raise KeyError(f"{self.md.modelName} has no variable {name!r}")

    def unit(self, name: str) -> str | None:
        """The unit of a variable, its own or its declared type's."""
        v = self.variable(name)
        if v.unit:
            return v.unit
        return v.declaredType.unit if v.declaredType is not None else None

    def start(self, name: str):
        """The start value(s): a scalar, or a numpy array of the variable's shape."""
        sig = self.signal(name)
        if sig.offset is not None:
            return np.ravel(self.start(self.variable(name).name))[sig.offset]
        if self.fmi3 or not sig.shape:
            v = self.variable(name)
            value = parse_start(v.start, v.type)
            return np.reshape(np.asarray(value), sig.shape) if sig.shape else value
        return np.reshape([parse_start(self.variables[n].start, self.variables[n].type)
                           for n in self.scalar_names(name)], sig.shape)

    def enumeration(self, name: str) -> dict[int, tuple[str, str | None]]:
        """{value: (item name, item description)} of the variable's declared Enumeration type
        ({} when the variable has no declared type with items)."""
        v = self.variable(name)
        declared = v.declaredType
        if declared is None or not declared.items:
            return {}
        return {int(it.value): (it.name, it.description) for it in declared.items}

    def describe(self, name: str, value) -> str | None:
        """What the enumeration item `value` of a variable means: its description (else its name);
        None when the model description does not say."""
        item = self.enumeration(name).get(int(value))
        if item is None:
            return None
        return item[1] or item[0]


def _typed(sig: Signal, values):
    """Values read from the FMU as the signal's Python type: a scalar, or an array of its shape."""
    if not sig.shape:
        return _CAST[sig.kind](values[0])
    dtype = {"Real": float, "Integer": np.int64, "Boolean": bool}.get(sig.kind, object)
    return np.reshape(np.asarray(values, dtype=dtype), sig.shape)


# -- the log -------------------------------------------------------------------

_LIBC = ctypes.CDLL(ctypes.util.find_library("c"))
_LIBC.calloc.restype = ctypes.c_void_p
_LIBC.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
_LIBC.free.argtypes = [ctypes.c_void_p]
_LIBC.free.restype = None


def _text(b) -> str:
    return (b or b"").decode(errors="replace") if isinstance(b, (bytes, type(None))) else str(b)


def _fmi2_callbacks(log: collections.deque):
    """fmi2CallbackFunctions whose logger stores the FMU's messages in `log` instead of printing.

    The message is taken as the FMU passes it, as a printf format without
    arguments (fmpy's formatting proxy keeps one logger per process, which
    instances of their own cannot share), with '%%' read as '%'."""
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

    def logger(_env, _name, status, category, message):
        log.append((int(status), _text(category), _text(message).replace("%%", "%")))

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(_LIBC.calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(_LIBC.free)
    return cb


class Fmu:
    """One Co-Simulation instance of an FMI 2.0 or FMI 3.0 FMU (a .fmu file or its unzipped folder).

    start_values are set after instantiation (parameters, start inputs), `inputs` in
    initialization mode; with init=False the instance stays instantiated (the caller
    enters and exits initialization mode through `raw`). The FMU's log messages go to
    `log` as (status, category, message), never to stdout.
    """

    def __init__(self, path, instance_name: str | None = None, *, start_values: dict | None = None,
                 inputs: dict | None = None, logging: bool = False, init: bool = True,
                 start_time: float = 0.0, description: ModelDescription | None = None):
        self.path = Path(path)
        self.info = description or ModelDescription.read(self.path)
        self.md = self.info.md
        self.fmi3 = self.info.fmi3
        unzipdir = unzipped(self.path)
        ident = self.md.coSimulation.modelIdentifier
        self.name = instance_name or ident
        #: (status, category, message) of the FMU's last log messages.
        self.log: collections.deque = collections.deque(maxlen=500)
        if self.fmi3:
            from fmpy.fmi3 import FMU3Slave

            self.raw = FMU3Slave(guid=self.md.guid, unzipDirectory=unzipdir, modelIdentifier=ident,
                                 instanceName=self.name)
            self.raw.instantiate(loggingOn=logging, logMessage=self._log3)
        else:
            from fmpy.fmi2 import FMU2Slave

            self.raw = FMU2Slave(guid=self.md.guid, unzipDirectory=unzipdir, modelIdentifier=ident,
                                 instanceName=self.name)
            self._callbacks = _fmi2_callbacks(self.log)
            self.raw.instantiate(loggingOn=logging, callbacks=self._callbacks)
        self.time = start_time
        self._freed = False
        if start_values:
            self.set(start_values)
        if init:
            self.enter_initialization_mode(start_time)
            if inputs:
                self.set(inputs)
            self.raw.exitInitializationMode()

    def _log3(self, _env, status, category, message):
        self.log.append((int(status), _text(category), _text(message)))

    def enter_initialization_mode(self, start_time: float = 0.0):
        """setupExperiment + enterInitializationMode (FMI 2.0) or enterInitializationMode (FMI 3.0)."""
        if self.fmi3:
            self.raw.enterInitializationMode(startTime=start_time)
        else:
            self.raw.setupExperiment(startTime=start_time)
            self.raw.enterInitializationMode()

    def logged(self, status: int, text: str) -> bool:
        """The FMU logged a message with this status containing `text`."""
        return any(s == status and text in m for s, _, m in self.log)

    def last_messages(self, n: int = 3) -> str:
        return " ".join(f"[{_STATUS[s] if 0 <= s < 6 else s}] {m}" for s, _, m in list(self.log)[-n:])

    # -- values --------------------------------------------------------------

    def shape(self, name: str) -> tuple:
        return self.info.shape(name)

    def unit(self, name: str) -> str | None:
        return self.info.unit(name)

    def start(self, name: str):
        return self.info.start(name)

    def describe(self, name: str, value) -> str | None:
        return self.info.describe(name, value)

    def _method(self, action: str, sig: Signal) -> str:
        """The fmpy method that gets or sets a signal: getReal, setFloat64, getInt64, ..."""
        if not self.fmi3:
            return action + sig.kind
        fmi_type = self.info.variable(sig.name).type
        if fmi_type == "Enumeration":
            return action + "Int64"
        return action + fmi_type

    def get_all(self, names) -> dict:
        """{name: value} of several names (or Signals), read in one call per variable type."""
        sigs = [n if isinstance(n, Signal) else self.info.signal(n) for n in names]
        groups: dict[str, list[Signal]] = {}
        out = {}
        for sig in sigs:
            if sig.offset is not None:
                out[sig.name] = self._get(sig)
            else:
                groups.setdefault(self._method("get", sig), []).append(sig)
        for method, group in groups.items():
            getter = getattr(self.raw, method)
            if self.fmi3:
                values = getter([s.refs[0] for s in group], sum(s.size for s in group))
            else:
                values = getter([r for s in group for r in s.refs])
            k = 0
            for sig in group:
                chunk = values[k:k + sig.size]
                k += sig.size
                out[sig.name] = _typed(sig, chunk)
        return {(n.name if isinstance(n, Signal) else n): out[(n.name if isinstance(n, Signal) else n)]
                for n in names}

    def _get(self, sig: Signal):
        getter = getattr(self.raw, self._method("get", sig))
        if self.fmi3:
            if sig.offset is not None:
                whole = self.info.signal(self.info.variable(sig.name).name)
                return _typed(sig, getter(list(sig.refs), whole.size)[sig.offset:sig.offset + 1])
            values = getter(list(sig.refs), sig.size)
        else:
            values = getter(list(sig.refs))
        return _typed(sig, values)

    def get(self, name: str):
        """A variable's value: a Python scalar, or a numpy array of its shape."""
        return self._get(self.info.signal(name))

    def get_many(self, names) -> np.ndarray:
        """The values of several names (scalars or arrays) as one flat float array."""
        values = self.get_all(names)
        return np.concatenate([np.ravel(np.asarray(values[n], dtype=float)) for n in names])

    def set(self, values: dict):
        """Set variables by name (scalars, element names or whole arrays), each by its type."""
        groups: dict[str, tuple[list, list]] = {}
        for name, value in values.items():
            sig = self.info.signal(name)
            cast = _CAST[sig.kind]
            if sig.offset is not None:  # an element of an FMI 3.0 array: read, change, write
                base = self.info.variable(name).name
                whole = np.ravel(self.get(base)).tolist()
                whole[sig.offset] = value
                name, sig, value = base, self.info.signal(base), whole
            flat = np.ravel(np.asarray(value, dtype=object)).tolist()
            if len(flat) != sig.size:
                raise ValueError(f"{name}: {len(flat)} values for the shape {sig.shape}")
            refs, vals = groups.setdefault(self._method("set", sig), ([], []))
            if self.fmi3:
                refs.append(sig.refs[0])
            else:
                refs.extend(sig.refs)
            vals.extend(cast(x) for x in flat)
        for method, (refs, vals) in groups.items():
            getattr(self.raw, method)(refs, vals)

    # -- stepping, state, derivatives ----------------------------------------

    def step(self, h: float = 1.0, at: float | None = None) -> bool:
        """One doStep of size h from the current time (or from `at`); False if the FMU
        discarded it (the time stays)."""
        t = self.time if at is None else at
        try:
            if self.fmi3:
                self.raw.doStep(t, h)
            else:
                self.raw.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except FMICallException as exc:
            if exc.status != _DISCARD:
                raise
            return False
        self.time = t + h
        return True

    def get_state(self):
        """The FMU state with the communication time it belongs to (free it with free_state)."""
        return (self.raw.getFMUState() if self.fmi3 else self.raw.getFMUstate(), self.time)

    def set_state(self, state):
        """Restore a saved state (and its time)."""
        if self.fmi3:
            self.raw.setFMUState(state[0])
        else:
            self.raw.setFMUstate(state[0])
        self.time = state[1]

    def free_state(self, state):
        if self.fmi3:
            self.raw.freeFMUState(state[0])
        else:
            self.raw.freeFMUstate(state[0])

    def serialize(self, state) -> bytes:
        return self.raw.serializeFMUState(state[0]) if self.fmi3 else self.raw.serializeFMUstate(state[0])

    def deserialize(self, blob: bytes, time: float):
        """A state (free it with free_state) from serialize()'s bytes, at communication time `time`."""
        st = self.raw.deserializeFMUState(blob) if self.fmi3 else self.raw.deSerializeFMUstate(blob)
        return (st, time)

    def directional_jacobian(self, unknowns: list[str], knowns: list[str]) -> np.ndarray:
        """d unknowns / d knowns (flattened, row-major), one seed per known element."""
        ru = [r for n in unknowns for r in self._refs(n)]
        rk = [r for n in knowns for r in self._refs(n)]
        n_u = sum(self.info.signal(n).size for n in unknowns)
        n_k = sum(self.info.signal(n).size for n in knowns)
        cols = []
        for j in range(n_k):
            seed = [0.0] * n_k
            seed[j] = 1.0
            if self.fmi3:
                cols.append(self.raw.getDirectionalDerivative(ru, rk, seed, n_u))
            else:
                cols.append(self.raw.getDirectionalDerivative(ru, rk, seed))
        return np.array(cols, dtype=float).T

    def _refs(self, name: str) -> list[int]:
        sig = self.info.signal(name)
        if self.fmi3:
            if sig.offset is not None:
                raise ValueError(f"{name}: FMI 3.0 derivatives take whole arrays")
            return [sig.refs[0]]
        return list(sig.refs)

    def close(self):
        """Terminate and free the instance (once)."""
        if self._freed:
            return
        self._freed = True
        try:
            self.raw.terminate()
        except FMICallException:
            pass
        finally:
            self.raw.freeInstance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
