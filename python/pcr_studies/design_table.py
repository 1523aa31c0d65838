"""The design study's result table: one row per design, in DIR/designs.parquet and DIR/designs.csv.

Rows are written as they arrive (the whole table, atomically, after each
row: a sweep cut short keeps every finished design). A row is identified by
its `key` (design_space.design_key: parameters and mode), so a re-run skips
what is done. Units are in the column names; NaN means not computed (the
row's reason says why).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq

from .design_space import VARIED

#: The columns: name -> type ('str', 'float', 'int').
COLUMNS = {
    "design": "str", "key": "str", "mode": "str", "status": "str", "reason": "str",
    **{k: "float" for k in VARIED},
    "scale": "float", "home_z_m": "float",
    "workspace_volume_m3": "float", "workspace_reachable_fraction": "float", "workspace_points": "int",
    **{f"k_eig{i}_N_per_m": "float" for i in range(1, 7)}, "k_z_N_per_m": "float",
    "buckling_load_N": "float", "branch_end_load_N": "float",
    "yaw_min_deg": "float", "yaw_max_deg": "float", "yaw_range_deg": "float",
    "helix_followed": "float", "helix_tau_peak_Nm": "float", "helix_margin_min_N_per_m": "float",
    "stability_from": "str", "seconds": "float", "cpu_seconds": "float", "worker": "str",
}
#: Columns that describe the run rather than the design (left out when comparing tables).
RUN_COLUMNS = ("seconds", "cpu_seconds", "worker")
#: Status of a row: every metric computed, some failed, parameters refused, home unreachable,
#: or the task itself lost (its worker died more often than Dask allows; re-run to retry).
STATUSES = ("ok", "failed", "refused", "unreachable", "lost")

_TYPES = {"str": pa.string(), "float": pa.float64(), "int": pa.int64()}
SCHEMA = pa.schema([(name, _TYPES[kind]) for name, kind in COLUMNS.items()])


class ResultTable:
    """The rows of DIR/designs.parquet, loaded if the file exists, rewritten on every add."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.parquet = self.folder / "designs.parquet"
        self.csv = self.folder / "designs.csv"
        self.rows: dict[str, dict] = {}
        if self.parquet.is_file():
            for row in pq.read_table(self.parquet).to_pylist():
                self.rows[row["key"]] = {**blank_row(), **{k: v for k, v in row.items() if k in COLUMNS}}

    def __len__(self) -> int:
        return len(self.rows)

    def keys(self, exclude_status=()) -> set[str]:
        """Keys of the rows present, without those of the given statuses."""
        return {k for k, r in self.rows.items() if r["status"] not in exclude_status}

    def add(self, row: dict) -> None:
        """Add (or replace, by key) one row and write both files."""
        self.rows[row["key"]] = {**blank_row(), **{k: row[k] for k in COLUMNS if k in row}}
        self.write()

    def table(self) -> pa.Table:
        """The rows, sorted by design name, as a pyarrow Table of SCHEMA."""
        rows = sorted(self.rows.values(), key=lambda r: (r["design"], r["key"]))
        return pa.Table.from_pylist([{k: _value(r[k], COLUMNS[k]) for k in COLUMNS} for r in rows],
                                    schema=SCHEMA)

    def write(self) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        t = self.table()
        tmp = self.parquet.with_suffix(".parquet.tmp")
        pq.write_table(t, tmp)
        tmp.replace(self.parquet)
        tmp = self.csv.with_suffix(".csv.tmp")
        pacsv.write_csv(t, tmp)
        tmp.replace(self.csv)

    def frame(self) -> dict[str, np.ndarray]:
        """Column name -> numpy array (floats with NaN, strings as str)."""
        t = self.table()
        return {name: np.array([_value(v, COLUMNS[name]) for v in t.column(name).to_pylist()],
                               dtype=float if COLUMNS[name] == "float" else None)
                for name in COLUMNS}


def blank_row() -> dict:
    """A row with every column empty: '' for text, 0 for counts, NaN for numbers."""
    return {name: ("" if kind == "str" else (0 if kind == "int" else float("nan")))
            for name, kind in COLUMNS.items()}


def _value(v, kind: str):
    if kind == "float":
        return float("nan") if v is None else float(v)
    if kind == "int":
        return 0 if v is None else int(v)
    return "" if v is None else str(v)
