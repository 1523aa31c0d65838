"""The reference paths of the paper's studies (helix, circles), read from reference_paths.json.

That file, beside this module, is the one definition: radius, start and end
height and turns of each path, p(s) = (R cos 2 pi turns s, R sin 2 pi turns s,
z_start + (z_end - z_start) s) for s in [0, 1], zero orientation.
"""

from __future__ import annotations

import json
from importlib import resources

import numpy as np

FILE = "reference_paths.json"


def paths() -> dict:
    """{name: {radius, z_start, z_end, turns, samples, used_by}} of every reference path."""
    text = resources.files(__package__).joinpath(FILE).read_text(encoding="utf-8")
    return json.loads(text)["paths"]


def spec(name: str) -> dict:
    """One path's definition (KeyError naming the known paths if there is none)."""
    known = paths()
    if name not in known:
        raise KeyError(f"no reference path {name!r} in {FILE} (it has {sorted(known)})")
    return known[name]


def at(name: str, s_angle, s_height=None, scale: float = 1.0) -> np.ndarray:
    """Positions (n, 3) in m of the path at the parameters s_angle (along the turns) and
    s_height (along the height; default s_angle), stretched by `scale` about the origin."""
    p = spec(name)
    sa = np.asarray(s_angle, dtype=float)
    sh = sa if s_height is None else np.asarray(s_height, dtype=float)
    theta = 2.0 * np.pi * p["turns"] * sa
    z = p["z_start"] + (p["z_end"] - p["z_start"]) * sh
    return scale * np.stack([p["radius"] * np.cos(theta), p["radius"] * np.sin(theta), z], axis=1)


def closed(name: str, steps: int, scale: float = 1.0) -> np.ndarray:
    """steps + 1 positions at s = 0, 1/steps, ..., 1 (the last one closes the turn)."""
    s = np.arange(steps + 1) / steps
    return at(name, s, scale=scale)


def study(name: str, n: int, scale: float = 1.0) -> np.ndarray:
    """n positions of the studies' sampling: one turn without repeating its start
    (angle at s = k / n) and the height from z_start to z_end, both reached (s = k / (n - 1))."""
    return at(name, np.arange(n) / n, np.linspace(0.0, 1.0, n), scale=scale)
