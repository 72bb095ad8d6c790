"""Outputs of ``antibend design``: the front's table and vehicle files, its figure, the history, the report."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from antibend.design import OBJECTIVES, DesignRun
from antibend.output.files import atomic_write, save_vehicle
from antibend.output.tables import md_table

__all__ = ["design_report", "pareto_figure", "write_design_outputs"]

_LABELS = {
    "comfort_aw": "a_w, largest over the speeds [m/s²]",
    "bars_mass_kg": "mass of the two bars [kg]",
    "carbody_bending_hz": "carbody bending frequency [Hz]",
}


def _axes_columns(run: DesignRun) -> tuple[str, str]:
    cols = [OBJECTIVES[o][0] for o in run.problem.objectives]
    if "bars_mass_kg" in cols and "comfort_aw" in cols:
        return "bars_mass_kg", "comfort_aw"
    return cols[0], cols[1]


def pareto_figure(run: DesignRun, reference: dict, no_bars: dict):
    """The front (two of its objectives), every evaluated design, the reference bars and no bars.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.
    reference : dict
        Columns of the base vehicle's bars (:meth:`DesignProblem.reference`).
    no_bars : dict
        Columns of the vehicle without bars (:meth:`DesignProblem.no_bars`).
    """
    from matplotlib.figure import Figure

    x, y = _axes_columns(run)
    fig = Figure(figsize=(7, 4.8), layout="constrained")
    ax = fig.subplots()
    hist = run.history.columns
    ok = run.history.feasible
    ax.scatter(hist[x][ok], hist[y][ok], s=6, color="0.75", label="evaluated (feasible)")
    if np.any(~ok):
        ax.scatter(hist[x][~ok], hist[y][~ok], s=6, color="0.9", marker="x", label="evaluated (infeasible)")
    fx, fy = hist[x][run.front], hist[y][run.front]
    label = "Pareto front" if run.feasible_found else "least-violating designs"
    ax.plot(fx, fy, "o-", color="C0", ms=4, label=label)
    ax.plot(hist[x][run.knee], hist[y][run.knee], "*", color="C3", ms=14, label="knee design")
    ax.plot(reference[x], reference[y], "s", color="C2", ms=9, label="article's reference bars")
    if np.isfinite(no_bars.get(x, np.nan)) and np.isfinite(no_bars.get(y, np.nan)):
        ax.plot(no_bars[x], no_bars[y], "D", color="k", ms=8, label="no bars")
    ax.set_xlabel(_LABELS.get(x, x))
    ax.set_ylabel(_LABELS.get(y, y))
    d = run.problem.describe()
    ax.set_title(
        f"{d['vehicle']}, {d['fidelity']}; {d['track'].split(':')[0]}, {d['weighting'].split(':')[0]}", fontsize=9
    )
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def design_report(run: DesignRun, reference: dict, no_bars: dict) -> str:
    """``report.md``: problem, settings, the knee design and comfort against speed for it.

    Comfort is also given for the reference bars and no bars.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.
    reference : dict
        Columns of the base vehicle's bars (:meth:`DesignProblem.reference`).
    no_bars : dict
        Columns of the vehicle without bars (:meth:`DesignProblem.no_bars`).
    """
    p = run.problem
    d = p.describe()
    cols = run.history.columns
    k = run.knee
    lines = [
        "# Bars design",
        "",
        f"Vehicle: {d['vehicle']}; bars: {d['bars']}; model: {d['model']}.",
        f"Track: {d['track']}; speeds: {d['speeds_kmh']} km/h; position: {d['position']}; weighting: {d['weighting']}.",
        "",
        "## Problem",
        "",
        md_table(
            ["varied key", "low", "high", "lattice step"],
            [
                [v.key, f"{v.low:g}", f"{v.high:g}", "continuous" if v.step is None else f"{v.step:g}"]
                for v in p.variables
            ],
        ),
        "",
        f"Objectives (minimised; bending maximised): {d['objectives']}. "
        f"Constraints: {', '.join(p.constraint_names)} ≥ 0"
        f" (minimum carbody bending frequency {d['min_bending_hz']} Hz, octave rule {d['octave_rule']}).",
        "",
        "## Settings",
        "",
        f"NSGA-II (pymoo): population {run.settings['population']}, generations {run.settings['generations']}, "
        f"seed {run.settings['seed']}; {len(run.generation)} designs evaluated.",
        "",
        "## Result",
        "",
    ]
    if run.feasible_found:
        lines.append(f"{len(run.front)} non-dominated designs (`pareto.csv`, `designs/NNN.toml`).")
    else:
        lines.append(
            "No design within the bounds meets every constraint: `pareto.csv` lists the "
            f"{len(run.front)} least-violating designs with their margins."
        )
    lines += [
        "",
        "| design | " + " | ".join(p.keys) + " | bars' mass [kg] | a_w [m/s²] | carbody bending [Hz] |",
        "|" + "---|" * (len(p.keys) + 4),
    ]

    def row(name, values, c):
        return (
            f"| {name} | "
            + " | ".join(f"{v:.4g}" for v in values)
            + (f" | {c['bars_mass_kg']:.1f} | {c['comfort_aw']:.4f} | {c['carbody_bending_hz']:.3f} |")
        )

    lines.append(row("knee", [run.history.values[key][k] for key in p.keys], {c: cols[c][k] for c in cols}))
    lines.append(row("reference bars", p.base_design()[0], reference))
    lines.append(
        "| no bars | "
        + " | ".join("–" for _ in p.keys)
        + f" | 0 | {no_bars['comfort_aw']:.4f} | {no_bars['carbody_bending_hz']:.3f} |"
    )
    lines += [
        "",
        "## Comfort against speed",
        "",
        f"a_w [m/s²] at {d['position']} (worst: the largest over centre, front, rear).",
        "",
    ]
    knee_aw = run.history.comfort[k].max(axis=1)
    ref_aw = reference["comfort"].max(axis=1)
    nob_aw = no_bars["comfort"].max(axis=1)
    lines.append(
        md_table(
            ["speed [km/h]", "knee", "reference bars", "no bars"],
            [
                [f"{v:g}", f"{a:.4f}", f"{b:.4f}", f"{c:.4f}"]
                for v, a, b, c in zip(p.speeds_kmh, knee_aw, ref_aw, nob_aw)
            ],
        )
    )
    lines.append("")
    return "\n".join(lines)


def write_design_outputs(run: DesignRun, reference: dict, no_bars: dict, folder) -> list[Path]:
    """Write ``pareto.csv``, ``designs/NNN.toml``, ``pareto.png``, ``history.csv``, ``report.md`` into ``folder``.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.
    reference : dict
        Columns of the base vehicle's bars (:meth:`DesignProblem.reference`).
    no_bars : dict
        Columns of the vehicle without bars (:meth:`DesignProblem.no_bars`).
    folder : str or pathlib.Path
        Output folder (its ``designs`` subfolder is created).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from antibend.output.plots import save_png

    folder = Path(folder)
    written = []
    header = "".join(f"# {k}: {v}\n" for k, v in run.problem.describe().items())
    front = run.to_pandas()
    front.insert(0, "design", [f"{i + 1:03d}" for i in range(len(front))])
    written.append(atomic_write(folder / "pareto.csv", header + front.to_csv(index=False)))
    (folder / "designs").mkdir(exist_ok=True)
    for i, h in enumerate(run.front):
        written.append(save_vehicle(run.vehicle(int(h)), folder / "designs" / f"{i + 1:03d}.toml"))
    written.append(atomic_write(folder / "history.csv", header + run.history_frame().to_csv(index=False)))
    written.append(save_png(pareto_figure(run, reference, no_bars), folder / "pareto.png"))
    written.append(atomic_write(folder / "report.md", design_report(run, reference, no_bars)))
    return written
