"""Parameters: derived quantities, validation, TOML round trip, overrides."""

import math
from dataclasses import fields

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antibend.output.files import save_vehicle
from antibend.parameters import CrossCheckError, ParameterError, Vehicle, parameter_keys, reference_vehicle, sections
from antibend.parameters.config import apply_overrides, dump_vehicle, load_vehicle, update_vehicle


def test_required_keys_exist():
    keys = parameter_keys()
    for key in ("fastening.vertical_stiffness", "fastening.longitudinal_factor", "bars.length", "carbody.mass"):
        assert key in keys
    assert all(info["unit"] and info["doc"] for info in keys.values())


def test_derived_bar_quantities(vehicle):
    # Apostol, Mazilu & Dumitriu 2025, reference parameters (docs/model.md): I = 4.0998e-5 m^4, m = 941 kg, k = 902.76 MN/m, supports 15.84 / 10.56 m.
    assert vehicle.bars.second_moment == pytest.approx(4.0998e-5, abs=5e-10)
    assert vehicle.bars.mass == pytest.approx(941, abs=0.5)
    assert vehicle.bars.axial_stiffness == pytest.approx(902.76e6, abs=0.005e6)
    l1, l2 = vehicle.support_positions
    assert (l1, l2) == (pytest.approx(15.84), pytest.approx(10.56))


def test_fastening_rules(vehicle):
    # By hand: a fastening of width b = 1.3 d (the default width ratio) as a bed of vertical springs,
    # k_z / b per metre across it; a rotation theta moves the spring at x by x theta, so the moment
    # is theta k_z / b ∫ x² dx over [-b/2, b/2] = theta k_z b² / 12. With k_z = 120 MN/m and
    # d = 0.1 m: b = 0.13 m, b² = 0.0169 m², k_theta = 1.2e8 × 0.0169 / 12 = 169 000 N m/rad.
    hand = update_vehicle(vehicle, {"fastening.vertical_stiffness": 1.2e8, "bars.diameter": 0.1})
    assert hand.rotational_stiffness == pytest.approx(1.69e5, rel=1e-12)
    # Second method: the same bed as 1000 springs of k_z / 1000 at the midpoints of equal strips,
    # whose sum of x² is b² / 12 (1 - 1 / 1000²) (midpoint rule on x², exact error term).
    x = (np.arange(1000) + 0.5) / 1000 * 0.13 - 0.065
    assert hand.rotational_stiffness == pytest.approx(np.sum(1.2e8 / 1000 * x**2) / (1 - 1e-6), rel=1e-12)
    # and on the reference vehicle (k_z = 10 GN/m, d = 0.17 m): b = 0.221 m, 1e10 × 0.048841 / 12
    assert vehicle.rotational_stiffness == pytest.approx(4.0700833e7, rel=1e-8)
    assert vehicle.effective_axial_stiffness == vehicle.bars.axial_stiffness  # K = inf
    v2 = update_vehicle(vehicle, {"fastening.longitudinal_factor": 2.0})
    k = vehicle.bars.axial_stiffness
    # Three springs in series: k, and k_x = K k twice.
    assert v2.effective_axial_stiffness == pytest.approx(1 / (1 / k + 2 / (2 * k)))


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("carbody.mass", 0.0),
        ("carbody.mass", -1.0),
        ("carbody.mass", math.nan),
        ("carbody.length", math.inf),
        ("bars.diameter", 0.0),
        ("suspension.vertical_stiffness", -5.0),
        ("fastening.vertical_stiffness", -1.0),
        ("fastening.longitudinal_factor", 0.0),
        ("suspension.position_1", 30.0),
        ("bars.length", 30.0),
        ("bars.centre_position", 1.0),
    ],
)
def test_invalid_values_name_the_key(vehicle, key, value):
    with pytest.raises(ParameterError) as err:
        update_vehicle(vehicle, {key: value})
    assert key in str(err.value) and "\n" not in str(err.value)


def test_zero_vertical_fastening_is_allowed(vehicle):
    v = update_vehicle(vehicle, {"fastening.vertical_stiffness": 0.0})
    assert v.rotational_stiffness == 0.0


def test_unknown_key_suggests_closest(vehicle):
    with pytest.raises(ParameterError, match="did you mean fastening.vertical_stiffness"):
        apply_overrides(vehicle, ["fastening.vertical_stifness=1"])


def test_override_parses_inf_and_rejects_text(vehicle):
    v = apply_overrides(vehicle, ["fastening.longitudinal_factor=inf", "bars.length=6"])
    assert math.isinf(v.fastening.longitudinal_factor) and v.bars.length == 6.0
    with pytest.raises(ParameterError, match="must be a number"):
        apply_overrides(vehicle, ["carbody.mass=heavy"])


def test_toml_round_trip(vehicle, tmp_path):
    path = save_vehicle(vehicle, tmp_path / "v.toml")
    assert load_vehicle(path) == vehicle
    assert "inf" in path.read_text()


_finite = st.floats(0.1, 10.0)


@settings(max_examples=25, deadline=None)
@given(
    scale=st.fixed_dictionaries(
        {
            k: _finite
            for k in ("carbody.mass", "carbody.bending_stiffness", "bars.diameter", "fastening.vertical_stiffness")
        }
    ),
    factor=st.one_of(st.just(math.inf), st.floats(0.01, 100.0)),
    centre=st.one_of(st.none(), st.floats(10.0, 16.0)),
)
def test_toml_round_trip_random(tmp_path_factory, scale, factor, centre):
    base = Vehicle()
    values = {k: getattr(getattr(base, k.split(".")[0]), k.split(".")[1]) * s for k, s in scale.items()}
    values |= {"fastening.longitudinal_factor": factor, "bars.centre_position": centre}
    v = update_vehicle(base, values)
    path = save_vehicle(v, tmp_path_factory.mktemp("toml") / "v.toml")
    assert load_vehicle(path, base=Vehicle()) == v


def test_dump_has_every_section(vehicle):
    doc = dump_vehicle(vehicle)
    for name, cls in sections().items():
        assert set(doc[name]) <= {f.name for f in fields(cls)}


def test_bad_toml_files(tmp_path):
    with pytest.raises(ParameterError, match="file not found"):
        load_vehicle(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[carbody\nmass = 1")
    with pytest.raises(ParameterError, match="not valid TOML"):
        load_vehicle(bad)
    unknown = tmp_path / "unknown.toml"
    unknown.write_text("[carbody]\nmas = 1.0\n")
    with pytest.raises(ParameterError, match="did you mean carbody.mass"):
        load_vehicle(unknown)
    text = tmp_path / "text.toml"
    text.write_text('[carbody]\nmass = "heavy"\n')
    with pytest.raises(ParameterError, match="carbody.mass"):
        load_vehicle(text)


def test_a_missing_extra_is_one_line_naming_the_extra(monkeypatch):
    import sys

    from antibend.parameters import MissingExtra, require

    monkeypatch.setitem(sys.modules, "distributed", None)  # an import of it now fails as if not installed
    with pytest.raises(MissingExtra) as err:
        require("distributed", "--scheduler", "sweep")
    assert str(err.value) == (
        '--scheduler needs the optional package distributed: pip install -e ".[sweep]" in the antibend clone'
    )
    # a missing package is an import error, not a bad value: `except ValueError` does not hide it
    assert isinstance(err.value, ImportError) and not isinstance(err.value, ValueError)
    assert err.value.name == "distributed"


def test_the_errors_module_and_the_validation_module_hold_what_the_parameters_export():
    import importlib

    import antibend.parameters as parameters

    # the package exports a function named `sections`: the module by its full name
    errors, sections, validation = (
        importlib.import_module(f"antibend.parameters.{m}") for m in ("errors", "sections", "validation")
    )

    for module in (errors, validation, sections):
        for name in module.__all__:
            assert getattr(parameters, name, getattr(module, name)) is getattr(module, name)
    assert {"ParameterError", "CrossCheckError", "MissingExtra", "ResourceLimit"} <= set(errors.__all__)
    assert all(
        name.startswith("check_")
        for name in validation.__all__
        if name not in ("closest", "is_real", "range_text", "unknown_key")
    )
    # sections holds the dataclasses and their keys, no error class or check
    assert not any(
        isinstance(getattr(sections, n), type) and issubclass(getattr(sections, n), Exception) for n in sections.__all__
    )
    assert not any(n.startswith("check_") for n in sections.__all__)
    # every user error (a missing package too) is one class for a caller to catch
    assert all(
        issubclass(getattr(errors, n), errors.UserError) for n in ("ParameterError", "MissingExtra", "ResourceLimit")
    )


def test_a_renamed_error_keeps_its_class_value_and_reason():
    from antibend.parameters import CrossCheckError, MissingExtra, ResourceLimit, renamed

    cases = [
        ParameterError("text", "x", "must be SECTION.KEY=VALUE"),
        ResourceLimit("axes", "3 × 4", "would need too much"),
        CrossCheckError("bars.length", 30.0, "must be shorter", ("carbody.length",)),
        MissingExtra("scheduler", "distributed", "sweep"),
    ]
    for err in cases:
        new = renamed(err, "--opt")
        assert type(new) is type(err) and new is not err
        assert (new.key, new.value, new.allowed) == ("--opt", err.value, err.allowed)
        assert str(new) == "--opt" + str(err)[len(err.key) :]
        assert str(err).startswith(err.key)  # the original is unchanged
        assert renamed(err, {"another": "--x"}) is err  # a mapping renames only its own keys
        assert renamed(err, {err.key: "--y"}).key == "--y"
        assert getattr(new, "name", None) == getattr(err, "name", None)  # an import error keeps its module
    assert renamed(cases[2], "--opt").keys == ("--opt", "carbody.length")


def test_overrides_name_their_argument_and_the_command_its_option(vehicle, capsys):
    from antibend.cli import main
    from antibend.parameters.config import parse_override

    with pytest.raises(ParameterError) as parsed:
        parse_override("carbody.mass")
    assert parsed.value.key == "text"
    with pytest.raises(ParameterError) as applied:
        apply_overrides(vehicle, ["carbody.mass"])
    assert applied.value.key == "overrides"
    assert main(["modes", "--set", "carbody.mass"]) == 2
    assert capsys.readouterr().err == f"antibend: error: --set = 'carbody.mass': {parsed.value.allowed}\n"
    with pytest.raises(ParameterError) as keyed:  # an error about the key itself names the key
        apply_overrides(vehicle, ["carbody.mass=heavy"])
    assert keyed.value.key == "carbody.mass"


@pytest.mark.parametrize(
    ("sections_", "blamed", "involved"),
    [
        # a shorter carbody leaves the default suspension off it: the carbody's length was changed
        ({"carbody": {"length": 10.0}}, "carbody.length", "suspension.position_1"),
        ({"carbody": {"length": 5.0}}, "carbody.length", "suspension.position_1"),
        # bars at their default length on a carbody shorter than them
        (
            {"carbody": {"length": 5.0}, "suspension": {"position_1": 4.0, "position_2": 1.0}},
            "carbody.length",
            "bars.length",
        ),
        # the key the check names by default was the one changed: named as before
        ({"suspension": {"position_1": 30.0}}, "suspension.position_1", "carbody.length"),
        ({"bars": {"length": 26.4}}, "bars.length", "carbody.length"),
    ],
)
def test_a_vehicle_built_directly_names_the_key_changed_from_the_default(sections_, blamed, involved):
    parts = {name: sections()[name](**values) for name, values in sections_.items()}
    with pytest.raises(CrossCheckError) as err:
        Vehicle(**parts)
    assert err.value.key == blamed, str(err.value)
    assert str(err.value).startswith(f"{blamed} = ")
    assert involved in err.value.keys and involved in str(err.value)
    assert len(set(err.value.keys)) == len(err.value.keys)


def test_a_vehicle_built_directly_with_two_keys_changed_lists_both():
    # position_2 moved onto position_1 on a longer carbody: the gap check names position_1 by
    # default, which is unchanged; both changed keys are in the message.
    from antibend.parameters.sections import Carbody, Suspension

    with pytest.raises(CrossCheckError) as err:
        Vehicle(carbody=Carbody(length=30.0), suspension=Suspension(position_2=22.0))
    message = str(err.value)
    assert err.value.key == "suspension.position_2"
    assert "carbody.length" in message and "suspension.position_1" in message
    assert set(err.value.keys) == {"suspension.position_1", "suspension.position_2", "carbody.length"}


def test_update_vehicle_still_names_the_key_it_changed_on_a_changed_base():
    # The base's carbody differs from the default; the update changes a suspension position.
    base = update_vehicle(reference_vehicle(), {"carbody.length": 30.0})
    with pytest.raises(CrossCheckError) as err:
        update_vehicle(base, {"suspension.position_2": 22.5})
    assert err.value.key == "suspension.position_2"
    # judged against the update (one "leaves"), not also against the default vehicle
    assert str(err.value).count("leaves") == 1 and "changed with" not in str(err.value)
    assert str(err.value).startswith("suspension.position_2 = 22.5: leaves suspension.position_1 = 22.7 wrong")


@pytest.mark.parametrize("factor", [1e308, 1.7e308, 0.5, 2.0])
def test_effective_axial_stiffness_is_the_series_formula_without_overflow(factor):
    # The bar (k) and its two fastenings (k_x = K k each) in series, by their compliances:
    # 1 / k_e = 1 / k + 2 / (K k). Near the largest float K k is inf, its compliance 0, and k_e = k
    # (a form k K / (K + 2) overflowed to inf, and the assembled stiffness to NaN). Each form
    # rounds at most four times, so the two agree within 8 × 2^-53 ≈ 9e-16.
    v = update_vehicle(reference_vehicle(), {"fastening.longitudinal_factor": factor})
    k = v.bars.axial_stiffness
    expected = 1 / (1 / k + 2 / (factor * k))
    assert math.isfinite(v.effective_axial_stiffness)
    assert v.effective_axial_stiffness == pytest.approx(expected, rel=1e-15)


def test_a_vehicle_reads_every_key_one_way_for_one_design_and_for_a_batch():
    vehicle = reference_vehicle()
    tables = dump_vehicle(vehicle)  # a second route to each value: the vehicle's TOML tables (unset keys left out)
    for key in parameter_keys(vehicle):
        value = vehicle.value(key)
        section, name = key.split(".")
        assert value == tables[section].get(name) and (value is None or isinstance(value, float))
        batch = vehicle.values(key, {}, 3)
        assert batch.shape == (3,) and batch.dtype == float
        # an unset optional key (the bars centred, the derived rotational stiffness) is NaN in a batch
        assert np.all(np.isnan(batch)) if value is None else np.all(batch == value)
    varied = vehicle.values("bars.length", {"bars.length": [4.0, 5.0]})
    assert varied.tolist() == [4.0, 5.0]
    assert vehicle.values("carbody.mass", {"bars.length": [4.0, 5.0]}).tolist() == [vehicle.carbody.mass] * 2
    with pytest.raises(ParameterError, match="did you mean carbody.mass"):
        vehicle.value("carbody.mas")


def test_the_bars_mass_for_one_bar_and_for_arrays_of_designs():
    from antibend.parameters import Bars

    # by hand: a steel bar d = 0.1 m, l = 2 m: 7850 kg/m³ × (π 0.1²/4 = 7.853982e-3 m²) × 2 m = 123.3075 kg
    assert Bars(diameter=0.1, length=2.0, density=7850.0).mass == pytest.approx(123.3075, rel=1e-6)
    d, l = np.array([0.1, 0.2]), np.array([2.0, 1.0])
    # doubling d quadruples the area: 4 × 123.3075 / 2 (half the length)
    assert Bars.bar_mass(7850.0, d, l) == pytest.approx([123.3075, 246.6150], rel=1e-6)
    assert Bars.section_second_moment(0.1) == pytest.approx(4.908739e-6, rel=1e-6)  # π 0.1⁴/64
