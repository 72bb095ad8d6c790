r"""Mode identity: which mode *is* the carbody bending, the bars' bounce, the bars' flexure.

One rule for every quantity, every design and every command: the mode named by a quantity is
the mode holding the **largest share** of that quantity's character, and the share travels
with the frequency.  A share of at most :data:`~antibend.analysis.character.MIXED_THRESHOLD`
= 1/2 makes the identity *mixed*: the answer then names both candidates (the two modes with
the largest shares), with the frequency and share of each.

The characters (:mod:`antibend.analysis.character`, ``docs/modes.md``):

* ``carbody bending`` — kinetic-energy share of the carbody's **first free–free bending
  shape**, :math:`(p_c\,\phi)^2` with the carbody's projector row :math:`p_c` (the
  Euler–Bernoulli function of the article's model and of ``modal``, the finite-element beam's
  own first free–free bending mode at ``fe``);
* ``bars bounce`` — kinetic-energy share of the bars' rigid bounce shape (on stiff
  fastenings the bars bow between their supports, a shape that projects mostly onto bounce:
  the article's "bars' bounce" there is the bars' flexural mode between supports);
* ``bars flexure`` — the bars' flexural mode between their supports: the lowest mode of the
  bars **on their fastenings with every other coordinate held** (the carbody rigid and fixed)
  whose strain energy is mostly the bars' own bending (share of the bars' stiffness above one
  half), :math:`\psi`; a mode's share is its kinetic energy in that shape,
  :math:`(\phi^T M \psi)^2` (:math:`\psi^T M \psi = 1`).  Its kinetic energy is then at least
  that much the bars' (Cauchy–Schwarz).  A model whose every held bar mode stores most of its
  strain energy in the fastenings (the article's one-mode bars on stiff rotational fastenings)
  has no such mode: the identity is then *none*.

Why kinetic-energy shares, not the MAC of the carbody's coordinates with the bare carbody's
bending: a MAC on the carbody's coordinates measures the *shape* of the carbody's motion and
ignores how much of the mode's energy is the carbody's, so both modes of a veering (each with
the carbody bending in the same shape, one with the bars moving with it, one against) score
close to one.  The kinetic-energy share measures both shape and amount; for mass-normalised
modes and a complete basis the shares of one character sum to one over the modes
(:math:`\sum_r (p_c\phi_r)^2 = p_c M^{-1} p_c^T = 1`; a reduced model bounds the sum by one),
so at most one mode can hold more than one half: the identity is unique, and "mixed" means
exactly that no mode holds most of it.  The same holds for the flexure shape
(:math:`\sum_r (\phi_r^T M\psi)^2 = \psi^T M \psi = 1`).

Every function works on stacks of designs (leading axes); a single design is the stack of
one.  Continuation (:mod:`antibend.analysis.tracking`) connects curves along a parameter; it
does not decide identity, and where a tracked branch loses its character the outputs say so.

References
----------
Allemang, R. J., "The modal assurance criterion — twenty years of use and abuse",
*Sound and Vibration* 37(8), 2003, 14–23; Ewins, D. J., *Modal Testing*, 2nd ed., 2000, §4.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from antibend.analysis.character import MIXED_THRESHOLD

__all__ = [
    "BARS_BODY",
    "BARS_BOUNCE",
    "BARS_FLEXURE",
    "CARBODY_BENDING",
    "FOLLOWS",
    "QUANTITIES",
    "STATUSES",
    "Identities",
    "Identity",
    "flexure_shape",
    "follow_codes",
    "identify",
    "identify_modes",
    "octave_margin_hz",
    "shape_share",
]

#: Name of the bars' body in every model (:mod:`antibend.model.arrangements`).
BARS_BODY = "bars"
#: The carbody's first bending (character ``carbody bending``).
CARBODY_BENDING = "carbody bending"
#: The bars' bounce (character ``bars bounce``).
BARS_BOUNCE = "bars bounce"
#: The bars' flexural mode between their supports.
BARS_FLEXURE = "bars flexure"
#: The quantities every command names by the same rule, in a fixed order.
QUANTITIES = (CARBODY_BENDING, BARS_BOUNCE, BARS_FLEXURE)
#: ``status`` codes: the identified mode holds more than one half (``pure``), at most one half
#: (``mixed``), or the model has no such character (``none``).
STATUSES = ("pure", "mixed", "none")
#: How a continued branch stands to its character at a design (:func:`follow_codes`): the
#: branch holds it (``branch``); the branch has lost it to another mode, which holds more than
#: one half (``character``: the quantity follows that mode); no mode holds more than one half
#: (``mixed``); no mode holds any (``none``).
FOLLOWS = ("branch", "character", "mixed", "none")


@dataclass(frozen=True)
class Identity:
    """The mode holding most of one character, per design (leading axes: designs).

    Attributes
    ----------
    quantity : str
        One of :data:`QUANTITIES` (or any character name).
    mode : numpy.ndarray
        Index of the mode (ascending in undamped frequency) holding the largest share, -1
        where no mode holds any (int, designs' shape).
    share : numpy.ndarray
        Its share [-] (0 where ``mode`` is -1).
    frequency_hz : numpy.ndarray
        Its undamped natural frequency [Hz] (NaN where ``mode`` is -1).
    other_mode, other_share, other_frequency_hz : numpy.ndarray
        The mode with the next largest share: the second candidate where ``mixed`` [-, -, Hz].
    peak_frequency_hz, other_peak_frequency_hz : numpy.ndarray
        The carbody-centre FRF peak of each candidate where computed (NaN otherwise) [Hz].
    """

    quantity: str
    mode: np.ndarray
    share: np.ndarray
    frequency_hz: np.ndarray
    other_mode: np.ndarray
    other_share: np.ndarray
    other_frequency_hz: np.ndarray
    peak_frequency_hz: np.ndarray | None = None
    other_peak_frequency_hz: np.ndarray | None = None

    def __post_init__(self):
        nan = np.full(np.shape(self.mode), np.nan)
        for name in ("peak_frequency_hz", "other_peak_frequency_hz"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, nan.copy())

    @property
    def found(self) -> np.ndarray:
        """True where some mode holds a share of the character (bool)."""
        return (np.asarray(self.mode) >= 0) & (np.asarray(self.share) > 0)

    @property
    def mixed(self) -> np.ndarray:
        """True where the identified mode holds at most one half of the character (bool)."""
        return self.found & (np.asarray(self.share) <= MIXED_THRESHOLD)

    @property
    def code(self) -> np.ndarray:
        """Index into :data:`STATUSES`: 0 pure, 1 mixed, 2 none (int8)."""
        return np.where(~self.found, 2, np.where(self.mixed, 1, 0)).astype(np.int8)

    @property
    def status(self) -> np.ndarray:
        """``"pure"``, ``"mixed"`` or ``"none"`` per design (object array)."""
        return np.asarray(STATUSES, dtype=object)[self.code]

    def __getitem__(self, index) -> Identity:
        """The identities of the designs ``index`` (an index into the leading axes)."""
        fields = {
            name: np.asarray(getattr(self, name))[index]
            for name in (
                "mode",
                "share",
                "frequency_hz",
                "other_mode",
                "other_share",
                "other_frequency_hz",
                "peak_frequency_hz",
                "other_peak_frequency_hz",
            )
        }
        return Identity(self.quantity, **fields)

    def with_peaks(self, peak_frequency_hz, other_peak_frequency_hz=None) -> Identity:
        """The same identity with the candidates' FRF peaks.

        Parameters
        ----------
        peak_frequency_hz : array_like
            Peak of the identified mode (designs' shape) [Hz].
        other_peak_frequency_hz : array_like, optional
            Peak of the second candidate [Hz] (default NaN).

        Returns
        -------
        Identity
        """
        other = np.full(np.shape(self.mode), np.nan) if other_peak_frequency_hz is None else other_peak_frequency_hz
        return replace(
            self,
            peak_frequency_hz=np.asarray(peak_frequency_hz, float),
            other_peak_frequency_hz=np.asarray(other, float),
        )

    def summary(self) -> str:
        """One line per design: the mode, its frequency and share, and both candidates where mixed.

        Returns
        -------
        str
        """
        lines = []
        for i in np.ndindex(np.shape(self.mode)):
            one = self[i]
            if not one.found:
                lines.append(f"{self.quantity}: none (no mode holds this character)")
                continue
            text = f"{self.quantity}: mode {int(one.mode) + 1}, {float(one.frequency_hz):.6g} Hz, share {float(one.share):.3f}"
            if one.mixed:
                text += (
                    f" — mixed; other candidate mode {int(one.other_mode) + 1}, "
                    f"{float(one.other_frequency_hz):.6g} Hz, share {float(one.other_share):.3f}"
                )
            lines.append(text)
        return "\n".join(lines)

    def record(self) -> dict:
        """A JSON-ready dict of one design's identity (leading shape ``()``).

        Returns
        -------
        dict
            ``status``, ``mode`` (1-based, None if none), ``frequency_hz``, ``share`` and, where
            mixed, ``other`` (the second candidate's ``mode``, ``frequency_hz``, ``share``).

        Raises
        ------
        ValueError
            If the identity holds more than one design.
        """
        if np.ndim(self.mode) != 0:
            raise ValueError("record() describes one design; index the identity first")
        out = {
            "status": str(self.status),
            "mode": int(self.mode) + 1 if self.found else None,
            "frequency_hz": float(self.frequency_hz) if self.found else None,
            "share": float(self.share),
        }
        if self.mixed:
            out["other"] = {
                "mode": int(self.other_mode) + 1 if self.other_mode >= 0 else None,
                "frequency_hz": float(self.other_frequency_hz) if self.other_mode >= 0 else None,
                "share": float(self.other_share),
            }
        return out


@dataclass(frozen=True)
class Identities:
    """The identity of every quantity of :data:`QUANTITIES` for a stack of designs.

    Attributes
    ----------
    carbody_bending, bars_bounce, bars_flexure : Identity
        One per quantity.
    attrs : dict
        Description of the designs (vehicle, model).
    """

    carbody_bending: Identity
    bars_bounce: Identity
    bars_flexure: Identity
    attrs: dict = field(default_factory=dict)

    def __getitem__(self, quantity: str) -> Identity:
        """The identity of ``quantity`` (one of :data:`QUANTITIES`)."""
        try:
            return getattr(self, quantity.replace(" ", "_"))
        except AttributeError:
            raise KeyError(f"no quantity {quantity!r}; the quantities are {', '.join(QUANTITIES)}") from None

    def __iter__(self):
        return iter((self.carbody_bending, self.bars_bounce, self.bars_flexure))

    def stack(self) -> dict[str, np.ndarray]:
        """The identities as arrays (..., 3 quantities, 2 candidates): ``identity_mode``,
        ``identity_share``, ``identity_frequency_hz``, ``identity_peak_frequency_hz``.

        The form the batched engine stores and gathers (:meth:`unstack` reads it back).

        Returns
        -------
        dict of str to numpy.ndarray
        """

        def both(a, b):
            return np.stack([np.stack([np.asarray(getattr(i, a)), np.asarray(getattr(i, b))], -1) for i in self], -2)

        return {
            "identity_mode": both("mode", "other_mode").astype(np.int32),
            "identity_share": both("share", "other_share"),
            "identity_frequency_hz": both("frequency_hz", "other_frequency_hz"),
            "identity_peak_frequency_hz": both("peak_frequency_hz", "other_peak_frequency_hz"),
        }

    @classmethod
    def unstack(cls, arrays: dict, attrs: dict | None = None) -> Identities:
        """The identities from the arrays of :meth:`stack`.

        Parameters
        ----------
        arrays : dict of str to numpy.ndarray
            ``identity_mode``, ``identity_share``, ``identity_frequency_hz`` and
            ``identity_peak_frequency_hz`` (..., 3, 2).
        attrs : dict, optional
            Description kept with the result.

        Returns
        -------
        Identities
        """
        mode, share = arrays["identity_mode"], arrays["identity_share"]
        freq, peak = arrays["identity_frequency_hz"], arrays["identity_peak_frequency_hz"]
        return cls(
            *(
                Identity(
                    q,
                    mode[..., i, 0],
                    share[..., i, 0],
                    freq[..., i, 0],
                    mode[..., i, 1],
                    share[..., i, 1],
                    freq[..., i, 1],
                    peak[..., i, 0],
                    peak[..., i, 1],
                )
                for i, q in enumerate(QUANTITIES)
            ),
            attrs=dict(attrs or {}),
        )

    def select(self, index) -> Identities:
        """The identities of the designs ``index``.

        Parameters
        ----------
        index : int, slice, tuple or array
            Index into the leading axes.

        Returns
        -------
        Identities
        """
        return Identities(*(i[index] for i in self), attrs=dict(self.attrs))

    def to_pandas(self):
        """One row per design, columns ``<quantity>_hz``, ``_share``, ``_status``, ``_other_hz``, ``_other_share``.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        cols = {}
        for ident in self:
            q = ident.quantity.replace(" ", "_")
            cols[f"{q}_hz"] = np.ravel(ident.frequency_hz)
            cols[f"{q}_share"] = np.ravel(ident.share)
            cols[f"{q}_status"] = np.ravel(ident.status)
            cols[f"{q}_other_hz"] = np.where(np.ravel(ident.mixed), np.ravel(ident.other_frequency_hz), np.nan)
            cols[f"{q}_other_share"] = np.where(np.ravel(ident.mixed), np.ravel(ident.other_share), np.nan)
        return pd.DataFrame(cols)


def identify(quantity: str, share, frequency_hz) -> Identity:
    """The mode with the largest share of a character, and the runner-up, per design.

    Parameters
    ----------
    quantity : str
        Name of the character or quantity.
    share : array_like
        Share of the character in every mode (..., n_modes) [-]; NaN counts as zero.
    frequency_hz : array_like
        Undamped natural frequency of every mode (..., n_modes) [Hz].

    Returns
    -------
    Identity
        With the leading shape of ``share``.

    Examples
    --------
    >>> import numpy as np
    >>> ident = identify("carbody bending", np.array([[0.0, 0.45, 0.4]]), np.array([[1.3, 9.0, 12.0]]))
    >>> ident.mode.tolist(), ident.mixed.tolist(), ident.other_mode.tolist()
    ([1], [True], [2])
    """
    share = np.nan_to_num(np.asarray(share, float), nan=0.0)
    f = np.asarray(frequency_hz, float)
    n = share.shape[-1]
    order = np.argsort(-share, axis=-1, kind="stable")
    first = order[..., 0]
    second = order[..., 1] if n > 1 else np.full(first.shape, -1)
    s1 = np.take_along_axis(share, first[..., None], axis=-1)[..., 0]
    s2 = np.take_along_axis(share, np.maximum(second, 0)[..., None], axis=-1)[..., 0] if n > 1 else np.zeros(s1.shape)
    f1 = np.take_along_axis(f, first[..., None], axis=-1)[..., 0]
    f2 = (
        np.take_along_axis(f, np.maximum(second, 0)[..., None], axis=-1)[..., 0] if n > 1 else np.full(s1.shape, np.nan)
    )
    has = s1 > 0
    has2 = (second >= 0) & (s2 > 0)
    return Identity(
        quantity=quantity,
        mode=np.where(has, first, -1),
        share=np.where(has, s1, 0.0),
        frequency_hz=np.where(has, f1, np.nan),
        other_mode=np.where(has2, second, -1),
        other_share=np.where(has2, s2, 0.0),
        other_frequency_hz=np.where(has2, f2, np.nan),
    )


def identify_modes(frequency_hz, shares, names, flexure_share=None, attrs: dict | None = None) -> Identities:
    """The carbody bending, the bars' bounce and the bars' flexure of every design.

    Parameters
    ----------
    frequency_hz : array_like
        Undamped natural frequencies (..., n_modes) [Hz].
    shares : array_like
        Kinetic-energy shares (..., n_modes, n_characters) [-]
        (:func:`antibend.analysis.character.energy_shares`).
    names : sequence of str
        The characters (columns of ``shares``).
    flexure_share : array_like, optional
        Share of the bars' flexure shape in every mode (..., n_modes) [-] (:func:`shape_share`);
        None: no flexure (every design's is ``none``).
    attrs : dict, optional
        Description kept with the result.

    Returns
    -------
    Identities
    """
    shares = np.asarray(shares, float)
    names = list(names)
    zeros = np.zeros(shares.shape[:-1])

    def column(name):
        return shares[..., names.index(name)] if name in names else zeros

    flex = zeros if flexure_share is None else np.asarray(flexure_share, float)
    return Identities(
        identify(CARBODY_BENDING, column(CARBODY_BENDING), frequency_hz),
        identify(BARS_BOUNCE, column(BARS_BOUNCE), frequency_hz),
        identify(BARS_FLEXURE, flex, frequency_hz),
        attrs=dict(attrs or {}),
    )


def flexure_shape(omega, phi, bars_stiffness) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""The bars' flexural shape between supports from the held bars' modes, batched.

    The held bars' modes are those of the bars' coordinates on their fastenings with every
    other coordinate fixed (:func:`antibend.analysis.modes.held_modes`).  The flexural shape
    is the lowest of them, above zero frequency, whose strain energy is mostly the bars' own:
    :math:`\psi^T K_\mathrm{bars}\psi / \omega^2 > 1/2` (mass-normalised :math:`\psi`).

    Parameters
    ----------
    omega : numpy.ndarray
        Held modes' angular frequencies (..., n) [rad/s], ascending.
    phi : numpy.ndarray
        Their mass-normalised shapes (..., n_coordinates, n) (zero outside the bars).
    bars_stiffness : numpy.ndarray
        The bars' own stiffness over the same coordinates (..., n_coordinates, n_coordinates) [N/m].

    Returns
    -------
    omega : numpy.ndarray
        The flexural shape's angular frequency (...) [rad/s]; NaN where none qualifies.
    psi : numpy.ndarray
        The shape (..., n_coordinates), mass-normalised; zero where none qualifies.
    strain_share : numpy.ndarray
        Its strain-energy share in the bars' own stiffness (...) [-]; NaN where none.
    """
    omega = np.asarray(omega, float)
    phi = np.asarray(phi, float)
    strain = np.einsum("...ij,...ij->...j", phi, np.asarray(bars_stiffness, float) @ phi)  # diag(ψᵀ K ψ)
    w2 = omega**2
    positive = omega > 1e-6 * np.maximum(omega.max(axis=-1, keepdims=True), 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(positive, strain / np.where(positive, w2, 1.0), 0.0)
    ok = positive & (s > MIXED_THRESHOLD)
    has = ok.any(axis=-1)
    first = ok.argmax(axis=-1)
    w = np.take_along_axis(omega, first[..., None], axis=-1)[..., 0]
    psi = np.take_along_axis(phi, first[..., None, None], axis=-1)[..., 0]
    share = np.take_along_axis(s, first[..., None], axis=-1)[..., 0]
    return np.where(has, w, np.nan), np.where(has[..., None], psi, 0.0), np.where(has, share, np.nan)


def shape_share(phi, mass, psi) -> np.ndarray:
    r"""Kinetic-energy share :math:`(\phi_r^T M \psi)^2` of a mass-normalised shape ``psi`` in every mode.

    Parameters
    ----------
    phi : numpy.ndarray
        Mass-normalised modes (..., n, n_modes).
    mass : numpy.ndarray
        Mass matrix (..., n, n) [kg].
    psi : numpy.ndarray
        The shape (..., n), mass-normalised (or zero).

    Returns
    -------
    numpy.ndarray
        (..., n_modes) [-]; they sum to at most one over the modes.
    """
    mpsi = np.einsum("...ij,...j->...i", np.asarray(mass, float), np.asarray(psi, float))
    return np.einsum("...ir,...i->...r", np.asarray(phi, float), mpsi) ** 2


def follow_codes(tracked_mode, identity: Identity) -> np.ndarray:
    """Index into :data:`FOLLOWS` of how a tracked mode stands to the identity of its character.

    Parameters
    ----------
    tracked_mode : array_like
        Index of the continued branch's mode at each design (designs' shape).
    identity : Identity
        The identity of the branch's character at the same designs.

    Returns
    -------
    numpy.ndarray
        0 ``branch``, 1 ``character``, 2 ``mixed``, 3 ``none`` (int8, designs' shape).
    """
    same = np.asarray(tracked_mode) == np.asarray(identity.mode)
    code = np.where(same, 0, 1)
    code = np.where(identity.mixed, 2, code)
    return np.where(~identity.found, 3, code).astype(np.int8)


def octave_margin_hz(identities: Identities) -> np.ndarray:
    r"""The octave rule's margin :math:`f_\mathrm{flexure} - 2 f_\mathrm{bending}` [Hz], per design.

    The rule of the article's group's spring-model work (Apostol, Mazilu & Dumitriu,
    Technologies 2025, 13(1), 31, §1): the bars' bending at least one octave above the
    carbody's.  The bars' bending is their flexural mode between supports
    (:data:`BARS_FLEXURE`), the carbody's its first bending (:data:`CARBODY_BENDING`), each
    the mode holding most of its character.  NaN where the model has no flexural mode.

    Parameters
    ----------
    identities : Identities
        From :func:`identify_modes` (or a sweep's, a design evaluation's, a :class:`Modes`').

    Returns
    -------
    numpy.ndarray
        The margin (designs' shape) [Hz]; below zero the rule is broken.
    """
    return np.asarray(identities.bars_flexure.frequency_hz) - 2 * np.asarray(identities.carbody_bending.frequency_hz)
