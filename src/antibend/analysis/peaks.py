r"""Exact maxima of ``|H|``: every peak in a band, and the carbody bending peak.

The maxima are roots of the analytic derivative :math:`d|H|^2/d\omega`, found
by Brent's method between grid points that bracket them, never read off a grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from antibend.analysis.frf import _response_and_slope, _transfer_by, crowded_frequencies, excitation_vector, point_rows
from antibend.analysis.modes import natural_modes
from antibend.analysis.results import ModeNotFound, Peak

from ..model.system import System
from ..parameters import ParameterError

__all__ = ["PEAK_WINDOW", "Peaks", "carbody_bending_peak", "response_peaks"]


@dataclass(frozen=True)
class Peaks(Sequence):
    """The maxima of one FRF magnitude, ascending in frequency; a sequence of :class:`Peak`.

    Parameters
    ----------
    peaks : tuple of Peak
        The maxima, ascending in frequency.
    output : str
        Output point name.
    quantity : str
        ``"displacement"`` [m/m] or ``"acceleration"`` [(m/s²)/m].
    excitation : str
        Description of the input amplitudes.
    band_hz : (float, float)
        Band searched [Hz].
    system : str
        Description of the model (bars, fidelity).
    """

    peaks: tuple[Peak, ...]
    output: str
    quantity: str
    excitation: str
    band_hz: tuple[float, float]
    system: str = ""

    def __len__(self) -> int:
        return len(self.peaks)

    def __getitem__(self, index):
        return self.peaks[index]

    @property
    def frequency_hz(self) -> np.ndarray:
        """Peak frequencies [Hz]."""
        return np.array([p.frequency_hz for p in self.peaks], dtype=float)

    @property
    def magnitude(self) -> np.ndarray:
        """``|H|`` at each peak [m/m or (m/s²)/m]; inf at an undamped resonance."""
        return np.array([p.magnitude for p in self.peaks], dtype=float)

    def to_pandas(self):
        """A :class:`pandas.DataFrame` with columns ``frequency_hz`` [Hz] and ``magnitude``.

        ``attrs`` names the output, quantity, excitation, band and model.
        """
        import pandas as pd

        frame = pd.DataFrame({"frequency_hz": self.frequency_hz, "magnitude": self.magnitude})
        frame.index.name = "peak"
        frame.attrs.update(
            output=self.output,
            quantity=self.quantity,
            excitation=self.excitation,
            band_hz=self.band_hz,
            system=self.system,
        )
        return frame

    def __repr__(self) -> str:
        rows = ", ".join(f"{p.frequency_hz:.6g} Hz" for p in self.peaks)
        return f"Peaks({self.output}, {self.quantity}: {rows or 'none'})"


def response_peaks(
    system: System,
    point="carbody centre",
    excitation="symmetric",
    f_min: float = 0.1,
    f_max: float = 100.0,
    quantity: str = "displacement",
) -> Peaks:
    """Every local maximum of ``|H|`` at ``point`` between ``f_min`` and ``f_max``.

    A grid that is dense around every damped pole brackets each maximum; the
    maximum itself is the root of :math:`d|H|^2/d\\omega = 2\\,\\mathrm{Re}(\\bar H\\,
    dH/d\\omega)` (Brent's method, to ~1e-12 relative), with the derivative from the
    same factorisation as ``H``.  In an undamped system every resonance is a pole:
    the peaks are then the natural frequencies, with infinite magnitude.

    Parameters
    ----------
    system : System
        The assembled model.
    point : str or Point
        Output: a name from ``system.points`` or a :class:`~antibend.model.bodies.Point`.
    excitation : str or sequence
        ``"symmetric"``, ``"antisymmetric"`` or one complex amplitude per input
        (:func:`antibend.analysis.frf.excitation_vector`).
    f_min, f_max : float
        Band searched [Hz], ``0 <= f_min < f_max``.
    quantity : {"displacement", "acceleration"}
        Maxima of the displacement FRF [m/m] or of the acceleration FRF [(m/s²)/m].

    Returns
    -------
    Peaks
        Ascending in frequency.

    Examples
    --------
    >>> from antibend import build_system, reference_vehicle
    >>> peaks = response_peaks(build_system(reference_vehicle(), "none"), f_max=30.0)
    >>> [round(p.frequency_hz, 2) for p in peaks]
    [1.31, 8.04]
    """
    if not (np.isfinite(f_min) and np.isfinite(f_max) and 0 <= f_min < f_max):
        raise ParameterError("f_min, f_max", (f_min, f_max), "must satisfy 0 <= f_min < f_max, finite [Hz]")
    if quantity not in ("displacement", "acceleration"):
        raise ParameterError("quantity", quantity, "must be displacement or acceleration")
    f_min, f_max = float(f_min), float(f_max)
    u, description = excitation_vector(system, excitation)
    rows, (name,) = point_rows(system, [point], argument="point")
    row = rows[0]
    modes = natural_modes(system)
    if not np.any(system.damping):
        # H(w) = sum_i r_i / (w_i^2 - w^2): a pole is a peak unless its residue vanishes.
        residue = (row @ modes.shapes) * (modes.shapes.T @ (system.input_stiffness @ u))
        seen = np.abs(residue) > 1e-12 * np.abs(residue).max()
        fn = modes.natural_frequency_hz
        keep = seen & (fn > 0) & (fn >= f_min) & (fn <= f_max)
        return Peaks(
            tuple(Peak(float(f), float("inf"), name) for f in fn[keep]),
            name,
            quantity,
            description,
            (f_min, f_max),
            system.name,
        )
    f = crowded_frequencies(f_min, f_max, modes.damped_frequency_hz, modes.damping_ratio)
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
    return Peaks(tuple(peaks), name, quantity, description, (f_min, f_max), system.name)


#: A peak belongs to a damped mode when it lies within this many ``|Re s|`` of the mode's
#: damped frequency ``Im s`` (a half-bandwidth is ``|Re s|``); farther maxima belong to other modes.
#: An isolated base-excited mode peaks within 0.16 ``|Re s|`` of ``Im s`` even at zeta = 0.5.
PEAK_WINDOW = 1.0


def carbody_bending_peak(system: System) -> Peak:
    """The peak of the carbody-centre FRF belonging to the carbody bending mode.

    The mode is the lowest labelled ``carbody bending``; its peak is the FRF
    maximum (exact, by root-finding) nearest to its damped frequency, within
    :data:`PEAK_WINDOW` half-bandwidths of it.

    Parameters
    ----------
    system : System
        A carbody–bars model (:func:`antibend.model.arrangements.build_system`) with
        damping.

    Raises
    ------
    ModeNotFound
        No mode is labelled ``carbody bending``, or no maximum lies in its window.
    """
    modes = natural_modes(system)
    i = modes.find("carbody bending")
    target, zeta = modes.damped_frequency_hz[i], np.nan_to_num(modes.damping_ratio[i])
    # |Re s| from the damped frequency and the damping ratio: Im s = |s| sqrt(1 - zeta^2).
    half_bandwidth = target * zeta / np.sqrt(1 - zeta**2) if zeta < 1 else np.inf
    peaks = response_peaks(system, "carbody centre", f_min=0.1, f_max=max(100.0, 2 * target))
    near = [p for p in peaks if abs(p.frequency_hz - target) <= PEAK_WINDOW * half_bandwidth + 1e-12 * target]
    if not near or zeta >= 1:
        raise ModeNotFound(
            f"|H_c(l_c/2)| has no maximum within {PEAK_WINDOW:g} half-bandwidths of the carbody bending mode "
            f"({target:.4g} Hz) for these parameters"
        )
    return min(near, key=lambda p: abs(p.frequency_hz - target))
