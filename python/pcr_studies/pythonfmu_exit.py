"""A clean process exit after FMUs exported with pythonfmu (0.7) ran in this process.

pythonfmu's export library (the binary of every pythonfmu FMU) keeps its
interpreter state in a namespace-scope ``std::shared_ptr<PyState>`` and resets
that pointer again in a library destructor (``onLibraryUnload`` ->
``finalizePythonInterpreter``). The library is never unloaded (its C++ unique
symbols make it NODELETE), so on Linux both run at process exit, in this
order: the C++ static destructor first (``__run_exit_handlers``: the last
reference goes, the 128-byte control block is freed), then the library
destructor (``_dl_fini``), whose reset of the destroyed pointer decrements
the reference count at offset 8 of the freed block (``lock xadd``). In a
glibc bin that word is the chunk's ``bk`` link: the heap is corrupted, and a
later free in the exit path (e.g. numpy's libgfortran closing its units)
aborts with ``corrupted double-linked list``. Whether it aborts depends on
where the freed block lies; the write happens at every exit.

:func:`release_interpreter_states` calls ``finalizePythonInterpreter`` of
every loaded FMU library that exports it while the interpreter still runs:
the pointer is empty before the exit handlers, and both destructors then
find nothing to release. Instances still alive keep their own reference, so
it is safe at any time after the FMUs are freed; :mod:`pcr_studies.fmi`
registers it to run at interpreter exit.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os

import _ctypes

#: The pythonfmu export library's reset of its interpreter state.
SYMBOL = "finalizePythonInterpreter"


class _PhdrInfo(ctypes.Structure):
    """The leading fields of glibc's ``struct dl_phdr_info``."""

    _fields_ = [("addr", ctypes.c_size_t), ("name", ctypes.c_char_p)]


_VISIT = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(_PhdrInfo), ctypes.c_size_t, ctypes.c_void_p)


def loaded_libraries() -> list[str]:
    """The paths of the shared objects loaded in this process, as the dynamic
    loader names them ([] where there is no ``dl_iterate_phdr``)."""
    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    if not hasattr(libc, "dl_iterate_phdr"):
        return []
    names = []

    def visit(info, _size, _data):
        # Runs under the loader's lock: only collect, load nothing here.
        if info.contents.name:
            names.append(os.fsdecode(info.contents.name))
        return 0

    libc.dl_iterate_phdr(_VISIT(visit), None)
    return names


def _opened(path):
    """A handle on the already loaded library `path` (None if it is not loaded)."""
    try:
        return ctypes.CDLL(path, mode=os.RTLD_NOLOAD | os.RTLD_LAZY)
    except OSError:
        return None


def fmu_libraries_exporting(symbol: str = SYMBOL) -> list[str]:
    """The loaded FMU binaries (a ``binaries/`` folder in the path) that export `symbol`."""
    found = []
    for path in loaded_libraries():
        if f"{os.sep}binaries{os.sep}" not in path:
            continue
        lib = _opened(path)
        if lib is None:
            continue
        if hasattr(lib, symbol):
            found.append(path)
        _ctypes.dlclose(lib._handle)
    return found


def release_interpreter_states() -> list[str]:
    """Call ``finalizePythonInterpreter`` of every loaded pythonfmu FMU
    library; returns their paths."""
    paths = fmu_libraries_exporting(SYMBOL)
    for path in paths:
        lib = _opened(path)
        if lib is None:
            continue
        release = getattr(lib, SYMBOL)
        release.restype = None
        release.argtypes = []
        release()
        _ctypes.dlclose(lib._handle)
    return paths
