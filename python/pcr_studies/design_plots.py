"""Figures of the design study: the Pareto chart and the parameter sensitivities.

pareto.png: workspace volume against buckling load (left) and against the
smallest home stiffness eigenvalue (right); the designs no other design
beats in all three (volume, buckling load, stiffness) are the Pareto set,
ringed; PACOMA is the star; the colour is the peak motor torque along the
helix under 4.9 N (grey: the robot cannot follow the helix under that load).

sensitivity.png: each metric against each varied parameter (relative to
PACOMA), with Spearman's rank correlation in each panel.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.stats import spearmanr  # noqa: E402

from .design_space import VARIED  # noqa: E402
from .geometry import default_params  # noqa: E402

#: Pareto objectives, all maximised: (column, label).
OBJECTIVES = (("workspace_volume_m3", "workspace volume [dm³]"),
              ("buckling_load_N", "buckling load at home [N]"),
              ("k_eig1_N_per_m", "smallest home stiffness eigenvalue [N/m]"))
#: Metrics of the sensitivity plot: (column, label, factor).
METRICS = (("workspace_volume_m3", "volume [dm³]", 1e3), ("buckling_load_N", "buckling [N]", 1.0),
           ("k_eig1_N_per_m", "min eig K [N/m]", 1.0), ("k_z_N_per_m", "k_z [N/m]", 1.0),
           ("yaw_range_deg", "yaw range [deg]", 1.0), ("helix_tau_peak_Nm", "peak torque [N m]", 1.0))


def pareto_mask(values: np.ndarray) -> np.ndarray:
    """Rows (n, k) not dominated by another row (>= in every column, > in one), all maximised."""
    n = len(values)
    keep = np.ones(n, dtype=bool)
    for i in range(n):
        ge = np.all(values >= values[i], axis=1)
        gt = np.any(values > values[i], axis=1)
        keep[i] = not np.any(ge & gt)
    return keep


def draw(frame: dict, folder: Path) -> list[Path]:
    """Write pareto.png and sensitivity.png from a ResultTable.frame(); returns their paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return [_pareto(frame, folder / "pareto.png"), _sensitivity(frame, folder / "sensitivity.png")]


def _usable(frame: dict) -> np.ndarray:
    cols = [frame[c] for c, _ in OBJECTIVES]
    return np.all([np.isfinite(c) for c in cols], axis=0)


def _pareto(frame: dict, path: Path) -> Path:
    ok = _usable(frame)
    vals = np.column_stack([frame[c][ok] for c, _ in OBJECTIVES])
    front = pareto_mask(vals) if len(vals) else np.zeros(0, bool)
    names = frame["design"][ok]
    is_ref = names == "pacoma"
    fig, axes = plt.subplots(1, 2, figsize=(13.5, 5), layout="constrained")
    vol = vals[:, 0] * 1e3 if len(vals) else np.zeros(0)
    tau = frame["helix_tau_peak_Nm"][ok]
    coloured = ~is_ref & np.isfinite(tau)
    for ax, j in zip(axes, (1, 2)):
        y = vals[:, j] if len(vals) else np.zeros(0)
        grey = ~is_ref & ~coloured
        ax.scatter(vol[grey], y[grey], color="0.65", s=30, edgecolor="none",
                   label="helix not followed under 4.9 N")
        sc = ax.scatter(vol[coloured], y[coloured], c=tau[coloured], cmap="viridis", s=30, edgecolor="none")
        ax.scatter(vol[front], y[front], s=110, facecolor="none", edgecolor="C3", lw=1.4,
                   label="Pareto set (volume, buckling, stiffness)")
        ax.scatter(vol[is_ref], y[is_ref], marker="*", s=260, color="C1", edgecolor="k", label="PACOMA")
        ax.set_xlabel(OBJECTIVES[0][1])
        ax.set_ylabel(OBJECTIVES[j][1])
        ax.grid(alpha=0.3)
        if coloured.any():
            fig.colorbar(sc, ax=ax, label="peak motor torque on the helix, 4.9 N [N m]")
    axes[0].legend(fontsize=8, loc="best")
    lost = len(frame["design"]) - int(ok.sum())
    fig.suptitle(f"{int(ok.sum())} designs with every objective"
                 + (f" ({lost} more without: refused, unreachable or failed)" if lost else ""))
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _sensitivity(frame: dict, path: Path) -> Path:
    fig, axes = plt.subplots(len(METRICS), len(VARIED), figsize=(2.2 * len(VARIED), 1.9 * len(METRICS)),
                             sharex="col", sharey="row", squeeze=False)
    for j, par in enumerate(VARIED):
        x = frame[par] / default_params()[par]
        for i, (col, label, factor) in enumerate(METRICS):
            ax = axes[i, j]
            y = frame[col] * factor
            good = np.isfinite(x) & np.isfinite(y)
            ax.plot(x[good], y[good], ".", ms=4, color="C0")
            if good.sum() >= 3 and np.ptp(x[good]) > 0 and np.ptp(y[good]) > 0:
                rho = spearmanr(x[good], y[good]).statistic
                ax.set_title(f"ρ = {rho:+.2f}", fontsize=8, color="C3" if abs(rho) >= 0.5 else "0.3")
            if i == len(METRICS) - 1:
                ax.set_xlabel(f"{par} / PACOMA")
            if j == 0:
                ax.set_ylabel(label, fontsize=8)
            ax.tick_params(labelsize=7)
    fig.suptitle("metric against parameter (Spearman's rank correlation ρ)")
    fig.tight_layout()
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return path
