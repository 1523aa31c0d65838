"""The design set of the design-space study: which robots to evaluate.

A design varies six model.md parameters of PACOMA (`pcr params --json`): rod
radius r, precurvature kappa, rod length L, platform edge t, base edge b and
crank length l1; the rest stays PACOMA's. The set is a Latin hypercube
(scipy.stats.qmc, fixed seed) over +-30 % of PACOMA in each of the six,
kept within the bounds the crate validates (src/model/params.rs), or the
rows of a CSV file whose columns are FMU parameter names.

A robot of another size gets the paper's studies stretched to its size by
one length scale `scale_of(params)`: the rigid reach of a leg, crank plus
the chord of the stress-free rod, relative to PACOMA's. The home pose is
(0, 0, 0.5 scale) m, the workspace levels and the helix are stretched alike.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
from pathlib import Path

import numpy as np
from scipy.stats import qmc

from .geometry import HOME_POSITION, Layout, default_params

#: The six varied parameters (model.md symbols), in the hypercube's order.
VARIED = ("r", "kappa", "L", "t", "b", "l1")
#: Relative half-width of the hypercube around PACOMA.
SPREAD = 0.30
#: Seed of the hypercube: the same --designs N gives the same designs.
SEED = 2026
#: Bounds of src/model/params.rs that the hypercube can touch.
MIN_RADIUS = 1e-5


def check_bounds(params: dict) -> str | None:
    """None if the crate's validation (params.rs) accepts the geometry, else why not."""
    p = {**default_params(), **params}
    for name in ("b", "t", "l1", "L", "r"):
        if not (math.isfinite(p[name]) and p[name] > 0.0):
            return f"{name} = {p[name]} is not positive"
    if p["kappa"] < 0.0:
        return f"kappa = {p['kappa']} is negative"
    if p["r"] < MIN_RADIUS:
        return f"r = {p['r']} is below {MIN_RADIUS}"
    if p["D"] >= p["b"]:
        return f"D = {p['D']} is not below b = {p['b']}"
    if p["d"] >= p["t"]:
        return f"d = {p['d']} is not below t = {p['t']}"
    if p["L"] > 10.0 * (p["b"] + p["t"] + p["l1"]):
        return f"L = {p['L']} is above ten times b + t + l1"
    if p["l1"] > 10.0 * (p["b"] + p["t"]):
        return f"l1 = {p['l1']} is above ten times b + t"
    if p["kappa"] * p["L"] >= 2.0 * math.pi:
        return f"kappa L = {p['kappa'] * p['L']:.4g} is not below 2 pi (the arc closes)"
    if 10.0 * p["r"] > p["L"]:
        return f"r = {p['r']} is above L / 10 (not a slender rod)"
    return None


def latin_hypercube(n: int, seed: int = SEED) -> list[dict]:
    """n designs {'design': 'lhs-000', r, kappa, L, t, b, l1} within +-SPREAD of PACOMA.

    Points outside the validated bounds are dropped and the hypercube is
    drawn again with more points until n remain (with +-30 % none is dropped).
    """
    lo = np.array([default_params()[k] * (1.0 - SPREAD) for k in VARIED])
    hi = np.array([default_params()[k] * (1.0 + SPREAD) for k in VARIED])
    m = n
    while True:
        unit = qmc.LatinHypercube(d=len(VARIED), rng=np.random.default_rng(seed)).random(m)
        rows = [dict(zip(VARIED, map(float, x))) for x in qmc.scale(unit, lo, hi)]
        rows = [r for r in rows if check_bounds(r) is None][:n]
        if len(rows) == n or m > 100 * max(n, 1):
            break
        m *= 2
    return [{"design": f"lhs-{i:03d}", **r} for i, r in enumerate(rows)]


def pacoma() -> dict:
    """PACOMA itself as a design (the reference point of the figures)."""
    return {"design": "pacoma", **{k: float(default_params()[k]) for k in VARIED}}


def read_csv(path: Path) -> list[dict]:
    """Designs from a CSV: a 'design' column (optional, a name) and FMU parameter columns."""
    designs = []
    with Path(path).open(newline="") as fh:
        for i, row in enumerate(csv.DictReader(fh)):
            name = (row.pop("design", "") or "").strip() or f"csv-{i:03d}"
            values = {k.strip(): float(v) for k, v in row.items() if k and v not in (None, "")}
            designs.append({"design": name, **values})
    return designs


def robot_params(design: dict) -> dict:
    """The FMU parameters of a design (its 'design' name removed)."""
    return {k: v for k, v in design.items() if k != "design"}


def scale_of(params: dict) -> float:
    """Length scale of a robot relative to PACOMA: (l1 + chord of the rod) / PACOMA's."""
    mine, ref = Layout({**default_params(), **params}), Layout(default_params())
    return float((mine.l1 + mine.chord_length()) / (ref.l1 + ref.chord_length()))


def home_of(params: dict) -> np.ndarray:
    """Home position of a robot, m: PACOMA's (0, 0, 0.5) stretched by scale_of."""
    return HOME_POSITION * scale_of(params)


def design_key(design: dict, fast: bool) -> str:
    """Identity of a design's result: its parameters (12 significant digits) and the mode."""
    canon = {k: float(f"{float(v):.12g}") for k, v in sorted(robot_params(design).items())}
    blob = json.dumps({"params": canon, "fast": bool(fast)}, sort_keys=True)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]
