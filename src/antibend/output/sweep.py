"""The output of ``antibend sweep``: the grid's dataset as netCDF or as a CSV with its units; its figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from antibend.output.files import atomic_write
from antibend.output.tables import key_column, with_unit
from antibend.parameters import check_choice, parameter_keys

__all__ = ["FORMATS", "dataset_bytes", "dataset_writer", "sweep_figure", "write"]

#: The file formats, by suffix.
FORMATS = (".nc", ".csv")


def dataset_bytes(ds, path) -> memoryview | str:
    """``ds`` encoded for ``path``: netCDF (scipy engine, netCDF3) for ``.nc``, CSV for ``.csv``.

    The CSV starts with ``#`` comment lines naming the vehicle, the model and the grid
    (``ds.attrs`` ``vehicle``, ``model`` and ``grid``, when present); its columns carry their
    units (a grid key ``fastening.vertical_stiffness_n_per_m``, ``peak_magnitude_m_per_m``).

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    path : str or Path
        The file to write (its suffix chooses the format).

    Returns
    -------
    memoryview or str
        The file's content: netCDF's bytes (the writer's buffer itself, not a copy) or the CSV's text.
    """
    path = Path(path)
    if path.suffix == ".nc":
        return memoryview(ds.to_netcdf(path=None, engine="scipy"))
    frame = ds.to_dataframe().reset_index()
    keys = parameter_keys()
    frame.columns = [  # every column with its unit (docs/outputs.md)
        key_column(c) if c in keys else with_unit(c, str(ds[c].attrs.get("units", ""))) if c in ds else c
        for c in frame.columns
    ]
    a = ds.attrs
    header = ""
    if "vehicle" in a:
        header += f"# vehicle: {a['vehicle']}\n"
    if "model" in a:
        damping = "" if "damped" not in a else ("; damped" if a["damped"] == "True" else "; undamped")
        header += f"# model: bars={a.get('bars', '')}, {a['model']}{damping}; grid: {a.get('grid', '')}\n"
    return header + frame.to_csv(index=False)


def write(study, path) -> Path:
    """Write a sweep study's dataset (:meth:`~antibend.studies.sweep.SweepStudy.to_xarray`) to ``path``.

    Parameters
    ----------
    study : SweepStudy
        The study (:func:`antibend.studies.sweep.run`).
    path : str or Path
        ``.nc`` (netCDF) or ``.csv``.

    Returns
    -------
    Path
        The file written.
    """
    return atomic_write(path, dataset_writer(study.to_xarray(), path))


def dataset_writer(ds, path):
    """What :func:`~antibend.output.files.atomic_write` writes for ``ds`` at ``path``.

    netCDF is streamed into the file by the scipy engine (no copy of the file in memory); CSV
    is :func:`dataset_bytes`' text.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    path : str or Path
        The file to write (its suffix chooses the format).

    Returns
    -------
    callable or str
        ``write(fh)`` for ``.nc``, the CSV's text otherwise.
    """
    if Path(path).suffix == ".nc":
        return lambda fh: ds.to_netcdf(fh, engine="scipy")
    return dataset_bytes(ds, path)


#: The variable :func:`sweep_figure` draws by default, and the one it draws without identities.
DEFAULT_VARIABLE, FALLBACK_VARIABLE = "carbody_bending_frequency_hz", "peak_frequency_hz"


def _is_log(axis) -> bool:
    """Whether ``axis`` is a log grid: typed ``:log``, or of geometric and not linear spacing."""
    if axis.log:
        return True
    v = np.asarray(axis.values, float)
    if len(v) < 3 or np.any(v <= 0):
        return False
    ratio, step = v[1:] / v[:-1], np.diff(v)
    return bool(np.allclose(ratio, ratio[0], rtol=1e-9) and not np.allclose(step, step[0], rtol=1e-9))


def _edges(values, log: bool) -> np.ndarray:
    """Cell edges around ``values``: midpoints (geometric on a log axis), the ends extended alike."""
    v = np.log(values) if log else np.asarray(values, float)
    mid = 0.5 * (v[1:] + v[:-1])
    edges = np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])
    return np.exp(edges) if log else edges


def _label(name: str, unit: str) -> str:
    """``name [unit]``, or the name alone for a dimensionless quantity."""
    return f"{name} [{unit}]" if unit and unit not in ("-", "1") else name


def _key_label(key: str) -> str:
    return _label(key, parameter_keys().get(key, {}).get("unit", ""))


def sweep_figure(study, variable: str | None = None, at: dict | None = None):
    """A sweep's carbody bending over its grid: a map over two axes, or a line over one.

    The axes drawn are the first two of more than one value (one: a line; none: the single
    design as a point), on log scales where the grid is geometric (``:log``); every other axis
    at its first value, or at the value of ``at`` nearest to the one given (named in the title).
    Designs without a value (no peak, an infinite undamped peak) are left blank.

    Parameters
    ----------
    study : SweepStudy
        The sweep (:func:`antibend.studies.sweep.run`).
    variable : str, optional
        A variable of :meth:`~antibend.studies.sweep.SweepStudy.to_xarray` over the grid keys
        alone (default ``carbody_bending_frequency_hz``, or ``peak_frequency_hz`` without the
        identities).
    at : dict of str to float, optional
        Values of the axes not drawn [units of the keys].

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ParameterError
        ``variable`` is not over the grid keys alone, or ``at`` names a key not on the grid.
    """
    from matplotlib.figure import Figure

    from antibend.output.plots import fit_texts

    ds = study.to_xarray()
    axes = study.result.axes
    keys = [a.key for a in axes]
    choices = [n for n, v in ds.data_vars.items() if set(v.dims) == set(keys)]
    if variable is None:
        variable = DEFAULT_VARIABLE if DEFAULT_VARIABLE in choices else FALLBACK_VARIABLE
    check_choice("variable", variable, choices)
    at = dict(at or {})
    for key in at:
        check_choice("at", key, keys)
    drawn = [a for a in axes if a.size > 1][:2] or [axes[0]]
    da = ds[variable]
    fixed = {}
    for a in axes:
        if a.key not in [d.key for d in drawn]:
            da = da.sel({a.key: at[a.key]}, method="nearest") if a.key in at else da.isel({a.key: 0})
            fixed[a.key] = float(da[a.key])
    label = _label(variable, str(da.attrs.get("units", "")))
    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    ax = fig.subplots()
    x = drawn[0]
    if len(drawn) == 1:
        ax.plot(x.values, da.transpose(x.key).values, marker="o", ms=3)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    else:
        y = drawn[1]
        z = np.ma.masked_invalid(da.transpose(y.key, x.key).values.astype(float))
        mesh = ax.pcolormesh(_edges(x.values, _is_log(x)), _edges(y.values, _is_log(y)), z, shading="flat")
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_ylabel(_key_label(y.key))
        if _is_log(y):
            ax.set_yscale("log")
    if _is_log(x):
        ax.set_xscale("log")
    ax.set_xlabel(_key_label(x.key))
    a = ds.attrs
    where = "; ".join(f"{k} = {v:g}" for k, v in fixed.items())
    head = f"{a.get('vehicle', '')}\n{a.get('model', '')}" + ("" if a.get("damped", "True") == "True" else ", undamped")
    fit_texts(fig, [fig.suptitle(head + (f"\nat {where}" if where else ""), fontsize=8)])
    return fig
