"""Outputs of ``antibend design``: the front's table and vehicle files, its figure, the history, the report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from antibend.design import OBJECTIVES, DesignRun
from antibend.output.files import atomic_write, save_vehicle
from antibend.output.tables import md_table

__all__ = [
    "BINDING_MARGIN",
    "MISSING_REASONS",
    "ROW_NAMES",
    "binding_constraint",
    "constraints_at_knee",
    "csv_columns",
    "design_findings",
    "design_report",
    "design_summary",
    "design_table",
    "empty_value_lines",
    "key_names",
    "missing_reason",
    "missing_values",
    "pareto_figure",
    "position_text",
    "relative_margins",
    "write",
    "write_design_outputs",
]

_LABELS = {
    "comfort_aw": "a_w, largest over the speeds [m/s²]",
    "bars_mass_kg": "mass of the two bars [kg]",
    "carbody_bending_hz": "carbody bending frequency [Hz]",
}


def csv_columns(columns) -> list[str]:
    """The CSV names of a design table's columns: each with its unit (docs/outputs.md).

    A varied key gets its parameter's unit (``bars.length_m``); a comfort column
    ``comfort_aw…`` its m/s² (``comfort_aw_m_per_s2``, ``comfort_aw_m_per_s2_p95``); the
    other quantities carry theirs already (``bars_mass_kg``, ``carbody_bending_hz_p5``).

    Parameters
    ----------
    columns : sequence of str
        The columns of :meth:`DesignRun.to_pandas` or :meth:`DesignRun.history_frame`.

    Returns
    -------
    list of str
        The CSV column names, in order.
    """
    from antibend.output.tables import key_column
    from antibend.parameters import parameter_keys

    keys = parameter_keys()
    out = []
    for c in columns:
        if c in keys:
            out.append(key_column(c))
        elif c == "comfort_aw" or c.startswith("comfort_aw_"):
            out.append("comfort_aw_m_per_s2" + c[len("comfort_aw") :])
        else:
            out.append(c)
    return out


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

    Returns
    -------
    matplotlib.figure.Figure
        One panel (``pareto.png``): the bars' mass [kg] and a_w [m/s²] where both are
        objectives (else the first two objectives), with the evaluated designs, the front
        (or the least-violating designs), the knee, the reference bars and no bars.
    """
    from matplotlib.figure import Figure

    x, y = _axes_columns(run)
    fig = Figure(figsize=(7.5, 5.4), layout="constrained")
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
    from antibend.output.plots import fit_texts, outside_legend

    title = f"{d['vehicle']}, {d['model']}; {d['track'].split(':')[0]}, {d['weighting'].split(':')[0]}"
    fit_texts(fig, [fig.suptitle(title, fontsize=9)])
    outside_legend(fig, ax.get_legend_handles_labels()[0])  # below the axes, never over a design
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

    Returns
    -------
    str
        The Markdown text: problem, settings and result, a table of the knee, the
        reference bars and no bars, the constraints at the knee, the findings and a_w
        [m/s²] against speed for the three.
    """
    p = run.problem
    d = p.describe()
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
        knee = f"{int(np.flatnonzero(run.front == k)[0]) + 1:03d}" if np.any(run.front == k) else None
        lines.append(
            f"{len(run.front)} non-dominated designs (`pareto.csv`, `designs/NNN.toml`); the knee is "
            + (f"design {knee}, also written as `knee.toml`." if knee else "written as `knee.toml`.")
        )
    else:
        lines.append(
            "No design within the bounds meets every constraint: `pareto.csv` lists the "
            f"{len(run.front)} least-violating designs with their margins."
        )
    summary = design_summary(run, reference, no_bars)
    lines += ["", design_table(summary, ("knee", "reference", "no_bars"), key_names=key_names(p.keys)), ""]
    lines += constraints_at_knee(run)
    lines += ["## Findings", ""] + [f"* {f}" for f in design_findings(summary)]
    lines += missing_values(run)
    lines += ["", "## Comfort against speed", "", f"a_w [m/s²], {position_text(p.position)}.", ""]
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


#: Where a_w is taken, by ``--position``.
_PLACES = {"centre": "at the carbody centre", "front": "above the front bogie", "rear": "above the rear bogie"}


def position_text(position: str) -> str:
    """Where a design's a_w is taken, in words, as ``--position`` says.

    Parameters
    ----------
    position : str
        ``centre``, ``front``, ``rear`` or ``worst``.

    Returns
    -------
    str
        E.g. ``"at the carbody centre"`` or ``"the largest of the carbody centre and above both bogies"``.
    """
    if position == "worst":
        return "the largest of the carbody centre and above both bogies"
    return _PLACES[position]


def key_names(keys) -> dict:
    """Column names of the varied keys in tables: the key and its unit (``bars.length [m]``).

    Parameters
    ----------
    keys : sequence of str
        Parameter keys.

    Returns
    -------
    dict
        Key → column name.
    """
    from antibend.parameters import parameter_keys

    info = parameter_keys()
    return {k: f"{k} [{info[k]['unit']}]" if info.get(k, {}).get("unit", "-") != "-" else k for k in keys}


def _design_text(values: dict) -> str:
    """A design's values in words: ``bars.length = 7.04 m, bars.diameter = 0.0859 m``."""
    from antibend.parameters import parameter_keys

    info = parameter_keys()

    def unit(k):
        u = info.get(k, {}).get("unit", "-")
        return "" if u == "-" else f" {u}"

    return ", ".join(f"{k} = {float(v):.4g}{unit(k)}" for k, v in values.items())


def design_findings(summary: dict) -> list[str]:
    """What a design run found, in sentences (the report's findings), from :func:`design_summary`.

    The knee against the reference bars and no bars; whether a design of the front is at least
    as comfortable as the reference bars for less mass; where the reference bars' largest a_w
    is and what they gain there; the range of the front.  Each sentence follows the run's
    options (its objectives, ``--position``, whether any design met the constraints).

    Parameters
    ----------
    summary : dict
        From :func:`design_summary` (or a run's ``summary.json``).

    Returns
    -------
    list of str
        The findings, one sentence or two each.
    """
    rows, d = summary["rows"], summary["description"]
    knee, ref, none = rows["knee"], rows["reference"], rows["no_bars"]
    out = []
    if not summary["feasible_found"]:
        out.append(
            "No design within the bounds meets every constraint: the designs below are the least violating "
            "(`pareto.csv` gives their margins); relax a constraint or widen the bounds."
        )
    out.append(
        f"The knee of the front ({_design_text(knee['values'])}) has {knee['bars_mass_kg']:.0f} kg of bars, "
        f"a_w = {knee['comfort_aw']:.4f} m/s² and its carbody bending at {knee['carbody_bending_hz']:.2f} Hz, "
        f"against the reference bars' {ref['bars_mass_kg']:.0f} kg, {ref['comfort_aw']:.4f} m/s² and "
        f"{ref['carbody_bending_hz']:.2f} Hz, and {none['comfort_aw']:.4f} m/s² without bars."
    )
    objectives = [o.strip() for o in d.get("objectives", "").split(",")]
    if {"comfort", "mass"} <= set(objectives):
        better = rows.get("lightest_dominating")
        if better is not None:
            out.append(
                f"The reference bars (the base vehicle's) are dominated: {_design_text(better['values'])} gives at least the same "
                f"a_w ({better['comfort_aw']:.4f} against {ref['comfort_aw']:.4f} m/s²) for "
                f"{better['bars_mass_kg'] / ref['bars_mass_kg']:.0%} of their mass "
                f"({better['bars_mass_kg']:.0f} against {ref['bars_mass_kg']:.0f} kg)."
            )
        else:
            out.append("No design of the front is both lighter than the reference bars and at least as comfortable.")
    positions, speeds = summary["positions"], summary["speeds_kmh"]
    pos, speed = ref["worst_position"], ref["worst_speed_kmh"]
    i, j = speeds.index(speed), positions.index(pos)
    gain = 1 - ref["comfort"][i][j] / none["comfort"][i][j]
    where = f"The reference bars' largest a_w is {_PLACES[pos]} at {speed:g} km/h"
    if len(positions) == 1:
        where = f"{position_text(positions[0]).capitalize()}, the reference bars' largest a_w is at {speed:g} km/h"
    change = f"lower a_w by {gain:.0%}" if gain >= 0 else f"raise a_w by {-gain:.0%}"
    text = f"{where}, where they {change} against no bars"
    if "centre" in positions and pos != "centre":
        k = positions.index("centre")
        text += f" ({1 - ref['comfort'][i][k] / none['comfort'][i][k]:.0%} at the carbody centre at that speed)"
    out.append(text + ".")
    heavy, light = rows["heaviest"], rows["lightest"]
    if summary["front_size"] > 1:
        out.append(
            f"Along the front, the heaviest design ({heavy['bars_mass_kg']:.0f} kg of bars) reaches "
            f"{heavy['comfort_aw']:.4f} m/s² and the lightest ({light['bars_mass_kg']:.0f} kg) "
            f"{light['comfort_aw']:.4f} m/s², against {none['comfort_aw']:.4f} m/s² without bars."
        )
    return out


#: Why a column of a design table can have no value, by column (``*_pN`` columns: see :func:`missing_values`).
MISSING_REASONS = {
    "carbody_bending_hz": "no mode of the design is labelled carbody bending, because in every mode where the "
    "carbody bends another character (the bars' bounce or bending) holds as much of the kinetic energy, and the "
    "mode is named after both (a mixed mode) or after the other",
    "bars_bending_hz": "no mode of the design is labelled bars bending, because the bars' bending is mixed with "
    "other modes or lies above the modes the model resolves",
    "comfort_aw": "the design cannot be built, its bars not fitting on the carbody (geometry margin below 0)",
}


def missing_values(run: DesignRun, label: str = "") -> list[str]:
    """Report lines explaining every empty (NaN) value of ``pareto.csv``: which designs, which column, why.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.
    label : str
        What the front is called in the lines (e.g. ``"robust "``).

    Returns
    -------
    list of str
        Markdown lines (a section), empty when every value of the front is known.
    """
    frame = run.to_pandas()
    lines = empty_value_lines(frame, [f"{i + 1:03d}" for i in range(len(frame))], noun="design")
    if not lines:
        return []
    return ["", f"## Empty values of the {label}front", "", *lines]


def empty_value_lines(frame, names, noun: str = "") -> list[str]:
    """Report lines naming, for every column of ``frame`` with an empty (NaN) value, the rows and why.

    Parameters
    ----------
    frame : pandas.DataFrame
        A table of designs (columns of :meth:`DesignRun.to_pandas`).
    names : sequence of str
        Each row's name in the lines.
    noun : str
        A word before the rows' names (``"design"``, ``"designs"`` for more than one); none if empty.

    Returns
    -------
    list of str
        One Markdown item per such column: its CSV name, the first 12 rows (and how many
        more) and :func:`missing_reason`; empty when every value is known.
    """
    lines = []
    for column in frame.columns:
        values = frame[column].to_numpy()
        if values.dtype.kind != "f" or not np.isnan(values).any():
            continue
        which = [n for n, v in zip(names, values) if np.isnan(v)]
        shown = ", ".join(which[:12]) + (f" and {len(which) - 12} more" if len(which) > 12 else "")
        if noun:
            shown = f"{noun}{'s' if len(which) > 1 else ''} {shown}"
        lines.append(f"* `{csv_columns([column])[0]}` is empty for {shown}: {missing_reason(column)}.")
    return lines


def missing_reason(column: str) -> str:
    """Why ``column`` of a design table can be empty (NaN).

    Parameters
    ----------
    column : str
        A column of :meth:`DesignRun.to_pandas` (``carbody_bending_hz``, ``comfort_aw_p95``, …).

    Returns
    -------
    str
        The reason, one clause.
    """
    import re

    base = re.sub(r"_p\d+(\.\d+)?$", "", column)
    if base != column:
        nominal = MISSING_REASONS.get(base)
        return "a percentile over the draws needs a value at every draw, and at least one draw has none" + (
            f"; a draw has none where {nominal}" if nominal else ""
        )
    if column.endswith("_margin_hz"):
        return "the margin needs the frequencies it compares, and one of them is empty"
    return MISSING_REASONS.get(column, "not computed for this design")


#: A margin below this (a hundredth of its scale, the dimensionless margins' unit) is said to bind.
BINDING_MARGIN = 0.01
#: What each constraint's margin measures, for the report.
_CONSTRAINT_TEXT = {
    "bending_margin_hz": ("carbody bending frequency above its minimum", "carbody_bending_hz", "Hz"),
    "octave_margin_hz": ("the bars' bending an octave above the carbody's", "bars_bending_hz", "Hz"),
    "geometry_margin_m": ("supports on the carbody", None, ""),
    "stress_margin": (
        "largest fibre stress (static + k rms) below yield / safety factor",
        "bars_fibre_stress_pa",
        "Pa",
    ),
    "buckling_margin": ("buckling safety factor above the required", "buckling_safety_factor", "-"),
    "fatigue_margin": ("fatigue life above the service hours", "fatigue_life_hours", "h"),
    "displacement_margin": (
        "bars' mid-span rms displacement over the carbody centre's",
        "bars_displacement_ratio",
        "-",
    ),
}


def binding_constraint(run: DesignRun, design: int | None = None) -> str:
    """The constraint with the smallest margin at ``design`` (default the knee): the one that binds.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.
    design : int, optional
        Index into ``run.history`` (default the knee).

    Returns
    -------
    str
        The name (in ``run.problem.constraint_names``) of the constraint with the smallest
        :func:`relative_margins`, whether or not it is met.
    """
    i = run.knee if design is None else int(design)
    return run.problem.constraint_names[int(np.argmin(relative_margins(run, i)))]


def relative_margins(run: DesignRun, design: int) -> np.ndarray:
    """The margins of one design as fractions of their scale, comparable across constraints.

    ``bending_margin_hz`` over the minimum frequency, ``octave_margin_hz`` over twice the carbody
    bending frequency, ``geometry_margin_m`` over the carbody length; the strength margins are
    fractions already.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.
    design : int
        Index into ``run.history``.

    Returns
    -------
    numpy.ndarray
        One margin per constraint, in the order of ``run.problem.constraint_names``
        (n_constraints,) [-]; ≥ 0 where met.
    """
    p, cols = run.problem, run.history.columns
    scale = {
        "bending_margin_hz": p.min_bending_hz or 1.0,
        "octave_margin_hz": 2 * float(cols["carbody_bending_hz"][design]) if "carbody_bending_hz" in cols else 1.0,
        "geometry_margin_m": p.vehicle.carbody.length,
    }
    return np.array([m / scale.get(c, 1.0) for c, m in zip(p.constraint_names, run.history.margins[design])])


def constraints_at_knee(run: DesignRun) -> list[str]:
    """Report lines: every constraint's margin and quantity at the knee, and which binds.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.

    Returns
    -------
    list of str
        Markdown lines of the section ``## Constraints at the knee``: a table of every
        constraint's margin and quantity, and a sentence on the binding (or closest to
        binding) one; the last line is empty.
    """
    k = run.knee
    cols = run.history.columns
    rows = []
    for j, name in enumerate(run.problem.constraint_names):
        text, column, unit = _CONSTRAINT_TEXT.get(name, (name, None, ""))
        value = "–" if column is None or column not in cols else f"{cols[column][k]:.4g} {unit}".strip()
        rows.append([name, text, f"{run.history.margins[k, j]:.4g}", value])
    binding = binding_constraint(run)
    margin = float(relative_margins(run, k)[list(run.problem.constraint_names).index(binding)])
    strength = ", ".join(run.problem.constraints) or "none"
    verb = "binds" if margin < BINDING_MARGIN else "is the closest to binding (none binds)"
    return [
        "## Constraints at the knee",
        "",
        f"Strength constraints: {strength} (criteria: {run.problem.describe()['criteria']}). "
        "Margins are met where ≥ 0; the smallest binds.",
        "",
        md_table(["constraint", "what", "margin at the knee", "quantity"], rows),
        "",
        f"At the knee **{binding}** {verb}: {_CONSTRAINT_TEXT.get(binding, (binding,))[0]}, "
        f"margin {margin:.3g} of its scale (Hz margins over their frequency, the geometry's over the carbody length).",
        "",
    ]


#: Rows of :func:`design_summary` and their names in tables.
ROW_NAMES = {
    "knee": "knee",
    "reference": "reference bars",
    "no_bars": "no bars",
    "lightest": "lightest on the front",
    "heaviest": "heaviest on the front",
    "lightest_dominating": "lightest at least as good as the reference bars",
}


def _finite_or_none(x) -> float | None:
    return float(x) if x is not None and np.isfinite(x) else None


def _row(values: dict, columns: dict, comfort: np.ndarray, speeds, positions) -> dict:
    import re

    worst = np.unravel_index(np.nanargmax(comfort), comfort.shape)
    row = {
        # JSON has no infinity: rigid fastenings (K = inf) are written "inf".
        "values": {k: float(v) if np.isfinite(v) else str(float(v)) for k, v in values.items()},
        "bars_mass_kg": float(columns["bars_mass_kg"]),
        "comfort_aw": float(columns["comfort_aw"]),
        "carbody_bending_hz": float(columns["carbody_bending_hz"]),
        # the bars' flexural mode between supports (None: no bars, spring bars, or none found)
        "bars_bending_hz": _finite_or_none(columns.get("bars_bending_hz")),
        "worst_speed_kmh": float(speeds[worst[0]]),
        "worst_position": positions[worst[1]],
        "comfort": [[float(a) for a in per_speed] for per_speed in comfort],
    }
    # a robust run's objectives: the percentiles over the draws (comfort_aw_p95, carbody_bending_hz_p5)
    percentiles = {c: float(v) for c, v in columns.items() if re.fullmatch(_PERCENTILE, c)}
    return row | ({"percentiles": percentiles} if percentiles else {})


#: The percentile columns of a robust run shown in its tables.
_PERCENTILE = r"(comfort_aw|carbody_bending_hz)_p\d+(\.\d+)?"


def design_summary(run: DesignRun, reference: dict, no_bars: dict) -> dict:
    """What the run found, as data (``summary.json``): the knee, the reference bars, no bars, the
    front's lightest and heaviest designs and (if any) its lightest design at least as comfortable
    as the reference bars for no more mass (``lightest_dominating``), each with its values, mass,
    a_w, bending frequency, the speed and position of its largest a_w and a_w per speed and position.

    Parameters
    ----------
    run : DesignRun
        The optimisation run.
    reference : dict
        Columns of the base vehicle's bars (:meth:`DesignProblem.reference`).
    no_bars : dict
        Columns of the vehicle without bars (:meth:`DesignProblem.no_bars`).

    Returns
    -------
    dict
        JSON-ready: ``description``, ``keys``, ``evaluated``, ``front_size``,
        ``feasible_found``, ``speeds_kmh``, ``positions``, ``rows`` (by the names of
        :data:`ROW_NAMES`: ``values``, ``bars_mass_kg`` [kg], ``comfort_aw`` [m/s²],
        ``carbody_bending_hz`` and ``bars_bending_hz`` [Hz], ``worst_speed_kmh`` [km/h],
        ``worst_position``, ``comfort`` per speed and position [m/s²] and, for a robust
        run, ``percentiles``), ``knee_margins`` and ``binding_constraint``.
    """
    p = run.problem
    cols = run.history.columns
    speeds = [float(v) for v in p.speeds_kmh]
    positions = ["centre", "front", "rear"] if p.position == "worst" else [p.position]
    mass = cols["bars_mass_kg"][run.front]

    def design(i):
        i = int(i)
        values = {key: run.history.values[key][i] for key in p.keys}
        return _row(values, {c: cols[c][i] for c in cols}, run.history.comfort[i], speeds, positions)

    at_least_as_good = [
        int(i)
        for i in run.front
        if cols["bars_mass_kg"][i] <= reference["bars_mass_kg"] and cols["comfort_aw"][i] <= reference["comfort_aw"]
    ]
    rows = {
        "knee": design(run.knee),
        "reference": _row(dict(zip(p.keys, p.base_design()[0])), reference, reference["comfort"], speeds, positions),
        "no_bars": _row({}, no_bars, no_bars["comfort"], speeds, positions),
        "lightest": design(run.front[np.argmin(mass)]),
        "heaviest": design(run.front[np.argmax(mass)]),
    }
    if at_least_as_good and run.feasible_found:
        rows["lightest_dominating"] = design(min(at_least_as_good, key=lambda i: cols["bars_mass_kg"][i]))
    return {
        "description": {k: str(v) for k, v in p.describe().items()},
        "keys": list(p.keys),
        "evaluated": int(len(run.generation)),
        "front_size": int(len(run.front)),
        "feasible_found": bool(run.feasible_found),
        "speeds_kmh": speeds,
        "positions": positions,
        "rows": rows,
        "knee_margins": {c: float(m) for c, m in zip(p.constraint_names, run.history.margins[run.knee])},
        "binding_constraint": binding_constraint(run),
    }


def design_table(summary: dict, rows, *, names: dict | None = None, key_names: dict | None = None) -> str:
    """A Markdown table of some rows of :func:`design_summary`: values, mass, a_w, bending frequency.

    Parameters
    ----------
    summary : dict
        From :func:`design_summary` (or ``summary.json``).
    rows : sequence of str
        Rows, among :data:`ROW_NAMES`.
    names : dict, optional
        Row names (default :data:`ROW_NAMES`).
    key_names : dict, optional
        Column name of each varied key (default the key).

    Returns
    -------
    str
        The Markdown table (:func:`antibend.output.tables.md_table`): one row per entry of
        ``rows``, columns the design's name, the varied keys, the bars' mass [kg], a_w
        [m/s²], the carbody bending [Hz] and, for a robust run, the percentiles.
    """
    names = {**ROW_NAMES, **(names or {})}
    keys = summary["keys"]
    head = ["design", *[(key_names or {}).get(k, k) for k in keys]]
    head += ["bars' mass [kg]", "a_w [m/s²]", "carbody bending [Hz]"]
    # a robust run's percentiles beside the nominal values (its objectives are the percentiles)
    extra = list(dict.fromkeys(c for name in rows for c in summary["rows"][name].get("percentiles", {})))
    if extra:
        head[-2:] = ["a_w nominal [m/s²]", "carbody bending nominal [Hz]"]
    head += [
        f"a_w {c.rsplit('_', 1)[1]} [m/s²]" if c.startswith("comfort") else f"bending {c.rsplit('_', 1)[1]} [Hz]"
        for c in extra
    ]
    body = []
    for name in rows:
        r = summary["rows"][name]
        values = [f"{float(r['values'][k]):.4g}" if k in r["values"] else "–" for k in keys]
        shown = r.get("percentiles", {})
        body.append(
            [
                names[name],
                *values,
                f"{r['bars_mass_kg']:.1f}",
                f"{r['comfort_aw']:.4f}",
                f"{r['carbody_bending_hz']:.3f}",
                *[f"{shown[c]:.4f}" if c in shown and np.isfinite(shown[c]) else "–" for c in extra],
            ]
        )
    return md_table(head, body)


def write_design_outputs(run: DesignRun, reference: dict, no_bars: dict, folder) -> list[Path]:
    """Write ``pareto.csv``, ``designs/NNN.toml``, ``knee.toml`` (the knee design's vehicle), ``pareto.png``,
    ``history.csv``, ``report.md`` and ``summary.json`` (:func:`design_summary`) into ``folder``.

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
    front.columns = csv_columns(front.columns)
    written.append(atomic_write(folder / "pareto.csv", header + front.to_csv(index=False)))
    (folder / "designs").mkdir(exist_ok=True)
    for i, h in enumerate(run.front):
        written.append(save_vehicle(run.vehicle(int(h)), folder / "designs" / f"{i + 1:03d}.toml"))
    # the knee, under a name a next step can use without reading the report (--config knee.toml)
    written.append(save_vehicle(run.vehicle(int(run.knee)), folder / "knee.toml"))
    history = run.history_frame()
    history.columns = csv_columns(history.columns)
    written.append(atomic_write(folder / "history.csv", header + history.to_csv(index=False)))
    written.append(save_png(pareto_figure(run, reference, no_bars), folder / "pareto.png"))
    written.append(atomic_write(folder / "report.md", design_report(run, reference, no_bars)))
    summary = json.dumps(design_summary(run, reference, no_bars), indent=1)
    written.append(atomic_write(folder / "summary.json", summary + "\n"))
    return written


def write(study, folder) -> list[Path]:
    """Write the outputs of a design study into ``folder``.

    The nominal run's files (:func:`write_design_outputs`); a robust study's run in the
    subfolder ``robust`` and both fronts side by side (``fronts.csv``, ``fronts.png``,
    ``robust.md``: :func:`antibend.output.uncertainty.write_robust_fronts`).

    Parameters
    ----------
    study : DesignStudy
        The study (:func:`antibend.design.run`).
    folder : str or pathlib.Path
        The (staged) output folder.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from antibend.output.uncertainty import write_robust_fronts

    folder = Path(folder)
    written = write_design_outputs(study.run, study.reference, study.no_bars, folder)
    if study.robust_run is not None:
        (folder / "robust").mkdir()
        written += write_design_outputs(study.robust_run, study.robust_reference, study.no_bars, folder / "robust")
        written += write_robust_fronts(study.fronts, study.robust_run.problem, folder)
    return written
