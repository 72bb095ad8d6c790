r"""Mode character: kinetic-energy shares by body and free–free shape, and unique labels.

Every free body projects a mode shape onto its own free–free shapes (rigid bounce and
pitch, then the free–free bending shapes in ascending order): a body's
``shape_projector()`` has rows :math:`p_c = b_c^T M_b` with :math:`b_c` an
:math:`M_b`-orthonormal basis of the body's motion, so that the kinetic energy of the
mode :math:`\phi` in shape :math:`c` is :math:`(p_c\,\phi)^2`
(:mod:`antibend.model.bodies`; a Craig–Bampton body projects through its reduction
basis onto the finite-element beam's shapes, :mod:`antibend.model.reduction`).  The
*character* of a mode is the vector of these energies over all bodies and shapes,
divided by their sum: its **energy shares** ``S[mode, character]``.

With a mass-normalised mode and a complete basis the shares of a mode sum to one and
so do the shares of a character over all modes (:math:`\sum_r (p_c\phi_r)^2 =
p_c M^{-1} p_c^T = 1`); a reduced model keeps the first (its modes lie in the full
space) and bounds the second by one (Bessel).  A character can therefore hold more than
half of the energy of at most one mode.  That is the **mixed threshold**: a mode is
*dominated* by a character holding more than :data:`MIXED_THRESHOLD` = 1/2 of its
kinetic energy and is labelled by it; a mode without such a character is *mixed* and
labelled by its two leading characters, ``"carbody bending + bars bounce"``.  The first
name of a mixed mode is its *primary* character, chosen among the characters no
dominated mode holds, by optimal assignment over the mixed modes of the design, so
that the labels of a design are unique.

All functions work on stacks of designs (leading axes); a single design is the stack
of one.

References
----------
Allemang, R. J., "The modal assurance criterion — twenty years of use and abuse",
*Sound and Vibration* 37(8), 2003, 14–23 (mass-weighted correlation of mode shapes).
See also ``docs/modes.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from antibend.analysis.assignment import assign

__all__ = [
    "MIXED_THRESHOLD",
    "Characters",
    "ModeCharacter",
    "character_codes",
    "character_labels",
    "characters",
    "classify",
    "energy_shares",
]

#: Largest share of a mixed mode's leading character: above one half, a character
#: dominates its mode, and no other mode of the design can be dominated by it.
MIXED_THRESHOLD = 0.5


@dataclass(frozen=True)
class Characters:
    """The characters of a system: one per body and free–free shape.

    Attributes
    ----------
    names : tuple of str
        ``"<body> <shape>"``, e.g. ``"carbody bounce"``, ``"bars bending 2"``.
    body : numpy.ndarray
        Index into ``body_names`` of each character's body.
    body_names : tuple of str
        The free bodies, in the system's order.
    symmetric : numpy.ndarray
        Whether each shape is symmetric about the body's centre (bool).
    projector : numpy.ndarray
        Rows ``p_c`` over the free coordinates (n_characters, n_dof) [sqrt(kg)]: the
        kinetic energy of mode ``phi`` in character ``c`` is ``(p_c · phi)²``.
    """

    names: tuple[str, ...]
    body: np.ndarray
    body_names: tuple[str, ...]
    symmetric: np.ndarray
    projector: np.ndarray

    def index(self, name: str) -> int:
        """Index of character ``name``; -1 if the system has none of that name.

        Parameters
        ----------
        name : str
            A character name, e.g. ``"carbody bounce"``.

        Returns
        -------
        int
            Its index into :attr:`names`, or -1.
        """
        return self.names.index(name) if name in self.names else -1


def characters(system) -> Characters:
    """The characters of ``system`` from its free bodies' ``shape_projector()``.

    Parameters
    ----------
    system : antibend.model.System
        An assembled model (reduced or not).

    Returns
    -------
    Characters
    """
    rows, bodies, names, sym = [], [], [], []
    for ib, body in enumerate(system.free_bodies):
        p = body.shape_projector()
        comps = body.shape_components(np.zeros(body.n_dof))
        full = np.zeros((len(p), system.n_dof))
        full[:, system.slice(body)] = p
        rows.append(full)
        bodies += [ib] * len(p)
        names += [f"{body.name} {c.shape}" for c in comps[: len(p)]]
        sym += [c.symmetric for c in comps[: len(p)]]
    return Characters(
        names=tuple(names),
        body=np.array(bodies, int),
        body_names=tuple(b.name for b in system.free_bodies),
        symmetric=np.array(sym, bool),
        projector=np.concatenate(rows),
    )


def energy_shares(coordinates: np.ndarray) -> np.ndarray:
    """Kinetic-energy shares from shape coordinates.

    Parameters
    ----------
    coordinates : numpy.ndarray
        ``P φ``: the modes' coordinates in the characters' shapes (..., n_characters,
        n_modes) [sqrt(kg) × shape unit].

    Returns
    -------
    numpy.ndarray
        Shares (..., n_modes, n_characters) [-], each mode's summing to one.
    """
    e = np.swapaxes(coordinates, -1, -2) ** 2
    total = e.sum(axis=-1, keepdims=True)
    return e / np.where(total > 0, total, 1.0)


@dataclass(frozen=True)
class ModeCharacter:
    """Classification of modes by their energy shares (leading axes: designs).

    Attributes
    ----------
    primary : numpy.ndarray
        Character index naming each mode (unique within a design).
    secondary : numpy.ndarray
        The leading character other than ``primary``.
    mixed : numpy.ndarray
        True where no character holds more than :data:`MIXED_THRESHOLD` of the energy.
    """

    primary: np.ndarray
    secondary: np.ndarray
    mixed: np.ndarray


def classify(shares: np.ndarray, threshold: float = MIXED_THRESHOLD) -> ModeCharacter:
    """Primary and secondary characters of each mode, and whether it is mixed.

    A dominated mode's primary character is its leading one.  Where that leaves two
    modes of a design with one primary (mixed modes leading on the same character),
    the design's mixed modes are given distinct primaries among the characters no
    dominated mode holds, maximising the sum of their shares
    (:func:`antibend.analysis.assignment.assign`, batched over those designs, a minority).

    Parameters
    ----------
    shares : numpy.ndarray
        Energy shares (..., n_modes, n_characters) [-], from :func:`energy_shares`.
    threshold : float
        The mixed threshold [-].

    Returns
    -------
    ModeCharacter
    """
    shares = np.asarray(shares, float)
    lead_shape = shares.shape[:-1]
    s = shares.reshape(-1, *shares.shape[-2:])
    primary = s.argmax(axis=-1)
    mixed = np.take_along_axis(s, primary[..., None], axis=-1)[..., 0] <= threshold
    srt = np.sort(primary, axis=-1)
    tie = np.flatnonzero(np.any(srt[:, 1:] == srt[:, :-1], axis=-1))
    if len(tie):
        p, mx = primary[tie], mixed[tie]
        held = np.zeros((len(tie), s.shape[2]), bool)
        held[np.nonzero(~mx)[0], p[~mx]] = True  # the characters that dominated modes hold
        # Rounding at exactly one half (two dominated modes on one character): assign all.
        everything = held.sum(axis=1) < (~mx).sum(axis=1)
        rows = mx | everything[:, None]
        free = ~held | everything[:, None]
        chosen = assign(s[tie], rows, free)
        primary[tie] = np.where(chosen >= 0, chosen, p)
    masked = s.copy()
    np.put_along_axis(masked, primary[..., None], -1.0, axis=-1)
    secondary = masked.argmax(axis=-1)
    return ModeCharacter(
        primary=primary.reshape(lead_shape),
        secondary=secondary.reshape(lead_shape),
        mixed=mixed.reshape(lead_shape),
    )


def character_labels(character: ModeCharacter, names) -> np.ndarray:
    """Labels as strings (object array, the shape of ``character.primary``).

    A dominated mode is named by its primary character, a mixed one by
    ``"<primary> + <secondary>"``.

    Parameters
    ----------
    character : ModeCharacter
        The classification, from :func:`classify`.
    names : sequence of str
        The character names, indexed by ``character.primary`` and ``character.secondary``
        (e.g. :attr:`Characters.names`).

    Returns
    -------
    numpy.ndarray
        The labels (object array of str).
    """
    names = np.asarray(list(names), dtype=object)
    pure = names[character.primary]
    both = pure + " + " + names[character.secondary]
    return np.where(character.mixed, both, pure)


def character_codes(character: ModeCharacter, n_names: int) -> np.ndarray:
    """Each mode's label as one integer: ``primary`` if dominated, ``n + primary n + secondary`` if mixed.

    The code of :func:`character_labels`' label, with ``n`` names: in ``[0, n + n²)``, so that
    labels are compared and counted as integers (:func:`antibend.analysis.sweep.run.label_codes`).

    Parameters
    ----------
    character : ModeCharacter
        The classification, from :func:`classify`.
    n_names : int
        How many character names ``primary`` and ``secondary`` index.

    Returns
    -------
    numpy.ndarray
        The codes, of the shape of ``character.primary``: int16 while ``n + n²`` fits, else
        int32 or int64.
    """
    v = int(n_names)
    span = v + v * v
    dtype = np.int16 if span <= 2**15 else np.int32 if span <= 2**31 else np.int64
    primary = np.asarray(character.primary).astype(dtype, copy=False)
    return np.where(character.mixed, v + primary * v + character.secondary, primary).astype(dtype, copy=False)
