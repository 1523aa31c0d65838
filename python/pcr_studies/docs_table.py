"""The table of docs/studies.md that sets our numbers next to the paper's,
rendered from docs/figures/numbers.json (the summaries of the full runs that
scripts/make_docs_figures.sh writes), so that the table and the numbers
cannot drift apart.

Usage:
  python -m pcr_studies.docs_table            rewrite the table in docs/studies.md
  python -m pcr_studies.docs_table --check    exit 1 if the committed table differs

The table sits between the two marker comments BEGIN and END; the rest of
the file is left as it is. scripts/make_docs_figures.sh runs this after it
has written numbers.json, and tests/python/test_studies.py checks that the
committed table equals the rendering.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

BEGIN = "<!-- generated from docs/figures/numbers.json by python -m pcr_studies.docs_table: do not edit -->"
END = "<!-- end of the generated table -->"

ROOT = Path(__file__).resolve().parents[2]
NUMBERS = ROOT / "docs" / "figures" / "numbers.json"
STUDIES_MD = ROOT / "docs" / "studies.md"


def sci(x: float, digits: int = 1) -> str:
    """`x` in scientific notation with a short exponent: 8.9e-11, 1e-7."""
    mantissa, exponent = f"{x:.{digits}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def ms(seconds: float) -> str:
    return f"{seconds * 1e3:.2f} ms"


def mm(metres: float) -> str:
    return f"{metres * 1e3:.1f} mm"


def rows(n: dict) -> list[tuple[str, str, str, str]]:
    """(quantity, paper, pcr-fmu, note) for every row of the table."""
    tr, st, rot, ws, rg, pb = (n[k] for k in ("trajectories", "stiffness", "rotation", "workspace", "rigid", "pybullet"))
    circle, helix = tr["circle"], tr["helix"]
    cb = st["corrected_bcs"]
    paper_st, paper_ws = st["paper"], ws["paper"]
    K = st["K_home_directional"]
    kd = st["K_home_diag"]
    times = [c[k] for c in (circle, helix) for k in ("time_per_sample_ik_s", "time_per_sample_fk_s")]
    r15, r20 = rg["circles"]
    p15, p20 = pb["circles"]
    cls = ws["classes"]
    fit_lo, fit_hi = cb["kz_fit_range_N"]
    return [
        (
            f"FK(IK) round trip, circle / helix ({circle['samples']} samples)",
            f"~{sci(tr['paper_round_trip_m'], 0)} m",
            f"{sci(circle['round_trip_error_max_m'])} m / {sci(helix['round_trip_error_max_m'])} m (max)",
            "tolerance 1e-10 vs the scripts' 1e-5",
        ),
        (
            "time per trajectory sample through fmpy (`simulate_fmu`, ~100 outputs recorded)",
            "—",
            f"{min(times) * 1e3:.2f}–{ms(max(times))}",
            "includes fmpy's Python overhead",
        ),
        (
            "time per solve through `FMU2Slave` (set inputs, doStep, read all outputs)",
            "—",
            f"{ms(rot['time_per_solve_s'])} (yaw sweep)",
            "",
        ),
        (
            f"workspace, {ws['points']} points",
            f"{paper_ws['scripts_s_per_point'][0]} s ± {paper_ws['scripts_s_per_point'][1]} s per point (scripts), i.e. hours",
            f"{ws['wall_time_s']:.2f} s wall on {ws['processes']} workers; per point mean "
            f"{ms(ws['time_per_point_mean_s'])}, median {ms(ws['time_per_point_median_s'])}; reachable points "
            f"{ms(ws['time_per_reachable_point_mean_s'])}, unreachable points "
            f"{ws['time_per_unreachable_point_mean_s'] * 1e3:.1f} ms (second neighbour's attempt included)",
            f"the cluster's start, {ws['cluster_start_s']:.1f} s, is not included",
        ),
        (
            "reachable points",
            "figure only",
            f"{ws['reachable']} of {ws['points']} ({ws['reachable_fraction'] * 100:.0f} %); every other point has a reason: "
            f"{cls['unstable']} unstable, {cls['outside_motor_limits']} outside the motor limits, "
            f"{cls['fold']} beyond a fold of the branch, {cls['out_of_reach']} out of the rods' reach, "
            f"{cls['gave_up']} solver give-ups",
            "reachable = converged, within the motor limits and stable; per level: section 4",
        ),
        (
            "k_z",
            f"~{paper_st['kz_N_per_m']:.0f} N/m over {paper_st['kz_range_N'][0]}–{paper_st['kz_range_N'][1]} N",
            f"tangent {cb['kz_tangent_at_zero_N_per_m']:.0f} N/m at zero load (`K[3,3]`), falling with the load: "
            f"{cb['kz_tangent_at_buckling_N_per_m']:.0f} N/m at {cb['buckling_load_N']:.0f} N, "
            f"{cb['kz_tangent_at_branch_end_N_per_m']:.0f} N/m at {cb['branch_end_load_N']:.0f} N (the end of the branch); "
            f"straight-line fit over {fit_lo:.0f}–{fit_hi:.0f} N: {cb['kz_fit_10_300_N_per_m']:.0f} N/m",
            "home motor angles held fixed",
        ),
        (
            "load limit (compression along z)",
            f"near {paper_st['limit_N']:.0f} N",
            f"loss of stability (lateral tilt mode) at {cb['buckling_load_from_stable_output_N']:.1f} N from the "
            f"FMU's `stable` output, {cb['buckling_load_interpolated_N']:.1f} N from K's eigenvalue crossing; "
            f"the symmetric branch ends in a fold at {cb['branch_end_load_N']:.1f} N",
            "section 2",
        ),
        (
            "6×6 stiffness at home",
            "—",
            f"diag({kd[0]:.0f}, {kd[1]:.0f}, {kd[2]:.0f} N/m, {kd[3]:.1f}, {kd[4]:.1f}, {kd[5]:.1f} N·m/rad), "
            f"x–pitch / y–roll coupling ±{abs(K[0][4]):.1f} N/rad",
            f"directional derivatives vs finite differences: {sci(st['K_rel_diff_dd_vs_fd'])} relative",
        ),
        (
            "yaw range at p = (0, 0, 0.5) m",
            "figure only",
            f"−{abs(rot['yaw_min_deg']):.1f}° … +{rot['yaw_max_deg']:.1f}° ({rot['yaw_range_deg']:.0f}°); "
            f"stable with the motors held only within −{abs(rot['stable_yaw_min_deg']):.1f}° … "
            f"+{rot['stable_yaw_max_deg']:.1f}°",
            "both ends: a motor reaches 90°; section 3",
        ),
        (
            f"loaded deviation, {tr['platform_mass_kg']} kg platform ({tr['load_N']:.1f} N)",
            "figure only",
            f"circle: mean {mm(circle['deviation_mean_m'])}, max {mm(circle['deviation_max_m'])}; "
            f"helix: mean {mm(helix['deviation_mean_m'])}, max {mm(helix['deviation_max_m'])}",
            "",
        ),
        (
            f"stability margin along circle / helix under {tr['load_N']:.1f} N",
            "—",
            f"{circle['stability_margin_loaded_min_N_per_m']:.1f}–{circle['stability_margin_loaded_max_N_per_m']:.1f} N/m / "
            f"{helix['stability_margin_loaded_min_N_per_m']:.1f}–{helix['stability_margin_loaded_max_N_per_m']:.1f} N/m",
            "error estimate of the reached pose ≤ "
            f"{sci(max(circle['error_estimate_loaded_max'], helix['error_estimate_loaded_max']))}",
        ),
        (
            f"rigid vs continuum, circles R = {r15['radius_m']} / {r20['radius_m']} m at z = {rg['height_m']} m",
            "(poster: rigid vs PyBullet, below)",
            f"motor angles differ by ≤ {r15['dq_max_abs_deg']:.2f}° / {r20['dq_max_abs_deg']:.2f}°; rigid angles on the "
            f"continuum robot: pose error ≤ {mm(r15['pose_error_max_m'])} / {mm(r20['pose_error_max_m'])}, "
            f"≤ {max(r15['rotation_error_max_deg'], r20['rotation_error_max_deg']):.2f}°",
            f"rigid legs = chords of the stress-free rods, {rg['rigid_leg_length_m']:.4f} m",
        ),
        (
            "rigid limit (E = 1e15 Pa, kappa = 0, rho = 1e-6, 0.5 kg + extra wrench)",
            "—",
            f"continuum = rigid closed form to {sci(rg['rigid_limit']['q1_max_abs_diff_rad'])} rad (q1), "
            f"{sci(rg['rigid_limit']['tau_max_abs_diff_Nm'])} N·m (tau), "
            f"{sci(rg['rigid_limit']['f_leg_max_abs_diff_N'])} N (leg forces)",
            "checks the FMU against [model.md](model.md)'s closed form",
        ),
        (
            f"rigid 6-RUS in PyBullet driven by the AIK angles, circles R = {p15['radius_m']} / {p20['radius_m']} m",
            "figure only (poster)",
            f"at rest on the AIK poses to {sci(p15['max_position_error_m'])} / {sci(p20['max_position_error_m'])} m and "
            f"{sci(pb['max_orientation_error_rad'])} rad; `pcr rigid-fk` of the same angles: "
            f"{sci(pb['pcr_rigid_fk_vs_aik_max_position_m'])} m; "
            f"{p15['time_per_pose_s'] * 1e3:.0f}–{p20['time_per_pose_s'] * 1e3:.0f} ms per pose",
            "`scripts/run_studies.py pybullet`; section 6",
        ),
    ]


def render(numbers: dict) -> str:
    """The Markdown table, with the marker comments around it."""
    lines = [BEGIN, "| quantity | paper (ARK 2024) | pcr-fmu | note |", "|---|---|---|---|"]
    lines += [f"| {q} | {p} | {v} | {note} |" for q, p, v, note in rows(numbers)]
    lines.append(END)
    return "\n".join(lines)


def replace(text: str, table: str) -> str:
    """`text` with the region between the markers (included) replaced by `table`."""
    start = text.index(BEGIN)
    end = text.index(END, start) + len(END)
    return text[:start] + table + text[end:]


def current(text: str) -> str:
    """The region between the markers (included) as it is in `text`."""
    start = text.index(BEGIN)
    return text[start : text.index(END, start) + len(END)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--numbers", type=Path, default=NUMBERS)
    ap.add_argument("--doc", type=Path, default=STUDIES_MD)
    ap.add_argument("--check", action="store_true", help="only compare; exit 1 on a difference")
    args = ap.parse_args(argv)
    table = render(json.loads(args.numbers.read_text()))
    text = args.doc.read_text()
    if args.check:
        if current(text) != table:
            print(f"{args.doc}: the table differs from the rendering of {args.numbers}", file=sys.stderr)
            return 1
        return 0
    new = replace(text, table)
    if new != text:
        args.doc.write_text(new)
        print(f"{args.doc}: table rewritten from {args.numbers}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
