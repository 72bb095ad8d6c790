"""Physical parameters of the carbody – anti-bending bars system.

Every quantity is a field of a frozen dataclass whose metadata carries its unit,
a one-line description and the range it may take.  Validation happens once, when
the dataclass is built, and raises :class:`ParameterError` naming the key
(``section.field``), the value and what is allowed.

The sections and their symbols follow Apostol, Mazilu & Dumitriu, *Study on the
dynamic response of the carbody–anti-bending bars system* (see
docs/model.md for the corrected model).
"""

from __future__ import annotations

import difflib
import functools
import math
import numbers
from dataclasses import dataclass, field, fields
from typing import Any

__all__ = [
    "Bars",
    "Bogie",
    "Carbody",
    "Fastening",
    "MissingExtra",
    "ParameterError",
    "require",
    "check_choice",
    "check_positive",
    "unknown_key",
    "Suspension",
    "Vehicle",
    "parameter_keys",
    "sections",
]


class ParameterError(ValueError):
    """A parameter has a value outside its allowed range.

    Parameters
    ----------
    key : str
        Dotted key of the parameter, ``section.field``.
    value : object
        The offending value.
    allowed : str
        Human-readable statement of what is allowed.
    """

    def __init__(self, key: str, value: Any, allowed: str):
        self.key = key
        self.value = value
        self.allowed = allowed
        super().__init__(f"{key} = {value!r}: {allowed}")


class MissingExtra(ParameterError):
    """A feature needs an optional package that is not installed.

    Parameters
    ----------
    feature : str
        What needs it, e.g. ``"--scheduler"``.
    module : str
        The missing importable module, e.g. ``"distributed"``.
    extra : str
        The package extra that installs it, e.g. ``"sweep"``.
    """

    def __init__(self, feature: str, module: str, extra: str):
        ValueError.__init__(self, f"{feature} needs the optional package {module}: pip install 'antibend[{extra}]'")
        self.key, self.value, self.allowed = feature, module, f"installed with the {extra} extra"


def require(module: str, feature: str, extra: str):
    """Import ``module`` or raise :class:`MissingExtra` naming ``feature`` and the ``extra`` that installs it.

    Parameters
    ----------
    module : str
        Module to import.
    feature : str
        What needs it (an argument or flag).
    extra : str
        The package extra that installs it.
    """
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtra(feature, module, extra) from None


def _closest(name, candidates, cutoff: float) -> str | None:
    close = difflib.get_close_matches(str(name), [str(c) for c in candidates], n=1, cutoff=cutoff)
    return close[0] if close else None


def check_choice(key: str, value, choices):
    """``value`` if it is one of ``choices``; else ParameterError listing them, with the closest.

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    choices : sequence of str
        The allowed values.
    """
    if value in choices:
        return value
    close = _closest(value, choices, 0.4)
    hint = f"; did you mean {close}?" if close else ""
    raise ParameterError(key, value, f"must be one of {', '.join(map(str, choices))}{hint}")


def check_positive(key: str, value, unit: str = "") -> float:
    """``value`` as a float if it is a finite number > 0; else ParameterError naming ``key`` (and ``unit``).

    Parameters
    ----------
    key : str
        Name of the argument (for the error message).
    value : object
        The value given.
    unit : str
        Unit, for the message (e.g. ``"m/s"``).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (math.isfinite(value) and value > 0):
        raise ParameterError(key, value, "must be a finite number > 0" + (f" [{unit}]" if unit else ""))
    return float(value)


def unknown_key(key: str, candidates, option: str | None = None) -> ParameterError:
    """The error for a parameter key not in ``candidates``, suggesting the closest one.

    Parameters
    ----------
    key : str
        The key given.
    candidates : iterable of str
        The known keys.
    option : str, optional
        Flag that gave the key (named in the message instead of the key).
    """
    close = _closest(key, candidates, 0.5)
    hint = f"did you mean {close}?" if close else f"known keys: {', '.join(sorted(candidates))}"
    return ParameterError(option or key, key if option else "(unknown key)", f"is not a parameter; {hint}")


# Range kinds used in field metadata.
POSITIVE = "a finite number > 0"
NONNEGATIVE = "a finite number >= 0"
POSITIVE_OR_INF = "a number > 0, or inf"
OPTIONAL = " (or leave it unset)"


def _param(default, unit: str, doc: str, check: str = POSITIVE):
    return field(default=default, metadata={"unit": unit, "doc": doc, "check": check})


def _check_value(key: str, value: Any, check: str) -> float | None:
    """Return ``value`` as a float after checking it against ``check``."""
    optional = check.endswith(OPTIONAL)
    if value is None:
        if optional:
            return None
        raise ParameterError(key, value, f"must be {check}")
    # numbers.Real: numpy scalars (np.float32(1e9), np.int64(3)) are numbers too
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(key, value, f"must be a number, {check.removesuffix(OPTIONAL)}")
    value = float(value)
    base = check.removesuffix(OPTIONAL)
    if math.isnan(value):
        raise ParameterError(key, value, f"must be {check}")
    if base == POSITIVE and not (math.isfinite(value) and value > 0):
        raise ParameterError(key, value, f"must be {check}")
    if base == NONNEGATIVE and not (math.isfinite(value) and value >= 0):
        raise ParameterError(key, value, f"must be {check}")
    if base == POSITIVE_OR_INF and not value > 0:
        raise ParameterError(key, value, f"must be {check}")
    return value


class _Section:
    """Mixin: validate and coerce every field on construction."""

    section: str = ""

    def __post_init__(self):
        for f in fields(self):
            checked = _check_value(f"{self.section}.{f.name}", getattr(self, f.name), f.metadata["check"])
            object.__setattr__(self, f.name, checked)


@dataclass(frozen=True)
class Carbody(_Section):
    """The carbody, a free–free Euler–Bernoulli beam.

    Parameters
    ----------
    mass : float
        Carbody mass ``m_c`` [kg].
    length : float
        Carbody length ``l_c`` [m].
    bending_stiffness : float
        Bending stiffness ``E_c I_c`` [N m²].
    material_damping : float
        Kelvin–Voigt structural damping relative to the Young's modulus,
        ``mu_c / E_c`` [s]; the modal damping of every bending mode is this times
        its modal stiffness.
    """

    section = "carbody"
    mass: float = _param(34_000.0, "kg", "carbody mass m_c")
    length: float = _param(26.4, "m", "carbody length l_c")
    bending_stiffness: float = _param(3.158e9, "N m^2", "bending stiffness E_c I_c")
    material_damping: float = _param(
        53.117e3 / 88.998e6, "s", "structural damping mu_c/E_c (modal damping / modal stiffness)", NONNEGATIVE
    )


@dataclass(frozen=True)
class Suspension(_Section):
    """Secondary suspension: one vertical Kelvin–Voigt group above each bogie.

    Parameters
    ----------
    vertical_stiffness : float
        Stiffness of one suspension group, the article's ``2 k_zc`` [N/m].
    vertical_damping : float
        Damping of one suspension group, the article's ``2 c_zc`` [N s/m].
    position_1, position_2 : float
        Positions ``l_c1`` and ``l_c2`` of the two groups from the carbody's left
        end [m].
    """

    section = "suspension"
    vertical_stiffness: float = _param(1.2e6, "N/m", "stiffness of one suspension group, 2 k_zc")
    vertical_damping: float = _param(34.28e3, "N s/m", "damping of one suspension group, 2 c_zc", NONNEGATIVE)
    position_1: float = _param(22.7, "m", "position l_c1 of suspension group 1 from the carbody's left end")
    position_2: float = _param(3.7, "m", "position l_c2 of suspension group 2 from the carbody's left end")


@dataclass(frozen=True)
class Bars(_Section):
    """The anti-bending bars (two identical bars moving together).

    Parameters
    ----------
    length : float
        Bar length ``l`` [m]; the bar spans its two supports.
    diameter : float
        Bar diameter ``d`` [m].
    youngs_modulus : float
        Young's modulus ``E`` [Pa].
    density : float
        Density ``rho_s`` [kg/m³].
    material_damping : float
        Structural damping ``mu / E`` [s]; modal damping over modal stiffness.
    lever_arm : float
        Distance ``h`` between the bars and the carbody neutral axis [m].
    centre_position : float or None
        Position of the bar centre from the carbody's left end [m]; ``None``
        keeps the bars centred on the carbody (``l_1,2 = l_c/2 ± l/2``).
    """

    section = "bars"
    length: float = _param(5.28, "m", "bar length l (distance between its supports)")
    diameter: float = _param(0.17, "m", "bar diameter d")
    youngs_modulus: float = _param(210e9, "Pa", "Young's modulus E")
    density: float = _param(7850.0, "kg/m^3", "density of the bar steel")
    material_damping: float = _param(
        860.0 / 30.33e6, "s", "structural damping mu/E (modal damping / modal stiffness)", NONNEGATIVE
    )
    lever_arm: float = _param(1.2, "m", "distance h from the bars to the carbody neutral axis")
    centre_position: float | None = _param(
        None, "m", "bar centre from the carbody's left end; unset keeps the bars centred", POSITIVE + OPTIONAL
    )

    @property
    def area(self) -> float:
        """Cross-section area ``pi d² / 4`` [m²]."""
        return math.pi * self.diameter**2 / 4

    @property
    def second_moment(self) -> float:
        """Second moment of area ``I = pi d⁴ / 64`` [m⁴]."""
        return math.pi * self.diameter**4 / 64

    @property
    def mass(self) -> float:
        """Mass of one bar ``rho_s A l`` [kg]."""
        return self.density * self.area * self.length

    @property
    def axial_stiffness(self) -> float:
        """Axial stiffness of one bar ``k = E A / l`` [N/m]."""
        return self.youngs_modulus * self.area / self.length


@dataclass(frozen=True)
class Fastening(_Section):
    """The elastic fastening of each bar end on its support.

    Parameters
    ----------
    vertical_stiffness : float
        Vertical stiffness ``k_z`` of one bar-end fastening [N/m]; 0 means no
        vertical coupling.
    longitudinal_factor : float
        ``K = k_x / k``, longitudinal fastening stiffness over the bar's axial
        stiffness [-]; ``inf`` is a rigid fastening.
    rotational_stiffness : float or None
        Rotational stiffness ``k_theta`` of one bar-end fastening [N m/rad];
        ``None`` derives it as ``k_z b² / 12`` with ``b = width_ratio * d``.
    width_ratio : float
        Fastening width over bar diameter, ``b / d`` [-].
    """

    section = "fastening"
    vertical_stiffness: float = _param(10e9, "N/m", "vertical stiffness k_z of one bar-end fastening", NONNEGATIVE)
    longitudinal_factor: float = _param(
        math.inf, "-", "K = k_x / k, longitudinal fastening over bar axial stiffness; inf is rigid", POSITIVE_OR_INF
    )
    rotational_stiffness: float | None = _param(
        None,
        "N m/rad",
        "rotational stiffness k_theta of one bar-end fastening; unset gives k_z b^2/12",
        NONNEGATIVE + OPTIONAL,
    )
    width_ratio: float = _param(1.3, "-", "fastening width over bar diameter, b/d")


@dataclass(frozen=True)
class Bogie(_Section):
    """One bogie of the full vehicle (both bogies are equal): a rigid frame on two wheelsets.

    Used only by the full-vehicle model (:func:`antibend.model.vehicle.build_vehicle_system`);
    the carbody – bars models ignore it.  The defaults are the bogie of the
    Manchester Benchmark coach (Iwnicki 1998, see
    :func:`antibend.parameters.presets.manchester_benchmark_bogie`), not the article's vehicle.

    Parameters
    ----------
    mass : float
        Bogie frame mass ``m_b`` [kg].
    pitch_inertia : float
        Pitch moment of inertia of the frame about its centre ``J_b`` [kg m²].
    wheelbase : float
        Distance between its two wheelsets ``2 a_b`` [m].
    axle_box_stiffness : float
        Vertical stiffness of the primary suspension of ONE axle box ``k_zw`` [N/m];
        a wheelset has two axle boxes, so one wheelset's primary stiffness is
        ``2 k_zw``.
    axle_box_damping : float
        Vertical damping of the primary suspension of ONE axle box ``c_zw``
        [N s/m]; one wheelset's primary damping is ``2 c_zw``.
    """

    section = "bogie"
    mass: float = _param(2_615.0, "kg", "bogie frame mass m_b")
    pitch_inertia: float = _param(1_476.0, "kg m^2", "bogie pitch inertia J_b about its centre")
    wheelbase: float = _param(2.56, "m", "bogie wheelbase 2 a_b (distance between its two wheelsets)")
    axle_box_stiffness: float = _param(1.2e6, "N/m", "primary vertical stiffness of ONE axle box k_zw (2 per wheelset)")
    axle_box_damping: float = _param(
        4.0e3, "N s/m", "primary vertical damping of ONE axle box c_zw (2 per wheelset)", NONNEGATIVE
    )

    @property
    def wheelset_stiffness(self) -> float:
        """Primary stiffness of one wheelset, two axle boxes ``2 k_zw`` [N/m]."""
        return 2 * self.axle_box_stiffness

    @property
    def wheelset_damping(self) -> float:
        """Primary damping of one wheelset, two axle boxes ``2 c_zw`` [N s/m]."""
        return 2 * self.axle_box_damping


@dataclass(frozen=True)
class Vehicle:
    """A complete parameter set: carbody, suspension, bars, fastening and bogie.

    ``bogie`` is used only by the full-vehicle model; its default is the
    Manchester Benchmark bogie (Iwnicki 1998), a cited default, not the article's.
    Cross-section checks (supports and suspension on the carbody, bars shorter
    than the carbody) run here, after each section has checked its own fields.

    Parameters
    ----------
    carbody : Carbody
        Carbody section.
    suspension : Suspension
        Secondary suspension section.
    bars : Bars
        Anti-bending bars section.
    fastening : Fastening
        Bar–support fastening section.
    bogie : Bogie
        Bogie section (full vehicle only).
    name : str
        Name of the parameter set (shown in every output).
    """

    carbody: Carbody = field(default_factory=Carbody)
    suspension: Suspension = field(default_factory=Suspension)
    bars: Bars = field(default_factory=Bars)
    fastening: Fastening = field(default_factory=Fastening)
    bogie: Bogie = field(default_factory=Bogie)
    name: str = "custom"

    def __post_init__(self):
        lc = self.carbody.length
        for key in ("position_1", "position_2"):
            value = getattr(self.suspension, key)
            if not 0 <= value <= lc:
                raise ParameterError(f"suspension.{key}", value, f"must lie on the carbody, 0 <= x <= {lc:g} m")
        if not self.bars.length < lc:
            raise ParameterError("bars.length", self.bars.length, f"must be shorter than the carbody ({lc:g} m)")
        centre = self.bars_centre
        if centre - self.bars.length / 2 < 0 or centre + self.bars.length / 2 > lc:
            key = "bars.centre_position" if self.bars.centre_position is not None else "bars.length"
            value = getattr(self.bars, key.split(".")[1])
            raise ParameterError(
                key,
                value,
                f"bar supports at {centre:g} ± {self.bars.length / 2:g} m must lie on the carbody (0–{lc:g} m)",
            )

    # Derived quantities -----------------------------------------------------------------
    @property
    def bars_centre(self) -> float:
        """Position of the bars' centre on the carbody [m]."""
        c = self.bars.centre_position
        return self.carbody.length / 2 if c is None else c

    @property
    def support_positions(self) -> tuple[float, float]:
        """Support positions ``(l_1, l_2)`` on the carbody, ``l_1 > l_2`` [m]."""
        half = self.bars.length / 2
        return self.bars_centre + half, self.bars_centre - half

    @property
    def rotational_stiffness(self) -> float:
        """``k_theta`` of one fastening [N m/rad] (given, or ``k_z b²/12``)."""
        if self.fastening.rotational_stiffness is not None:
            return self.fastening.rotational_stiffness
        width = self.fastening.width_ratio * self.bars.diameter
        return self.fastening.vertical_stiffness * width**2 / 12

    @property
    def effective_axial_stiffness(self) -> float:
        """``k_e = k K / (K + 2)``: bar and its two fastenings in series [N/m]."""
        k = self.bars.axial_stiffness
        factor = self.fastening.longitudinal_factor
        return k if math.isinf(factor) else k * factor / (factor + 2)


def sections() -> dict[str, type]:
    """The parameter sections of :class:`Vehicle`, by name (TOML tables, key prefixes)."""
    return {f.name: f.default_factory for f in fields(Vehicle) if f.name != "name"}


def parameter_keys() -> dict[str, dict[str, Any]]:
    """All parameter keys ``section.field`` with unit, description, range and default."""
    return {key: dict(entry) for key, entry in _parameter_keys().items()}


@functools.lru_cache(maxsize=1)
def _parameter_keys() -> dict[str, dict[str, Any]]:
    out = {}
    for section, cls in sections().items():
        for f in fields(cls):
            out[f"{section}.{f.name}"] = {
                "unit": f.metadata["unit"],
                "doc": f.metadata["doc"],
                "allowed": f.metadata["check"],
                "default": f.default,
            }
    return out
