r"""Scattered designs through the batched engine: optimiser generations and random samples.

A grid (:mod:`~antibend.analysis.sweep.plan`) evaluates every combination of its
axes' values; an optimiser's generation or a Monte Carlo sample is a set of
*scattered* designs, each with its own value of every varied key.  The same
method applies (:meth:`antibend.model.system.System.terms`: a design's matrices
are sums of parts):

* a *scaling* key multiplies each part by a factor that depends on its value
  only.  :func:`~antibend.analysis.sweep.factors.fit_factor_model` records that
  dependence once per key, as a rational function of its value fitted to a few
  builds across the key's bounds and checked at others, each value to a relative
  1e-10 of itself (:mod:`~antibend.analysis.sweep.factors`).  The factors of every
  design are then a vectorised evaluation of those rationals, multiplied across
  keys — no model is built per design;
* a *shape* key (a length, a position: new rows in the matrices) is built once
  per distinct combination of the designs' shape values.  An optimiser can
  work on a lattice of those keys so that designs share builds.

:func:`design_parts` gives, for scattered designs, the parts of each shape
group and every design's part coefficients, and checks the product rule
against the builder on sample designs, as the grid plan does.
:func:`evaluate_designs` gives the modes, labels and carbody bending peak of
every design through the grid engine's chunks (:func:`~antibend.analysis.sweep.run.run_sweep`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from antibend.analysis.identity import QUANTITIES, Identities
from antibend.analysis.sweep.factors import FIT_RTOL, FactorModel, fit_factor_model, part_matrices  # noqa: F401 (re-exported)
from antibend.analysis.sweep.plan import KINDS, plan_scattered, system_builder
from antibend.analysis.sweep.run import run_sweep
from antibend.analysis.sweep.store import ArrayStore
from antibend.model.arrangements import ModelChoice
from antibend.parameters import ParameterError, Vehicle, parameter_keys, unknown_key

__all__ = [
    "DesignParts",
    "DesignResult",
    "FactorModel",
    "design_parts",
    "evaluate_designs",
    "fit_factor_model",
]


@dataclass(frozen=True)
class DesignParts:
    """Parts and per-design coefficients of a set of scattered designs.

    Attributes
    ----------
    keys : tuple of str
        Varied keys.
    values : dict of str to numpy.ndarray
        The designs (n,) per key [unit of the key].
    scaling_keys, shape_keys : tuple of str
        Keys that scale parts (factor models) and keys built once per distinct value.
    factor_models : tuple of FactorModel
        One per scaling key.
    group : numpy.ndarray
        Shape group of each design (n,).
    systems : tuple of System
        One built system per shape group (scaling keys at the base design's values).
    parts : numpy.ndarray
        Part matrices per group (n_groups, n_parts, N, N), free coordinates then inputs.
    kinds : numpy.ndarray
        Index into ``("mass", "damping", "stiffness")`` of each part.
    coefficients : numpy.ndarray
        Factor of every part for every design (n, n_parts): the design's matrices are
        ``sum_j coefficients[i, j] * parts[group[i], j]``.
    n_dof : int
        Free coordinates.
    """

    keys: tuple[str, ...]
    values: dict
    scaling_keys: tuple[str, ...]
    shape_keys: tuple[str, ...]
    factor_models: tuple[FactorModel, ...]
    group: np.ndarray
    systems: tuple
    parts: np.ndarray
    kinds: np.ndarray
    coefficients: np.ndarray
    n_dof: int

    @property
    def n_designs(self) -> int:
        return len(self.group)

    def matrices(self, rows) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Full ``(M, C, K)`` (len(rows), N, N) of designs ``rows`` (all of one shape group).

        Parameters
        ----------
        rows : array_like of int
            Indices of the designs, all in one shape group (see ``group``).

        Returns
        -------
        m, c, k : numpy.ndarray
            Mass, damping and stiffness matrices (len(rows), N, N) [kg, N s/m, N/m], over
            the free coordinates then the inputs (as ``parts``).

        Raises
        ------
        ValueError
            If ``rows`` span more than one shape group.
        """
        rows = np.asarray(rows)
        g = int(self.group[rows[0]])
        if np.any(self.group[rows] != g):
            raise ValueError("rows must belong to one shape group")
        n = self.parts.shape[-1]
        flat = self.parts[g].reshape(len(self.kinds), n * n)
        coef = self.coefficients[rows]
        return tuple((coef[:, self.kinds == k] @ flat[self.kinds == k]).reshape(-1, n, n) for k in range(3))


def check_design_values(values: dict, option: str = "values") -> tuple[tuple[str, ...], dict, int]:
    """Validated keys, float arrays and design count of ``values`` (``{key: array}``)."""
    keys = parameter_keys()
    if not values:
        raise ParameterError(option, "(none)", "give at least one parameter key with its values")
    arrays, n = {}, None
    for key, v in values.items():
        if key not in keys:
            raise unknown_key(key, keys, option)
        a = np.atleast_1d(np.asarray(v, dtype=float))
        if a.ndim != 1 or (n is not None and len(a) != n):
            raise ParameterError(option, key, "every key needs a 1-D array of the same length (one value per design)")
        if not np.all(np.isfinite(a)):
            raise ParameterError(option, key, "values must be finite")
        n = len(a)
        arrays[key] = a
    return tuple(arrays), arrays, int(n)


def design_parts(
    build,
    values: dict,
    *,
    bounds: dict | None = None,
    shape_keys=None,
    factor_models: dict | None = None,
    n_checks: int = 3,
) -> DesignParts:
    """Parts of each shape group and part coefficients of every design (see the module docstring).

    Parameters
    ----------
    build : callable
        ``build(values: dict) -> System`` (base design updated with ``values``).
    values : dict of str to array_like
        One value per design for each varied key [units of the keys].
    bounds : dict of str to (float, float), optional
        Interval of each key for the factor fits (default: the designs' range).  Give
        the problem's bounds so that one fit serves every generation.
    shape_keys : iterable of str, optional
        Keys known to change the parts' shape (skips their fit).
    factor_models : dict of str to FactorModel, optional
        Fits from an earlier call (reused when their bounds cover the values).
    n_checks : int
        Sample designs on which the product rule is checked against the builder.

    Returns
    -------
    DesignParts
        The keys split into scaling and shape keys, one system and set of parts per shape
        group, and every design's part coefficients.

    Raises
    ------
    ParameterError
        Invalid ``values``, shape keys that change the model's size, or scaling keys whose
        product of per-key factors does not reproduce the builder.
    """
    keys, arrays, n = check_design_values(values)
    bounds = dict(bounds or {})
    known_shape = set(shape_keys or ())
    models = dict(factor_models or {})
    scaling, shape = [], []
    for key in keys:
        a = arrays[key]
        lo, hi = bounds.get(key, (float(a.min()), float(a.max())))
        model = models.get(key)
        usable = model is not None and model.bounds[0] <= a.min() and a.max() <= model.bounds[1]
        if not usable and key not in known_shape and hi > lo:
            model = fit_factor_model(build, key, (lo, hi))
        if key in known_shape or not usable and (hi <= lo or model is None):
            shape.append(key)
        else:
            scaling.append(key)
            models[key] = model
    if shape:
        combos, group = np.unique(np.column_stack([arrays[k] for k in shape]), axis=0, return_inverse=True)
        group = group.ravel()
    else:
        combos, group = np.zeros((1, 0)), np.zeros(n, int)
    systems, parts = [], []
    sig0 = None
    for combo in combos:
        s = build({k: float(v) for k, v in zip(shape, combo)})
        sig, p = part_matrices(s)
        if sig0 is None:
            sig0 = sig
        elif sig[0] != sig0[0] or sig[2:] != sig0[2:]:
            raise ParameterError("values", ", ".join(shape), "changes the model's size")
        systems.append(s)
        parts.append(p)
    kinds = np.array([KINDS.index(k) for k in sig0[0]])
    coef = np.ones((n, len(kinds)))
    for key in scaling:
        coef *= models[key](arrays[key])
    result = DesignParts(
        keys=keys,
        values=arrays,
        scaling_keys=tuple(scaling),
        shape_keys=tuple(shape),
        factor_models=tuple(models[k] for k in scaling),
        group=group,
        systems=tuple(systems),
        parts=np.stack(parts),
        kinds=kinds,
        coefficients=coef,
        n_dof=sig0[2],
    )
    _check_designs(result, build, n_checks)
    return result


def _check_designs(dp: DesignParts, build, n_checks: int) -> None:
    """The product rule on the first, last and random designs, against the builder."""
    rng = np.random.default_rng(54321)
    picks = {0, dp.n_designs - 1} | set(rng.integers(dp.n_designs, size=max(0, n_checks - 2)).tolist())
    for i in sorted(picks):
        sig, actual = part_matrices(build({k: float(dp.values[k][i]) for k in dp.keys}))
        m = dp.matrices([i])
        for k in range(3):
            want = actual[np.array([KINDS.index(s) for s in sig[0]]) == k].sum(axis=0)
            got = m[k][0]
            if np.abs(got - want).max() > 1e-9 * max(np.abs(want).max(), 1e-300):
                raise ParameterError(
                    "values",
                    ", ".join(dp.scaling_keys),
                    "these keys do not combine as products of per-key factors; vary them one at a time",
                )


@dataclass(frozen=True)
class DesignResult:
    """Modes and carbody bending peak of scattered designs (one row per design).

    Attributes
    ----------
    values : dict of str to numpy.ndarray
        The designs (n,) per key.
    natural_frequency_hz, damped_frequency_hz, damping_ratio : numpy.ndarray
        (n, n_modes), modes ascending in undamped frequency [Hz, Hz, -].
    mode_label : numpy.ndarray
        Index into ``labels`` (n, n_modes).
    labels : tuple of str
        Mode labels.
    peak_frequency_hz, peak_magnitude : numpy.ndarray
        Carbody-centre bending peak (n,) [Hz, m/m], as :class:`~antibend.analysis.sweep.run.SweepResult`.
    attrs : dict
        Description of the model.
    identity : Identities or None
        The carbody bending, the bars' bounce and the bars' flexure of every design (n,)
        (:mod:`antibend.analysis.identity`).
    """

    values: dict
    natural_frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    mode_label: np.ndarray
    labels: tuple[str, ...]
    peak_frequency_hz: np.ndarray
    peak_magnitude: np.ndarray
    attrs: dict = field(default_factory=dict)
    identity: Identities | None = None

    def frequency_of(self, label: str, which: str = "natural") -> np.ndarray:
        """Frequency [Hz] per design of the mode a quantity names, or of the lowest mode labelled ``label``.

        A quantity of :data:`antibend.analysis.identity.QUANTITIES` (``"carbody bending"``,
        ``"bars bounce"``, ``"bars flexure"``) names the mode holding the largest share of its
        character (:attr:`identity`, the rule of every command); any other label is looked up
        among the modes' labels.  NaN where absent (or, for a damped frequency, where the
        identified mode lies above the modes reported).

        Parameters
        ----------
        label : str
            A quantity or a mode label (one of ``labels``).
        which : str
            ``"natural"`` for the natural frequency; any other value gives the damped one.

        Returns
        -------
        numpy.ndarray
            (n,) [Hz].
        """
        freq = self.natural_frequency_hz if which == "natural" else self.damped_frequency_hz
        if label in QUANTITIES and self.identity is not None:
            ident = self.identity[label]
            if which == "natural":
                return np.asarray(ident.frequency_hz, float)
            mode = np.asarray(ident.mode)
            inside = (mode >= 0) & (mode < freq.shape[1])
            return np.where(inside, freq[np.arange(len(freq)), np.clip(mode, 0, freq.shape[1] - 1)], np.nan)
        members = [i for i, lab in enumerate(self.labels) if lab == label]
        if not members:
            return np.full(len(freq), np.nan)
        hit = np.isin(self.mode_label, members)
        first = hit.argmax(axis=1)
        return np.where(hit.any(axis=1), freq[np.arange(len(freq)), first], np.nan)

    def to_pandas(self):
        """One row per design: the keys, the lowest mode of each label, the peak, then the identities.

        Returns
        -------
        pandas.DataFrame
            The identities' columns are ``identity <quantity>_hz``, ``_share``, ``_status``,
            ``_other_hz`` and ``_other_share`` (:meth:`Identities.to_pandas`).
        """
        import pandas as pd

        frame = pd.DataFrame({k: v for k, v in self.values.items()})
        for lab in self.labels:
            frame[f"{lab.replace(' ', '_')}_hz"] = self.frequency_of(lab)
        frame["peak_frequency_hz"] = self.peak_frequency_hz
        frame["peak_magnitude"] = self.peak_magnitude
        if self.identity is not None:
            ident = self.identity.to_pandas()
            ident.columns = [f"identity {c}" for c in ident.columns]
            frame = pd.concat([frame, ident], axis=1)
        return frame


def evaluate_designs(
    vehicle: Vehicle,
    values: dict,
    bars: str = "beam",
    model: ModelChoice | None = None,
    *,
    damped: bool = True,
    n_modes: int | None = None,
    bounds: dict | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    parts: DesignParts | None = None,
) -> DesignResult:
    """Modes, labels and the carbody bending peak of scattered designs, batched.

    Parameters
    ----------
    vehicle : Vehicle
        Base design (every key not in ``values``).
    values : dict of str to array_like
        One value per design for each varied key [units of the keys].
    bars : str
        Bars variant.
    model : ModelChoice, optional
        Beam model (default ``ModelChoice()``; ``fe``: the reduced-order model of
        :mod:`antibend.model.reduction`, with the base design's mode counts).
    damped : bool
        Keep damping.
    n_modes : int, optional
        Lowest modes to report (default as :func:`~antibend.analysis.sweep.plan.plan_sweep`).
    bounds : dict, optional
        Interval of each key for the factor fits (see :func:`design_parts`).
    scheduler, workers
        As :func:`~antibend.analysis.sweep.run.run_sweep`.
    parts : DesignParts, optional
        Precomputed :func:`design_parts` of these designs with the carbody–bars builder.

    Returns
    -------
    DesignResult

    Examples
    --------
    >>> import numpy as np
    >>> from antibend.parameters import reference_vehicle
    >>> r = evaluate_designs(reference_vehicle(), {"fastening.vertical_stiffness": np.array([1e6, 1e9])})
    >>> r.frequency_of("carbody bending").shape
    (2,)
    """
    model = ModelChoice() if model is None else model
    build = system_builder(vehicle, bars, model, damped)
    if parts is None:
        parts = design_parts(build, values, bounds=bounds)
    n = parts.n_designs
    out, stacks = ArrayStore((n,)), ArrayStore((n,))
    labels: list[str] = []
    for g, system in enumerate(parts.systems):
        rows = np.flatnonzero(parts.group == g)
        plan = plan_scattered(system, parts.coefficients[rows], n_modes=n_modes, fidelity=model.fidelity, damped=damped)
        res = run_sweep(plan, scheduler=scheduler, workers=workers)
        local = np.asarray(res.labels, dtype=object)
        for lab in res.labels:
            if lab not in labels:
                labels.append(lab)
        remap = np.array([labels.index(lab) for lab in local], dtype=np.int16)
        names = ("natural_frequency_hz", "damped_frequency_hz", "damping_ratio", "peak_frequency_hz", "peak_magnitude")
        out.put(rows, {name: getattr(res, name) for name in names} | {"mode_label": remap[res.mode_label]})
        stacks.put(rows, res.identity.stack())
    attrs = {"vehicle": vehicle.name, "bars": bars, "model": model.description, "damped": str(damped)}
    return DesignResult(
        values=dict(parts.values),
        labels=tuple(labels),
        attrs=attrs,
        identity=Identities.unstack(stacks, attrs),
        **out,
    )


def lattice(values, low: float, high: float, step: float) -> np.ndarray:
    """``values`` rounded to the lattice ``low + k step`` within ``[low, high]``."""
    if not (step > 0 and math.isfinite(step)):
        raise ParameterError("step", step, "must be a positive number")
    k = np.round((np.asarray(values, float) - low) / step)
    return np.clip(low + k * step, low, high)
