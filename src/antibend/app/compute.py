"""What the explorer page shows, computed from a :class:`~antibend.app.design.Design` (no UI here).

Each function is one panel of the page and calls the library's own analyses:

* :func:`response_view` — ``|H|`` at the carbody centre and the bars' middle
  (:func:`antibend.analysis.frf.frequency_response`), the no-bars and spring-model curves
  for reference, and the mode table (:func:`antibend.analysis.modes.natural_modes`);
* :func:`bending_continuation` — the carbody bending frequency along the slider's key, a
  batched sweep (:func:`antibend.analysis.sweep.sweep`);
* :func:`comfort_curve` — ``a_w`` against speed at the three floor positions of the full
  vehicle (:func:`antibend.studies.comfort.comfort_study`).

At ``fidelity="fe"`` the carbody – bars models are the Craig–Bampton reductions of the
default mesh (:func:`antibend.model.reduction.reduce_system`: carbody bending within 2e-5
of the full FE model), which is what keeps a redraw under a second.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from antibend.analysis.frf import frequency_response
from antibend.analysis.modes import natural_modes
from antibend.analysis.sweep import GridAxis, sweep
from antibend.model.arrangements import ModelChoice
from antibend.model.reduction import reduce_system
from antibend.model.system import System
from antibend.ride.comfort import get_weighting
from antibend.ride.track import get_track
from antibend.studies.comfort import comfort_study

from .design import Design, slider_values

__all__ = [
    "FREQUENCIES_HZ",
    "SPEEDS_KMH",
    "Continuation",
    "ResponseView",
    "bending_continuation",
    "comfort_curve",
    "model_choice",
    "response_view",
    "view_system",
]

#: Frequencies of the FRF plot [Hz]: the article's band, 0.1–100 Hz, log-spaced.
FREQUENCIES_HZ = np.geomspace(0.1, 100.0, 800)
#: Speeds of the comfort curve [km/h].
SPEEDS_KMH = tuple(range(80, 201, 10))
#: Bending modes per beam at ``fidelity="modal"`` (the CLI's ``--modes`` default).
MODAL_MODES = 6


def model_choice(fidelity: str) -> ModelChoice:
    """The beam model of a fidelity, with the command line's defaults."""
    return ModelChoice(fidelity, MODAL_MODES if fidelity == "modal" else 1, None)


def view_system(design: Design, bars: str | None = None) -> System:
    """The carbody – bars system the page draws: reduced (Craig–Bampton) at ``fe``."""
    system = model_choice(design.fidelity).build(design.vehicle, bars or design.bars)
    return reduce_system(system) if design.fidelity == "fe" else system


@dataclass(frozen=True)
class ResponseView:
    """The FRF plot and the mode table of one design.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Frequencies [Hz].
    curves : dict
        Curve name → ``|H|`` [m/m]: ``"carbody centre"`` and ``"bars middle"`` of the
        design's bars variant, ``"carbody centre, no bars"`` and ``"carbody centre, spring
        model"`` for reference.
    modes : pandas.DataFrame
        The mode table (``Modes.to_pandas()``, with each body's share of the kinetic energy).
    bending_hz : float
        Undamped frequency of the lowest mode labelled ``carbody bending`` [Hz] (NaN if none).
    label : str
        Vehicle, bars and model.
    elapsed_s : float
        Wall time of the computation [s].
    """

    frequency_hz: np.ndarray
    curves: dict
    modes: object
    bending_hz: float
    label: str
    elapsed_s: float = 0.0


def _mode_table(modes):
    df = modes.to_pandas()
    for body in sorted({b for fr in modes.kinetic_energy_fraction for b in fr}):
        column = f"{body} energy share"
        if column not in df.columns:
            df[column] = [fr.get(body, 0.0) for fr in modes.kinetic_energy_fraction]
    return df


def response_view(design: Design) -> ResponseView:
    """FRFs and modes of ``design`` (see :class:`ResponseView`)."""
    start = time.perf_counter()
    system = view_system(design)
    modes = natural_modes(system)
    try:
        bending = float(modes.natural_frequency_hz[modes.find("carbody bending")])
    except KeyError:
        bending = float("nan")
    points = ["carbody centre"] + (["bars middle"] if design.bars == "beam" else [])
    frf = frequency_response(system, FREQUENCIES_HZ, points, design.excitation)
    curves = {p: np.abs(frf[p]) for p in points}
    for bars, name in (("none", "no bars"), ("spring", "spring model")):
        if bars != design.bars:
            ref = frequency_response(view_system(design, bars), FREQUENCIES_HZ, ["carbody centre"], design.excitation)
            curves[f"carbody centre, {name}"] = np.abs(ref["carbody centre"])
    return ResponseView(
        FREQUENCIES_HZ,
        curves,
        _mode_table(modes),
        bending,
        f"{design.label()}, {design.excitation} excitation",
        time.perf_counter() - start,
    )


@dataclass(frozen=True)
class Continuation:
    """The carbody bending frequency along the slider's key.

    Attributes
    ----------
    key : str
        The parameter key.
    values : numpy.ndarray
        Its values [SI unit of the key] (may end with ``inf`` for ``K``).
    bending_hz : numpy.ndarray
        Undamped frequency of the mode labelled ``carbody bending`` at each value [Hz]
        (NaN where no mode carries the label).
    label : str
        Vehicle, bars and model.
    """

    key: str
    values: np.ndarray
    bending_hz: np.ndarray
    label: str = ""


def bending_continuation(design: Design, values=None) -> Continuation:
    """The carbody bending frequency of ``design`` along ``design.slider``, by one batched sweep.

    Parameters
    ----------
    design : Design
        The design; every key but the slider's keeps its value.
    values : array_like, optional
        Values of the slider's key (default :func:`~antibend.app.design.slider_values`).
    """
    values = slider_values(design.vehicle, design.slider) if values is None else np.asarray(values, float)
    result = sweep(
        design.vehicle, [GridAxis(design.slider, values)], design.bars, model_choice(design.fidelity), workers=1
    )
    labels = result.label_of(np.s_[:])
    is_bending = labels == "carbody bending"
    first = np.argmax(is_bending, axis=1)
    bending = np.where(is_bending.any(axis=1), result.natural_frequency_hz[np.arange(len(values)), first], np.nan)
    return Continuation(design.slider, values, bending, design.label())


def comfort_curve(design: Design, speeds_kmh=SPEEDS_KMH):
    """``a_w`` [m/s²] against speed at the carbody centre and above each bogie, full vehicle.

    Returns
    -------
    pandas.DataFrame
        Columns ``speed_kmh``, ``position`` (``centre``, ``front``, ``rear``), ``weighted_rms``.
    dict
        The study's settings (track, weighting, model, …).
    """
    import pandas as pd

    study = comfort_study(
        design.vehicle,
        model_choice(design.fidelity),
        get_track(design.track),
        list(speeds_kmh),
        (design.bars,),
        get_weighting(design.weighting),
    )
    df = pd.DataFrame(study.rows)[["speed_kmh", "position", "weighted_rms"]]
    return df, study.settings
