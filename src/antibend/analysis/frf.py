r"""Frequency responses of an assembled :class:`~antibend.model.System`.

:func:`frequency_response` gives displacement or acceleration FRFs at points, by
modal superposition of the state-space eigen-decomposition
(:mod:`antibend.analysis.modal`) or by a direct (batched, chunked) solve of
:math:`(K + i\omega C - \omega^2 M) Q = F(\omega)`.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence

import numpy as np
import scipy.linalg

from antibend.analysis.modal import modal_transfer
from antibend.analysis.results import FrequencyResponse

from ..model.bodies import Point
from ..model.system import System
from ..parameters import ParameterError, check_array, check_choice, check_memory

__all__ = ["FRF_METHODS", "MAX_FREQUENCY_HZ", "QUANTITIES", "excitation_vector", "frequency_response"]

#: Highest frequency an FRF may be asked for [Hz]: far above every mode of the models
#: (the bars' highest modes of the reference vehicle are at a few kHz), and low enough
#: that omega^2 M stays many orders of magnitude inside double precision.
MAX_FREQUENCY_HZ = 1e5
#: Output quantities of :func:`frequency_response`.
QUANTITIES = ("displacement", "acceleration")

#: Complex entries per chunk of the batched solve (bounds memory to ~ 16 × this bytes).
_CHUNK_ENTRIES = 4_000_000


def excitation_vector(system: System, excitation) -> tuple[np.ndarray, str]:
    """Input amplitudes ``u`` for ``excitation`` and a description.

    ``"symmetric"`` is ``z_b1 = z_b2``, ``"antisymmetric"`` ``z_b1 = -z_b2`` (two
    inputs); otherwise a sequence of one complex amplitude per input.
    """
    if isinstance(excitation, str):
        if system.n_inputs != 2 and excitation in ("symmetric", "antisymmetric"):
            raise ParameterError("excitation", excitation, f"needs two inputs, the system has {system.n_inputs}")
        if excitation == "symmetric":
            return np.array([1.0, 1.0]), "symmetric (z_b1 = z_b2)"
        if excitation == "antisymmetric":
            return np.array([1.0, -1.0]), "antisymmetric (z_b1 = -z_b2)"
        raise ParameterError("excitation", excitation, "must be symmetric, antisymmetric or one amplitude per input")
    try:
        u = np.asarray(excitation, dtype=complex).ravel()
    except (TypeError, ValueError):
        raise ParameterError("excitation", excitation, "must be symmetric, antisymmetric or numbers") from None
    if u.shape != (system.n_inputs,):
        raise ParameterError("excitation", excitation, f"must have {system.n_inputs} amplitudes")
    if not np.all(np.isfinite(u)) or not np.any(u):
        raise ParameterError("excitation", excitation, "amplitudes must be finite and not all zero")
    return u, "inputs " + ", ".join(f"{a:g}" for a in u)


def _resolve_points(system: System, points) -> tuple[list[Point], list[str]]:
    named = system.metadata.get("points", {})
    out, names = [], []
    for p in points:
        if isinstance(p, str):
            if p not in named:
                close = difflib.get_close_matches(p, list(named), n=1, cutoff=0.5)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise ParameterError("points", p, f"must be one of {', '.join(named)} or a Point{hint}")
            out.append(named[p])
            names.append(p)
        elif isinstance(p, Point):
            out.append(p)
            names.append(f"{p.body.name} x={p.x:g}")
        else:
            raise ParameterError("points", p, f"must be names ({', '.join(named)}) or Points")
    return out, names


def _transfer(system: System, omega: np.ndarray, rows: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Displacement transfer ``rows · Q(ω)`` per unit ``u``, shape (n_freq, n_rows)."""
    m, c, k = system.mass, system.damping, system.stiffness
    ks, cs = system.input_stiffness @ u, system.input_damping @ u
    n = system.n_dof
    out = np.empty((len(omega), rows.shape[0]), dtype=complex)
    chunk = max(1, _CHUNK_ENTRIES // (n * n))
    for start in range(0, len(omega), chunk):
        w = omega[start : start + chunk, None, None]
        a = k[None] + 1j * w * c[None] - w**2 * m[None]
        f = ks[None, :, None] + 1j * w * cs[None, :, None]
        q = np.linalg.solve(a, f)[..., 0]
        out[start : start + chunk] = q @ rows.T
    return out


#: Methods of :func:`frequency_response`.
FRF_METHODS = ("auto", "modal", "direct")
#: Below this many frequencies ``"auto"`` solves directly: cheaper than an eigen-decomposition,
#: and exact to rounding however stiff the connections (the modal sum loses ~eps·ω_max²/ω_min²).
_MODAL_MIN_FREQUENCIES = 64


def _transfer_by(system: System, omega: np.ndarray, rows: np.ndarray, u: np.ndarray, method: str) -> np.ndarray:
    """``_transfer`` by ``method``; ``"auto"``: modal for many frequencies with well-conditioned eigenvectors."""
    if method not in FRF_METHODS:
        raise ParameterError("method", method, f"must be one of {', '.join(FRF_METHODS)}")
    if method == "direct" or (method == "auto" and len(omega) < _MODAL_MIN_FREQUENCIES):
        return _transfer(system, omega, rows, u)
    h, eigenvector_error = modal_transfer(system, omega, rows, u)
    if method == "auto" and eigenvector_error > 1e-9:
        return _transfer(system, omega, rows, u)
    return h


def frequency_response(
    system: System,
    frequency_hz,
    points: Sequence = ("carbody centre",),
    excitation="symmetric",
    quantity: str = "displacement",
    method: str = "auto",
) -> FrequencyResponse:
    r"""FRFs of the vertical displacement or acceleration at ``points``.

    Parameters
    ----------
    system : System
        The assembled model.
    frequency_hz : array_like
        Frequencies [Hz].
    points : sequence of str or Point
        Outputs: names from ``system.metadata["points"]`` (``"carbody centre"``,
        ``"bars middle"``) or :class:`~antibend.model.bodies.Point` objects.
    excitation : str or sequence
        ``"symmetric"``, ``"antisymmetric"`` or one complex amplitude per input.
    quantity : {"displacement", "acceleration"}
        Displacement per unit input displacement [m/m] or acceleration per unit
        input displacement [(m/s²)/m] (``-ω²`` times the former).
    method : {"auto", "modal", "direct"}
        ``"modal"``: pole–residue sum (:func:`antibend.analysis.modal.pole_residue`), no
        factorisation per frequency; ``"direct"``: one linear solve per frequency
        (the reference); ``"auto"``: modal for 64 frequencies or more unless the
        eigenvectors are ill-conditioned (``||V V^-1 - I|| > 1e-9``, e.g.
        near-critical damping), direct otherwise.

    Returns
    -------
    FrequencyResponse
    """
    check_choice("quantity", quantity, QUANTITIES)
    check_choice("method", method, FRF_METHODS)
    f = check_array("frequency_hz", frequency_hz, low=0.0, high=MAX_FREQUENCY_HZ)
    u, desc = excitation_vector(system, excitation)
    if isinstance(points, (str, Point)):
        points = [points]
    pts, names = _resolve_points(system, points)
    if not pts:
        raise ParameterError("points", points, "must name at least one output point")
    # Modal sums and direct solves hold a few (n_freq × 2 n_dof) complex arrays.
    check_memory("frequency_hz", f"{f.size} frequencies", 16 * 4 * f.size * (2 * system.n_dof + len(pts)), "the FRF")
    rows = system.output_rows(pts)
    omega = 2 * np.pi * f
    h = _transfer_by(system, omega, rows, u, method)
    if quantity == "acceleration":
        h = -(omega**2)[:, None] * h
    return FrequencyResponse(f, h, tuple(names), quantity, desc, {"system": system.name})


def _response_and_slope(system: System, omega: float, row: np.ndarray, u: np.ndarray, quantity: str):
    """``H(ω)`` and ``dH/dω`` for one output row, from one factorisation."""
    m, c, k = system.mass, system.damping, system.stiffness
    a = k + 1j * omega * c - omega**2 * m
    b = system.input_stiffness @ u + 1j * omega * (system.input_damping @ u)
    lu = scipy.linalg.lu_factor(a)
    x = scipy.linalg.lu_solve(lu, b)
    dx = scipy.linalg.lu_solve(lu, 1j * (system.input_damping @ u) - (1j * c - 2 * omega * m) @ x)
    h, dh = row @ x, row @ dx
    if quantity == "acceleration":
        h, dh = -(omega**2) * h, -2 * omega * h - omega**2 * dh
    return h, dh
