r"""Parts and their factors: how one parameter scales the parts of a design's matrices.

A design's matrices are sums of parts (:meth:`antibend.model.system.System.terms`).  A
*scaling* key multiplies each part by a factor that depends on its value only;
:func:`part_ratios` reads those factors off two builds of the model, and
:func:`fit_factor_model` records the dependence once per key: it builds the model at a
few values, fits each part's factor with the lowest-degree rational function
:math:`P(x)/Q(x)` (:math:`x = v/v_\mathrm{ref}`, numerator degree ≤ 4, denominator ≤ 2,
:math:`Q` without a root on the interval) and keeps it only if it reproduces the builder at
further check values, each to a relative ``rtol`` of its own value (of one thousandth of the
factor's largest value where the factor comes near zero).  ``k_z`` is linear, a bar's
``A``, ``I`` are powers of the diameter, ``k_e = (EA/l) K/(K + 2)`` is rational in ``K``.
A grid axis (:func:`axis_factors`) is fitted on its own values, a dozen builds instead of one
per value; scattered designs (:mod:`~antibend.analysis.sweep.designs`) on their bounds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "FIT_RTOL",
    "GRID_FIT_RTOL",
    "FactorModel",
    "axis_factors",
    "fit_factor_model",
    "part_matrices",
    "part_ratios",
]

#: Relative tolerance of the proportionality check of :func:`part_ratios`.
RATIO_RTOL = 1e-11
#: Candidate (numerator, denominator) degrees of a part's factor, simplest first.
_DEGREES = ((0, 0), (1, 0), (2, 0), (1, 1), (3, 0), (4, 0), (2, 1), (2, 2), (4, 1), (4, 2))
#: Relative tolerance of the factor fits of scattered designs, at each fitted and checked value.
FIT_RTOL = 1e-10
#: Relative tolerance of a grid axis's factor fit at each value: a thousand times the rounding
#: of a factor read off two builds (:func:`part_ratios`, a few ulps), which the weighted fits of
#: the linear and rational factors meet; a fit that misses it falls back to building every value.
GRID_FIT_RTOL = 1e-12
#: Below this fraction of a factor's largest value (a factor through zero), a fit's tolerance is
#: relative to that fraction.
_FLOOR = 1e-9
#: Grid axes of at most this many values are built at every value.
_BUILT_AXIS = 24


def part_matrices(system) -> tuple[tuple, np.ndarray]:
    """Signature ``(kinds, sources, n_dof, n_inputs)`` and stacked part matrices of ``system``.

    Parameters
    ----------
    system : System
        The system whose ``terms()`` are stacked.

    Returns
    -------
    signature : tuple
        ``(kinds, sources, n_dof, n_inputs)``: each part's kind (``"mass"``,
        ``"damping"`` or ``"stiffness"``) and body or connector name, and the numbers of
        free and prescribed coordinates.
    parts : numpy.ndarray
        The part matrices (n_parts, N, N), ``N = n_dof + n_inputs``.
    """
    terms = system.terms()
    sig = (tuple(t[0] for t in terms), tuple(t[1] for t in terms), system.n_dof, system.n_inputs)
    return sig, np.stack([t[2] for t in terms])


def part_ratios(base: np.ndarray, other: np.ndarray) -> np.ndarray | None:
    """Per-part factor ``other_j = rho_j base_j``; None if some part is not a multiple of its base.

    Parameters
    ----------
    base, other : numpy.ndarray
        Stacked part matrices (n_parts, N, N) of two systems of the same signature.

    Returns
    -------
    numpy.ndarray or None
        The factors ``rho`` (n_parts,) [-] (0 for a zero base part), or None if some
        ``other_j`` differs from ``rho_j base_j`` by more than a relative 1e-11.
    """
    b = base.reshape(len(base), -1)
    o = other.reshape(len(other), -1)
    nb = np.einsum("ij,ij->i", b, b)
    rho = np.where(nb > 0, np.einsum("ij,ij->i", o, b) / np.where(nb > 0, nb, 1.0), 0.0)
    resid = np.abs(o - rho[:, None] * b).max(axis=1)
    scale = np.maximum(np.abs(o).max(axis=1), np.abs(b).max(axis=1))
    if np.any(resid > RATIO_RTOL * scale):
        return None
    return rho


@dataclass(frozen=True)
class FactorModel:
    """Per-part factor of one scaling key as a rational function of its value.

    Attributes
    ----------
    key : str
        Parameter key.
    reference : float
        ``v_ref`` of ``x = v / v_ref`` [unit of the key].
    numerator, denominator : numpy.ndarray
        Polynomial coefficients in ascending powers of ``x``, (n_parts, 5) and (n_parts, 3);
        ``denominator[:, 0] == 1``.
    bounds : tuple of float
        The interval over which the fit was checked [unit of the key].
    """

    key: str
    reference: float
    numerator: np.ndarray
    denominator: np.ndarray
    bounds: tuple[float, float]

    def __call__(self, values) -> np.ndarray:
        """Factors (n_values, n_parts) at ``values``."""
        x = np.asarray(values, dtype=float) / self.reference
        p = np.power.outer(x, np.arange(self.numerator.shape[1])) @ self.numerator.T
        q = np.power.outer(x, np.arange(self.denominator.shape[1])) @ self.denominator.T
        return p / q


def _fit_part(x, rho, x_check, rho_check, rtol: float = FIT_RTOL):
    """Lowest-degree rational ``P/Q`` through ``(x, rho)`` that also meets the check points, or None.

    Each value is met to ``rtol`` of itself (of ``_FLOOR`` times the largest where smaller), and
    ``Q`` has no root between the smallest and the largest ``x``.
    """
    x_all, rho_all = np.concatenate([x, x_check]), np.concatenate([rho, rho_check])
    scale = np.abs(rho_all).max()
    if scale == 0:
        return np.zeros(5), np.array([1.0, 0, 0])
    tol = rtol * np.maximum(np.abs(rho_all), _FLOOR * scale)
    # Rows weighted by their own value: the fit is relative at the low end of a long (log) axis too.
    weight = 1.0 / np.maximum(np.abs(rho), _FLOOR * scale)
    lo, hi = x_all.min(), x_all.max()
    for p, q in _DEGREES:
        if p + q + 1 > len(x):
            break
        a = np.column_stack([x**k for k in range(p + 1)] + [-rho * x**k for k in range(1, q + 1)])
        try:
            coef, *_ = np.linalg.lstsq(a * weight[:, None], rho * weight, rcond=None)
        except np.linalg.LinAlgError:  # e.g. factors that overflow: no fit
            return None
        num = np.zeros(5)
        num[: p + 1] = coef[: p + 1]
        den = np.zeros(3)
        den[0] = 1.0
        den[1 : q + 1] = coef[p + 1 :]
        if q:
            roots = np.roots(den[: q + 1][::-1])
            real = roots[np.abs(roots.imag) <= 1e-12 * np.maximum(np.abs(roots.real), 1.0)].real
            if np.any((real >= lo) & (real <= hi)):
                continue
        value = np.polyval(num[::-1], x_all) / np.polyval(den[::-1], x_all)
        if np.all(np.abs(value - rho_all) <= tol):
            return num, den
    return None


def _fit(key, ref, values, rhos, n_fit, bounds, rtol) -> FactorModel | None:
    """The :class:`FactorModel` through the first ``n_fit`` of ``(values, rhos)``, checked on the rest."""
    x = np.asarray(values, dtype=float) / ref
    num, den = np.zeros((rhos.shape[1], 5)), np.zeros((rhos.shape[1], 3))
    for j in range(rhos.shape[1]):
        fit = _fit_part(x[:n_fit], rhos[:n_fit, j], x[n_fit:], rhos[n_fit:, j], rtol)
        if fit is None:
            return None
        num[j], den[j] = fit
    return FactorModel(key, ref, num, den, bounds)


def _ratios(build, key, values, sig0, base):
    """Part factors (n_values, n_parts) of ``key`` at ``values``; None where a value changes the parts' shape."""
    rhos = []
    for v in values:
        sig, parts = part_matrices(build({key: float(v)}))
        rho = part_ratios(base, parts) if sig == sig0 else None
        if rho is None:
            return None
        rhos.append(rho)
    return np.array(rhos)


def fit_factor_model(build, key: str, bounds: tuple[float, float], n_samples: int = 9, n_checks: int = 3):
    """The :class:`FactorModel` of ``key`` over ``bounds``, or None if the key changes the parts' shape.

    Parameters
    ----------
    build : callable
        ``build(values: dict) -> System`` (the base design updated with ``values``).
    key : str
        Parameter key.
    bounds : (float, float)
        Values the factors will be evaluated at lie in ``[low, high]`` [unit of the key].
    n_samples, n_checks : int
        Chebyshev nodes fitted, and further random values checked.

    Returns
    -------
    FactorModel or None
        The fit of every part's factor (each value met to :data:`FIT_RTOL` of itself); None if
        a value of the key changes the parts' shape or a part's factor has no rational fit of
        the allowed degrees.
    """
    lo, hi = map(float, bounds)
    sig0, base = part_matrices(build({}))
    ref = 0.5 * (abs(lo) + abs(hi)) or 1.0
    k = np.arange(n_samples)
    nodes = 0.5 * (lo + hi) + 0.5 * (hi - lo) * np.cos(np.pi * (2 * k + 1) / (2 * n_samples))
    checks = np.random.default_rng(2024).uniform(lo, hi, n_checks)
    values = np.concatenate([nodes, checks])
    rhos = _ratios(build, key, values, sig0, base)
    return None if rhos is None else _fit(key, ref, values, rhos, n_samples, (lo, hi), FIT_RTOL)


def axis_factors(build, key: str, values, sig0: tuple, base: np.ndarray) -> np.ndarray | None:
    """Part factors of a grid axis at each of its ``values``, or None if the key changes the parts' shape.

    An axis of more than 24 finite values is built at 9 of them (spread over their ranks, both
    ends included) and checked at 6 others; the factors are a :class:`FactorModel`'s if it meets
    :data:`GRID_FIT_RTOL` at all 15, else the other values are built too.

    Parameters
    ----------
    build : callable
        ``build(values: dict) -> System``.
    key : str
        Parameter key.
    values : numpy.ndarray
        The axis's values [unit of the key].
    sig0 : tuple
        Signature of the base design (:func:`part_matrices`).
    base : numpy.ndarray
        The base design's part matrices (n_parts, N, N).

    Returns
    -------
    numpy.ndarray or None
        The factors (n_values, n_parts) [-], or None if a value changes the parts' shape.
    """
    values = np.asarray(values, dtype=float)
    n = len(values)
    if n <= _BUILT_AXIS or not np.all(np.isfinite(values)):  # (a rational is not evaluated at inf)
        return _ratios(build, key, values, sig0, base)
    # Chebyshev-spread ranks of the values (both ends), then checks between them.
    rank = np.argsort(values, kind="stable")
    fit_at = np.unique(np.round((n - 1) * 0.5 * (1 - np.cos(np.pi * np.arange(9) / 8))).astype(int))
    rest = np.setdiff1d(np.arange(n), fit_at)
    check_at = rest[np.linspace(0, len(rest) - 1, 6).round().astype(int)]
    fit_idx, check_idx = rank[fit_at], rank[check_at]
    picked = np.concatenate([fit_idx, check_idx])
    rhos = _ratios(build, key, values[picked], sig0, base)
    if rhos is None:
        return None
    ref = float(np.abs(values).max()) or 1.0
    model = _fit(
        key, ref, values[picked], rhos, len(fit_idx), (float(values.min()), float(values.max())), GRID_FIT_RTOL
    )
    if model is not None:
        return model(values)
    # No fit: the values not built yet are built too.
    rest_idx = np.setdiff1d(np.arange(n), picked)
    more = _ratios(build, key, values[rest_idx], sig0, base)
    if more is None:
        return None
    out = np.empty((n, rhos.shape[1]))
    out[picked], out[rest_idx] = rhos, more
    return out
