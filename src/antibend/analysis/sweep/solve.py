"""One chunk of a sweep: assembly by one matrix product, stacked eigensolves, pairing, labels and peaks."""

from __future__ import annotations

import numpy as np

from antibend.analysis.peaks import PEAK_WINDOW
from antibend.analysis.sweep.plan import Block, SweepPlan
from antibend.parameters import ParameterError

__all__ = ["evaluate_chunk"]


# Evaluation ----------------------------------------------------------------------------
def _coefficients(plan: SweepPlan, start: int, stop: int) -> np.ndarray:
    """Factor of every part (B, n_parts) for designs ``start:stop``: products of per-axis factors."""
    sizes = [plan.axes[i].size for i in plan.scaling_axes]
    flat = np.arange(start, stop)
    coef = np.ones((len(flat), len(plan.kinds)))
    if sizes:
        for f, idx in zip(plan.factors, np.unravel_index(flat, sizes)):
            coef *= f[idx]
    return coef


def _distinct(block: Block, multi, sizes, n: int):
    """Designs of a chunk that differ in ``block`` (first of each) and the map back, or None."""
    if len(block.axes) == len(sizes):
        return np.arange(n), None
    if block.axes:
        key = np.ravel_multi_index([multi[ia] for ia in block.axes], [sizes[ia] for ia in block.axes])
    else:
        key = np.zeros(n, np.int64)
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    return first, inverse


def _solve_block(block: Block, cu: np.ndarray, damped: bool) -> dict[str, np.ndarray]:
    """Undamped modes, damped poles and carbody-centre residues of one block, for part factors ``cu``.

    Undamped modes: ``M = L Lᵀ``, ``eigh`` of ``K̃ = L⁻¹ K L⁻ᵀ`` (eigenvectors ``y``, shapes
    ``φ = L⁻ᵀ y``) and Rayleigh quotients ``φᵀKφ / φᵀMφ``, as :mod:`antibend.analysis.modal`; a mass that no
    design of the chunk changes is factorised once and the parts are transformed instead of the
    designs.  Damped poles: ``eig`` of the balanced modal state matrix, paired with the modes by
    MAC.  Returns per design: ``omega`` (B, nb), ``energy`` (B, n_components, nb), and when
    damped ``s`` (B, nb, the pole of each mode), ``partner`` (the second real pole of an
    overdamped mode, else NaN) and, if the block carries the output, ``poles`` and
    ``residues`` (B, 2 nb).
    """
    from scipy.optimize import linear_sum_assignment

    n = len(block.coords)
    (sel_m, sel_c, sel_k), (mat_m, mat_c, mat_k) = block.parts, block.matrices
    cm = cu[:, sel_m]
    shared = bool(np.all(cm == cm[:1]))
    m = ((cm[:1] if shared else cm) @ mat_m).reshape(-1, n, n)
    t = np.linalg.inv(np.linalg.cholesky(m)).transpose(0, 2, 1)  # L⁻ᵀ: M⁻¹ = T Tᵀ

    def normalised(sel, mats):
        """``Tᵀ A T`` (B, n, n) of the parts ``sel`` combined."""
        if shared:
            parts = t[0].T @ mats.reshape(-1, n, n) @ t[0]
            return (cu[:, sel] @ parts.reshape(len(sel), n * n)).reshape(-1, n, n)
        return t.transpose(0, 2, 1) @ (cu[:, sel] @ mats).reshape(-1, n, n) @ t

    _, y = np.linalg.eigh(normalised(sel_k, mat_k))
    # Rayleigh quotients in the physical coordinates: the low modes of a stiff design to ~1e-11,
    # where eigh's eigenvalues carry ~eps·ω_max²/ω² (4e-9 at 100 GN/m).
    phi = t @ y
    kk = (phi * ((cu[:, sel_k] @ mat_k).reshape(-1, n, n) @ phi)).sum(axis=1)
    omega = np.sqrt(np.clip(kk / (phi * (m @ phi)).sum(axis=1), 0.0, None))
    out = {"omega": omega, "energy": ((block.projector @ t) @ y) ** 2}
    if not damped:
        return out
    if np.any(omega <= 1e-6 * omega.max(axis=1, keepdims=True)):
        # The balanced state form below has no room for a rigid-body mode.
        raise ParameterError(
            "--grid",
            "a design with a free body",
            "a damped sweep needs every body held (a zero-frequency mode, e.g. fastening.vertical_stiffness = 0 "
            "with --bars beam); start the grid above zero or sweep --undamped",
        )
    ct = y.transpose(0, 2, 1) @ normalised(sel_c, mat_c) @ y
    a = np.zeros((len(y), 2 * n, 2 * n))
    idx = np.arange(n)
    a[:, idx, n + idx] = omega
    a[:, n + idx, idx] = -omega
    a[:, n:, n:] = -ct
    lam, v = np.linalg.eig(a)
    # LAPACK lists a complex pair as (upper, lower) neighbours, the lower the exact conjugate: when
    # every pole of the chunk is in such a pair, the upper ones carry everything.
    paired = bool(np.all(lam[:, 1::2] == lam[:, ::2].conj()) and np.all(lam[:, ::2].imag > 0))
    if paired:
        lam, v = lam[:, ::2], v[:, :, ::2]
    x = v[:, :n, :] / omega[:, :, None]  # modal displacements of each pole
    eta2 = x.real**2 + x.imag**2
    keep = lam.imag >= -1e-12 * np.maximum(1.0, np.abs(lam))
    mac = np.where(keep[:, None, :], eta2 / eta2.sum(axis=1, keepdims=True), -1.0)
    choice = mac.argmax(axis=2)  # (B, n)
    srt = np.sort(choice, axis=1)
    for b in np.flatnonzero(np.any(srt[:, 1:] == srt[:, :-1], axis=1)):  # a tie: optimal assignment
        cols = np.flatnonzero(keep[b])
        r, cc = linear_sum_assignment(-mac[b][:, cols])
        choice[b, r] = cols[cc]
    s = np.take_along_axis(lam, choice, axis=1)
    # An overdamped mode has two real poles (s1 s2 = w², s1 + s2 = -2 zeta w): as natural_modes
    # does, pair the assigned one with the best-matching unassigned real pole (rare: a loop).
    partner = np.full(s.shape, np.nan)
    real_assigned = (s.imag == 0) & (omega > 0)
    for b in np.flatnonzero(real_assigned.any(axis=1)):
        used = set(choice[b].tolist())
        spare = [j for j in np.flatnonzero(keep[b] & (lam[b].imag == 0)) if j not in used]
        for i in np.flatnonzero(real_assigned[b]):
            if not spare:
                break
            j = spare.pop(int(np.argmax(mac[b, i, spare])))
            partner[b, i] = lam[b, j].real
    out.update(s=s, partner=partner)
    out_modal = (block.output @ t)[:, None, :] @ y
    f0 = ((cu[:, sel_k] @ block.forcing[1])[:, None, :] @ t) @ y
    f1 = ((cu[:, sel_c] @ block.forcing[0])[:, None, :] @ t) @ y
    if np.any(out_modal) and (np.any(f0) or np.any(f1)):
        # Residues of the carbody-centre displacement per unit symmetric input, from the
        # symmetric pencil s²I + sC̃ + Ω² (no inverse of V):
        #   R_k = (c·x_k)(x_k·(f0 + λ_k f1)) / (x_kᵀ(2λ_k I + C̃)x_k).
        ctx = (ct @ x.real) + 1j * (ct @ x.imag)
        norm = 2 * lam * np.einsum("bij,bij->bj", x, x) + np.einsum("bij,bij->bj", x, ctx)
        residues = (out_modal @ x)[:, 0] * ((f0 @ x)[:, 0] + lam * (f1 @ x)[:, 0]) / norm
        if paired:
            lam, residues = (
                np.concatenate([lam, lam.conj()], axis=1),
                np.concatenate([residues, residues.conj()], axis=1),
            )
        out.update(poles=lam, residues=residues)
    return out


def _response(poles, residues, w):
    """``H``, ``dH/dω`` and ``d²H/dω²`` of the pole–residue form at ``w`` (one per design)."""
    d = 1.0 / (1j * w[:, None] - poles)
    t1 = d * residues
    t2 = t1 * d
    one = np.ones(poles.shape[1])  # sums as products: much faster than .sum over a short axis
    return t1 @ one, -1j * (t2 @ one), -2 * ((t2 * d) @ one)


def _slope(poles, residues, w):
    """``d|H|²/dω / 2`` and its derivative at ``w``, and ``|H|``."""
    h, dh, d2h = _response(poles, residues, w)
    return np.real(np.conj(h) * dh), np.abs(dh) ** 2 + np.real(np.conj(h) * d2h), np.abs(h)


def _newton_peak(poles, residues, w0, width, iterations=8):
    """Stationary point of |H|² reached from ``w0`` (vectorised Newton, steps ≤ ``width``); NaN
    where it has not converged to a maximum within ``iterations``."""
    w = w0.copy()
    active = np.arange(len(w))  # designs still moving
    for _ in range(iterations):
        g, gp, _ = _slope(poles[active], residues[active], w[active])
        step = np.where(gp < 0, -g / np.where(gp < 0, gp, -1.0), np.sign(g) * width[active])
        step = np.clip(step, -width[active], width[active])
        w[active] += step
        active = active[np.abs(step) > 1e-14 * np.abs(w[active])]
        if not len(active):
            break
    g, gp, mag = _slope(poles, residues, w)
    ok = (gp < 0) & (np.abs(g) <= 1e-8 * np.abs(gp) * np.abs(w))
    return np.where(ok, w, np.nan), np.where(ok, mag, np.nan)


#: Points per window of the bracketing scan (as dense as the single-design grid of
#: :func:`antibend.analysis.peaks.response_peaks`: 10 per half-bandwidth).
_SCAN_POINTS = 21


def _bracketed_peak(poles, residues, w0, width):
    """The maximum of |H| nearest ``w0`` within ``w0 ± width``: a scan of the slope's sign
    brackets each maximum, then Newton steps kept inside the bracket (else bisection)."""
    grid = w0[:, None] + width[:, None] * np.linspace(-1.0, 1.0, _SCAN_POINTS)
    b, p = grid.shape
    g = _slope(np.repeat(poles, p, axis=0), np.repeat(residues, p, axis=0), grid.ravel())[0].reshape(b, p)
    falls = (g[:, :-1] > 0) & (g[:, 1:] <= 0)
    middle = 0.5 * (grid[:, :-1] + grid[:, 1:])
    distance = np.where(falls, np.abs(middle - w0[:, None]), np.inf)
    i = distance.argmin(axis=1)
    found = np.isfinite(distance[np.arange(b), i])
    lo, hi = grid[np.arange(b), i], grid[np.arange(b), i + 1]
    w = 0.5 * (lo + hi)
    for _ in range(100):
        gw, gp, _ = _slope(poles, residues, w)
        lo, hi = np.where(gw > 0, w, lo), np.where(gw > 0, hi, w)
        newton = w - gw / np.where(gp < 0, gp, -1.0)
        w_new = np.where((gp < 0) & (newton > lo) & (newton < hi), newton, 0.5 * (lo + hi))
        settled = (np.abs(w_new - w) <= 1e-14 * w) | (hi - lo <= 1e-13 * hi) | ~found
        w = w_new
        if np.all(settled):
            break
    mag = _slope(poles, residues, w)[2]
    return np.where(found, w, np.nan), np.where(found, mag, np.nan)


def _bending_peak(poles, residues, w0, width):
    """The carbody bending peak of :func:`antibend.analysis.peaks.carbody_bending_peak`, per design: a
    maximum of |H| within ``PEAK_WINDOW`` × ``width`` of ``w0``; NaN where there is none.

    Newton from the damped pole finds it in a few steps; where it does not (heavy damping,
    a maximum outside the window) a bracketing scan of the window decides.
    """
    w, mag = _newton_peak(poles, residues, w0, width)
    window = PEAK_WINDOW * width
    retry = ~(np.abs(w - w0) <= window)  # also NaN
    if np.any(retry):
        w[retry], mag[retry] = _bracketed_peak(poles[retry], residues[retry], w0[retry], window[retry])
    return w, mag


def evaluate_chunk(plan: SweepPlan, task: tuple[int, int, int]) -> dict[str, np.ndarray]:
    """Modes and peak of the designs of one task (see :meth:`SweepPlan.tasks`).

    Parameters
    ----------
    plan : SweepPlan
        The planned sweep.
    task : tuple of int
        ``(shape combination, first, last + 1)`` from :meth:`SweepPlan.tasks`.
    """
    g, start, stop = task
    coef = _coefficients(plan, start, stop)
    bsz = len(coef)
    damping_parts = np.flatnonzero((plan.kinds == 1) & np.any(plan.parts[g] != 0, axis=(1, 2)))
    damped = plan.damped and bool(np.any(coef[:, damping_parts]))
    sizes = [plan.axes[i].size for i in plan.scaling_axes]
    multi = np.unravel_index(np.arange(start, stop), sizes) if sizes else ()
    solved = []
    for block in plan.blocks[g]:
        # A block that some axis does not change is solved once along that axis.
        rows, inverse = _distinct(block, multi, sizes, bsz)
        res = _solve_block(block, coef[rows], damped)
        solved.append(res if inverse is None else {name: arr[inverse] for name, arr in res.items()})

    def joined(name, axis=1):
        return np.concatenate([r[name] for r in solved if name in r], axis=axis)

    poles = [r["poles"] for r in solved if "poles" in r]
    residues = [r["residues"] for r in solved if "residues" in r]
    omega, energy = joined("omega"), joined("energy", axis=2)
    if damped:
        s, partner = joined("s"), joined("partner")
    order = np.argsort(omega, axis=1, kind="stable")
    omega = np.take_along_axis(omega, order, axis=1)
    # Labels: dominant body by kinetic energy, then its dominant shape; a component's energy
    # scales with its body's mass factor (the projectors are those of the base masses).
    energy *= coef[:, plan.component_mass_part[g], None]
    comp_body, comp_label = plan.component_body[g], plan.component_label[g]
    n_bodies = comp_body.max() + 1
    body_energy = np.stack([energy[:, comp_body == ib].sum(axis=1) for ib in range(n_bodies)], axis=1)
    dominant = body_energy.argmax(axis=1)  # (B, n_modes)
    masked = np.where(comp_body[None, :, None] == dominant[:, None, :], energy, -1.0)
    label = np.take_along_axis(comp_label[masked.argmax(axis=1)], order, axis=1)
    if damped:
        s = np.take_along_axis(s, order, axis=1)
        fd = np.abs(s.imag) / (2 * np.pi)
        mag = np.abs(s)
        with np.errstate(invalid="ignore", divide="ignore"):
            zeta = np.where(mag > 1e-9 * np.maximum(1.0, mag.max(axis=1, keepdims=True)), -s.real / mag, np.nan)
            partner = np.take_along_axis(partner, order, axis=1)
            over = np.isfinite(partner) & (s.real * partner > 0)
            zeta = np.where(over, -(s.real + partner) / (2 * np.sqrt(np.abs(s.real * partner))), zeta)
    else:
        fd = omega / (2 * np.pi)
        zeta = np.where(omega > 0, 0.0, np.nan)
    # The carbody bending peak.
    is_bending = label == plan.bending_label
    has = is_bending.any(axis=1)
    r_b = is_bending.argmax(axis=1)
    rows_b = np.arange(bsz)
    if not damped:
        peak_w = np.where(has, omega[rows_b, r_b], np.nan)
        peak_mag = np.where(has, np.inf, np.nan)
    elif poles:
        pole = s[rows_b, r_b]
        width = np.maximum(np.abs(pole.real), 1e-9)
        peak_w = np.full(bsz, np.nan)
        peak_mag = np.full(bsz, np.nan)
        lam_all, res_all = np.concatenate(poles, axis=1)[has], np.concatenate(residues, axis=1)[has]
        peak_w[has], peak_mag[has] = _bending_peak(lam_all, res_all, np.abs(pole.imag[has]), width[has])
    else:
        peak_w = peak_mag = np.full(bsz, np.nan)
    nm = plan.n_modes
    return {
        "natural_frequency_hz": omega[:, :nm] / (2 * np.pi),
        "damped_frequency_hz": fd[:, :nm],
        "damping_ratio": zeta[:, :nm],
        "mode_label": label[:, :nm].astype(np.int16),
        "peak_frequency_hz": peak_w / (2 * np.pi),
        "peak_magnitude": peak_mag,
    }
