"""The `pcr` CLI for what the FMUs do not give: rod centre lines for drawing.

`pcr ik --pose ... --centerlines` / `pcr fk --q ... --centerlines` print the
solution as JSON with the FMU variable names plus `centerlines` (6 x N x 3,
m, world). A single CLI solve is a cold solve; the studies only use it to
draw the robot at a few samples whose inputs the FMUs already solved.
When the CLI is not there, `centerlines()` returns None and the figures fall
back to straight crank-tip-to-joint lines (geometry.straight_legs).
"""

from __future__ import annotations

import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from .paths import cli_path


def _fmt(values) -> str:
    return ",".join(repr(float(v)) for v in values)


def run_cli(args: list[str], params: dict | None = None, timeout: float = 30.0) -> dict:
    """Run `pcr <args>` (with --robot FILE.json from params) and parse its JSON output."""
    exe = cli_path()
    if exe is None:
        raise FileNotFoundError("the pcr CLI is not built (cargo build --release --bin pcr)")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [str(exe), *args]
        if params:
            robot = Path(tmp) / "robot.json"
            robot.write_text(json.dumps(params))
            cmd += ["--robot", str(robot)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr.strip()}")
    return json.loads(proc.stdout)


def centerlines(kind: str, inputs, force=(0.0, 0.0, 0.0), moment=(0.0, 0.0, 0.0),
                params: dict | None = None, expect=None):
    """Rod centre lines (6, N, 3) in m from the CLI, or None if the CLI is missing or fails.

    kind "inverse": inputs = (x, y, z, roll, pitch, yaw); "forward": inputs = q[6].
    expect: the FMU's solution {'q': (6,), 'q_u': (6, 2)}; a CLI solve (cold)
    that landed on another branch than the FMU (warm) is refused (None).
    """
    if cli_path() is None:
        return None
    sub, flag = ("ik", "--pose") if kind == "inverse" else ("fk", "--q")
    args = [sub, f"{flag}={_fmt(inputs)}", f"--force={_fmt(force)}", f"--moment={_fmt(moment)}",
            "--centerlines"]
    try:
        out = run_cli(args, params)
    except (RuntimeError, FileNotFoundError, json.JSONDecodeError, subprocess.TimeoutExpired):
        return None
    lines = out.get("centerlines")
    if lines is None:
        return None
    if expect is not None:
        gap = max(np.abs(np.asarray(out["q"]) - np.asarray(expect["q"])).max(),
                  np.abs(np.asarray(out["q_u"]) - np.asarray(expect["q_u"]).reshape(6, 2)).max())
        if not gap < 1e-6:
            return None
    return np.asarray(lines, dtype=float)
