r"""The bars' design problem: variables, objectives, constraints, batched evaluation.

Which bars give the best ride for their mass?  A design is a value of each varied
key (any parameter key, e.g. ``bars.length``, ``bars.diameter``, ``bars.lever_arm``,
``bars.centre_position``, ``fastening.vertical_stiffness``,
``fastening.longitudinal_factor``) on top of a base vehicle.  Every objective is
minimised:

* ``comfort`` — the largest Wb-weighted rms acceleration :math:`a_w` (ISO 2631-1;
  EN 12299's Wb by default) over the given speeds at the given position
  (``worst``: the largest over ``centre``, ``front`` and ``rear`` too), from the
  full vehicle's random response on the track (:mod:`antibend.ride.batched`) [m/s²];
* ``mass`` — the two bars' mass :math:`2 \rho_s A l` [kg] (:attr:`antibend.parameters.sections.Bars.mass`);
* ``bending`` — the carbody bending frequency of the carbody–bars model
  (:func:`antibend.analysis.sweep.designs.evaluate_designs`), maximised (its negative is minimised) [Hz].

The carbody bending (``carbody_bending_hz``) and the bars' bending (``bars_bending_hz``, their
flexural mode between supports) are the identities of :mod:`antibend.analysis.identity`: each
the mode holding the largest share of its character, with that share beside it
(``carbody_bending_share``, ``bars_bending_share``; at most one half: mixed).

Constraints, as margins that are ≥ 0 when met (pymoo's ``G = -margin ≤ 0``):

* ``bending_margin_hz`` = :math:`f_b - f_{b,\min}` (only with ``min_bending_hz > 0``);
* ``octave_margin_hz`` = :math:`f_\mathrm{bars} - 2 f_b` with ``octave_rule``: the bars'
  flexural mode between their supports at least an octave above the carbody bending
  (:func:`antibend.analysis.identity.octave_margin_hz`, the same function and the same
  identities as the report's U2), the length limit of the article's group's earlier
  spring-model work (Apostol, Mazilu & Dumitriu, Technologies 2025, 13(1), 31, §1);
* ``geometry_margin_m`` = :math:`\min(l_2,\ l_c - l_1)`: both supports on the carbody,
  clear of its ends (always);
* the bars' strength (``constraints``, beam bars; :mod:`antibend.ride.bars_strength`, criteria
  :class:`~antibend.parameters.strength.StrengthCriteria`): ``stress_margin`` (largest fibre stress,
  static + k sigma_rms, below the yield stress over its safety factor), ``buckling_margin``,
  ``fatigue_margin`` (on by default) and ``displacement_margin`` (the bars' mid-span rms
  displacement over the carbody centre's, on request), each dimensionless; their quantities
  (``bars_fibre_stress_pa``, ``buckling_safety_factor``, ``fatigue_life_hours``, …) are columns too.

Shape-changing keys (lengths, positions, the diameter at FE fidelity) are evaluated
on a lattice of ``(high - low) / LATTICE_STEPS`` so that designs of a generation share
model builds; scaling keys are continuous.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from antibend.analysis.identity import octave_margin_hz
from antibend.analysis.sweep.designs import design_parts, evaluate_designs, fit_factor_model
from antibend.analysis.sweep.plan import system_builder
from antibend.model.arrangements import ModelChoice
from antibend.model.vehicle import POSITIONS
from antibend.parameters import (
    Bars,
    ParameterError,
    Vehicle,
    check_assignment,
    check_choice,
    parameter_keys,
    vehicle_summary,
)
from antibend.parameters.config import update_vehicle
from antibend.parameters.strength import CONSTRAINTS, StrengthCriteria
from antibend.ride import speeds as ride_speeds
from antibend.ride.bars_loads import fastened_bar_builder
from antibend.ride.bars_strength import evaluate as evaluate_strength
from antibend.ride.bars_strength import strength_columns
from antibend.ride.batched import batched_comfort, comfort_frequencies
from antibend.ride.comfort import get_weighting
from antibend.ride.mounts import check_mounts
from antibend.ride.track import get_track

__all__ = [
    "LATTICE_STEPS",
    "OBJECTIVES",
    "DesignEvaluation",
    "DesignProblem",
    "DesignVariable",
    "parse_speeds",
    "parse_vary",
]

#: Objectives, with their column in the outputs and unit.
OBJECTIVES = {
    "comfort": ("comfort_aw", "m/s²"),
    "mass": ("bars_mass_kg", "kg"),
    "bending": ("carbody_bending_hz", "Hz"),
}
#: Lattice steps over the bounds of a shape-changing key.
LATTICE_STEPS = 500


@dataclass(frozen=True)
class DesignVariable:
    """One varied key with its bounds.

    Attributes
    ----------
    key : str
        Parameter key ``section.field``.
    low, high : float
        Bounds, ``low < high`` [unit of the key].
    step : float or None
        Lattice step of a shape-changing key (None: continuous) [unit of the key].
    """

    key: str
    low: float
    high: float
    step: float | None = None


def parse_vary(text: str, option: str = "variable") -> DesignVariable:
    """Parse ``KEY=LOW:HIGH`` (a known key, finite ``LOW < HIGH``).

    Parameters
    ----------
    text : str
        ``KEY=LOW:HIGH``.
    option : str
        Option named in the error messages.

    Returns
    -------
    DesignVariable
        The key and its bounds, ``step`` None (:class:`DesignProblem` sets the lattice step
        of a shape-changing key and checks the bounds against the key's range).

    Raises
    ------
    ParameterError
        If ``text`` is malformed, the key unknown or the bounds invalid.
    """
    form = "must be KEY=LOW:HIGH, e.g. bars.length=4:9"
    key, spec = check_assignment(option, text, parameter_keys(), form)
    parts = [p.strip() for p in spec.split(":")]
    if len(parts) != 2:
        raise ParameterError(option, text, form)
    try:
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        raise ParameterError(option, text, "LOW and HIGH must be numbers") from None
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ParameterError(option, text, "LOW and HIGH must be finite numbers")
    if not low < high:
        raise ParameterError(option, text, "needs LOW < HIGH")
    # Each bound against the key's range: DesignProblem builds the vehicle at both.
    return DesignVariable(key, low, high)


def parse_speeds(text: str, option: str = "speeds_kmh") -> np.ndarray:
    """``V1,V2,...`` or ``START:STOP:N`` [km/h], as every command reads speeds (:func:`antibend.ride.speeds.parse_speeds`).

    Parameters
    ----------
    text : str
        ``V1,V2,...`` or ``START:STOP:N`` [km/h].
    option : str
        Option named in the error messages.

    Returns
    -------
    numpy.ndarray
        The speeds [km/h], (n_speeds,).

    Raises
    ------
    ParameterError
        If ``text`` is malformed or a speed is out of the common range.
    """
    return np.asarray(ride_speeds.parse_speeds(text, option))


@dataclass(frozen=True)
class DesignEvaluation:
    """Objectives, derived quantities and constraint margins of a batch of designs.

    Attributes
    ----------
    values : dict of str to numpy.ndarray
        The designs (n,) per varied key.
    columns : dict of str to numpy.ndarray
        ``bars_mass_kg``, ``comfort_aw``, ``carbody_bending_hz``, ``carbody_bending_share``,
        ``bars_bending_hz`` (the bars' flexural mode between supports), ``bars_bending_share``
        and the margins (``*_margin_*``), (n,) each; NaN where the geometry could not be built.
    objectives : numpy.ndarray
        (n, n_objectives), every objective minimised.
    margins : numpy.ndarray
        (n, n_constraints), met where ≥ 0.
    comfort : numpy.ndarray
        :math:`a_w` (n, n_speeds, n_positions) [m/s²].
    """

    values: dict
    columns: dict
    objectives: np.ndarray
    margins: np.ndarray
    comfort: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        return np.all(self.margins >= 0, axis=1)

    @property
    def violation(self) -> np.ndarray:
        """Sum of the unmet margins' magnitudes (0 for a feasible design)."""
        return np.clip(-self.margins, 0, None).sum(axis=1)


@dataclass
class DesignProblem:
    """Which values of ``variables`` give the best ride for the bars' mass (see the module docstring).

    Parameters
    ----------
    vehicle : Vehicle
        Base vehicle.
    variables : sequence of DesignVariable
        Varied keys and bounds (each key once).
    objectives : sequence of str
        Among ``comfort``, ``mass``, ``bending``; two or three.
    track : str
        Track spectrum (``antibend.ride.track.TRACKS``).
    speeds_kmh : array_like
        Running speeds [km/h].
    position : str
        ``centre``, ``front``, ``rear`` or ``worst``.
    weighting : str
        Frequency weighting (``wb-en12299`` default).
    min_bending_hz : float
        Lowest carbody bending frequency allowed [Hz] (0: no constraint).
    octave_rule : bool, optional
        Require the bars' flexural mode between supports at least twice the carbody bending
        (:func:`antibend.analysis.identity.octave_margin_hz`).  Default: on for beam bars in the
        converged finite-element model (``fe``), off otherwise: springs have no flexural mode, and
        the article's one-mode model (``paper``) or a ``modal`` model of few modes resolves the
        bars' flexure between their supports only for some designs (not with the reference's stiff
        fastenings); asked for there, a design whose flexure the model does not resolve is
        infeasible.
    bars : str
        ``spring`` or ``beam``.
    model : ModelChoice
        Beam model (default: converged FE, through the reduced model).
    frequency_hz : numpy.ndarray
        Integration grid of the comfort objective [Hz] (default
        :func:`~antibend.ride.batched.comfort_frequencies`).
    constraints : sequence of str, optional
        The bars' strength constraints, among ``stress``, ``buckling``, ``fatigue``,
        ``displacement`` (default the first three for beam bars, none for springs).
    criteria : StrengthCriteria
        Their criteria (default :class:`~antibend.parameters.strength.StrengthCriteria`; the
        ``displacement`` constraint needs ``displacement_ratio_limit``).
    """

    vehicle: Vehicle
    variables: tuple
    objectives: tuple = ("comfort", "mass")
    track: str = "ore-low"
    speeds_kmh: np.ndarray = field(default_factory=lambda: np.linspace(80, 200, 7))
    position: str = "worst"
    weighting: str = "wb-en12299"
    min_bending_hz: float = 0.0
    octave_rule: bool | None = None
    bars: str = "beam"
    model: ModelChoice = field(default_factory=lambda: ModelChoice("fe"))
    frequency_hz: np.ndarray = field(default_factory=comfort_frequencies)
    constraints: tuple | None = None
    criteria: StrengthCriteria = field(default_factory=StrengthCriteria)

    def __post_init__(self):
        self.variables = tuple(self.variables)
        keys = [v.key for v in self.variables]
        if not keys:
            raise ParameterError("variables", "(none)", "give at least one design variable")
        dup = [k for k in keys if keys.count(k) > 1]
        if dup:
            raise ParameterError("variables", dup[0], "each key may be varied once")
        self.objectives = tuple(check_choice("objectives", o, tuple(OBJECTIVES)) for o in self.objectives)
        if len(set(self.objectives)) != len(self.objectives):
            raise ParameterError("objectives", ",".join(self.objectives), "each objective once")
        if not 2 <= len(self.objectives) <= 3:
            raise ParameterError("objectives", ",".join(self.objectives), "NSGA-II here needs two or three objectives")
        for field_name, get, name in (("track", get_track, self.track), ("weighting", get_weighting, self.weighting)):
            try:  # named by the problem's own fields
                get(name)
            except ParameterError as err:
                raise ParameterError(field_name, err.value, err.allowed) from None
        check_choice("position", self.position, (*POSITIONS, "worst"))
        check_choice("bars", self.bars, ("spring", "beam"))
        if not (math.isfinite(self.min_bending_hz) and self.min_bending_hz >= 0):
            raise ParameterError("min_bending_hz", self.min_bending_hz, "must be >= 0 [Hz]")
        if self.octave_rule is None:
            self.octave_rule = self.bars == "beam" and self.model.fidelity == "fe"
        if self.octave_rule and self.bars != "beam":
            raise ParameterError("octave_rule", self.bars, "needs beam bars (springs have no bending mode)")

        self.speeds_kmh = np.asarray(ride_speeds.check_speeds(self.speeds_kmh, "speeds_kmh"))
        self._check_constraints()
        # Each key's variables at both bounds must make a vehicle (ranges, geometry of a lone key).
        for v in self.variables:
            for bound in (v.low, v.high):
                try:
                    update_vehicle(self.vehicle, {v.key: bound})
                except ParameterError as err:
                    raise ParameterError(
                        "variables", f"{v.key}={v.low:g}:{v.high:g}", f"a bound is not allowed: {err}"
                    ) from None
        # Equipment mounts inside the comfort band at every corner of their varied masses and stiffnesses.
        mounts = [v for v in self.variables if v.key.startswith("equipment.") and v.key.endswith(("mass", "stiffness"))]
        corners = list(itertools.product(*[(v.low, v.high) for v in mounts]))
        try:
            check_mounts(
                self.vehicle,
                {v.key: np.array([c[i] for c in corners]) for i, v in enumerate(mounts)},
                (float(np.min(self.frequency_hz)), float(np.max(self.frequency_hz))),
            )
        except ParameterError as err:
            v = next((v for v in mounts if v.key == err.key), None)
            if v is None:
                raise
            raise ParameterError(
                "variables", f"{v.key}={v.low:g}:{v.high:g}", f"a bound is not allowed: {err}"
            ) from None
        self._builders = {
            "carbody": system_builder(self.vehicle, self.bars, self.model),
            "vehicle": system_builder(self.vehicle, self.bars, self.model, full_vehicle=True),
        }
        if self.constraints:
            self._builders["bar"] = fastened_bar_builder(self.vehicle)
        self._models = {name: {} for name in self._builders}
        shape, bar_shape = set(), set()
        for v in self.variables:
            for name, build in self._builders.items():
                model = fit_factor_model(build, v.key, (v.low, v.high))
                if model is None:
                    (bar_shape if name == "bar" else shape).add(v.key)
                else:
                    self._models[name][v.key] = model
        self._shape, self._bar_shape = shape, bar_shape
        self.variables = tuple(
            DesignVariable(v.key, v.low, v.high, (v.high - v.low) / LATTICE_STEPS if v.key in shape else None)
            for v in self.variables
        )

    # ---------------------------------------------------------------------------------
    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(v.key for v in self.variables)

    @property
    def lower(self) -> np.ndarray:
        return np.array([v.low for v in self.variables])

    @property
    def upper(self) -> np.ndarray:
        return np.array([v.high for v in self.variables])

    def _check_constraints(self) -> None:
        """The strength constraints: known, on beam bars, the displacement one with its limit."""
        if self.constraints is None:
            self.constraints = ("stress", "buckling", "fatigue") if self.bars == "beam" else ()
        self.constraints = tuple(dict.fromkeys(check_choice("constraints", c, CONSTRAINTS) for c in self.constraints))
        if self.constraints and self.bars != "beam":
            raise ParameterError("constraints", ",".join(self.constraints), "need beam bars (springs have no bending)")
        if not isinstance(self.criteria, StrengthCriteria):
            raise ParameterError("criteria", type(self.criteria).__name__, "must be a StrengthCriteria")
        if "displacement" in self.constraints and self.criteria.displacement_ratio_limit is None:
            raise ParameterError(
                "constraints", "displacement", "needs the criterion displacement_ratio_limit (e.g. 1.5)"
            )

    @property
    def constraint_names(self) -> tuple[str, ...]:
        names = []
        if self.min_bending_hz > 0:
            names.append("bending_margin_hz")
        if self.octave_rule:
            names.append("octave_margin_hz")
        names.append("geometry_margin_m")
        names += [f"{c}_margin" for c in self.constraints]
        return tuple(names)

    def on_lattice(self, x: np.ndarray) -> np.ndarray:
        """``x`` (n, n_var) with the shape-changing keys rounded to their lattice.

        Parameters
        ----------
        x : numpy.ndarray
            Designs (n, n_var), one column per variable [units of the keys].

        Returns
        -------
        numpy.ndarray
            A copy of ``x`` (n, n_var) [units of the keys]: the shape-changing keys on their lattice,
            within their bounds, rounded to two digits below the step; the others unchanged.
        """
        x = np.array(x, dtype=float, copy=True)
        for i, v in enumerate(self.variables):
            if v.step is not None:
                on = np.clip(v.low + np.round((x[:, i] - v.low) / v.step) * v.step, v.low, v.high)
                # Printed as typed: rounded to two digits below the step (0.01 m → 4 decimals).
                x[:, i] = np.round(on, max(0, 2 - math.floor(math.log10(v.step))))
        return x

    @property
    def positions(self) -> tuple[str, ...]:
        """The carbody positions whose :math:`a_w` is computed: all three for ``"worst"``."""
        return ("centre", "front", "rear") if self.position == "worst" else (self.position,)

    def _parts(self, name: str, values: dict, bounds: dict):
        """The batched engine's parts of the builder ``name`` (``carbody``, ``vehicle`` or ``bar``) for ``values``."""
        return design_parts(
            self._builders[name],
            values,
            bounds=bounds,
            shape_keys=self._bar_shape if name == "bar" else self._shape,
            factor_models=self._models[name],
            n_checks=2,
        )

    def _engine_values(self, values: dict) -> dict:
        """``values`` without the keys that keep the base vehicle's value in every design.

        The batched engine takes those from the vehicle itself, which is how a base value
        outside the factor fits is evaluated, e.g. rigid fastenings (``K = inf``) for the
        reference bars when ``fastening.longitudinal_factor`` is varied over finite bounds.
        The engine needs one key at least: ``bars.length`` at its base value then.
        """
        base = self.base_design()[0]
        own = {k: base[i] for i, k in enumerate(self.keys)}
        kept = {k: v for k, v in values.items() if not (k in own and np.all(v == own[k]))}
        if kept:
            return kept
        n = len(next(iter(values.values())))
        return {"bars.length": np.full(n, self.vehicle.bars.length)}

    def geometry_margin(self, values: dict, n: int) -> np.ndarray:
        """``min(l_2, l_c - l_1)`` of every design [m] (supports on the carbody when ≥ 0).

        Parameters
        ----------
        values : dict of str to numpy.ndarray
            Values per key (n,) [units of the keys]; other keys from the base vehicle.
        n : int
            Number of designs.

        Returns
        -------
        numpy.ndarray
            (n,) the margin [m]: the distance of the nearer support from its end of the carbody,
            negative where a support is off the carbody.
        """
        lc, length, centre = (
            self.vehicle.values(k, values, n) for k in ("carbody.length", "bars.length", "bars.centre_position")
        )
        centre = np.where(np.isnan(centre), lc / 2, centre)  # unset: the bars centred (Vehicle.bars_centre)
        return np.minimum(centre - length / 2, lc - (centre + length / 2))

    def bars_mass(self, values: dict, n: int) -> np.ndarray:
        """Mass of the two bars ``2 rho_s (pi d²/4) l`` [kg] of every design.

        Parameters
        ----------
        values : dict of str to numpy.ndarray
            Values per key (n,) [units of the keys]; other keys from the base vehicle.
        n : int
            Number of designs.

        Returns
        -------
        numpy.ndarray
            (n,) the two bars' mass [kg].
        """
        if self.bars == "none":
            return np.zeros(n)
        diameter, density, length = (
            self.vehicle.values(k, values, n) for k in ("bars.diameter", "bars.density", "bars.length")
        )
        return 2 * Bars.bar_mass(density, diameter, length)

    def evaluate(
        self, x, *, scheduler: str | None = None, workers: int | None = None, extra: dict | None = None
    ) -> DesignEvaluation:
        """Objectives and margins of the designs ``x`` (n, n_var), as one batch.

        ``extra`` gives further keys, one value per design (``{key: (n,) array}``), e.g. the
        uncertain parameters of :class:`~antibend.design.robust.RobustDesignProblem`.

        Parameters
        ----------
        x : array_like
            Designs (n, n_var) [units of the keys].
        scheduler : str, optional
            Address of a dask.distributed scheduler.
        workers : int, optional
            Local threads (default one per core).
        extra : dict of str to numpy.ndarray, optional
            Further keys, one value per design [units of the keys].

        Returns
        -------
        DesignEvaluation
            The designs' values (``x`` and ``extra`` per key), columns, objectives (n, n_objectives),
            margins (n, n_constraints) and :math:`a_w` (n, n_speeds, n_positions) [m/s²].  A design
            whose supports are off the carbody is not built: its quantities are NaN and every other
            margin is ``min(geometry margin, -1)``, as is a margin a built design leaves NaN.
        """
        x = np.atleast_2d(np.asarray(x, dtype=float))
        n = len(x)
        values = {k: x[:, i] for i, k in enumerate(self.keys)}
        values.update(extra or {})
        geometry = self.geometry_margin(values, n)
        ok = geometry >= 0  # the others cannot be built: only their geometry margin is known
        cols = {
            "bars_mass_kg": self.bars_mass(values, n),
            "comfort_aw": np.full(n, np.nan),
            "carbody_bending_hz": np.full(n, np.nan),
            "carbody_bending_share": np.full(n, np.nan),
            "bars_bending_hz": np.full(n, np.nan),
            "bars_bending_share": np.full(n, np.nan),
        }
        octave = np.full(n, np.nan)
        if self.constraints:
            cols.update({name: np.full(n, np.nan) for name in strength_columns(self.criteria)})
        a_w = np.full((n, len(self.speeds_kmh), len(self.positions)), np.nan)
        if np.any(ok):
            sub = self._engine_values({k: v[ok] for k, v in values.items()})
            bounds = {v.key: (v.low, v.high) for v in self.variables}
            modes = evaluate_designs(
                self.vehicle,
                sub,
                self.bars,
                self.model,
                scheduler=scheduler,
                workers=workers,
                parts=self._parts("carbody", sub, bounds),
            )
            ident = modes.identity
            cols["carbody_bending_hz"][ok] = ident.carbody_bending.frequency_hz
            cols["carbody_bending_share"][ok] = ident.carbody_bending.share
            cols["bars_bending_hz"][ok] = ident.bars_flexure.frequency_hz
            cols["bars_bending_share"][ok] = ident.bars_flexure.share
            octave[ok] = octave_margin_hz(ident)
            vehicle_parts = self._parts("vehicle", sub, bounds)
            if self.constraints:  # the bars' strength from the same batched response as the comfort
                strength, ride = evaluate_strength(
                    self.vehicle,
                    sub,
                    criteria=self.criteria,
                    track=self.track,
                    speeds_kmh=self.speeds_kmh,
                    model=self.model,
                    vehicle_parts=vehicle_parts,
                    bar_parts=self._parts("bar", sub, bounds),
                    weighting=self.weighting,
                    positions=self.positions,
                    frequency_hz=self.frequency_hz,
                    workers=workers,
                )
                for name, column in strength.columns.items():
                    cols[name][ok] = column
            else:
                ride = batched_comfort(
                    self.vehicle,
                    sub,
                    track=self.track,
                    speeds_kmh=self.speeds_kmh,
                    bars=self.bars,
                    model=self.model,
                    weighting=self.weighting,
                    positions=self.positions,
                    frequency_hz=self.frequency_hz,
                    workers=workers,
                    parts=vehicle_parts,
                )
            a_w[ok] = ride.weighted_rms
            cols["comfort_aw"][ok] = ride.worst("worst")
        margins = []
        if self.min_bending_hz > 0:
            cols["bending_margin_hz"] = cols["carbody_bending_hz"] - self.min_bending_hz
            margins.append(cols["bending_margin_hz"])
        if self.octave_rule:
            cols["octave_margin_hz"] = octave
            margins.append(cols["octave_margin_hz"])
        cols["geometry_margin_m"] = geometry
        margins.append(geometry)
        for c in self.constraints:
            margins.append(cols[f"{c}_margin"])
        margins = np.column_stack(margins)
        # Unbuilt designs: every other margin unknown, counted as unmet by their geometry's.
        margins = np.where(np.isnan(margins), np.minimum(geometry, -1.0)[:, None], margins)
        sign = {"comfort": 1.0, "mass": 1.0, "bending": -1.0}
        obj = np.column_stack([sign[o] * cols[OBJECTIVES[o][0]] for o in self.objectives])
        return DesignEvaluation(values, cols, obj, margins, a_w)

    def vehicle_of(self, design) -> Vehicle:
        """The complete vehicle of one design (a row of ``x``).

        Parameters
        ----------
        design : sequence of float
            Values of the variables, in the order of ``keys`` [units of the keys].

        Returns
        -------
        Vehicle
            The base vehicle with the design's values of the varied keys.
        """
        values = {k: float(v) for k, v in zip(self.keys, design)}
        return update_vehicle(self.vehicle, values)

    def base_design(self) -> np.ndarray:
        """The base vehicle's values of the varied keys (1, n_var) (the article's reference bars).

        Returns
        -------
        numpy.ndarray
            (1, n_var) [units of the keys]; an unset ``bars.centre_position`` as the carbody's
            centre, another unset key as NaN.
        """
        values = {k: self.vehicle.values(k, {})[0] for k in self.keys}  # an unset key as NaN
        if "bars.centre_position" in values and np.isnan(values["bars.centre_position"]):
            values["bars.centre_position"] = self.vehicle.bars_centre
        return np.array([[values[k] for k in self.keys]])

    def reference(self) -> dict:
        """Columns and comfort (per speed and position) of the base vehicle's bars.

        Returns
        -------
        dict
            Column name → float, as in :attr:`DesignEvaluation.columns` (mass, :math:`a_w`,
            bending frequencies and shares, margins), and ``"comfort"``: :math:`a_w`
            (n_speeds, n_positions) [m/s²].
        """
        ev = self.evaluate(self.base_design())
        out = {k: float(v[0]) for k, v in ev.columns.items()}
        out["comfort"] = ev.comfort[0]
        return out

    def no_bars(self) -> dict:
        """Comfort (per speed and position) and carbody bending frequency of the vehicle without bars.

        Returns
        -------
        dict
            ``bars_mass_kg`` (0.0) [kg], ``comfort_aw`` (the largest :math:`a_w` over the speeds
            and positions) [m/s²], ``carbody_bending_hz`` [Hz], and ``comfort``: :math:`a_w`
            (n_speeds, n_positions) [m/s²].
        """
        value = self._engine_values({k: v for k, v in zip(self.keys, self.base_design().T)})
        ride = batched_comfort(
            self.vehicle,
            value,
            track=self.track,
            speeds_kmh=self.speeds_kmh,
            bars="none",
            model=self.model,
            weighting=self.weighting,
            positions=self.positions,
            frequency_hz=self.frequency_hz,
        )
        modes = evaluate_designs(self.vehicle, value, "none", self.model)
        return {
            "bars_mass_kg": 0.0,
            "comfort_aw": float(ride.worst("worst")[0]),
            "carbody_bending_hz": float(modes.identity.carbody_bending.frequency_hz[0]),
            "comfort": ride.weighted_rms[0],
        }

    def describe(self) -> dict:
        """Which vehicle, model, track, weighting and position: for every output.

        Returns
        -------
        dict of str to str
            ``vehicle``, ``bars``, ``model``, ``fidelity``, ``track``, ``weighting``, ``position``,
            ``speeds_kmh``, ``objectives``, ``min_bending_hz``, ``octave_rule``, ``constraints`` and
            ``criteria``, each as text.
        """
        track, weighting = get_track(self.track), get_weighting(self.weighting)
        return {
            "vehicle": vehicle_summary(self.vehicle),  # the name, and what it changes against its preset
            "bars": self.bars,
            "model": self.model.description + (" (Craig–Bampton reduced)" if self.model.fidelity == "fe" else ""),
            "fidelity": self.model.fidelity,
            "track": f"{track.name}: {track.description}",
            "weighting": f"{weighting.name}: {weighting.description}",
            "position": self.position,
            "speeds_kmh": ", ".join(f"{v:g}" for v in self.speeds_kmh),
            "objectives": ", ".join(self.objectives),
            "min_bending_hz": f"{self.min_bending_hz:g}",
            "octave_rule": str(self.octave_rule),
            "constraints": ", ".join(self.constraints) or "none",
            "criteria": ", ".join(f"{k}={v}" for k, v in self.criteria.describe().items()),
        }
