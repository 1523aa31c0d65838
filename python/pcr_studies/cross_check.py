"""The FMUs in the FMI Cross-Check layout that FMU exporters publish in.

    fmus/<2.0|3.0>/<cs|me>/<platform>/pcr-fmu/<version>/<Model>/
        <Model>.fmu  <Model>_in.csv  <Model>_ref.csv  <Model>_ref.opt  ReadMe.txt  LICENSE.txt

The input is a short stretch of the paper's helix (PcrInverse: the platform
position p, m; PcrForward: the motor angles q, rad, of those poses). The
reference result is computed by the Rust library itself through the `pcr`
CLI (the same solver, not through an FMI interface), so a simulation of the
FMU with fmpy, Co-Simulation or Model Exchange, is checked against an
independent path to the numbers. Model Exchange sees the input at every
output time; a Co-Simulation step holds the input of its start, so the
Co-Simulation reference at t_k is the solution of the input at t_(k-1).

FMI 3.0 names arrays without indices (`p`, `q`), and a cross-check CSV column
names one scalar variable, so the FMI 3.0 entries carry no `_in.csv`: they
run at the start values (the home pose), and their reference holds scalar
outputs only.

    python -m pcr_studies.cross_check OUT_DIR FMU_DIR PCR_CLI VERSION PLATFORM...
writes the layout and validates it (exit 1 on any problem).
"""

from __future__ import annotations

import csv
import io
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from . import reference

#: Simulation: start, stop and step of every entry (s).
START, STOP, STEP = 0.0, 1.0, 0.1
#: Helix stretch: this fraction of the paper's helix, sampled at every step.
STRETCH = 0.2
#: Outputs in the FMI 2.0 references.
REF_OUTPUTS = {"PcrInverse": [f"q[{i}]" for i in range(1, 7)] + ["stability_margin"],
               "PcrForward": [f"p[{i}]" for i in range(1, 4)] + ["stability_margin"]}
#: Scalar outputs in the FMI 3.0 references (at the start values).
REF_OUTPUTS_FMI3 = ["stability_margin", "stable"]

README = """{model} of pcr-fmu {version}: statics of the 6-RUS parallel continuum robot
with Cosserat rods (FMI {fmi} {kind}).

Input ({model}_in.csv): {inputs}.
Reference ({model}_ref.csv): computed by the pcr-fmu library through its `pcr`
command line, not through the FMU. Options: {model}_ref.opt.
"""


def times() -> np.ndarray:
    n = int(round((STOP - START) / STEP))
    return START + STEP * np.arange(n + 1)


def helix_poses() -> np.ndarray:
    """(n, 6) poses x, y, z (m), roll, pitch, yaw (rad) at the sample times."""
    s = STRETCH * (times() - START) / (STOP - START)
    p = reference.at("helix", s)
    return np.hstack([p, np.zeros_like(p)])


def _cli_csv(pcr: str, problem: str, flag: str, rows: np.ndarray, header: list[str]) -> list[dict]:
    text = ",".join(header) + "\n" + "\n".join(",".join(repr(float(x)) for x in r) for r in rows) + "\n"
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "inputs.csv"
        path.write_text(text)
        out = subprocess.run([pcr, problem, flag, str(path), "--jobs", "1"], capture_output=True,
                             text=True, check=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


def _write_csv(path: Path, names: list[str], columns: list[np.ndarray]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*columns):
            w.writerow([repr(float(x)) for x in row])


def held(column: np.ndarray) -> np.ndarray:
    """What Co-Simulation reports of a quasi-static output: a step holds the inputs of its
    start (canInterpolateInputs = false), so the output at t_k is the solution of the input at
    t_(k-1) (at t_0, of the input at t_0)."""
    return np.concatenate([column[:1], column[:-1]])


def references(pcr: str) -> dict:
    """{model: (input names, input columns, reference names, reference columns)} of the FMI 2.0
    entries, from the CLI."""
    t = times()
    poses = helix_poses()
    ik = _cli_csv(pcr, "ik", "--poses", poses, ["x", "y", "z", "roll", "pitch", "yaw"])
    q = np.array([[float(r[f"q[{i}]"]) for i in range(1, 7)] for r in ik])
    fk = _cli_csv(pcr, "fk", "--qs", q, [f"q{i}" for i in range(1, 7)])
    out = {}
    zero = np.zeros((len(t), 3))
    for model, inputs, rows in [("PcrInverse", [("p", poses[:, :3]), ("rpy", poses[:, 3:])], ik),
                                ("PcrForward", [("q", q)], fk)]:
        inputs += [("F", zero), ("M", zero)]  # no external wrench
        in_names = [f"{name}[{i + 1}]" for name, v in inputs for i in range(v.shape[1])]
        columns = [c for _, v in inputs for c in v.T]
        ref = REF_OUTPUTS[model]
        out[model] = (["time"] + in_names, [t] + columns,
                      ["time"] + ref, [t] + [np.array([float(r[n]) for r in rows]) for n in ref])
    return out


def start_reference(pcr: str, model: str) -> dict:
    """The scalar outputs of the FMI 3.0 entries at the start values (the home pose)."""
    home = ["--pose", "0,0,0.5,0,0,0"]
    if model == "PcrForward":
        q = json.loads(subprocess.run([pcr, "ik", *home], capture_output=True, text=True,
                                      check=True).stdout)["q"]
        args = ["fk", "--q", ",".join(repr(x) for x in q)]
    else:
        args = ["ik", *home]
    v = json.loads(subprocess.run([pcr, *args], capture_output=True, text=True, check=True).stdout)
    return {n: float(v[n]) for n in REF_OUTPUTS_FMI3}


def write(out: Path, fmu_dir: Path, pcr: str, version: str, platforms: list[str],
          licence: Path) -> list[Path]:
    """Write every entry; returns the model folders."""
    refs = references(pcr)
    dirs = []
    t = times()
    for fmi, kinds, src in [("2.0", ("cs", "me"), fmu_dir), ("3.0", ("cs",), fmu_dir / "fmi3")]:
        for kind in kinds:
            for platform in platforms:
                for model in ("PcrInverse", "PcrForward"):
                    d = out / "fmus" / fmi / kind / platform / "pcr-fmu" / version / model
                    d.mkdir(parents=True, exist_ok=True)
                    shutil.copy(src / f"{model}.fmu", d / f"{model}.fmu")
                    shutil.copy(licence, d / "LICENSE.txt")
                    if fmi == "2.0":
                        in_names, in_cols, ref_names, ref_cols = refs[model]
                        if kind == "cs":
                            ref_cols = [t] + [held(c) for c in ref_cols[1:]]
                        _write_csv(d / f"{model}_in.csv", in_names, in_cols)
                        _write_csv(d / f"{model}_ref.csv", ref_names, ref_cols)
                        inputs = ("the platform position p[1..3] (m) along the paper's helix"
                                  if model == "PcrInverse" else
                                  "the motor angles q[1..6] (rad) of the helix poses")
                    else:
                        ref = start_reference(pcr, model)
                        _write_csv(d / f"{model}_ref.csv", ["time", *ref],
                                   [t] + [np.full(t.shape, v) for v in ref.values()])
                        inputs = "none: the start values (the home pose)"
                    (d / f"{model}_ref.opt").write_text(
                        f"StartTime,{START}\nStopTime,{STOP}\nStepSize,{STEP}\nRelTol,1e-6\n")
                    (d / "ReadMe.txt").write_text(README.format(
                        model=model, version=version, fmi=fmi, inputs=inputs,
                        kind="Co-Simulation" if kind == "cs" else "Model Exchange"))
                    dirs.append(d)
    return dirs


def check(model_dir: Path) -> list[str]:
    """Problems of one entry: fmpy's validation of the layout, then fmpy's simulation with the
    entry's input and options against its reference."""
    from fmpy import simulate_fmu
    from fmpy.cross_check import validate_result
    from fmpy.cross_check.validate_vendor_repo import read_csv, validate_test_fmu
    from fmpy.util import read_ref_opt_file

    problems = list(validate_test_fmu(str(model_dir)))
    if problems:
        return problems
    model = model_dir.name
    kind = model_dir.parents[3].name
    opts = read_ref_opt_file(str(model_dir / f"{model}_ref.opt"))
    in_csv = model_dir / f"{model}_in.csv"
    ref = read_csv(str(model_dir / f"{model}_ref.csv"))
    result = simulate_fmu(str(model_dir / f"{model}.fmu"),
                          fmi_type="CoSimulation" if kind == "cs" else "ModelExchange",
                          start_time=opts["StartTime"], stop_time=opts["StopTime"],
                          output_interval=opts["StepSize"],
                          input=read_csv(str(in_csv)) if in_csv.exists() else None,
                          output=list(ref.dtype.names[1:]))
    problem = validate_result(result, ref, opts["StartTime"], opts["StopTime"])
    return [f"{model_dir}: {problem}"] if problem else []


def main(argv: list[str]) -> int:
    out, fmu_dir, pcr, version, *platforms = argv
    licence = Path(__file__).resolve().parents[2] / "LICENSE"  # the repository's
    dirs = write(Path(out), Path(fmu_dir), pcr, version, platforms, licence)
    problems = [p for d in dirs for p in check(d)]
    for p in problems:
        print(p, file=sys.stderr)
    print(f"cross-check: {len(dirs)} entries, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
