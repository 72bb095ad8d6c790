r"""Undamped modes and damped poles of an assembled :class:`~antibend.model.System`.

:func:`natural_modes` solves ``K φ = ω² M φ`` and pairs each mode with the damped
pole of the first-order model whose eigenvector matches it best, with symmetry
and an energy-based label.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from scipy.optimize import linear_sum_assignment

from antibend.analysis.results import Modes

from ..model.system import System

__all__ = ["natural_modes", "state_space_poles"]


def state_space_poles(system: System) -> tuple[np.ndarray, np.ndarray]:
    """Poles ``s`` and displacement parts of the eigenvectors of the first-order model.

    Parameters
    ----------
    system : System
        The assembled model.
    """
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
