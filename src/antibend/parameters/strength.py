r"""What a bar must withstand: the strength criteria of the bars and their cited defaults.

:class:`StrengthCriteria` holds the numbers a designer signs for, apart from the vehicle: the
steel and its yield stress, the safety factors on yield and on buckling, the peak factor of the
random stress, the S–N detail, the service life and the payload.  Every default is a published
value or says it is an assumption; a designer sets their own (``--criterion KEY=VALUE``).

* ``steel`` — the grade of EN 10025-2:2019 (S235, S275, S355); its minimum yield stress falls
  with the nominal thickness (the diameter of a solid round bar), EN 10025-2 Table 7:
  :func:`yield_stress` (``yield_stress_pa`` replaces it);
* ``yield_safety_factor`` — 1.15, the safety factor ``S1`` on the yield stress of EN 12663-1:2010
  (structural requirements of railway vehicle bodies) for a design validated by calculation and test;
* ``peak_factor`` — 3: the largest stress taken as ``static + 3 sigma`` of the random stress
  (the three-sigma level of a Gaussian process, exceeded 0.27 % of the time; Wirsching, Paez &
  Ortiz, *Random Vibrations: Theory and Practice*, Wiley, 1995, §3);
* ``buckling_safety_factor`` — 1.5 on the elastic critical load, the safety factor ``S3`` of
  EN 12663-1:2010 for the stability of vehicle-body members (the value of its ultimate factor
  ``S2`` as well);
* ``detail_category_mpa`` — 80 MPa with ``fatigue_material_factor`` 1.35 and ``fatigue_load_factor``
  1.0: EN 1993-1-9:2005 Table 8.4, a transverse attachment welded to the bar (length ≤ 50 mm: a
  support's lug), and its Table 3.1 for a safe-life, high-consequence detail.  The plain rolled
  bar is category 160 (Table 8.1); **set the detail your bars' fastenings actually have**;
* ``service_hours`` — 120 000 running hours: 30 years, the usual design life of a passenger
  vehicle body, of 4 000 running hours each (an assumption: use the operator's);
* ``payload_mass_kg`` — 6 400 kg, 80 seated passengers of 80 kg each (EN 15663:2017, the
  conventional mass of a passenger; the 80 seats are an assumption), spread along the carbody;
* ``compressive_load_n`` — 0: a share of compression the user adds to one bar's (e.g. from the
  carbody's proof load cases of EN 12663-1, which this vertical model does not have);
* ``displacement_ratio_limit`` — unset: the optional limit on the bars' mid-span rms
  displacement over the carbody centre's (no standard sets one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from antibend.parameters.errors import ParameterError
from antibend.parameters.validation import check_assignment, check_choice, check_number, unknown_key

__all__ = ["CONSTRAINTS", "DETAIL_CATEGORIES_MPA", "STEELS", "StrengthCriteria", "parse_criterion", "yield_stress"]

#: Minimum yield stress of EN 10025-2:2019 Table 7 [MPa] for the nominal thicknesses up to each
#: bound [mm] (a solid round bar's thickness is its diameter).
_THICKNESS_MM = (16, 40, 63, 80, 100, 150, 200, 250)
STEELS = {
    "S235": (235, 225, 215, 215, 215, 195, 185, 175),
    "S275": (275, 265, 255, 245, 235, 225, 215, 205),
    "S355": (355, 345, 335, 325, 315, 295, 285, 275),
}
#: The detail categories of EN 1993-1-9:2005, Tables 8.1–8.10 [MPa].
DETAIL_CATEGORIES_MPA = (160, 140, 125, 112, 100, 90, 80, 71, 63, 56, 50, 45, 40, 36)
#: The strength constraints of ``antibend design``: ``stress``, ``buckling``, ``fatigue`` on by default.
CONSTRAINTS = ("stress", "buckling", "fatigue", "displacement")


def yield_stress(steel: str, diameter_m) -> np.ndarray:
    """Minimum yield stress of ``steel`` for bars of ``diameter_m`` [Pa] (EN 10025-2:2019 Table 7).

    Parameters
    ----------
    steel : str
        Grade, one of :data:`STEELS`.
    diameter_m : array_like
        Bar diameter, the nominal thickness of a solid round bar [m], at most 250 mm.

    Returns
    -------
    numpy.ndarray
        The minimum yield stress [Pa], of the shape of ``diameter_m``.

    Raises
    ------
    ParameterError
        For an unknown grade, or a bar thicker than the table's 250 mm.
    """
    check_choice("steel", steel, tuple(STEELS))
    d_mm = np.asarray(diameter_m, float) * 1e3
    if np.any(d_mm > _THICKNESS_MM[-1]):
        raise ParameterError(
            "bars.diameter",
            float(np.max(d_mm)) / 1e3,
            f"has no yield stress in EN 10025-2 above {_THICKNESS_MM[-1]} mm: give yield_stress_pa",
        )
    idx = np.searchsorted(np.asarray(_THICKNESS_MM, float), d_mm, side="left")
    return np.asarray(STEELS[steel], float)[idx] * 1e6


#: The criteria that may be left unset (None).
_OPTIONAL = ("yield_stress_pa", "displacement_ratio_limit")


@dataclass(frozen=True)
class StrengthCriteria:
    """The bars' strength criteria (see the module docstring for each default and its source).

    Parameters
    ----------
    steel : str
        Steel grade of EN 10025-2 (``S235``, ``S275``, ``S355``).
    yield_stress_pa : float or None
        Yield stress [Pa]; None: the grade's for the bar's diameter.
    yield_safety_factor : float
        Safety factor on the yield stress [-].
    peak_factor : float
        ``k`` of the largest stress ``static + k sigma_rms`` [-].
    buckling_safety_factor : float
        Required critical load over the largest compression [-].
    detail_category_mpa : float
        EN 1993-1-9 detail category [MPa].
    fatigue_material_factor : float
        ``gamma_Mf`` [-].
    fatigue_load_factor : float
        ``gamma_Ff`` [-].
    service_hours : float
        Running hours the bars must last [h].
    payload_mass_kg : float
        Payload spread along the carbody [kg].
    compressive_load_n : float
        Further compression of one bar [N].
    displacement_ratio_limit : float or None
        Largest bars' mid-span over carbody-centre rms displacement [-]; None: no limit.
    """

    steel: str = "S355"
    yield_stress_pa: float | None = None
    yield_safety_factor: float = 1.15
    peak_factor: float = 3.0
    buckling_safety_factor: float = 1.5
    detail_category_mpa: float = 80.0
    fatigue_material_factor: float = 1.35
    fatigue_load_factor: float = 1.0
    service_hours: float = 120_000.0
    payload_mass_kg: float = 6_400.0
    compressive_load_n: float = 0.0
    displacement_ratio_limit: float | None = None

    def __post_init__(self):
        check_choice("steel", self.steel, tuple(STEELS))
        checks = {
            "yield_stress_pa": dict(low=1e6, high=1e10, unit="Pa"),
            "yield_safety_factor": dict(low=1.0, high=10.0),
            "peak_factor": dict(low=0.0, high=10.0),
            "buckling_safety_factor": dict(low=1.0, high=100.0),
            "fatigue_material_factor": dict(low=1.0, high=10.0),
            "fatigue_load_factor": dict(low=1.0, high=10.0),
            "service_hours": dict(low=0.0, low_open=True, high=1e7, unit="h"),
            "payload_mass_kg": dict(low=0.0, high=1e7, unit="kg"),
            "compressive_load_n": dict(low=0.0, high=1e10, unit="N"),
            "displacement_ratio_limit": dict(low=0.0, low_open=True, high=1e6),
        }
        for key, kw in checks.items():
            value = getattr(self, key)
            if value is None and key in _OPTIONAL:
                continue
            object.__setattr__(self, key, check_number(key, value, **kw))
        if self.detail_category_mpa not in DETAIL_CATEGORIES_MPA:
            raise ParameterError(
                "detail_category_mpa",
                self.detail_category_mpa,
                "must be a detail category of EN 1993-1-9: " + ", ".join(map(str, DETAIL_CATEGORIES_MPA)) + " [MPa]",
            )

    def yield_stress(self, diameter_m) -> np.ndarray:
        """The yield stress of bars of ``diameter_m`` [Pa]: ``yield_stress_pa``, or the grade's.

        Parameters
        ----------
        diameter_m : array_like
            Bar diameter [m].

        Returns
        -------
        numpy.ndarray
            The yield stress [Pa], of the shape of ``diameter_m``.
        """
        if self.yield_stress_pa is not None:
            return np.full(np.shape(diameter_m), self.yield_stress_pa)
        return yield_stress(self.steel, diameter_m)

    def allowed_stress(self, diameter_m) -> np.ndarray:
        """Yield stress over its safety factor [Pa].

        Parameters
        ----------
        diameter_m : array_like
            Bar diameter [m].

        Returns
        -------
        numpy.ndarray
            The allowed stress [Pa], of the shape of ``diameter_m``.
        """
        return self.yield_stress(diameter_m) / self.yield_safety_factor

    def updated(self, **changes) -> StrengthCriteria:
        """These criteria with ``changes`` (checked again).

        Parameters
        ----------
        **changes
            Field names and new values.

        Returns
        -------
        StrengthCriteria
            New criteria, the other fields as in these.
        """
        names = {f.name for f in fields(self)}
        for key in changes:
            if key not in names:
                raise unknown_key(key, names, "criterion")
        return replace(self, **changes)

    def describe(self) -> dict[str, str]:
        """Each criterion as text, for the outputs.

        Returns
        -------
        dict of str
            Field name → its value as text (``"unset"`` for None, numbers as ``:g``).
        """
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            out[f.name] = "unset" if v is None else (v if isinstance(v, str) else f"{v:g}")
        return out


def parse_criterion(text: str, option: str = "--criterion") -> tuple[str, object]:
    """``KEY=VALUE`` of a :class:`StrengthCriteria` field, the value as its type.

    Parameters
    ----------
    text : str
        ``KEY=VALUE`` (``steel=S275``, ``detail_category_mpa=71``, ``yield_stress_pa=unset``).
    option : str
        Option named in the errors.

    Returns
    -------
    key : str
        The field name.
    value : str, float or None
        The text for ``steel``; None for ``unset``/``none`` given to an optional field; else a
        finite float.
    """
    names = [f.name for f in fields(StrengthCriteria)]
    key, value = check_assignment(option, text, names, "must be KEY=VALUE, e.g. detail_category_mpa=71")
    if key == "steel":
        return key, value
    if value.lower() in ("unset", "none") and key in _OPTIONAL:
        return key, None
    try:
        number = float(value)
    except ValueError:
        raise ParameterError(option, text, f"{key} must be a number") from None
    if not math.isfinite(number):
        raise ParameterError(option, text, f"{key} must be a finite number")
    return key, number
