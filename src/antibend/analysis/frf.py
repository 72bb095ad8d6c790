r"""Frequency responses of an assembled :class:`~antibend.model.System`.

:func:`frequency_response` gives displacement or acceleration FRFs at points, by
modal superposition of the state-space eigen-decomposition
(:mod:`antibend.analysis.modal`) or by a direct (batched, chunked) solve of
:math:`(K + i\omega C - \omega^2 M) Q = F(\omega)`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg

from antibend.analysis.modal import modal_transfer
from antibend.analysis.results import FrequencyResponse

from ..model.bodies import Point
from ..model.system import Excitation, System
from ..parameters import ParameterError

__all__ = ["FRF_METHODS", "QUANTITIES", "direct_transfer", "excitation_vector", "frequency_response", "response_unit"]

#: Complex entries per chunk of the batched solve (bounds memory to ~ 16 × this bytes).
_CHUNK_ENTRIES = 4_000_000


def excitation_vector(system: System, excitation) -> tuple[np.ndarray, str]:
    """Input amplitudes ``u`` for ``excitation`` and a description.

    ``"symmetric"`` is ``z_b1 = z_b2``, ``"antisymmetric"`` ``z_b1 = -z_b2`` (two
    inputs); otherwise a sequence of one complex amplitude per input.  An
    :class:`~antibend.model.system.Excitation` (e.g. forces,
    :meth:`~antibend.model.system.System.force_excitation`) is returned as it is.
    """
    if isinstance(excitation, Excitation):
        return excitation, excitation.description
    if isinstance(excitation, str):
        if system.n_inputs != 2 and excitation in ("symmetric", "antisymmetric"):
            raise ParameterError("excitation", excitation, f"needs two inputs, the system has {system.n_inputs}")
        if excitation == "symmetric":
            return np.array([1.0, 1.0]), "symmetric (z_b1 = z_b2)"
        if excitation == "antisymmetric":
            return np.array([1.0, -1.0]), "antisymmetric (z_b1 = -z_b2)"
        raise ParameterError("excitation", excitation, "must be symmetric, antisymmetric or one amplitude per input")
    u = np.asarray(excitation, dtype=complex).ravel()
    if u.shape != (system.n_inputs,):
        raise ParameterError("excitation", excitation, f"must have {system.n_inputs} amplitudes")
    return u, "inputs " + ", ".join(f"{a:g}" for a in u)


def _resolve_points(system: System, points) -> tuple[list[Point], list[str]]:
    named = system.metadata.get("points", {})
    out, names = [], []
    for p in points:
        if isinstance(p, str):
            if p not in named:
                raise ParameterError("output", p, f"must be one of {', '.join(named)} or a Point")
            out.append(named[p])
            names.append(p)
        else:
            out.append(p)
            names.append(f"{p.body.name} x={p.x:g}")
    return out, names


def direct_transfer(mass, damping, stiffness, static, velocity, rows, omega) -> np.ndarray:
    r"""Displacement transfers of a batch of designs by one linear solve per design and frequency.

    Solves :math:`(K_d + i\omega C_d - \omega^2 M_d)\,Q = f_{0,d} + i\omega f_{1,d}` for every
    design ``d`` and frequency at once (chunked to bound memory) and returns ``rows_d · Q``;
    one design is the batch of one (:func:`frequency_response` calls it so).

    Parameters
    ----------
    mass, damping, stiffness : numpy.ndarray
        (n_designs, n_dof, n_dof) matrices [kg, N s/m, N/m].
    static, velocity : numpy.ndarray
        (n_designs, n_dof) parts :math:`f_0`, :math:`f_1` of the excitation
        (:class:`~antibend.model.system.Excitation`).
    rows : numpy.ndarray
        (n_designs, n_rows, n_dof) output rows.
    omega : numpy.ndarray
        (n_freq,) angular frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        (n_designs, n_freq, n_rows), complex [m per unit input].
    """
    m, c, k = (np.asarray(a) for a in (mass, damping, stiffness))
    f0, f1 = np.asarray(static), np.asarray(velocity)
    rows = np.asarray(rows)
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    d, n = m.shape[0], m.shape[1]
    out = np.empty((d, len(omega), rows.shape[1]), dtype=complex)
    chunk = max(1, _CHUNK_ENTRIES // (n * n * d))
    for start in range(0, len(omega), chunk):
        w = omega[None, start : start + chunk, None, None]
        a = k[:, None] + 1j * w * c[:, None] - w**2 * m[:, None]
        f = f0[:, None, :, None] + 1j * w * f1[:, None, :, None]
        q = np.linalg.solve(a, f)[..., 0]  # (d, n_chunk, n)
        out[:, start : start + chunk] = np.einsum("dfn,drn->dfr", q, rows)
    return out


def _as_excitation(system: System, u) -> Excitation:
    return u if isinstance(u, Excitation) else system.displacement_excitation(u)


def _transfer(system: System, omega: np.ndarray, rows: np.ndarray, u) -> np.ndarray:
    """Displacement transfer ``rows · Q(ω)`` per unit ``u`` (amplitudes or Excitation), shape (n_freq, n_rows)."""
    e = _as_excitation(system, u)
    return direct_transfer(
        system.mass[None],
        system.damping[None],
        system.stiffness[None],
        e.static[None],
        e.velocity[None],
        rows[None],
        omega,
    )[0]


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
    excitation : str, sequence or Excitation
        ``"symmetric"``, ``"antisymmetric"``, one complex amplitude per input, or
        an :class:`~antibend.model.system.Excitation`: forces at points from
        :meth:`~antibend.model.system.System.force_excitation` give the FRFs a
        hammer or shaker test measures.
    quantity : {"displacement", "velocity", "acceleration"}
        Displacement, velocity (``iω`` times it) or acceleration (``-ω²`` times
        it) per unit input: [m/m], [(m/s)/m], [(m/s²)/m] for prescribed
        displacements; receptance [m/N], mobility [(m/s)/N] and accelerance
        [(m/s²)/N] for a force (:func:`response_unit`).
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
    if quantity not in QUANTITIES:
        raise ParameterError("quantity", quantity, f"must be one of {', '.join(QUANTITIES)}")
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    u, desc = excitation_vector(system, excitation)
    pts, names = _resolve_points(system, points)
    rows = system.output_rows(pts)
    omega = 2 * np.pi * f
    h = _transfer_by(system, omega, rows, u, method) * _derivative_factor(omega, quantity)[:, None]
    kind = u.kind if isinstance(u, Excitation) else "displacement"
    meta = {"system": system.name, "input": kind, "unit": response_unit(quantity, kind)}
    return FrequencyResponse(f, h, tuple(names), quantity, desc, meta)


#: Output quantities of :func:`frequency_response`.
QUANTITIES = ("displacement", "velocity", "acceleration")


def _derivative_factor(omega: np.ndarray, quantity: str) -> np.ndarray:
    """``1``, ``iω`` or ``-ω²``: displacement to ``quantity`` of a harmonic response."""
    return {"displacement": np.ones_like(omega), "velocity": 1j * omega, "acceleration": -(omega**2)}[quantity] + 0j


def response_unit(quantity: str, input_kind: str = "displacement") -> str:
    """The unit of an FRF of ``quantity`` per unit input of ``input_kind`` (``"displacement"`` or ``"force"``)."""
    top = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s²"}[quantity]
    bottom = "N" if input_kind == "force" else "m"
    return f"{top}/{bottom}" if quantity == "displacement" else f"({top})/{bottom}"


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
