r"""Bending modes of a free–free uniform Euler–Bernoulli beam.

The eigenvalues :math:`\lambda_n = \alpha_n L` are the positive roots of
:math:`\cos\lambda \cosh\lambda = 1`, and the mode shapes are normalised as in
Apostol, Mazilu & Dumitriu (their Eqs. 8–9, with the sign typo of the last
bracket corrected, docs/model.md, free–free modes):

.. math::

    Y(x) = \sin ax + \sinh ax + s(\cos ax + \cosh ax), \qquad
    s = \frac{\sin aL - \sinh aL}{\cosh aL - \cos aL}, \qquad a = \lambda/L.

The hyperbolic terms are evaluated in a form that does not cancel for high modes
(``sinh + s cosh`` rewritten with decaying exponentials), so any number of modes
is accurate to rounding.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.optimize import brentq

__all__ = ["free_free_roots", "mode_shape", "modal_integrals"]


def free_free_roots(n_modes: int) -> np.ndarray:
    r"""First ``n_modes`` positive roots of :math:`\cos\lambda\cosh\lambda = 1`.

    Solved as :math:`\cos\lambda - 1/\cosh\lambda = 0`, which stays finite for
    every mode, in the bracket :math:`(n\pi, (n+1)\pi)` around :math:`(2n+1)\pi/2`.

    Parameters
    ----------
    n_modes : int
        Number of bending modes.

    Returns
    -------
    numpy.ndarray
        Roots :math:`\lambda_n` [-], ascending: 4.730041, 7.853205, 10.995608, …

    Examples
    --------
    >>> free_free_roots(2).round(6)
    array([4.730041, 7.853205])
    """

    return _roots(n_modes).copy()


@functools.lru_cache(maxsize=64)
def _roots(n_modes: int) -> np.ndarray:
    """:func:`free_free_roots`, cached (every model build asks for them), read-only."""

    def f(lam):
        return np.cos(lam) - 1 / np.cosh(lam)

    roots = np.array([brentq(f, n * np.pi, (n + 1) * np.pi, xtol=1e-14, rtol=1e-15) for n in range(1, n_modes + 1)])
    roots.flags.writeable = False
    return roots


def _coefficients(lam: float):
    """Coefficients of the stable form of the mode shape of root ``lam``."""
    e = np.exp(-lam)
    denom = 1 + e * e - 2 * np.cos(lam) * e  # 2 (cosh - cos) e^{-lam}
    s = (np.sin(lam) * 2 * e - (1 - e * e)) / denom  # (sin - sinh) / (cosh - cos)
    grow = (np.sin(lam) - np.cos(lam) + e) / denom  # (1 + s)/2 e^{lam}
    decay = (1 - s) / 2
    return s, grow, decay


def mode_shape(lam: float, length: float, x, derivative: int = 0) -> np.ndarray:
    r"""Mode shape :math:`Y` of root ``lam`` or its ``derivative``-th derivative.

    Parameters
    ----------
    lam : float
        Root :math:`\lambda_n` [-].
    length : float
        Beam length :math:`L` [m].
    x : array_like
        Positions along the beam, from its left end [m].
    derivative : int
        Order of the derivative in :math:`x` (0 to 3) [-].

    Returns
    -------
    numpy.ndarray
        :math:`d^k Y/dx^k` at ``x`` [m^-k].
    """
    x = np.asarray(x, dtype=float)
    a = lam / length
    ax = a * x
    s, grow, decay = _coefficients(lam)
    k = derivative
    # d^k/dx^k of sin, cos: shift of k quarter periods.
    trig = np.sin(ax + k * np.pi / 2) + s * np.cos(ax + k * np.pi / 2)
    hyper = grow * np.exp(ax - lam) - decay * (-1) ** k * np.exp(-ax)
    return a**k * (trig + hyper)


@functools.lru_cache(maxsize=64)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights on [-1, 1] (cached: computing them costs an eigen-solve)."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.flags.writeable = weights.flags.writeable = False
    return nodes, weights


def modal_integrals(lam: float, length: float, n_points: int | None = None) -> dict[str, float]:
    r"""Integrals of one mode shape over the beam, by Gauss–Legendre quadrature.

    Parameters
    ----------
    lam : float
        Root :math:`\lambda_n` [-].
    length : float
        Beam length [m].
    n_points : int, optional
        Quadrature points; the default resolves the mode to rounding.

    Returns
    -------
    dict
        ``"Y2"`` :math:`\int Y^2 dx` [m] (modal mass / mass per length),
        ``"Ypp2"`` :math:`\int Y''^2 dx` [1/m³] (modal stiffness / EI),
        ``"Y"`` :math:`\int Y dx` and ``"xY"`` :math:`\int (x - L/2) Y dx`
        (both zero for a free–free mode: orthogonality to the rigid modes).
    """
    return dict(zip(("Y2", "Ypp2", "Y", "xY"), _integrals(float(lam), float(length), n_points or int(60 + 4 * lam))))


@functools.lru_cache(maxsize=1024)
def _integrals(lam: float, length: float, n: int) -> tuple[float, float, float, float]:
    """:func:`modal_integrals` as a tuple, cached (a sweep rebuilds the same beams many times)."""
    nodes, weights = _gauss_legendre(n)
    x = (nodes + 1) * length / 2
    w = weights * length / 2
    y = mode_shape(lam, length, x)
    ypp = mode_shape(lam, length, x, 2)
    return float(w @ y**2), float(w @ ypp**2), float(w @ y), float(w @ ((x - length / 2) * y))
