r"""Whether a calibration explains its data: the checks of a fit and its verdict.

A least-squares fit always returns numbers; whether they mean anything is judged
here, from quantities that do not depend on the optimiser's own claims:

* **the residual left, in units of the noise**: the root mean square of the FRF
  residuals weighted by the measured values' standard deviations
  (:mod:`antibend.calibration.noise`),
  :math:`\nu = \sqrt{\sum_i (r_i/\sigma_i)^2/(m - p)}`, before and after the fit.  A
  model that explains the data to their noise leaves :math:`\nu \approx 1`; a model of
  another structure, or a fit stuck far from the data, leaves many times that;
* **the modes**: the modes identified from the data (LSCF poles, LSFD shapes, see
  :func:`antibend.calibration.fit.identify_modes`) paired each with the model mode of
  largest MAC within half its frequency, and the pair's MAC and frequency error
  (acceptance by MAC and frequency is the common practice of model updating:
  Friswell & Mottershead, *Finite Element Model Updating in Structural Dynamics*,
  Kluwer, 1995, ch. 3; Allemang, *The modal assurance criterion – twenty years of use
  and abuse*, Sound and Vibration 37(8), 2003);
* **the bounds**: an estimate on a bound is where the optimiser was stopped, not a
  minimum; an interval reaching past a bound is not an interval the bounds allow;
* **identifiability**: the condition number of the column-scaled, weighted Jacobian
  (the ratio of its largest to smallest singular value) and the correlation of the
  estimates; parameters the data cannot separate have no finite interval;
* **the optimiser**: a fit that ran out of evaluations has not converged.

A fit failing any check is *rejected*, with every reason; the thresholds are those of
:class:`Criteria` and may be changed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from antibend.parameters import ParameterError, check_number

__all__ = ["Criteria", "FitQuality", "ModePairs", "pair_modes"]


@dataclass(frozen=True)
class Criteria:
    """The thresholds a fit must meet to be accepted.

    Parameters
    ----------
    max_residual : float
        Largest normalised residual :math:`\\nu` after the fit (residual rms over the
        noise's standard deviation) [-]; 2 allows a residual variance four times the
        noise's, which :math:`m \\ge 100` residuals of noise alone exceed with a
        probability below 1e-30 (:math:`P(\\chi^2_m > 4m) \\le e^{-m(3 - \\ln 4)/2}`, the
        Chernoff bound).
    min_mac : float
        Least MAC of every identified mode with its model partner, in (0, 1] [-].
    max_frequency_error : float
        Largest relative frequency error of every paired mode, > 0 [-].
    max_condition : float
        Largest condition number of the column-scaled Jacobian, > 1 [-] (above it the
        data do not separate the parameters).
    """

    max_residual: float = 2.0
    min_mac: float = 0.9
    max_frequency_error: float = 0.05
    max_condition: float = 1e6

    def __post_init__(self):
        check_number("max_residual", self.max_residual, low=0.0, low_open=True)
        check_number("min_mac", self.min_mac, low=0.0, high=1.0, low_open=True)
        check_number("max_frequency_error", self.max_frequency_error, low=0.0, low_open=True)
        check_number("max_condition", self.max_condition, low=1.0, low_open=True)


@dataclass(frozen=True)
class ModePairs:
    """Identified (measured) modes, each with its model partner.

    Attributes
    ----------
    measured_frequency_hz, measured_damping_ratio : numpy.ndarray
        (n,) identified natural frequencies [Hz] and damping ratios [-].
    model_frequency_hz, model_damping_ratio : numpy.ndarray
        (n,) the partners' [Hz], [-] (NaN: no model mode within half the frequency).
    mac : numpy.ndarray
        (n,) MAC of each pair at the response points [-] (0: no partner).
    """

    measured_frequency_hz: np.ndarray
    measured_damping_ratio: np.ndarray
    model_frequency_hz: np.ndarray
    model_damping_ratio: np.ndarray
    mac: np.ndarray

    @property
    def frequency_error(self) -> np.ndarray:
        """(n,) relative frequency error of each pair, model over measured minus one [-]."""
        return self.model_frequency_hz / self.measured_frequency_hz - 1


def pair_modes(identified, frequency_hz, damping_ratio, shapes) -> ModePairs:
    """Pair every identified mode with the model mode of largest MAC within half its frequency.

    Parameters
    ----------
    identified : antibend.calibration.fit.IdentifiedModes
        The modes identified from the data.
    frequency_hz, damping_ratio : numpy.ndarray
        (n_modes,) the model's natural frequencies [Hz] and damping ratios [-].
    shapes : numpy.ndarray
        (n_points, n_modes) the model's complex shapes at the response points.

    Returns
    -------
    ModePairs
    """
    from antibend.analysis.correlation import mac

    f_id = np.asarray(identified.frequency_hz, float)
    values = mac(identified.shapes, shapes)  # (n_identified, n_modes)
    near = np.abs(np.asarray(frequency_hz)[None, :] - f_id[:, None]) <= 0.5 * f_id[:, None]
    scored = np.where(near, values, -1.0)
    pick = np.argmax(scored, axis=1)
    found = scored[np.arange(len(f_id)), pick] >= 0
    take = np.where(found, pick, 0)
    return ModePairs(
        f_id,
        np.asarray(identified.damping_ratio, float),
        np.where(found, np.asarray(frequency_hz)[take], np.nan),
        np.where(found, np.asarray(damping_ratio)[take], np.nan),
        np.where(found, values[np.arange(len(f_id)), take], 0.0),
    )


@dataclass(frozen=True)
class FitQuality:
    """The checks of a fit and its verdict (module docstring).

    Attributes
    ----------
    accepted : bool
        Whether every check passed.
    reasons : tuple of str
        Why the fit is rejected, one sentence each (empty if accepted).
    criteria : Criteria
        The thresholds applied.
    normalised_residual_initial, normalised_residual : float
        :math:`\\nu` at the start and at the estimates [-].  Each is the weighted residuals' RMS over the
        degrees of freedom they keep, so that 1 is the noise for a right model: at the start
        nothing is fitted (:math:`\\sqrt{\\|r\\|^2/m}`), at the estimates :math:`p` parameters are
        (:math:`\\sqrt{\\|r\\|^2/(m - p)}`, the :math:`s` of the intervals).
    converged : bool
        The optimiser met a convergence test (not the evaluation limit) and no estimate is on a bound.
    stop : str
        What the optimiser reported.
    at_bound : tuple of str
        Keys whose estimate is on a bound.
    beyond_bound : tuple of str
        Keys whose 95 % interval reaches past a bound.
    condition_number : float
        Of the column-scaled, weighted Jacobian at the estimates [-].
    modes_initial, modes : ModePairs or None
        Identified modes paired with the starting model's and the fitted model's (None: not identified).
    modes_note : str
        Why no modes were identified ("" if they were).
    """

    accepted: bool
    reasons: tuple[str, ...]
    criteria: Criteria
    normalised_residual_initial: float
    normalised_residual: float
    converged: bool
    stop: str
    at_bound: tuple[str, ...]
    beyond_bound: tuple[str, ...]
    condition_number: float
    modes_initial: ModePairs | None
    modes: ModePairs | None
    modes_note: str

    @property
    def verdict(self) -> str:
        """``"accepted"`` or ``"rejected"``."""
        return "accepted" if self.accepted else "rejected"

    def summary(self) -> str:
        """One line: the verdict and why.

        Returns
        -------
        str
            ``"accepted: residuals … times the noise (limit …), every check passed"``, or
            ``"rejected: "`` followed by the reasons, separated by ``"; "``.
        """
        if self.accepted:
            return (
                f"accepted: residuals {self.normalised_residual:.3g} times the noise (limit "
                f"{self.criteria.max_residual:g}), every check passed"
            )
        return "rejected: " + "; ".join(self.reasons)

    def to_pandas(self):
        """The paired modes, one row each: measured against the model before and after, with MAC.

        Returns
        -------
        pandas.DataFrame
            Columns ``measured_frequency_hz``, ``measured_damping_ratio`` and, for ``before`` and
            ``after``, ``model_<when>_frequency_hz``, ``model_<when>_damping_ratio``,
            ``frequency_error_<when>`` and ``mac_<when>`` ([Hz] and [-]); empty if no modes were
            identified.
        """
        import pandas as pd

        if self.modes is None:
            return pd.DataFrame()
        rows = {
            "measured_frequency_hz": self.modes.measured_frequency_hz,
            "measured_damping_ratio": self.modes.measured_damping_ratio,
        }
        for name, pairs in (("before", self.modes_initial), ("after", self.modes)):
            rows[f"model_{name}_frequency_hz"] = pairs.model_frequency_hz
            rows[f"model_{name}_damping_ratio"] = pairs.model_damping_ratio
            rows[f"frequency_error_{name}"] = pairs.frequency_error
            rows[f"mac_{name}"] = pairs.mac
        return pd.DataFrame(rows)


def judge(
    *,
    keys,
    units,
    estimate,
    ci_low,
    ci_high,
    low,
    high,
    on_bound,
    inseparable,
    status: int,
    message: str,
    evaluations: int,
    residual_initial: float,
    residual: float,
    singular_values,
    modes_initial: ModePairs | None,
    modes: ModePairs | None,
    modes_note: str,
    criteria: Criteria,
) -> FitQuality:
    """Apply ``criteria`` to a fit's numbers (the arguments are :func:`~antibend.calibration.fit.calibrate`'s).

    Parameters
    ----------
    keys, units : sequence of str
        Fitted keys and their units.
    estimate, ci_low, ci_high, low, high : numpy.ndarray
        Estimates, their 95 % interval and the bounds, in the keys' units.
    on_bound : sequence of str
        Keys whose estimate the optimiser left on a bound.
    inseparable : sequence of str
        Keys the data cannot separate.
    status : int
        :func:`scipy.optimize.least_squares` status (0: evaluation limit).
    message : str
        Its message.
    evaluations : int
        Residual evaluations made.
    residual_initial, residual : float
        Normalised residual at the start and at the estimates.
    singular_values : numpy.ndarray
        Of the column-scaled, weighted Jacobian.
    modes_initial, modes : ModePairs or None
        Paired modes before and after.
    modes_note : str
        Why there are no paired modes.
    criteria : Criteria
        Thresholds.
    """
    if not isinstance(criteria, Criteria):
        raise ParameterError("criteria", type(criteria).__name__, "must be a Criteria")
    reasons = []
    sv = np.asarray(singular_values, float)
    condition = float(sv[0] / sv[-1]) if sv[-1] > 0 else math.inf
    for k, e, lo, hi, u in zip(keys, estimate, low, high, units):
        if k in on_bound:
            side = "lower" if abs(e - lo) <= abs(e - hi) else "upper"
            reasons.append(
                f"{k} = {e:.6g} {u} is on its {side} bound ({lo:.6g}–{hi:.6g}): the data want it beyond; widen "
                "the bounds or free another parameter"
            )
    if not residual <= criteria.max_residual:
        reasons.append(
            f"the fit leaves residuals {residual:.3g} times the noise (limit {criteria.max_residual:g}; "
            f"{residual_initial:.3g} at the start): the model does not explain the data"
        )
    if modes is not None:
        for i in range(len(modes.mac)):
            f, fm, m = modes.measured_frequency_hz[i], modes.model_frequency_hz[i], modes.mac[i]
            if not np.isfinite(fm):
                reasons.append(f"the measured mode at {f:.4g} Hz has no model mode within half its frequency")
                continue
            err = fm / f - 1
            if m < criteria.min_mac or abs(err) > criteria.max_frequency_error:
                reasons.append(
                    f"the measured mode at {f:.4g} Hz is {fm:.4g} Hz in the model ({100 * err:+.1f} %, limit "
                    f"{100 * criteria.max_frequency_error:g} %), MAC {m:.2f} (least {criteria.min_mac:g})"
                )
    beyond = []
    for k, a, b, lo, hi, u in zip(keys, ci_low, ci_high, low, high, units):
        if k in on_bound or k in inseparable:
            continue
        slack = 1e-12 * max(abs(lo), abs(hi))  # rounding of the interval's ends, not a crossing
        if a < lo - slack or b > hi + slack:
            beyond.append(k)
            reasons.append(
                f"the 95 % interval of {k} ({a:.6g}–{b:.6g} {u}) reaches past its bounds ({lo:.6g}–{hi:.6g})"
            )
    if inseparable or condition > criteria.max_condition:
        names = ", ".join(inseparable) if inseparable else ", ".join(keys)
        reasons.append(
            f"the data cannot separate {names} (condition number {condition:.3g}, limit {criteria.max_condition:g})"
        )
    if status == 0:
        reasons.append(
            f"the optimiser reached its evaluation limit (max_evaluations, --max-evaluations) after {evaluations} "
            "batched evaluations without converging"
        )
    converged = status > 0 and not on_bound
    return FitQuality(
        accepted=not reasons,
        reasons=tuple(reasons),
        criteria=criteria,
        normalised_residual_initial=float(residual_initial),
        normalised_residual=float(residual),
        converged=bool(converged),
        stop=message,
        at_bound=tuple(on_bound),
        beyond_bound=tuple(beyond),
        condition_number=condition,
        modes_initial=modes_initial,
        modes=modes,
        modes_note=modes_note,
    )
