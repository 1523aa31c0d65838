"""Calibration study: `pcr calibrate` on synthetic data of perturbed robots, and the plot of the
pose errors before and after a fit (docs/estimation.md, "Calibration").

Usage:
  python -m pcr_studies.calibration [--out DIR]          # the study: both cases, figures, summary
  python -m pcr_studies.calibration plot RESIDUALS.csv --png FIG.png [--title TEXT]

The study perturbs two presets (pacoma: E +5 %, precurvature -3 %, rod lengths -2.5..+2.5 mm,
platform mass 0.2 kg, crank offsets +-10 mrad; csg_ik: E -3 %, platform mass 0.15 kg, length
offsets up to 2 mm), writes samples with `pcr calibrate --synthesize` (noise 0.1 mm, 1 mrad),
fits the nominal preset to them with `pcr calibrate --data`, and writes into DIR (default
out/studies/calibration/) per case: truth.json, samples.csv, report.json, fitted.json,
residuals.csv and errors.png; and summary.json with each fitted value, its standard error and
its distance from the truth in standard errors. Needs the CLI (cargo build --release --bin pcr).
Units: m and rad in the files; the figures show mm and mrad.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .paths import ROOT, cli_path  # noqa: E402

#: The two cases: preset, the groups fitted, the synthesis options, the perturbation.
CASES = {
    "pacoma": {
        "fit": "E,precurvature,lengths,mass,offsets",
        "synth": ["--synthesize", "60", "--load", "5,0.3", "--spread", "0.04,0.2",
                  "--offsets", "-0.01,0,0.01,-0.01,0,0.01", "--seed", "1"],
    },
    "csg_ik": {
        "fit": "E,mass,offsets",
        "synth": ["--synthesize", "40", "--load", "2,0.1", "--spread", "0.04,0.2",
                  "--offsets", "0.001,-0.001,0.002,0,-0.002,0.0005", "--seed", "7"],
    },
}

def _offsets(case: dict) -> list[float]:
    """The true actuator offsets of a case's --synthesize line (rad for cranks, m for insertions)."""
    synth = case["synth"]
    return [float(v) for v in synth[synth.index("--offsets") + 1].split(",")]


def _pcr(args: list[str], stdout=None) -> str:
    cli = cli_path()
    if cli is None:
        raise FileNotFoundError("the pcr CLI is not built: cargo build --release --bin pcr")
    done = subprocess.run([str(cli), *args], check=True, text=True, capture_output=stdout is None,
                          stdout=stdout)
    return done.stdout if stdout is None else ""


def perturb(name: str, robot: dict) -> dict:
    """The true robot of case `name`: its preset's description, perturbed."""
    legs = robot["legs"]
    if name == "pacoma":
        for i, leg in enumerate(legs):
            leg["rod"]["E"] *= 1.05
            leg["rod"]["precurvature"][0] *= 0.97
            leg["rod"]["length"] += 1e-3 * (i - 2.5)
        robot["platform_mass"] = 0.2
    else:
        for leg in legs:
            leg["rod"]["E"] *= 0.97
        robot["platform_mass"] = 0.15
    return robot


def truth_value(name: str, robot: dict, offsets: list[float]) -> float:
    """The true value of the parameter `name` (`E`, `precurvature`, `L[i]`, `platform_mass`,
    `offset[i]`) of `robot` with the actuator offsets `offsets`."""
    if name == "E":
        return robot["legs"][0]["rod"]["E"]
    if name == "precurvature":
        return robot["legs"][0]["rod"]["precurvature"][0]
    if name == "platform_mass":
        return robot["platform_mass"]
    index = int(name[name.index("[") + 1:-1]) - 1
    if name.startswith("L["):
        return robot["legs"][index]["rod"]["length"]
    return offsets[index]


def read_residuals(path: Path) -> dict[str, list[float]]:
    """The columns of a `pcr calibrate --residuals` file, by name."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def plot_residuals(residuals: Path, png: Path, title: str = "") -> None:
    """Per-sample position (mm) and orientation (mrad) error lengths before and after the fit."""
    cols = read_residuals(residuals)
    n = len(cols["sample"])

    def norm(when: str, keys: str) -> list[float]:
        return [math.sqrt(sum(cols[f"{when}_{k}"][i] ** 2 for k in keys)) * 1e3 for i in range(n)]

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, keys, label in ((axes[0], ("dx", "dy", "dz"), "position error, mm"),
                            (axes[1], ("rx", "ry", "rz"), "orientation error, mrad")):
        ax.semilogy(cols["sample"], norm("before", keys), "o", label="before (nominal model)")
        ax.semilogy(cols["sample"], norm("after", keys), "s", label="after (fitted model)")
        ax.set_xlabel("sample")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def run_case(name: str, out: Path) -> dict:
    """Synthesize, fit and plot case `name` into out/name/; its summary."""
    case = CASES[name]
    d = out / name
    d.mkdir(parents=True, exist_ok=True)
    truth = perturb(name, json.loads(_pcr(["robot", "show", name])))
    (d / "truth.json").write_text(json.dumps(truth, indent=1))
    with open(d / "samples.csv", "w") as f:
        _pcr(["calibrate", "--robot", str(d / "truth.json"), *case["synth"]], stdout=f)
    report = json.loads(_pcr(["calibrate", "--robot", name, "--data", str(d / "samples.csv"),
                              "--fit", case["fit"], "--out", str(d / "fitted.json"),
                              "--residuals", str(d / "residuals.csv"), "--pretty"]))
    (d / "report.json").write_text(json.dumps(report, indent=1))
    offsets = _offsets(case)
    params = []
    for p in report["parameters"]:
        t = truth_value(p["name"], truth, offsets)
        params.append({**p, "truth": t, "z": (p["value"] - t) / p["std_error"]})
    plot_residuals(d / "residuals.csv", d / "errors.png",
                   f"{name}: fit of {case['fit']} to {report['samples']} synthetic samples")
    return {"parameters": params, "before": report["before"], "after": report["after"],
            "residual_variance": report["residual_variance"], "iterations": report["iterations"],
            "converged": report["converged"]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command")
    plot = sub.add_parser("plot", help="plot a --residuals CSV")
    plot.add_argument("residuals", type=Path)
    plot.add_argument("--png", type=Path, required=True)
    plot.add_argument("--title", default="")
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "studies" / "calibration")
    args = parser.parse_args(argv)
    if args.command == "plot":
        plot_residuals(args.residuals, args.png, args.title)
        print(args.png)
        return 0
    summary = {name: run_case(name, args.out) for name in CASES}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=1))
    for name, s in summary.items():
        worst = max(abs(p["z"]) for p in s["parameters"])
        print(f"{name}: position RMS {s['before']['position_rms'] * 1e3:.3f} -> "
              f"{s['after']['position_rms'] * 1e3:.3f} mm, largest |fit - truth| {worst:.2f} sigma; "
              f"{args.out / name / 'errors.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
