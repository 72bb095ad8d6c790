"""One chunk of a sweep: assembly by one matrix product, then the stacked eigensolves, pairing,
character and peaks of :mod:`antibend.analysis.modes`, :mod:`antibend.analysis.character` and
:mod:`antibend.analysis.peaks` (the functions :func:`~antibend.analysis.modes.natural_modes` calls
for one design)."""

from __future__ import annotations

import threading
import time
from contextlib import contextmanager
from dataclasses import replace

import numpy as np

from antibend.analysis.character import MIXED_THRESHOLD, character_codes, classify, energy_shares
from antibend.analysis.identity import flexure_shape, identify_modes, shape_share
from antibend.analysis.modes import damping_ratios, held_modes, mode_poles, refined_modes
from antibend.analysis.peaks import mode_peaks
from antibend.analysis.sweep.plan import Block, SweepPlan
from antibend.parameters import ParameterError

__all__ = ["Stages", "evaluate_chunk"]


class Stages:
    """Time spent in each stage of a sweep, summed over its chunks and threads.

    ``with stages("name"):`` adds the block's wall-clock time and the CPU time of the thread
    that ran it (:func:`time.thread_time`, which other jobs on a busy machine do not inflate) to
    stage ``name``; safe from several threads.  Chunks sent to a dask cluster are not timed.

    Attributes
    ----------
    wall_s, cpu_s : dict
        Seconds per stage, in the order the stages first ran.
    """

    def __init__(self):
        self.wall_s: dict[str, float] = {}
        self.cpu_s: dict[str, float] = {}
        self._lock = threading.Lock()

    @contextmanager
    def __call__(self, name: str):
        """Time the ``with`` block as stage ``name``.

        Parameters
        ----------
        name : str
            The stage.
        """
        t0, c0 = time.perf_counter(), time.thread_time()
        try:
            yield
        finally:
            wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
            with self._lock:
                self.wall_s[name] = self.wall_s.get(name, 0.0) + wall
                self.cpu_s[name] = self.cpu_s.get(name, 0.0) + cpu


@contextmanager
def _untimed(name: str):
    yield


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


def _solve_block(block: Block, cu: np.ndarray, damped: bool, pole_method: str, stage) -> dict[str, np.ndarray]:
    """Undamped modes, damped poles and carbody-centre residues of one block, for part factors ``cu``.

    Undamped modes: :func:`~antibend.analysis.modes.refined_modes` of ``K̃ = Tᵀ K T`` (``M = L Lᵀ``,
    ``T = L⁻ᵀ``); a mass that no design of the chunk changes is factorised once and the parts
    are transformed instead of the designs.  Damped poles:
    :func:`~antibend.analysis.modes.mode_poles` (``pole_method``).
    Returns per design: ``omega`` (B, nb), ``coordinates`` (B, n_components, nb: the modes in the
    bodies' free–free shapes, ``P φ``), and when damped ``s`` (B, nb, the pole of each mode),
    ``partner`` (the second real pole of an overdamped mode, else NaN) and, if the block carries
    the output, ``poles`` and ``residues`` (B, 2 nb).
    """
    n = len(block.coords)
    (sel_m, sel_c, sel_k), (mat_m, mat_c, mat_k) = block.parts, block.matrices
    with stage("undamped modes"):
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

        k = (cu[:, sel_k] @ mat_k).reshape(-1, n, n)
        omega, y, phi = refined_modes(t, normalised(sel_k, mat_k), k, m)
        out = {"omega": omega, "coordinates": block.projector @ phi}
    with stage("bars' flexure"):
        # The bars' flexural shape between supports: the bars' modes with the rest held.
        out["flexure_omega"] = np.full(len(cu), np.nan)
        out["flexure_share"] = np.zeros(omega.shape)
        if len(block.bars) and block.bars_part >= 0:
            k_bars = cu[:, sel_k[block.bars_part], None, None] * mat_k[block.bars_part].reshape(n, n)
            w_held, phi_held = held_modes(m, k, block.bars)
            out["flexure_omega"], psi, _ = flexure_shape(w_held, phi_held, k_bars)
            out["flexure_share"] = shape_share(phi, m, psi)
    if not damped:
        return out
    if np.any(omega <= 1e-6 * omega.max(axis=1, keepdims=True)):
        # The balanced state form has no room for a rigid-body mode.
        raise ParameterError(
            "plan",
            "a design with a free body",
            "a damped sweep needs every body held (a zero-frequency mode, e.g. fastening.vertical_stiffness = 0 "
            "with --bars beam); start the grid above zero or sweep --undamped",
        )
    with stage("damped poles"):
        ct = y.transpose(0, 2, 1) @ normalised(sel_c, mat_c) @ y
        poles = mode_poles(omega, ct, pole_method)
    out.update(s=poles.pole, partner=poles.partner)
    lam, x, paired = poles.poles, poles.vectors, poles.paired  # x: modal displacements of each pole
    with stage("residues"):
        # The output row and the forces per unit input in the modes (B, 3, nb): c T y, f0 T y, f1 T y.
        rows = np.empty((len(y), 3, n))
        rows[:, 0] = block.output @ t if len(t) > 1 else block.output @ t[0]
        rows[:, 1] = cu[:, sel_k] @ block.forcing[1]
        rows[:, 2] = cu[:, sel_c] @ block.forcing[0]
        if len(t) > 1:
            rows[:, 1:] = rows[:, 1:] @ t
        else:
            rows[:, 1:] = (rows[:, 1:].reshape(-1, n) @ t[0]).reshape(-1, 2, n)
        rows = rows @ y
        if np.any(rows[:, 0]) and np.any(rows[:, 1:]):
            # Residues of the carbody-centre displacement per unit symmetric input, from the
            # symmetric pencil s²I + sC̃ + Ω² (no inverse of V):
            #   R_k = (c·x_k)(x_k·(f0 + λ_k f1)) / (x_kᵀ(2λ_k I + C̃)x_k).
            ctx = ct.astype(complex) @ x
            norm = 2 * lam * np.einsum("bij,bij->bj", x, x) + np.einsum("bij,bij->bj", x, ctx)
            seen = rows.astype(complex) @ x  # (B, 3, n_poles)
            residues = seen[:, 0] * (seen[:, 1] + lam * seen[:, 2]) / norm
            if paired:
                lam, residues = (
                    np.concatenate([lam, lam.conj()], axis=1),
                    np.concatenate([residues, residues.conj()], axis=1),
                )
            out.update(poles=lam, residues=residues)
    return out


def mode_character(plan: SweepPlan, g: int, coef: np.ndarray, coordinates: np.ndarray):
    """Energy shares and classification of a chunk's modes (ascending), from the blocks' shape coordinates.

    A component's amplitude scales with the square root of its body's mass factor (the blocks'
    projectors are those of the base masses; a body's mass only ever scales as a whole).

    Parameters
    ----------
    plan : SweepPlan
        The sweep.
    g : int
        The shape combination of the chunk.
    coef : numpy.ndarray
        Part factors of the chunk's designs (B, n_parts).
    coordinates : numpy.ndarray
        The modes in the shape components of the combination (B, n_components, n_modes).

    Returns
    -------
    full : numpy.ndarray
        The modes in the plan's characters (B, n_characters, n_modes).
    shares : numpy.ndarray
        Energy shares (B, n_modes, n_characters) [-].
    kind : antibend.analysis.character.ModeCharacter
        Primary and secondary characters and mixed flags (B, n_modes).
    """
    mass = coef[:, plan.component_mass_part[g]]
    coords = coordinates if np.all(mass == 1.0) else coordinates * np.sqrt(mass)[:, :, None]
    # Onto the plan's characters (a FE mesh may have more components for a longer bar).
    labels = plan.component_label[g]
    if len(labels) == len(plan.labels) and np.array_equal(labels, np.arange(len(labels))):
        full = coords
    else:
        full = np.zeros((len(coords), len(plan.labels), coords.shape[2]))
        if len(np.unique(labels)) == len(labels):
            full[:, labels] = coords
        else:
            np.add.at(full, (slice(None), labels), coords)
    shares = energy_shares(full)  # (B, n_modes, n_characters)
    return full, shares, classify(shares, MIXED_THRESHOLD)


def evaluate_chunk(
    plan: SweepPlan,
    task: tuple[int, int, int],
    detail: bool = False,
    pole_method: str = "auto",
    stages: Stages | None = None,
) -> dict[str, np.ndarray]:
    """Modes, character and peak of the designs of one task (see :meth:`SweepPlan.tasks`).

    Parameters
    ----------
    plan : SweepPlan
        The sweep.
    task : tuple of int
        ``(shape combination, first design, last design + 1)``.
    detail : bool
        Also return, for all modes: ``coordinates`` (B, n_modes, n_characters, the modes in the
        characters' shapes, indexed like ``plan.labels``), ``pole`` (B, n_modes) and the
        carbody-centre pole–residue form ``poles``, ``residues`` (B, n_poles) — what
        :mod:`antibend.analysis.tracking` needs.
    pole_method : {"auto", "newton", "eig"}
        How the damped poles are found (:func:`antibend.analysis.modes.mode_poles`).
    stages : Stages, optional
        Adds the time of each stage (undamped modes, damped poles, residues, mode character,
        peaks, the rest) to it.

    Returns
    -------
    dict of str to numpy.ndarray
        For the task's ``B`` designs, modes ascending in undamped frequency:
        ``natural_frequency_hz``, ``damped_frequency_hz`` [Hz] and ``damping_ratio`` [-]
        (B, n_modes); ``mode_code`` (each mode's label over ``plan.labels``,
        :func:`~antibend.analysis.character.character_codes`) and ``mode_mixed`` (B, n_modes);
        ``carbody_bending_share`` (B, n_modes) [-] (NaN without that character);
        ``peak_frequency_hz`` [Hz] and ``peak_magnitude`` [m/m] (B,) of the carbody
        bending peak (NaN without a bending mode, inf magnitude undamped); the
        identities' arrays of :meth:`antibend.analysis.identity.Identities.stack`
        (B, 3, 2); with ``detail`` also ``coordinates``, ``pole`` and, damped,
        ``poles`` and ``residues``.
    """
    stage = _untimed if stages is None else stages
    g, start, stop = task
    with stage("undamped modes"):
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
        res = _solve_block(block, coef[rows], damped, pole_method, stage)
        solved.append(res if inverse is None else {name: arr[inverse] for name, arr in res.items()})

    def joined(name, axis=1):
        return np.concatenate([r[name] for r in solved if name in r], axis=axis)

    with stage("joining blocks"):
        poles = [r["poles"] for r in solved if "poles" in r]
        residues = [r["residues"] for r in solved if "residues" in r]
        omega, coords = joined("omega"), joined("coordinates", axis=2)
        # The bars' flexure: the block whose held bars have the lowest flexural shape.
        flex_w = np.stack([r["flexure_omega"] for r in solved], axis=1)
        finite = np.isfinite(flex_w)
        chosen = np.where(finite.any(axis=1), np.argmin(np.where(finite, flex_w, np.inf), 1), -1)
        block_of = np.concatenate([np.full(r["omega"].shape[1], i) for i, r in enumerate(solved)])
        flexure = np.where(block_of[None, :] == chosen[:, None], joined("flexure_share"), 0.0)
        order = np.argsort(omega, axis=1, kind="stable")
        omega = np.take_along_axis(omega, order, axis=1)
        coords = np.take_along_axis(coords, order[:, None, :], axis=2)
        flexure = np.take_along_axis(flexure, order, axis=1)
        if damped:
            s, partner = joined("s"), joined("partner")
            s = np.take_along_axis(s, order, axis=1)
            wd, zeta = damping_ratios(s, np.take_along_axis(partner, order, axis=1), omega)
            fd = wd / (2 * np.pi)
        else:
            s = 1j * omega
            fd = omega / (2 * np.pi)
            zeta = np.where(omega > 0, 0.0, np.nan)
    with stage("mode character"):
        full, shares, kind = mode_character(plan, g, coef, coords)
    with stage("identity"):
        # Identity (the one rule, antibend.analysis.identity), over every mode of the design.
        ident = identify_modes(omega / (2 * np.pi), shares, plan.labels, flexure)
    with stage("peaks"):
        bend = ident.carbody_bending
        # The carbody bending peak: the mode holding most of the carbody-bending character, and
        # where it holds at most one half, the other candidate's peak too.
        has = bend.found
        r_b = np.maximum(bend.mode, 0)
        r_o = np.maximum(bend.other_mode, 0)
        two = bend.mixed & (bend.other_mode >= 0)
        rows_b = np.arange(bsz)
        peak_w = np.full(bsz, np.nan)
        peak_mag = np.full(bsz, np.nan)
        other_w = np.full(bsz, np.nan)
        if not damped:
            peak_w = np.where(has, omega[rows_b, r_b], np.nan)
            peak_mag = np.where(has, np.inf, np.nan)
            other_w = np.where(two, omega[rows_b, r_o], np.nan)
        elif poles:
            lam_all = poles[0] if len(poles) == 1 else np.concatenate(poles, axis=1)
            res_all = residues[0] if len(residues) == 1 else np.concatenate(residues, axis=1)
            if has.all():
                peak_w, peak_mag = mode_peaks(lam_all, res_all, s[rows_b, r_b])
            else:
                peak_w[has], peak_mag[has] = mode_peaks(lam_all[has], res_all[has], s[rows_b, r_b][has])
            if np.any(two):
                other_w[two] = mode_peaks(lam_all[two], res_all[two], s[rows_b, r_o][two])[0]
        ident = replace(ident, carbody_bending=bend.with_peaks(peak_w / (2 * np.pi), other_w / (2 * np.pi)))
    nm = plan.n_modes
    bending = plan.bending_label
    out = {
        "natural_frequency_hz": omega[:, :nm] / (2 * np.pi),
        "damped_frequency_hz": fd[:, :nm],
        "damping_ratio": zeta[:, :nm],
        "mode_code": character_codes(kind, len(plan.labels))[:, :nm],
        "mode_mixed": kind.mixed[:, :nm],
        "carbody_bending_share": shares[:, :nm, bending] if bending >= 0 else np.full((bsz, nm), np.nan),
        "peak_frequency_hz": peak_w / (2 * np.pi),
        "peak_magnitude": peak_mag,
        **ident.stack(),
    }
    if detail:
        out.update(coordinates=np.swapaxes(full, 1, 2), pole=s)
        if damped and poles:
            out.update(poles=np.concatenate(poles, axis=1), residues=np.concatenate(residues, axis=1))
    return out
