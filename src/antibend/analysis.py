r"""Analyses of an assembled :class:`~antibend.assembly.System`.

* :func:`natural_modes` — undamped modes (``K φ = ω² M φ``) paired with the damped
  poles of the state-space model, with symmetry and an energy-based label;
* :func:`frequency_response` — displacement or acceleration FRFs at points, by modal
  superposition of the state-space eigen-decomposition (:mod:`antibend.fast`) or by a
  direct (batched, chunked) solve of :math:`(K + i\omega C - \omega^2 M) Q = F(\omega)`;
* :func:`response_peaks` — every local maximum of ``|H|`` in a band, located by
  root-finding on the analytic derivative :math:`d|H|^2/d\omega`, not on a grid.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg
from scipy.optimize import brentq, linear_sum_assignment

from .assembly import System
from .bodies import Point
from .fast import modal_transfer
from .parameters import ParameterError
from .results import FrequencyResponse, Modes, Peak

__all__ = ["excitation_vector", "frequency_response", "natural_modes", "response_peaks", "state_space_poles"]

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
    u = np.asarray(excitation, dtype=complex).ravel()
    if u.shape != (system.n_inputs,):
        raise ParameterError("excitation", excitation, f"must have {system.n_inputs} amplitudes")
    return u, "inputs " + ", ".join(f"{a:g}" for a in u)


# Modes -------------------------------------------------------------------------------
def state_space_poles(system: System) -> tuple[np.ndarray, np.ndarray]:
    """Poles ``s`` and displacement parts of the eigenvectors of the first-order model."""
    n = system.n_dof
    m, c, k = system.mass, system.damping, system.stiffness
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    minv = np.linalg.inv(m)
    a[n:, :n] = -minv @ k
    a[n:, n:] = -minv @ c
    s, v = np.linalg.eig(a)
    return s, v[:n]


def _label(system: System, phi: np.ndarray):
    comps, fractions = [], {}
    for body in system.free_bodies:
        cs = body.shape_components(phi[system.slice(body)])
        comps += cs
        fractions[body.name] = sum(c.kinetic_energy for c in cs)
    total = sum(fractions.values()) or 1.0
    fractions = {b: e / total for b, e in fractions.items()}
    dominant_body = max(fractions, key=fractions.get)
    own = [c for c in comps if c.body == dominant_body]
    shape = max(own, key=lambda c: c.kinetic_energy).shape
    sym = sum(c.kinetic_energy for c in comps if c.symmetric)
    anti = sum(c.kinetic_energy for c in comps if not c.symmetric)
    return f"{dominant_body} {shape}", "symmetric" if sym >= anti else "antisymmetric", fractions


def natural_modes(system: System) -> Modes:
    """Undamped modes of ``system`` with their damped poles.

    Each undamped mode is paired with the damped pole whose eigenvector matches it
    best (modal assurance criterion weighted by ``M``, optimal assignment).

    Parameters
    ----------
    system : System
        The assembled model.

    Returns
    -------
    Modes
        Ascending in undamped natural frequency.
    """
    m, k, c = system.mass, system.stiffness, system.damping
    w2, phi = scipy.linalg.eigh(k, m)
    omega = np.sqrt(np.clip(w2, 0.0, None))
    n = len(omega)
    if not np.any(c):
        fd, zeta = omega.copy(), np.where(omega > 0, 0.0, np.nan)
    else:
        s, psi = state_space_poles(system)
        keep = s.imag >= -1e-12 * np.maximum(1.0, np.abs(s))
        s, psi = s[keep], psi[:, keep]
        mphi = phi.T @ m
        num = np.abs(mphi @ psi) ** 2
        den = np.real(np.einsum("ij,ik,kj->j", psi.conj(), m, psi))[None, :] * np.ones((n, 1))
        mac = num / np.where(den > 0, den, 1.0)
        rows, cols = linear_sum_assignment(-mac)
        order = np.empty(n, int)
        order[rows] = cols
        s_kept, s = s, s[order]
        fd = np.abs(s.imag)
        mag = np.abs(s)
        with np.errstate(invalid="ignore", divide="ignore"):
            zeta = np.where(mag > 1e-9 * max(1.0, mag.max()), -s.real / mag, np.nan)
        # An overdamped mode has two real poles with s1 s2 = w^2, s1 + s2 = -2 zeta w: pair the
        # one assigned above with the best-matching unassigned real pole.
        spare = [j for j in np.flatnonzero(s_kept.imag == 0) if j not in set(cols)]
        for i in np.flatnonzero((s.imag == 0) & (omega > 0)):
            if not spare:
                break
            j = spare.pop(int(np.argmax(mac[i, spare])))
            if s[i].real * s_kept[j].real > 0:
                zeta[i] = -(s[i].real + s_kept[j].real) / (2 * np.sqrt(s[i].real * s_kept[j].real))
    labels, syms, fracs = zip(*(_label(system, phi[:, i]) for i in range(n)))
    return Modes(
        natural_frequency_hz=omega / (2 * np.pi),
        damped_frequency_hz=fd / (2 * np.pi),
        damping_ratio=zeta,
        symmetry=tuple(syms),
        label=tuple(labels),
        shapes=phi,
        kinetic_energy_fraction=tuple(fracs),
        coordinate_names=tuple(system.coordinate_names),
        system_name=system.name,
    )


# Frequency response -----------------------------------------------------------------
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
        ``"bars middle"``) or :class:`~antibend.bodies.Point` objects.
    excitation : str or sequence
        ``"symmetric"``, ``"antisymmetric"`` or one complex amplitude per input.
    quantity : {"displacement", "acceleration"}
        Displacement per unit input displacement [m/m] or acceleration per unit
        input displacement [(m/s²)/m] (``-ω²`` times the former).
    method : {"auto", "modal", "direct"}
        ``"modal"``: pole–residue sum (:func:`antibend.fast.pole_residue`), no
        factorisation per frequency; ``"direct"``: one linear solve per frequency
        (the reference); ``"auto"``: modal for 64 frequencies or more unless the
        eigenvectors are ill-conditioned (``||V V^-1 - I|| > 1e-9``, e.g.
        near-critical damping), direct otherwise.

    Returns
    -------
    FrequencyResponse
    """
    if quantity not in ("displacement", "acceleration"):
        raise ParameterError("quantity", quantity, "must be displacement or acceleration")
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    u, desc = excitation_vector(system, excitation)
    pts, names = _resolve_points(system, points)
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


def response_peaks(
    system: System,
    point="carbody centre",
    excitation="symmetric",
    f_min: float = 0.1,
    f_max: float = 100.0,
    quantity: str = "displacement",
) -> list[Peak]:
    """Every local maximum of ``|H|`` at ``point`` between ``f_min`` and ``f_max``.

    A grid that is dense around every damped pole brackets each maximum; the
    maximum itself is the root of :math:`d|H|^2/d\\omega = 2\\,\\mathrm{Re}(\\bar H\\,
    dH/d\\omega)` (Brent's method, to ~1e-12 relative), with the derivative from the
    same factorisation as ``H``.  In an undamped system every resonance is a pole:
    the peaks are then the natural frequencies, with infinite magnitude.

    Returns
    -------
    list of Peak
        Ascending in frequency.
    """
    if not (np.isfinite(f_min) and np.isfinite(f_max) and 0 <= f_min < f_max):
        raise ParameterError("frequency range", (f_min, f_max), "must satisfy 0 <= f_min < f_max, finite")
    u, _ = excitation_vector(system, excitation)
    (pt,), (name,) = _resolve_points(system, [point])
    row = system.output_rows([pt])[0]
    modes = natural_modes(system)
    if not np.any(system.damping):
        # H(w) = sum_i r_i / (w_i^2 - w^2): a pole is a peak unless its residue vanishes.
        residue = (row @ modes.shapes) * (modes.shapes.T @ (system.input_stiffness @ u))
        seen = np.abs(residue) > 1e-12 * np.abs(residue).max()
        fn = modes.natural_frequency_hz
        keep = seen & (fn > 0) & (fn >= f_min) & (fn <= f_max)
        return [Peak(float(f), float("inf"), name) for f in fn[keep]]
    grid = [np.geomspace(max(f_min, 1e-3), f_max, 2000), [f_min, f_max]]
    for fd, z in zip(modes.damped_frequency_hz, np.nan_to_num(modes.damping_ratio)):
        if fd > 0:
            width = max(abs(z), 1e-9) * fd
            grid.append(fd + width * np.linspace(-8, 8, 81))
    f = np.unique(np.concatenate(grid))
    f = f[(f >= f_min) & (f <= f_max)]
    # Points closer than rounding would let noise pass for a local maximum.
    f = f[np.r_[True, np.diff(f) > 1e-9 * f[1:]]]
    omega = 2 * np.pi * f
    mag = np.abs(_transfer_by(system, omega, row[None], u, "auto")[:, 0])
    if quantity == "acceleration":
        mag = mag * omega**2

    def slope(w):
        h, dh = _response_and_slope(system, w, row, u, quantity)
        return float(np.real(np.conj(h) * dh))

    peaks = []
    for i in np.flatnonzero((mag[1:-1] > mag[:-2]) & (mag[1:-1] >= mag[2:])) + 1:
        lo, hi = omega[i - 1], omega[i + 1]
        if not slope(lo) > 0 > slope(hi):
            continue  # no stationary point between the neighbours: a ripple of rounding, not a peak
        w = brentq(slope, lo, hi, xtol=1e-13 * hi, rtol=1e-14)
        h, _ = _response_and_slope(system, w, row, u, quantity)
        peaks.append(Peak(float(w / (2 * np.pi)), float(abs(h)), name))
    return peaks
