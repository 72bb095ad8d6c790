"""Tolerances derived once and shared by the tests that compare two computations of the same poles."""

import numpy as np

#: Rounding of a pole, relative to the largest pole of its design: eig and the Newton refinement
#: are both backward stable, so each pole is off by about eps times the state matrix's norm,
#: ~ eps × ω_max (a margin of 64 on numpy's eps).
POLE_ROUNDING = 64 * np.finfo(float).eps


def damping_ratio_rounding(natural_frequency_hz: np.ndarray) -> np.ndarray:
    """Absolute rounding of each mode's damping ratio ζ = -Re(s)/|s| (shape of the input).

    A pole off by eps·ω_max leaves ζ off by about eps·ω_max/ω: a nearly undamped mode (ζ ~ 1e-7)
    is known to that absolute error, not to 1e-10 of itself.

    Parameters
    ----------
    natural_frequency_hz : numpy.ndarray
        (designs..., modes) undamped frequencies [Hz].

    Returns
    -------
    numpy.ndarray
        ``POLE_ROUNDING × f_max / f`` per mode [-].
    """
    f = np.asarray(natural_frequency_hz)
    return POLE_ROUNDING * np.nanmax(f, axis=-1, keepdims=True) / f


def share_rounding(natural_frequency_hz: np.ndarray) -> np.ndarray:
    """Absolute rounding of each mode's energy shares (shape of the input).

    A share is a squared component of a unit mode vector.  A change of eps in the matrices
    (eps·ω_max² in K̃) turns a mode vector by about eps·ω_max²/gap, the gap being the distance of
    ω² to the design's nearest other ω²; a share moves by at most twice that.

    Parameters
    ----------
    natural_frequency_hz : numpy.ndarray
        (designs..., modes) undamped frequencies [Hz], all the design's modes.

    Returns
    -------
    numpy.ndarray
        ``2 × POLE_ROUNDING × f_max² / gap`` per mode [-] (inf for a repeated frequency).
    """
    w2 = np.asarray(natural_frequency_hz, dtype=float) ** 2
    gaps = np.abs(w2[..., :, None] - w2[..., None, :])
    n = w2.shape[-1]
    gaps[..., np.arange(n), np.arange(n)] = np.inf
    with np.errstate(divide="ignore"):
        return 2 * POLE_ROUNDING * np.nanmax(w2, axis=-1, keepdims=True) / gaps.min(axis=-1)
