"""Nothing wrong, nothing lost: every input and fault a user can throw at the package.

Ranges and cross-checks of the parameters, validation of every option and library
argument, memory limits checked before allocating, outputs that are never damaged
(devices, read-only files, links, a path given twice, full disks, file-size limits,
signals), and a property-based run of the CLI over every key and option.
"""

from __future__ import annotations

import csv
import dataclasses
import errno
import io
import json
import math
import os
import re
import resource
import signal
import socket
import stat
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from antibend.analysis.frf import frequency_response
from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import response_peaks
from antibend.cli import main
from antibend.model.arrangements import FE_MAX_BENDING_STIFFNESS, MAX_MODES, build_system
from antibend.output import files
from antibend.output.files import TMP_PREFIX, OutputError, atomic_write, check_output_file, staged_folder
from antibend.parameters import (
    CrossCheckError,
    ParameterError,
    check_integer,
    check_number,
    load_vehicle,
    memory_limit,
    parameter_keys,
    reference_vehicle,
    sections,
    update_vehicle,
)
from antibend.parameters.resources import MEMORY_ENV
from antibend.ride.comfort import comfort_scale, weighted_rms
from processes import antibend


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code, err, *words):
    """Exit 2, one line on stderr naming ``words``, no traceback."""
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("antibend"), err
    assert "Traceback" not in err
    for w in words:
        assert w in err, (w, err)


def _meta(key):
    section, name = key.split(".")
    return {f.name: f.metadata for f in dataclasses.fields(sections()[section])}[name]


def _temporaries(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(TMP_PREFIX))


# 1. Ranges and cross-checks ----------------------------------------------------------------


@pytest.mark.parametrize("key", list(parameter_keys()))
def test_every_key_has_a_documented_range_that_is_enforced(key, capsys):
    meta = _meta(key)
    assert meta["unit"] and meta["doc"] and meta["low"] is not None
    code, out, _ = run(capsys, "params")
    line = next(line for line in out.splitlines() if line.startswith(key + " "))
    assert f"allowed: {meta['check']}" in line
    below = meta["low"] - max(1.0, abs(meta["low"]))
    with pytest.raises(ParameterError) as err:
        update_vehicle(reference_vehicle(), {key: below})
    assert err.value.key == key
    if meta["high"] is not None:
        with pytest.raises(ParameterError) as err:
            update_vehicle(reference_vehicle(), {key: 2 * meta["high"]})
        assert err.value.key == key
    for bad in (math.nan, True, "1", -math.inf):
        with pytest.raises(ParameterError) as err:
            update_vehicle(reference_vehicle(), {key: bad})
        assert err.value.key == key


def test_numpy_scalars_are_accepted_and_bools_refused():
    v = update_vehicle(reference_vehicle(), {"carbody.mass": np.float32(30_000), "bars.length": np.int64(5)})
    assert v.carbody.mass == 30_000 and v.bars.length == 5.0 and isinstance(v.bars.length, float)
    assert build_system(v, "beam", "modal", modes=np.int64(3)).n_dof == build_system(v, "beam", "modal", modes=3).n_dof
    for bad in (True, np.bool_(True), 2.5, "3", None):
        with pytest.raises(ParameterError, match="modes"):
            build_system(v, "beam", "modal", modes=bad)
    assert check_number("x", np.float64(2.0), low=0) == 2.0
    assert check_integer("n", np.int32(7), low=1) == 7


@pytest.mark.parametrize(
    ("changes", "blamed"),
    [
        ({"carbody.length": 10.0}, "carbody.length"),  # leaves the suspension groups off the carbody
        ({"carbody.length": 5.0}, "carbody.length"),
        ({"suspension.position_1": 30.0}, "suspension.position_1"),
        ({"bars.length": 26.4}, "bars.length"),
        ({"bars.centre_position": 1.0}, "bars.centre_position"),
    ],
)
def test_cross_checks_name_the_key_that_was_changed(changes, blamed):
    with pytest.raises(CrossCheckError) as err:
        update_vehicle(reference_vehicle(), changes)
    assert err.value.key == blamed


def test_tiny_carbody_length_names_the_carbody_length(capsys):
    code, _, err = run(capsys, "modes", "--set", "carbody.length=1e-300")
    one_line_error(code, err, "carbody.length")
    assert "suspension" not in err


def test_suspension_at_the_carbody_end_is_allowed_and_coincident_groups_are_refused():
    # The range of a position is 0 <= x <= l_c, the same as the cross-check.
    v = update_vehicle(reference_vehicle(), {"suspension.position_1": 0.0, "suspension.position_2": 26.4})
    modes = natural_modes(build_system(v))
    assert np.all(modes.natural_frequency_hz > 0) and np.all(modes.damping_ratio >= 0)
    with pytest.raises(CrossCheckError) as err:
        update_vehicle(reference_vehicle(), {"suspension.position_1": 3.7})
    assert err.value.key == "suspension.position_1" and "suspension.position_2" in err.value.keys


@pytest.mark.parametrize("fidelity", ["paper", "modal", "fe"])
@pytest.mark.parametrize("changes", [{"bars.length": 26.3999}, {"bars.centre_position": 2.74}])
def test_bars_at_the_carbody_ends_give_resolved_modes_at_every_fidelity(fidelity, changes):
    v = update_vehicle(reference_vehicle(), changes)
    modes = natural_modes(build_system(v, "beam", fidelity, modes=4))
    assert np.all(modes.natural_frequency_hz > 0.1)
    # Kelvin–Voigt material damping grows with frequency: a mesh's highest modes are overdamped.
    assert np.all(modes.damping_ratio >= 0)
    assert "carbody bending" in modes.label


@pytest.mark.slow
def test_finite_elements_are_continuous_as_a_support_reaches_the_carbody_end():
    # Supports 0.05 mm from the ends (a connection inside an element) against supports on the
    # end nodes (l = l_c (1 - 1e-10)): the geometry differs by 5e-5 m in 26.4 m, so the natural
    # frequencies may differ by about that relative amount (sensitivity of order one), not more.
    near = update_vehicle(reference_vehicle(), {"bars.length": 26.3999})
    at = update_vehicle(reference_vehicle(), {"bars.length": 26.4 * (1 - 1e-10)})
    f_near = natural_modes(build_system(near, "beam", "fe")).natural_frequency_hz
    f_at = natural_modes(build_system(at, "beam", "fe")).natural_frequency_hz
    np.testing.assert_allclose(f_near[:10], f_at[:10], rtol=1e-4)


@pytest.mark.parametrize("bars", ["none", "beam"])
def test_the_stiffest_carbody_meshed_has_resolved_poles_and_a_stiffer_one_is_refused(bars):
    v = update_vehicle(reference_vehicle(), {"carbody.bending_stiffness": FE_MAX_BENDING_STIFFNESS})
    modes = natural_modes(build_system(v, bars, "fe"))
    assert np.all(modes.damping_ratio >= 0) and np.all(modes.natural_frequency_hz > 0)
    stiffer = update_vehicle(reference_vehicle(), {"carbody.bending_stiffness": 3 * FE_MAX_BENDING_STIFFNESS})
    with pytest.raises(ParameterError) as err:
        build_system(stiffer, bars, "fe")
    assert err.value.key == "carbody.bending_stiffness"
    modes = natural_modes(build_system(stiffer, bars, "paper"))
    assert np.all(modes.damping_ratio >= 0)


def test_toml_errors_name_the_section_and_survive_huge_integers(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("carbody = 5\n")
    with pytest.raises(ParameterError) as err:
        load_vehicle(bad)
    assert "must be a table [carbody]" in str(err.value)
    bad.write_text("[carbody]\nmass = " + "9" * 400 + "\n")
    with pytest.raises(ParameterError) as err:
        load_vehicle(bad)
    assert err.value.key == "carbody.mass"


# 2. Options and library arguments ----------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "flag"),
    [
        (["--excitation", "nan,1"], "--excitation"),
        (["--excitation", "inf,0"], "--excitation"),
        (["--excitation", "0,0"], "--excitation"),
        (["--f-max", "1e308"], "--f-max"),
        (["--f-min", "nan"], "--f-min"),
        (["--n", "1"], "--n"),
        (["--n", "abc"], "--n"),
        (["--point", "carbody centr"], "did you mean 'carbody centre'"),
        (["--point", "carbody:nan"], "--point"),
        (["--modes", "0"], "--modes"),
        (["--modes", "2.5"], "--modes"),
        (["--elements", "-3"], "--elements"),
    ],
)
def test_frf_options_are_validated_before_anything_is_written(capsys, tmp_path, args, flag):
    out = tmp_path / "h.csv"
    code, _, err = run(capsys, "frf", *args, "--out", str(out))
    one_line_error(code, err, flag)
    assert not out.exists()


def test_library_arguments_raise_parameter_errors_naming_them():
    system = build_system(reference_vehicle())
    for f in ([math.nan], [-1.0], [], [1e308], "abc", [[1.0, 2.0]]):
        with pytest.raises(ParameterError) as err:
            frequency_response(system, f)
        assert err.value.key == "frequency_hz"
    with pytest.raises(ParameterError, match="excitation"):
        frequency_response(system, [1.0], excitation=[math.nan, 1.0])
    with pytest.raises(ParameterError, match="did you mean 'carbody centre'"):
        frequency_response(system, [1.0], points=["carbody centr"])
    with pytest.raises(ParameterError) as err:
        response_peaks(system, quantity="velocity")
    assert err.value.key == "quantity"
    with pytest.raises(ParameterError) as err:
        response_peaks(system, f_min=math.nan)
    assert err.value.key == "f_min"
    for bad in (math.nan, -1.0, "low", True):
        with pytest.raises(ParameterError) as err:
            comfort_scale(bad)
        assert err.value.key == "n_mv"
    f = np.linspace(0.5, 80, 50)
    with pytest.raises(ParameterError, match="psd"):
        weighted_rms(f, -np.ones(50), "wb-en12299")
    with pytest.raises(ParameterError, match="psd"):
        weighted_rms(f, np.full(50, np.nan), "wb-en12299")


def test_sweep_chunk_must_be_a_whole_number():
    from antibend.analysis.sweep import sweep

    for bad in (0, -1, 2.5, True):
        with pytest.raises(ParameterError) as err:
            sweep(reference_vehicle(), ["fastening.vertical_stiffness=1e8:1e9:2"], chunk=bad)
        assert err.value.key == "chunk"


def test_a_profile_seed_is_a_whole_number_from_zero():
    from antibend.ride.track import get_track, random_profile

    track = get_track("ore-low")
    for bad in (-1, 1.5, "7", True, math.nan):
        with pytest.raises(ParameterError) as err:
            random_profile(track, 100.0, 0.25, (1.0, 50.0), bad)
        assert err.value.key == "seed"
    same = [random_profile(track, 100.0, 0.25, (1.0, 50.0), s).elevation() for s in (np.int64(3), 3)]
    np.testing.assert_array_equal(*same)


def test_seed_and_duration_are_checked(capsys, tmp_path):
    common = ["comfort", "--speeds", "100", "--track", "ore-low", "--out", str(tmp_path / "c")]
    for args, flag in ((["--seed", "-1"], "--seed"), (["--time-domain", "--duration", "nan"], "--duration")):
        code, _, err = run(capsys, *common, *args)
        one_line_error(code, err, flag)
    assert not (tmp_path / "c").exists()


def test_an_undamped_vehicle_on_a_random_track_is_refused_not_nan(capsys, tmp_path):
    zero = [f"{k}=0" for k in ("suspension.vertical_damping", "bogie.axle_box_damping", "carbody.material_damping")]
    argv = ["comfort", "--speeds", "120", "--track", "ore-low", "--bars", "none", "--out", str(tmp_path / "c")]
    code, _, err = run(capsys, *argv, *[a for z in zero for a in ("--set", z)])
    one_line_error(code, err, "no damping", "suspension.vertical_damping")
    assert not (tmp_path / "c").exists()


def test_an_impossible_speed_fails_before_anything_is_written(capsys, tmp_path):
    out = tmp_path / "c"
    code, _, err = run(capsys, "comfort", "--speeds", "100,1e300", "--track", "ore-low", "--out", str(out))
    one_line_error(code, err, "--speeds")
    assert list(tmp_path.iterdir()) == []


# 3. Memory limits --------------------------------------------------------------------------


def test_memory_limit_reads_the_environment(monkeypatch):
    monkeypatch.setenv(MEMORY_ENV, "8G")
    assert memory_limit() == 8 * 2**30
    monkeypatch.setenv(MEMORY_ENV, "1.5M")
    assert memory_limit() == int(1.5 * 2**20)
    monkeypatch.setenv(MEMORY_ENV, "lots")
    with pytest.raises(ParameterError, match=MEMORY_ENV):
        memory_limit()
    monkeypatch.delenv(MEMORY_ENV)
    assert memory_limit() > 0


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["sweep", "--grid", "bars.diameter=0.1:0.2:100000", "--grid", "bars.length=4:5:100000"], "--grid"),
        (["modes", "--fidelity", "fe", "--elements", "100000"], "--elements"),
        (["frf", "--n", "1e9"], "--n"),
        (["comfort", "--speeds", "100", "--track", "ore-low", "--time-domain", "--duration", "1e9"], "--duration"),
    ],
)
def test_oversized_work_is_refused_in_one_line_naming_the_option_and_the_limit(capsys, tmp_path, argv, flag):
    out = tmp_path / ("s.nc" if argv[0] == "sweep" else "out.csv" if argv[0] == "frf" else "c")
    code, _, err = run(capsys, *argv, *([] if argv[0] == "modes" else ["--out", str(out)]))
    one_line_error(code, err, flag, "would need about", "more than the limit", MEMORY_ENV)
    assert not out.exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["modes", "--fidelity", "fe", "--elements", "9" * 400],
        ["frf", "--n", "9" * 400, "--out", "h.csv"],
        ["sweep", "--grid", "bars.length=4:5:" + "9" * 400, "--out", "s.nc"],
    ],
)
def test_sizes_with_hundreds_of_digits_are_one_line(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, *argv)
    one_line_error(code, err, "more than the limit")
    assert list(tmp_path.iterdir()) == []


def test_the_limit_can_be_lowered(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv(MEMORY_ENV, "1M")
    # the article's model: its matrices are tiny, so the FRF's frequencies are what meets the limit
    code, _, err = run(capsys, "frf", "--fidelity", "paper", "--n", "100000", "--out", str(tmp_path / "h.csv"))
    one_line_error(code, err, "--n", "1 MiB")


def test_too_many_modes_are_refused(capsys):
    code, _, err = run(capsys, "modes", "--fidelity", "modal", "--modes", "100000")
    one_line_error(code, err, "--modes", str(MAX_MODES))


# 4. Outputs never damaged ------------------------------------------------------------------


def _good(path, text="good\n"):
    path.write_text(text)
    return path


def test_a_device_a_folder_and_a_path_given_twice_are_refused(capsys, tmp_path):
    code, _, err = run(capsys, "frf", "--out", os.devnull)
    one_line_error(code, err, "--out", "regular file")
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)
    code, _, err = run(capsys, "frf", "--out", str(tmp_path))
    one_line_error(code, err, "--out")
    same = _good(tmp_path / "same.csv")
    code, _, err = run(capsys, "frf", "--out", str(same), "--png", str(same))
    one_line_error(code, err, "--png", "same file")
    assert same.read_text() == "good\n"


def test_a_read_only_file_is_respected(capsys, tmp_path):
    target = _good(tmp_path / "h.csv")
    target.chmod(0o444)
    code, _, err = run(capsys, "frf", "--out", str(target))
    one_line_error(code, err, "--out", "read-only")
    assert target.read_text() == "good\n" and _temporaries(tmp_path) == []


def test_a_link_is_followed_and_kept(tmp_path):
    real = _good(tmp_path / "real.csv")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    atomic_write(link, "new\n")
    assert link.is_symlink() and real.read_text() == "new\n"
    dangling = tmp_path / "dangling.csv"
    dangling.symlink_to(tmp_path / "nowhere" / "x.csv")
    with pytest.raises(ParameterError, match="does not exist"):
        check_output_file(dangling)


@pytest.mark.parametrize("code_", [errno.ENOSPC, errno.EFBIG, errno.EIO])
def test_a_failing_write_is_one_line_and_leaves_the_previous_file(capsys, tmp_path, monkeypatch, code_):
    target = _good(tmp_path / "h.csv")
    real_fdopen = os.fdopen

    class Failing(io.RawIOBase):
        def __init__(self, fh):
            self.fh = fh

        def write(self, data):
            self.fh.write(data[: len(data) // 2])  # half of it reaches the disk
            raise OSError(code_, os.strerror(code_))

        def close(self):
            self.fh.close()

    monkeypatch.setattr(files.os, "fdopen", lambda fd, *a, **k: Failing(real_fdopen(fd, *a, **k)))
    code, _, err = run(capsys, "frf", "--n", "50", "--out", str(target))
    one_line_error(code, err, "nothing was changed", os.strerror(code_))
    assert target.read_text() == "good\n" and _temporaries(tmp_path) == []


def test_a_failing_write_inside_a_staged_folder_keeps_the_previous_folder(tmp_path, monkeypatch):
    out = tmp_path / "run"
    out.mkdir()
    _good(out / "a.csv")
    monkeypatch.setattr(files.os, "fsync", lambda fd: (_ for _ in ()).throw(OSError(errno.ENOSPC, "No space")))
    with pytest.raises(OutputError) as err, staged_folder(out) as stage:
        atomic_write(stage / "a.csv", "new")
    assert str(out) in str(err.value) and "previous folder is unchanged" in str(err.value)
    assert (out / "a.csv").read_text() == "good\n" and _temporaries(tmp_path) == []


def test_a_file_size_limit_is_one_line_and_leaves_the_previous_file(tmp_path):
    target = _good(tmp_path / "h.csv")

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, resource.RLIM_INFINITY))

    proc = antibend("frf", "--n", "2000", "--out", str(target), preexec_fn=limit)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 2, err
    assert err.count("\n") == 1 and "File too large" in err and "Traceback" not in err
    assert target.read_text() == "good\n" and _temporaries(tmp_path) == []


def test_sweep_into_a_read_only_folder_fails_before_the_sweep(capsys, tmp_path, monkeypatch):
    import antibend.studies.sweep as sweep_study  # the command's caller of plan_sweep, imported before the patch

    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    monkeypatch.setattr(sweep_study, "plan_sweep", lambda *a, **k: pytest.fail("the sweep ran"))
    try:
        code, _, err = run(capsys, "sweep", "--grid", "bars.length=4:5:2", "--out", str(folder / "s.nc"), "--quiet")
    finally:
        folder.chmod(0o755)
    one_line_error(code, err, "--out", "read-only")


def _wait_for_temporary(folder, proc, name, deadline=120.0):
    """Poll until ``proc`` has created the temporary of output ``name`` in ``folder``; True if seen."""
    start = time.monotonic()
    while time.monotonic() - start < deadline and proc.poll() is None:
        if any(p.startswith(f"{TMP_PREFIX}{name}.") for p in _temporaries(folder)):
            return True
        time.sleep(0.0005)
    return False


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
def test_a_signal_during_a_large_write_leaves_the_previous_output_intact(tmp_path, sig):
    target = _good(tmp_path / "big.csv")
    # ~30 MB of CSV: the write is long enough to be interrupted in the middle.
    argv = ("frf", "--n", "300000", "--point", "carbody centre", "--point", "bars middle", "--out", str(target))
    for _attempt in range(5):
        proc = antibend(*argv)
        seen = _wait_for_temporary(tmp_path, proc, "big.csv")
        if seen and proc.poll() is None:
            proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
        if seen and proc.returncode != 0:
            break
        _good(target)  # it finished before the signal: try again
    else:
        pytest.skip("the write always finished before the signal could be sent")
    assert "Traceback" not in err
    assert target.read_text() == "good\n"
    if sig != signal.SIGKILL:
        assert _temporaries(tmp_path) == []
    # A killed run leaves its temporary; the next run removes it.
    proc = antibend("frf", "--n", "20", "--out", str(target))
    proc.communicate(timeout=120)
    assert proc.returncode == 0 and _temporaries(tmp_path) == []
    # the CSV names its vehicle and model in '#' comment lines, then the header
    assert [line for line in target.read_text().splitlines() if not line.startswith("#")][0].startswith("frequency_hz")


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_a_signal_during_a_staged_run_leaves_the_previous_folder_intact(tmp_path, sig):
    out = tmp_path / "c"
    out.mkdir()
    _good(out / "comfort.csv")
    argv = ("comfort", "--speeds", "100", "--track", "ore-low", "--bars", "none", "--out", str(out))
    proc = antibend(*argv)
    seen = _wait_for_temporary(tmp_path, proc, "c")
    if not seen:
        pytest.skip("the run finished before its staged folder was seen")
    proc.send_signal(sig)
    proc.communicate(timeout=120)
    assert sorted(p.name for p in out.iterdir()) == ["comfort.csv"]
    assert (out / "comfort.csv").read_text() == "good\n"
    if sig != signal.SIGKILL:
        assert _temporaries(tmp_path) == []
    proc = antibend(*argv)
    proc.communicate(timeout=300)
    assert proc.returncode == 0 and _temporaries(tmp_path) == []
    assert "report.md" in {p.name for p in out.iterdir()}


# 5. Property-based run over every key and option --------------------------------------------

_KEYS = list(parameter_keys())


def _in_range(key):
    meta = _meta(key)
    low = meta["low"] if meta["low"] > 0 else 1e-6 * (meta["high"] or 1.0)
    high = meta["high"] or 1e6 * low
    return st.floats(0, 1).map(lambda u: low * (high / low) ** u)


_NASTY = st.sampled_from(["1e308", "-1e308", "1e-300", "0", "-1", "nan", "inf", "-inf", "abc", "", " "])


@st.composite
def _override(draw):
    key = draw(st.sampled_from(_KEYS))
    value = draw(st.one_of(_in_range(key).map(repr), _NASTY))
    return f"{key}={value}"


def _finite_json(doc):
    if isinstance(doc, float):
        return math.isfinite(doc)
    if isinstance(doc, dict):
        return all(_finite_json(v) for v in doc.values())
    if isinstance(doc, list):
        return all(_finite_json(v) for v in doc)
    return True


def _outcome(capsys, argv):
    """Exit 0 or exit 2 with one line and no traceback; anything else fails."""
    try:
        code = main(argv)
    except BaseException as err:  # noqa: BLE001 (what escapes is the failure being looked for)
        pytest.fail(f"{argv}: {type(err).__name__}: {err}")
    out, err = capsys.readouterr()
    assert code in (0, 2), (argv, code, err)
    if code == 2:
        assert err.count("\n") == 1 and "Traceback" not in err, (argv, err)
    return code, out


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(override=_override(), fidelity=st.sampled_from(["paper", "modal", "fe"]), bars=st.sampled_from(["none", "beam"]))
def test_every_key_gives_finite_modes_or_one_line(capsys, override, fidelity, bars):
    argv = ["modes", "--json", "--fidelity", fidelity, "--modes", "3", "--bars", bars, "--set", override]
    code, out = _outcome(capsys, argv)
    if code == 0:
        doc = json.loads(out)
        assert _finite_json(doc), (argv, out)
        for m in doc["modes"]:
            assert m["natural_frequency_hz"] >= 0, (argv, m)
            assert m["damping_ratio"] is None or m["damping_ratio"] >= 0, (argv, m)
            if m["damping_ratio"] is None:  # an undamped rigid body: no stiffness
                assert m["natural_frequency_hz"] == 0, (argv, m)


_FRF_OPTIONS = {
    "--f-min": st.one_of(st.floats(0.01, 10).map(repr), _NASTY),
    "--f-max": st.one_of(st.floats(10, 1e5).map(repr), _NASTY),
    "--n": st.one_of(st.integers(2, 300).map(str), _NASTY),
    "--excitation": st.one_of(
        st.sampled_from(["symmetric", "antisymmetric", "1,0", "0,1j", "nan,1", "1", "symetric"]), _NASTY
    ),
    "--point": st.one_of(
        st.sampled_from(["carbody centre", "bars middle", "carbody:0", "carbody:26.4", "bars:2.64", "carbody:30"]),
        _NASTY,
    ),
    "--spacing": st.sampled_from(["log", "linear", "lin", ""]),
    "--quantity": st.sampled_from(["displacement", "acceleration", "velocity"]),
    "--modes": st.one_of(st.integers(1, 8).map(str), _NASTY),
    "--elements": st.one_of(st.integers(2, 60).map(str), _NASTY),
    "--fidelity": st.sampled_from(["paper", "modal", "fe", "exact"]),
    "--bars": st.sampled_from(["none", "spring", "beam", "rods"]),
    "--set": _override(),
}


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(options=st.dictionaries(st.sampled_from(list(_FRF_OPTIONS)), st.none(), min_size=1, max_size=3), data=st.data())
def test_every_frf_option_gives_a_finite_csv_or_one_line(capsys, tmp_path_factory, options, data):
    folder = tmp_path_factory.mktemp("frf")
    out = folder / "h.csv"
    argv = ["frf", "--fidelity", "paper", "--out", str(out), "--n", "40"]  # a drawn --fidelity comes after
    for flag in options:
        argv += [flag, data.draw(_FRF_OPTIONS[flag], label=flag)]
    code, _ = _outcome(capsys, argv)
    if code == 0:
        with open(out, newline="") as fh:
            rows = [row for row in csv.reader(fh) if not row[0].startswith("#")]  # comment lines name the vehicle
        values = [float(x) for row in rows[1:] for x in row[1:]]
        assert values and all(math.isfinite(x) for x in values), argv
    else:
        assert not out.exists()
    assert _temporaries(folder) == []


_COMFORT_OPTIONS = {
    "--speeds": st.one_of(
        st.sampled_from(["80,160", "100:200:3", "0", "100,100", "5:1:2", "1e300", "80:90:0"]), _NASTY
    ),
    "--track": st.sampled_from(["ore-low", "ore-high", "fra6", "fra9", "ore"]),
    "--weighting": st.sampled_from(["wb-en12299", "wb-iso", "wd", "wb"]),
    "--seed": st.one_of(st.integers(0, 2**40).map(str), _NASTY),
    "--duration": st.one_of(st.floats(10, 20).map(repr), _NASTY),
    "--set": _override(),
}


@pytest.mark.slow
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(options=st.dictionaries(st.sampled_from(list(_COMFORT_OPTIONS)), st.none(), max_size=2), data=st.data())
def test_every_comfort_option_gives_finite_indices_or_one_line(capsys, tmp_path_factory, options, data):
    folder = tmp_path_factory.mktemp("comfort")
    out = folder / "c"
    argv = ["comfort", "--fidelity", "paper", "--bars", "none", "--out", str(out)]
    values = {"--speeds": "120", "--track": "ore-low", **{f: data.draw(_COMFORT_OPTIONS[f], label=f) for f in options}}
    for flag, value in values.items():
        argv += [flag, value]
    if "--duration" in options:
        argv.append("--time-domain")
    code, _ = _outcome(capsys, argv)
    if code == 0:
        with open(out / "comfort.csv", newline="") as fh:
            rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
        for row in rows:
            for column in ("weighted_rms_m_per_s2", "sperling_wz"):
                assert math.isfinite(float(row[column])), (argv, row)
    else:
        assert not out.exists()
    assert _temporaries(folder) == []


_REMEDIES_OPTIONS = {
    "--speeds": st.one_of(st.sampled_from(["120", "100,180", "100:200:2", "0", "120,120"]), _NASTY),
    "--track": st.sampled_from(["ore-low", "fra6", "fra9"]),
    "--position": st.sampled_from(["centre", "front", "rear", "middle"]),
    "--weighting": st.sampled_from(["wb-en12299", "wb-iso", "wd"]),
    "--equipment-mass": st.one_of(st.floats(100, 2e4).map(repr), _NASTY),
    "--set": _override(),
}


@pytest.mark.slow
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(options=st.dictionaries(st.sampled_from(list(_REMEDIES_OPTIONS)), st.none(), max_size=2), data=st.data())
def test_every_remedies_option_gives_finite_tables_or_one_line(capsys, tmp_path_factory, options, data):
    folder = tmp_path_factory.mktemp("remedies")
    out = folder / "r"
    argv = ["remedies", "--fidelity", "paper", "--out", str(out)]
    values = {
        "--speeds": "120",
        "--track": "ore-low",
        "--equipment-mass": "3400",
        **{f: data.draw(_REMEDIES_OPTIONS[f], label=f) for f in options},
    }
    for flag, value in values.items():
        argv += [flag, value]
    code, _ = _outcome(capsys, argv)
    if code == 0:
        with open(out / "remedies.csv", newline="") as fh:
            rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
        assert rows, argv
        for row in rows:
            for column in ("weighted_rms", "sperling_wz", "carbody_bending_hz", "added_mass_kg"):
                assert math.isfinite(float(row[column])), (argv, row)
    else:
        assert not out.exists()
    assert _temporaries(folder) == []


_SWEEP_OPTIONS = {
    "--chunk": st.one_of(st.integers(1, 50).map(str), _NASTY),
    "--n-modes": st.one_of(st.integers(1, 6).map(str), _NASTY),
    "--bars": st.sampled_from(["none", "spring", "beam"]),
    "--set": _override(),
}
_GRIDS = st.one_of(
    st.sampled_from(
        [
            "fastening.vertical_stiffness=1e6:1e11:4:log",
            "bars.length=4:6:3",
            "carbody.mass=3e4:4e4:2",
            "bars.length=4:60:3",
            "carbody.mass=-1:1:2",
            "fastening.vertical_stiffness=0:1e9:3:log",
            "carbody.mas=1:2:2",
            "bars.length=4:5:0",
            "bars.length=nan:5:2",
        ]
    ),
    _NASTY,
)


@pytest.mark.slow
@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    grid=_GRIDS,
    options=st.dictionaries(st.sampled_from(list(_SWEEP_OPTIONS)), st.none(), max_size=2),
    suffix=st.sampled_from([".nc", ".csv", ".txt"]),
    data=st.data(),
)
def test_every_sweep_option_gives_finite_frequencies_or_one_line(capsys, tmp_path_factory, grid, options, suffix, data):
    folder = tmp_path_factory.mktemp("sweep")
    out = folder / f"s{suffix}"
    argv = ["sweep", "--fidelity", "paper", "--quiet", "--grid", grid, "--out", str(out)]
    for flag in options:
        argv += [flag, data.draw(_SWEEP_OPTIONS[flag], label=flag)]
    code, _ = _outcome(capsys, argv)
    if code == 0 and suffix == ".csv":
        with open(out, newline="") as fh:
            rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
        assert rows and all(math.isfinite(float(r["natural_frequency_hz"])) for r in rows), argv
    elif code != 0:
        assert not out.exists()
    assert _temporaries(folder) == []


# 6. Property-based run over the options of every other command ------------------------------
#
# Each run is small (--fidelity paper, not the converged default, one speed, a population of 4 and one generation, two
# samples, three optimiser evaluations); the expensive studies (reproduce, convergence) are
# replaced by a recorder: their option checking is what is drawn here, the studies themselves
# are run by test_cli.py and test_convergence.py.

_HUGE = "9" * 400
_BAD_INTS = st.sampled_from(["0", "-1", "-4", "2.5", "1e3", _HUGE, "-" + _HUGE])
_OUT_STATES = st.sampled_from(["new", "existing", "a file", "below a file", "empty"])


def _prepare_out(folder, state):
    """The output path of a run in ``state``: what is there before, to compare with after."""
    out = folder / "out"
    if state == "existing":
        out.mkdir()
        _good(out / "previous.txt")
    elif state == "a file":
        _good(out)
    elif state == "below a file":
        _good(folder / "blocker")
        out = folder / "blocker" / "out"
    elif state == "empty":
        return "", None
    return str(out), _snapshot(folder)


def _snapshot(folder):
    return {str(p.relative_to(folder)): p.read_bytes() if p.is_file() else None for p in sorted(folder.rglob("*"))}


def _names_an_option(err, argv):
    """The one-line error names one of the options given, a key they set, or an option left out."""
    words = {a for a in argv if a.startswith("--")} | {"--out", "--track", "--speeds", "--vary", "--dist", "--layout"}
    words |= {a.split("=", 1)[0].strip() for a in argv if "=" in a and not a.startswith("--")}
    words |= {a for a in argv if "." in a and a.split(".")[0] in sections()}
    return any(w and w in err for w in words)


class _Started(Exception):
    """Raised by a stand-in for an expensive study: every option was valid and the study began."""


def _run_property(capsys, argv, folder=None, before=None):
    """Exit 0, or exit 2 in one line naming an option with nothing left behind; the code and stdout.

    The code is None if a stand-in study raised :class:`_Started`: then, too, nothing may be
    left behind (the staged output is removed, a previous one kept).
    """
    try:
        code = main(argv)
    except _Started:
        code = None
    except BaseException as err:  # noqa: BLE001 (what escapes is the failure being looked for)
        pytest.fail(f"{argv}: {type(err).__name__}: {err}")
    out, err = capsys.readouterr()
    assert code in (0, 2, None) or (code == 3 and argv[0] == "calibrate"), (argv, code, err)
    event(f"{argv[0]}: {'study started' if code is None else f'exit {code}'}")
    if code == 3:  # a fit made and rejected: one line with its reason, the outputs written
        assert err.count("\n") == 1 and err.startswith("antibend calibrate: fit rejected: "), (argv, err)
    if code == 2:
        assert err.count("\n") == 1 and err.startswith("antibend") and "Traceback" not in err, (argv, err)
        assert _names_an_option(err, argv), (argv, err)
    if code not in (0, 3) and before is not None:  # 3: a fit made, rejected and written
        assert _snapshot(folder) == before, argv  # nothing written, nothing changed
    if folder is not None:
        assert _temporaries(folder) == [], argv
    return code, out


def _finite_csv(path):
    """Every number of a CSV file (``#`` comment lines skipped) is finite; the count of numbers."""
    n = 0
    with open(path, newline="") as fh:
        for row in csv.reader(line for line in fh if not line.startswith("#")):
            for cell in row:
                try:
                    x = float(cell)
                except ValueError:
                    continue
                assert math.isfinite(x), (path, row)
                n += 1
    return n


_SPEEDS = st.one_of(st.sampled_from(["120", "80,160", "100:140:2", "0", "5:1:2", "1e300", "80:90:0"]), _NASTY)
_DISTS = st.sampled_from(
    [
        "carbody.mass=normal:34000:1500",
        "fastening.vertical_stiffness=loguniform:1e8:1e11",
        "bars.length=uniform:4:6",
        "bars.length=triangular:4:5:6",
        "carbody.material_damping=lognormal:6e-4:0.1",
        "carbody.mass=normal:34000:-1",
        "carbody.mass=uniform:-1:1",
        "carbody.mass=normal:1e300:1",
        "bars.length=uniform:4:30",
        "carbody.mass=gauss:1:2",
        "carbody.mas=normal:1:2",
        "carbody.mass",
        "carbody.mass=normal:nan:1",
        "carbody.mass=uniform:2:1",
    ]
)

_DESIGN_OPTIONS = {
    "--vary": st.one_of(
        st.sampled_from(
            [
                "bars.length=4:9",
                "bars.diameter=0.08:0.25",
                "fastening.vertical_stiffness=1e8:1e11",
                "bars.length=9:4",
                "bars.length=4:4",
                "bars.length=4:60",
                "bars.length=nan:9",
                "carbody.mas=1:2",
                "bars.length",
                "bars.length=4:9:2",
            ]
        ),
        _NASTY,
    ),
    "--objective": st.sampled_from(["comfort", "mass", "bending", "speed", ""]),
    "--track": st.sampled_from(["ore-low", "fra6", "ore", ""]),
    "--speeds": _SPEEDS,
    "--position": st.sampled_from(["centre", "front", "rear", "worst", "middle", ""]),
    "--weighting": st.sampled_from(["wb-en12299", "wb-iso", "wd", "wb"]),
    "--min-bending-frequency": st.one_of(st.floats(0, 20).map(repr), _NASTY),
    "--population": st.one_of(st.integers(4, 6).map(str), _BAD_INTS, _NASTY),
    "--generations": st.one_of(st.just("1"), st.sampled_from(["0", "-1", "2.5", _HUGE]), _NASTY),
    "--seed": st.one_of(st.integers(0, 2**62).map(str), _BAD_INTS, _NASTY),
    "--bars": st.sampled_from(["none", "spring", "beam"]),
    "--octave-rule": st.none(),
    "--robust": st.none(),
    "--dist": _DISTS,
    "--robust-samples": st.one_of(st.integers(2, 3).map(str), _BAD_INTS, _NASTY),
    "--set": _override(),
}


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    options=st.dictionaries(st.sampled_from(list(_DESIGN_OPTIONS)), st.none(), max_size=3),
    state=_OUT_STATES,
    data=st.data(),
)
def test_every_design_option_gives_a_finite_front_or_one_line(capsys, tmp_path_factory, options, state, data):
    folder = tmp_path_factory.mktemp("design")
    out, before = _prepare_out(folder, state)
    values = {"--vary": "bars.length=4:9", "--track": "ore-low", "--speeds": "120", "--population": "4"}
    values["--generations"] = "1"
    values.update({f: data.draw(_DESIGN_OPTIONS[f], label=f) for f in options})
    if "--robust" in options and "--dist" not in options:
        values["--dist"] = "carbody.mass=normal:34000:1500"
    argv = ["design", "--fidelity", "paper", "--quiet", "--out", out]
    for flag, value in values.items():
        argv += [flag] if value is None else [flag, value]
    code, _ = _run_property(capsys, argv, folder, before)
    if code == 0:
        assert _finite_csv(folder / "out" / "pareto.csv") > 0, argv
        assert _finite_csv(folder / "out" / "history.csv") > 0, argv
        assert not (folder / "out" / "previous.txt").exists()  # the folder was replaced whole


_UNCERTAINTY_OPTIONS = {
    "--dist": _DISTS,
    "--output": st.sampled_from(["bending", "peak", "comfort", "mass"]),
    "--track": st.sampled_from(["ore-low", "fra6", "ore", ""]),
    "--speeds": _SPEEDS,
    "--position": st.sampled_from(["centre", "front", "rear", "worst"]),
    "--weighting": st.sampled_from(["wb-en12299", "wb-iso", "wd", "wb"]),
    "--samples": st.one_of(st.sampled_from(["2", "4", "3", "1"]), _BAD_INTS, _NASTY),
    "--method": st.sampled_from(["sobol", "montecarlo", "lhs"]),
    "--seed": st.one_of(st.integers(0, 2**62).map(str), _BAD_INTS, _NASTY),
    "--bars": st.sampled_from(["none", "spring", "beam"]),
    "--set": _override(),
}


@pytest.mark.slow
@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    options=st.dictionaries(st.sampled_from(list(_UNCERTAINTY_OPTIONS)), st.none(), max_size=3),
    twice=st.booleans(),
    state=_OUT_STATES,
    data=st.data(),
)
def test_every_uncertainty_option_gives_finite_summaries_or_one_line(
    capsys, tmp_path_factory, options, twice, state, data
):
    folder = tmp_path_factory.mktemp("uncertainty")
    out, before = _prepare_out(folder, state)
    values = {"--dist": "carbody.mass=normal:34000:1500", "--samples": "2"}
    values.update({f: data.draw(_UNCERTAINTY_OPTIONS[f], label=f) for f in options})
    argv = ["uncertainty", "--fidelity", "paper", "--quiet", "--out", out]
    for flag, value in values.items():
        argv += [flag, value]
    if twice:  # a second distribution: of the same key (refused) or of another
        argv += ["--dist", data.draw(_DISTS, label="second --dist")]
    code, _ = _run_property(capsys, argv, folder, before)
    if code == 0:
        assert _finite_csv(folder / "out" / "summary.csv") > 0, argv
        for name in ("sobol.csv", "convergence.csv"):
            if (folder / "out" / name).exists():
                _finite_csv(folder / "out" / name)


_MEASURED = os.path.join(os.path.dirname(__file__), os.pardir, "examples", "data", "synthetic_carbody.uff")
_CALIBRATE_OPTIONS = {
    "--fit": st.one_of(
        st.sampled_from(
            [
                "fastening.vertical_stiffness",
                "carbody.material_damping",
                "suspension.vertical_damping=1e4:1e5",
                "carbody.mass=1:1e9",
                "carbody.mass=100:1e9",
                "carbody.length=10:30",
                "bars.length=1:26",
                "fastening.vertical_stiffness=0:1",
                "bars.centre_position",
                "fastening.rotational_stiffness",
                "carbody.mass=5:1",
                "carbody.mass=a:b",
                "carbody.mas",
                "carbody.mass=nan:1",
            ]
        ),
        _NASTY,
    ),
    "--method": st.sampled_from(["frf", "modal", "lscf"]),
    "--f-min": st.one_of(st.floats(0, 5).map(repr), _NASTY),
    "--f-max": st.one_of(st.floats(10, 40).map(repr), _NASTY),
    "--max-evaluations": st.one_of(st.integers(1, 4).map(str), _BAD_INTS, _NASTY),
    "--layout": st.sampled_from(["default", "missing", "the measured file", "a folder"]),
    "--measured": st.sampled_from(["a TOML file", "missing", "empty", "a folder"]),
    "--bars": st.sampled_from(["none", "spring", "beam"]),
    "--set": _override(),
}


@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    options=st.dictionaries(st.sampled_from(list(_CALIBRATE_OPTIONS)), st.none(), max_size=3),
    twice=st.booleans(),
    state=_OUT_STATES,
    data=st.data(),
)
def test_every_calibrate_option_gives_finite_estimates_or_one_line(
    capsys, tmp_path_factory, options, twice, state, data
):
    folder = tmp_path_factory.mktemp("calibrate")
    measured = os.path.abspath(_MEASURED)
    values = {"--measured": "the example", "--fit": "fastening.vertical_stiffness", "--max-evaluations": "3"}
    values.update({f: data.draw(_CALIBRATE_OPTIONS[f], label=f) for f in options})
    files_ = {
        "default": measured.replace(".uff", "_layout.toml"),
        "missing": str(folder / "missing.toml"),
        "the measured file": measured,
        "a folder": str(folder),
        "a TOML file": str(_good(folder / "vehicle.toml", "[carbody]\nmass = 1\n")),
        "empty": str(_good(folder / "empty.uff", "")),
        "the example": measured,
    }
    for flag in ("--layout", "--measured"):
        if flag in values:
            values[flag] = files_[values[flag]]
    out, before = _prepare_out(folder, state)
    argv = ["calibrate", "--fidelity", "paper", "--quiet", "--out", out]
    for flag, value in values.items():
        argv += [flag, value]
    if twice:
        argv += ["--fit", data.draw(_CALIBRATE_OPTIONS["--fit"], label="second --fit")]
    code, _ = _run_property(capsys, argv, folder, before)
    if code in (0, 3):
        _check_calibration_outputs(folder / "out", argv, accepted=code == 0)


def _check_calibration_outputs(out, argv, accepted: bool) -> None:
    """A calibration's folder: finite estimates, a modes table or the reason there is none, the verdict first.

    A rejected fit may give an interval the data do not bound (an infinite end); its estimate is
    still finite, and the report's first lines say why the fit is rejected."""
    if accepted:
        assert _finite_csv(out / "estimates.csv") > 0, argv
    else:
        import pandas as pd

        estimates = pd.read_csv(out / "estimates.csv", comment="#")
        assert len(estimates) and np.isfinite(estimates["estimate"]).all(), argv
        assert not np.isnan(estimates[["ci_low", "ci_high"]].to_numpy(float)).any(), argv
    report = (out / "report.md").read_text()
    if (out / "modes.csv").exists():
        _finite_csv(out / "modes.csv")
    else:  # LSCF found no modes in a narrow band: the report says so
        assert "no mode check" in report, argv
    assert report.startswith("# Calibration accepted" if accepted else "# Calibration REJECTED"), argv
    assert load_vehicle(out / "calibrated.toml") is not None


_MODEL_OPTIONS = {
    "--fidelity": st.sampled_from(["paper", "modal", "fe", "exact"]),
    "--modes": st.one_of(st.integers(1, 4).map(str), _BAD_INTS, _NASTY),
    "--elements": st.one_of(st.integers(2, 12).map(str), _BAD_INTS, _NASTY),
    "--bars": st.sampled_from(["none", "spring", "beam", "rods"]),
    "--preset": st.sampled_from(["apostol-mazilu-dumitriu", "apostol", ""]),
    "--set": _override(),
}


class _Recorder:
    """Stands for an expensive study: records that it was started, and with what vehicle."""

    def __init__(self):
        self.calls = []

    def started(self, vehicle):
        record = dataclasses.asdict(vehicle)
        values = [v for section in record.values() if isinstance(section, dict) for v in section.values()]
        assert all(v is None or not math.isnan(v) for v in values), vehicle
        self.calls.append(vehicle)


@pytest.mark.slow
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    options=st.dictionaries(st.sampled_from(list(_MODEL_OPTIONS)), st.none(), max_size=3),
    port=st.one_of(st.integers(1, 65535).map(str), st.sampled_from(["0", "65536", "-1", "http", _HUGE]), _NASTY),
    data=st.data(),
)
def test_explore_checks_every_option_before_it_serves(capsys, monkeypatch, options, port, data):
    pytest.importorskip("panel")
    import antibend.app.server as server

    recorder = _Recorder()

    class Server:  # serves nothing: the io loop returns at once
        def __init__(self, design):
            self.io_loop = self
            recorder.started(design.vehicle)

        def start(self):
            pass

        def stop(self):
            pass

    monkeypatch.setattr(server, "make_server", lambda design, port, show: Server(design))
    argv = ["explore", "--no-browser", "--port", port]
    for flag in options:
        value = data.draw(_MODEL_OPTIONS[flag], label=flag)
        argv += [flag, value]
    code, _ = _run_property(capsys, argv)
    assert len(recorder.calls) == (1 if code == 0 else 0), argv


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    options=st.dictionaries(st.sampled_from(list(_MODEL_OPTIONS)), st.none(), max_size=3),
    state=_OUT_STATES,
    data=st.data(),
)
def test_reproduce_checks_every_option_before_the_studies(capsys, tmp_path_factory, monkeypatch, options, state, data):
    import antibend.studies.reproduce as reproduce

    recorder = _Recorder()

    def studies(vehicle, model=None, converged="fe", progress=None):
        recorder.started(vehicle)
        raise _Started  # stopped at once: the staged folder must go, a previous one stay

    monkeypatch.setattr(reproduce, "run", studies)
    folder = tmp_path_factory.mktemp("reproduce")
    out, before = _prepare_out(folder, state)
    argv = ["reproduce", "--out", out]
    for flag in options:
        if flag != "--bars":  # reproduce runs every bars variant
            argv += [flag, data.draw(_MODEL_OPTIONS[flag], label=flag)]
    code, _ = _run_property(capsys, argv, folder, before)
    assert (code is None) == bool(recorder.calls) and code != 0, argv


_CONVERGENCE_STUDIES = st.sampled_from(["reference", "fastening", "longitudinal", "bar-length", "bars", ""])


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    studies=st.lists(_CONVERGENCE_STUDIES, max_size=2),
    overrides=st.lists(_override(), max_size=2),
    state=_OUT_STATES,
)
def test_convergence_checks_every_option_before_the_study(
    capsys, tmp_path_factory, monkeypatch, studies, overrides, state
):
    import antibend.studies.convergence as study

    recorder = _Recorder()

    def run_study(vehicle, cases, progress=None, **kwargs):
        recorder.started(vehicle)
        assert cases, studies
        raise _Started

    monkeypatch.setattr(study, "convergence_study", run_study)
    folder = tmp_path_factory.mktemp("convergence")
    out, before = _prepare_out(folder, state)
    argv = ["convergence", "--out", out, *[a for s in studies for a in ("--study", s)]]
    argv += [a for o in overrides for a in ("--set", o)]
    code, _ = _run_property(capsys, argv, folder, before)
    assert (code is None) == bool(recorder.calls) and code != 0, argv


@pytest.mark.slow
def test_convergence_of_a_changed_vehicle_has_finite_tables(capsys, tmp_path):
    # The one convergence run here: one group of cases on a vehicle with two keys changed.
    out = tmp_path / "c"
    argv = ["convergence", "--study", "reference", "--out", str(out)]
    argv += ["--set", "bars.length=8", "--set", "fastening.vertical_stiffness=1e8"]
    assert main(argv) == 0
    capsys.readouterr()
    for name in ("convergence.csv", "orders.csv", "summary.csv"):
        assert _finite_csv(out / name) > 0, name


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    overrides=st.lists(_override(), max_size=3),
    preset=st.sampled_from([None, "apostol-mazilu-dumitriu", "apostol", ""]),
    config=st.sampled_from([None, "saved", "missing", "a folder", "bad TOML", "the save file", "nan"]),
    save=st.sampled_from([None, "new", "existing", "a folder", "empty", "below a file", "the config file"]),
)
def test_every_params_option_lists_or_saves_finite_values_or_one_line(
    capsys, tmp_path_factory, overrides, preset, config, save
):
    folder = tmp_path_factory.mktemp("params")
    saved = _good(folder / "saved.toml", "[carbody]\nmass = 30000.0\n")
    paths = {
        "saved": str(saved),
        "missing": str(folder / "missing.toml"),
        "a folder": str(folder),
        "bad TOML": str(_good(folder / "bad.toml", "[carbody\n")),
        "nan": str(_good(folder / "nan.toml", "[carbody]\nmass = nan\n")),
        "new": str(folder / "new.toml"),
        "existing": str(_good(folder / "existing.toml")),
        "empty": "",
        "below a file": str(folder / "existing.toml" / "x.toml"),
    }
    paths["the save file"] = paths["the config file"] = str(saved)
    argv = ["params", *[a for o in overrides for a in ("--set", o)]]
    if preset is not None:
        argv += ["--preset", preset]
    if config is not None:
        argv += ["--config", paths[config]]
    if save is not None:
        argv += ["--save", paths[save]]
    before = _snapshot(folder)
    code, out = _run_property(capsys, argv, folder, before)
    if code == 0 and save is None:
        values = [line[32:46].strip() for line in out.splitlines()]  # blank: an optional key unset
        assert len(values) == len(_KEYS) and all(math.isfinite(float(v)) or v == "inf" for v in values if v), out
    elif code == 0:
        saved_vehicle = load_vehicle(paths[save])  # what was saved reads back
        assert saved_vehicle is not None


# 7. Random combinations of keys ----------------------------------------------------------------


def _near_range(key):
    """Values within the key's documented range, on its ends, and just outside them."""
    meta = _meta(key)
    low, high = meta["low"], meta["high"]
    edges = [low, low - max(1e-9 * abs(low), 1e-12)]
    if high is not None:
        edges += [high, high * (1 + 1e-9)]
    if meta["inf"]:
        edges.append(math.inf)
    return st.one_of(_in_range(key), st.sampled_from(edges))


@st.composite
def _combination(draw):
    keys = draw(st.lists(st.sampled_from(_KEYS), min_size=2, max_size=4, unique=True))
    return {k: draw(_near_range(k)) for k in keys}


def _outside(key, value):
    meta = _meta(key)
    if math.isinf(value):
        return not meta["inf"]
    below = value <= meta["low"] if meta["low_open"] else value < meta["low"]
    return below or (meta["high"] is not None and value > meta["high"])


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(changes=_combination(), fidelity=st.sampled_from(["paper", "modal"]), bars=st.sampled_from(["none", "beam"]))
def test_combinations_of_keys_give_finite_modes_or_name_a_key_involved(capsys, changes, fidelity, bars):
    argv = ["modes", "--json", "--fidelity", fidelity, "--modes", "2", "--bars", bars]
    argv += [a for k, v in changes.items() for a in ("--set", f"{k}={v!r}")]
    try:
        vehicle = update_vehicle(reference_vehicle(), changes)
    except ParameterError as err:
        involved = set(err.keys) if isinstance(err, CrossCheckError) else {err.key}
        assert err.key in changes, (changes, str(err))
        assert involved & set(changes), (changes, str(err))
        if not isinstance(err, CrossCheckError):
            assert _outside(err.key, changes[err.key]), (changes, str(err))
        code, out = _outcome(capsys, argv)
        assert code == 2
        event(f"refused: {type(err).__name__}")
        return
    assert not any(_outside(k, v) for k, v in changes.items()), changes
    code, out = _outcome(capsys, argv)
    event(f"built: exit {code}")
    if code == 2:  # refused by the model (e.g. no stiffness against a rigid-body motion): one line
        return
    doc = json.loads(out)
    assert _finite_json(doc), (changes, out)
    for m in doc["modes"]:
        assert m["natural_frequency_hz"] >= 0 and (m["damping_ratio"] is None or m["damping_ratio"] >= 0), m
    assert vehicle is not None


# 8. What the property runs found ---------------------------------------------------------------

_DESIGN = ["design", "--fidelity", "paper", "--vary", "bars.length=4:9", "--track", "ore-low", "--speeds", "120"]
_UNCERTAINTY = ["uncertainty", "--dist", "carbody.mass=normal:34000:1500", "--samples", "2", "--quiet"]
_CALIBRATE = ["calibrate", "--measured", os.path.abspath(_MEASURED), "--max-evaluations", "2"]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        # negative seeds reached numpy's SeedSequence: a traceback
        ([*_DESIGN, "--population", "4", "--generations", "1", "--seed", "-1"], ["--seed", "from 0"]),
        ([*_UNCERTAINTY, "--seed", "-1"], ["--seed"]),
        # a seed past 64 bits could not be written to samples.nc: a traceback after the run
        ([*_UNCERTAINTY, "--seed", str(10**26)], ["--seed"]),
        # sizes that cannot be held: "out of memory", naming no option
        ([*_DESIGN, "--population", str(10**12), "--generations", "1"], ["--population", "from 4 to 10000"]),
        ([*_DESIGN, "--population", "4", "--generations", _HUGE], ["--generations", "more than the limit"]),
        ([*_UNCERTAINTY[:-3], "--samples", str(2**40)], ["--samples", "more than the limit"]),
        # a key fitted twice was named "fit", after the progress bar had started
        ([*_CALIBRATE, "--fit", "carbody.mass", "--fit", "carbody.mass"], ["--fit", "carbody.mass", "once"]),
        # a key without a start, and bounds past the key's range, failed once the fit had begun
        ([*_CALIBRATE, "--fit", "bars.centre_position"], ["--fit", "give bounds"]),
        ([*_CALIBRATE, "--fit", "carbody.mass=100:1e9"], ["--fit", "HIGH must lie in the parameter's range"]),
        ([*_CALIBRATE, "--fit", "carbody.mass=1:2"], ["--fit", "LOW must lie in the parameter's range"]),
        # the example's layout has a node on the bars: named as the file's node, not as an option
        ([*_CALIBRATE, "--fit", "carbody.mass", "--bars", "none"], ["--layout", "node 11", "--bars none"]),
        # the preset and the parameter file were named without their dashes
        (["params", "--preset", "apostol"], ["--preset", "'apostol'"]),
        (["params", "--config", "/nonexistent/v.toml"], ["--config", "file not found"]),
    ],
)
def test_options_found_wanting_by_the_property_runs_are_one_line(capsys, tmp_path, argv, words):
    needs_out = argv[0] in ("design", "uncertainty", "calibrate")
    code, _, err = run(capsys, *argv, *(["--out", str(tmp_path / "o")] if needs_out else []))
    one_line_error(code, err, *words)
    assert list(tmp_path.iterdir()) == []


def test_a_bad_value_in_a_parameter_file_names_the_file_and_the_key(capsys, tmp_path):
    bad = _good(tmp_path / "v.toml", "[carbody]\nmass = nan\n")
    code, _, err = run(capsys, "params", "--config", str(bad))
    one_line_error(code, err, f"--config {bad}", "carbody.mass = nan", "from 100 to 1e+07")


def test_saving_parameters_to_an_empty_path_is_refused(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "params", "--save", "")  # it listed the parameters and exited 0
    one_line_error(code, err, "--save")
    assert out == "" and list(tmp_path.iterdir()) == []


def test_an_unresolvable_damping_ratio_is_zero_not_negative():
    # Tiny light bars on stiff fastenings: a 4 MHz mode with (almost) no damping came out at
    # zeta = -3e-18, rounding of its pole's real part, read as an unstable mode.
    v = update_vehicle(reference_vehicle(), {"bars.length": 0.1, "bars.density": 0.1})
    modes = natural_modes(build_system(v, "beam", "paper"))
    assert np.all(modes.damping_ratio >= 0), modes.damping_ratio
    # the reference vehicle's damping ratios are resolved and kept (positive, none set to zero)
    reference = natural_modes(build_system(reference_vehicle(), "beam", "paper"))
    assert np.all(reference.damping_ratio > 0)


@pytest.mark.slow
def test_a_failed_mode_identification_prints_nothing_of_lapack(capfd, tmp_path):
    # A band ending at 10.5 Hz: the modes table's LSCF meets NaN and LAPACK printed
    # "** On entry to DLASCL ..." on the process's stdout; the report says why there is no table.
    out = tmp_path / "cal"
    argv = [*_CALIBRATE, "--fit", "fastening.vertical_stiffness", "--f-max", "10.5", "--out", str(out)]
    assert main(argv) == 3  # two evaluations: the fit is rejected, its outputs written
    printed, _ = capfd.readouterr()
    assert "DLASCL" not in printed and "wrote" in printed
    assert _finite_csv(out / "estimates.csv") > 0
    report = (out / "report.md").read_text()
    assert "modes.csv" in report and ((out / "modes.csv").exists() or "no mode check" in report)


# 9. The last tracebacks and silent results -----------------------------------------------------

_COMFORT = ["comfort", "--bars", "none", "--track", "ore-low"]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        # 1e-300 km/h: every a_w underflowed to 0 and the findings divided by it (a traceback)
        ([*_COMFORT, "--speeds", "1e-300"], ["--speeds", "from 1 to 1200 km/h"]),
        # design took any speed (comfort refused > 1200 km/h): one grammar, one range everywhere
        ([*_DESIGN, "--speeds", "1e9", "--population", "4", "--generations", "1"], ["--speeds", "from 1 to 1200"]),
        ([*_DESIGN, "--speeds", "80:200:1", "--population", "4", "--generations", "1"], ["--speeds", "START = STOP"]),
        ([*_UNCERTAINTY, "--track", "ore-low", "--speeds", "1e9"], ["--speeds", "from 1 to 1200"]),
        # a key that starts at inf, fitted without bounds: inf / 10 and inf * 10 reached the optimiser
        ([*_CALIBRATE, "--fit", "fastening.longitudinal_factor"], ["--fit", "starts at inf", "KEY=LOW:HIGH"]),
        # --set of a key that --dist also gives: the --set was dropped without a word
        ([*_UNCERTAINTY, "--set", "carbody.mass=30000"], ["--dist", "carbody.mass", "also set to 30000.0"]),
        (
            [*_DESIGN, "--population", "4", "--generations", "1", "--robust", "--set", "carbody.mass=30000"]
            + ["--dist", "carbody.mass=normal:34000:100"],
            ["--dist", "carbody.mass", "also set"],
        ),
        # a distribution whose draws the vehicle refuses named the draw, not --dist, once sampling ran
        (
            ["uncertainty", "--dist", "suspension.position_1=uniform:0:20", "--samples", "4", "--quiet"],
            ["--dist", "suspension.position_1=uniform:0:20", "draws suspension.position_1 from", "to 20"],
        ),
        (
            ["uncertainty", "--dist", "bars.length=uniform:4:30", "--samples", "4", "--quiet"],
            ["--dist", "bars.length=uniform:4:30", "shorter than carbody.length"],
        ),
        # 10^8 designs a generation ran for minutes without a word; a run's size is estimated first
        ([*_DESIGN, "--population", "100000000", "--generations", "1"], ["--population", "from 4 to 10000"]),
        ([*_DESIGN, "--population", "1e4", "--generations", "1e6"], ["--generations", "more than the limit"]),
    ],
)
def test_the_last_tracebacks_and_silent_results_are_one_line(capsys, tmp_path, argv, words):
    code, _, err = run(capsys, *argv, "--out", str(tmp_path / "o"))
    one_line_error(code, err, *words)
    assert list(tmp_path.iterdir()) == []


def test_a_distribution_of_a_key_left_unset_is_sampled(capsys, tmp_path):
    """fastening.rotational_stiffness is unset by default (the model derives it): its samples were
    tracked from a base value of None (a traceback)."""
    argv = ["uncertainty", "--dist", "fastening.rotational_stiffness=uniform:0:1e6", "--samples", "2", "--quiet"]
    code, _, err = run(capsys, *argv, "--out", str(tmp_path / "u"))
    assert code == 0, err
    assert _finite_csv(tmp_path / "u" / "summary.csv") > 0


def test_every_command_reads_speeds_with_one_grammar_and_one_range():
    from antibend.app.design import Design
    from antibend.design import parse_speeds as design_speeds
    from antibend.ride.speeds import MAX_SPEED_KMH, MIN_SPEED_KMH, check_speeds, parse_speeds

    for text in ("80,120", "80:200:13", "120", " 100 : 140 : 2 "):
        expected = parse_speeds(text)
        assert list(design_speeds(text)) == expected
        assert Design(reference_vehicle(), speeds=text).speeds_kmh == expected
    for text in ("1e9", "0.5", "1e-300", "0", "-1", "nan", "80,80", "200:80:3", "80:200:0", "80:200:1", "a", ""):
        with pytest.raises(ParameterError) as lib:
            parse_speeds(text, "--speeds")
        with pytest.raises(ParameterError) as design:
            design_speeds(text, "--speeds")
        with pytest.raises(ParameterError) as page:
            Design(reference_vehicle(), speeds=text)
        assert lib.value.allowed == design.value.allowed == page.value.allowed, text
    assert check_speeds([MIN_SPEED_KMH, MAX_SPEED_KMH]) == [1.0, 1200.0]
    for bad in ([0.5], [1e9], [1 + 1j], ["80"], [True]):
        with pytest.raises(ParameterError):
            check_speeds(bad)
    with pytest.raises(TypeError, match="speeds_kmh"):
        check_speeds("80,120")


def test_the_size_of_a_design_run_is_estimated_before_it_starts():
    from antibend.design import DesignProblem, parse_vary, run_size
    from antibend.design.optimise import MAX_POPULATION

    problem = DesignProblem(
        reference_vehicle(), [parse_vary("bars.length=4:9")], track="ore-low", speeds_kmh=[80, 120, 160]
    )
    size = run_size(problem, 40, 30)
    # worst of three positions at three speeds: nine random-response runs a design
    assert (size.designs, size.responses) == (1200, 1200 * 9)
    assert size.history_bytes == 30 * size.generation_bytes / 4  # four copies of a generation at once
    with pytest.raises(ParameterError) as err:
        run_size(problem, MAX_POPULATION + 1, 1)
    assert err.value.key == "population"


def test_natural_modes_takes_a_threshold_in_zero_one():
    system = build_system(reference_vehicle())
    for bad in (2.0, math.nan, -1, 0.0, math.inf, "0.5", True):
        with pytest.raises(ParameterError) as err:
            natural_modes(system, threshold=bad)
        assert err.value.key == "threshold"
    # the threshold decides which modes are called mixed, not the modes themselves
    np.testing.assert_array_equal(
        natural_modes(system, threshold=1.0).natural_frequency_hz, natural_modes(system).natural_frequency_hz
    )


def test_complex_and_text_frequencies_are_refused_not_truncated():
    system = build_system(reference_vehicle())
    for bad in ([1 + 1j, 2.0], np.array([1.0, 2.0], complex), ["1", "2"], "1,2", [True, False], {"f": 1.0}):
        with pytest.raises(ParameterError) as err:
            frequency_response(system, bad)
        assert err.value.key == "frequency_hz"


@pytest.mark.parametrize(
    ("call", "argument"),
    [
        (lambda v, s: build_system({"carbody": {}}), "vehicle"),
        (lambda v, s: build_system(b"vehicle"), "vehicle"),
        (lambda v, s: build_system([v]), "vehicle"),
        (lambda v, s: update_vehicle({"carbody.mass": 1.0}, {}), "vehicle"),
        (lambda v, s: update_vehicle(v, [("carbody.mass", 3e4)]), "values"),
        (lambda v, s: update_vehicle(v, b"carbody.mass=3e4"), "values"),
        (lambda v, s: load_vehicle(b"vehicle.toml"), "path"),
        (lambda v, s: load_vehicle(["vehicle.toml"]), "path"),
        (lambda v, s: frequency_response(v, [1.0]), "system"),
        (lambda v, s: frequency_response(s, [1.0], b"carbody centre"), "points"),
        (lambda v, s: frequency_response(s, [1.0], {"carbody centre": 1}), "points"),
        (lambda v, s: response_peaks(v), "system"),
        (lambda v, s: natural_modes(v), "system"),
        (lambda v, s: files.save_vehicle({"carbody": {}}, "v.toml"), "vehicle"),
        (lambda v, s: files.save_vehicle(v, b"v.toml"), "path"),
    ],
)
def test_library_seams_name_the_argument_of_a_wrong_type(call, argument):
    """A dict, bytes or a list where a Vehicle, a System or a file name belongs: a TypeError or
    ParameterError naming the argument, not the AttributeError of some attribute inside."""
    vehicle = reference_vehicle()
    with pytest.raises((TypeError, ParameterError)) as err:
        call(vehicle, build_system(vehicle))
    text = str(err.value)
    assert text.startswith(argument) or getattr(err.value, "key", None) == argument, text


def _sleeper():
    """A live process that is not this one (its pid holds an output lock)."""
    return subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])


def test_a_second_run_into_a_folder_being_written_is_refused_naming_it(capsys, tmp_path):
    out = tmp_path / "c"
    lock = tmp_path / f"{TMP_PREFIX}c.lock"
    other = _sleeper()
    try:
        lock.write_text(f"{socket.gethostname()} {other.pid}\n")  # as a run writing c holds it
        code, _, err = run(capsys, *_COMFORT, "--speeds", "120", "--out", str(out))
        one_line_error(code, err, "--out", str(out), "being written by another antibend run", str(other.pid))
        assert TMP_PREFIX not in err.replace(TMP_PREFIX + "c.lock", "")  # the folder named, no stage
        with pytest.raises(ParameterError, match="being written"), staged_folder(out, "--out"):
            pass
        assert lock.exists()  # the other run's lock is left alone
    finally:
        other.kill()
        other.wait()
    # that run has died: its lock is stale, taken over, and removed when the run ends
    code, _, err = run(capsys, *_COMFORT, "--speeds", "120", "--out", str(out))
    assert code == 0, err
    assert not lock.exists() and (out / "comfort.csv").is_file()


@pytest.mark.slow
def test_two_runs_into_one_folder_at_once(tmp_path):
    """Started together: one writes the folder, the other is refused in one line naming it
    (before or after computing, whichever finds the other's lock), never an internal path."""
    out = tmp_path / "c"
    argv = [*_COMFORT, "--speeds", "80:200:5", "--out", str(out)]
    procs = [antibend(*argv) for _ in range(2)]
    results = [p.communicate(timeout=600) for p in procs]
    codes = sorted(p.returncode for p in procs)
    errs = [err for _, err in results]
    if codes == [0, 0]:
        pytest.skip("the two runs did not overlap on this machine")
    assert codes == [0, 2], errs
    refused = next(e for e, p in zip(errs, procs) if p.returncode == 2).strip().splitlines()[-1]
    assert "being written by another antibend run" in refused and str(out) in refused
    assert TMP_PREFIX + "c." not in refused.replace(TMP_PREFIX + "c.lock", "")
    assert (out / "comfort.csv").is_file() and _temporaries(tmp_path) == []


# 10. Property runs over measured files and the explorer's query strings ------------------------

_CAL_LAYOUT = (
    '[nodes]\n1 = "carbody:2.0"\n3 = "carbody centre"\n11 = "bars middle"\n[excitation]\ntype = "force"\nnode = 3\n'
)
_BREAKS = st.sampled_from(
    [
        "none",
        "cut",  # the file ends at a random line
        "drop a line",  # a random line removed
        "bad number",  # a random number replaced by text
        "nan",  # a random number replaced by nan
        "dataset type",  # a dataset's type changed to 55
        "real ordinates",  # record 7's ordinate type changed to real double
        "points",  # record 7's number of points changed
        "empty",
        "garbage",
    ]
)


def _measured_file(folder, form: str, n: int, noise: float, seed: int):
    """A small synthetic test (the article's model, three accelerances), as UFF, 58b or CSV."""
    import pandas as pd

    from antibend.calibration import Layout, synthetic_test, write_uff
    from antibend.model.arrangements import ModelChoice

    layout = Layout({1: "carbody:2.0", 3: "carbody centre", 11: "bars middle"}, "force", 3)
    data = synthetic_test(
        reference_vehicle(), layout, np.linspace(5.0, 25.0, n), noise=noise, seed=seed, model=ModelChoice("paper")
    )
    (folder / "m_layout.toml").write_text(_CAL_LAYOUT)
    if form == "csv":
        cols = {"frequency_hz": data.frequency_hz}
        for i, r in enumerate(data.response_nodes):
            cols[f"re {r}:+Z/3:+Z"] = data.values[:, i].real
            cols[f"im {r}:+Z/3:+Z"] = data.values[:, i].imag
        path = folder / "m.csv"
        path.write_text("# quantity = accelerance\n" + pd.DataFrame(cols).to_csv(index=False, float_format="%.17g"))
        return path
    return write_uff(data, folder / "m.uff", binary=form == "58b")


def _break(path, how: str, rnd) -> None:
    data = path.read_bytes()
    lines = data.splitlines(keepends=True)
    if how == "cut":
        path.write_bytes(b"".join(lines[: rnd.randrange(1, len(lines))]))
    elif how == "drop a line":
        del lines[rnd.randrange(len(lines))]
        path.write_bytes(b"".join(lines))
    elif how in ("bad number", "nan"):
        numbers = [i for i, line in enumerate(lines) if b"e-" in line or b"e+" in line]
        if numbers:
            i = rnd.choice(numbers)
            lines[i] = re.sub(rb"[-+]?\d\.\d+e[-+]\d+", b"nan" if how == "nan" else b"abc", lines[i], count=1)
        path.write_bytes(b"".join(lines))
    elif how == "dataset type" and path.suffix == ".uff":
        heads = [i + 1 for i, line in enumerate(lines[:-1]) if line.strip() == b"-1" and lines[i + 1][:6].strip()]
        i = rnd.choice(heads)
        lines[i] = b"    55" + lines[i][6:]
        path.write_bytes(b"".join(lines))
    elif how in ("real ordinates", "points") and path.suffix == ".uff" and b"58b" not in data[:200]:
        sevens = [i for i, line in enumerate(lines) if re.match(rb"^\s+[56]\s+\d+\s+[01]\s", line)]
        if sevens:
            i = rnd.choice(sevens)
            fields = lines[i].split()
            if how == "real ordinates":
                fields[0] = b"4"
            else:
                fields[1] = str(int(fields[1]) + rnd.choice([-3, 1, 7])).encode()
            lines[i] = b"%10s%10s%10s%13s%13s%13s\n" % tuple(fields[:6])
        path.write_bytes(b"".join(lines))
    elif how == "empty":
        path.write_bytes(b"")
    elif how == "garbage":
        path.write_bytes(bytes(rnd.randrange(256) for _ in range(rnd.randrange(1, 400))))


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    form=st.sampled_from(["uff", "58b", "csv"]),
    n=st.integers(3, 80),
    noise=st.sampled_from([0.0, 0.01, 0.2]),
    seed=st.integers(0, 2**32 - 1),
    how=_BREAKS,
    magnitude=st.booleans(),
)
def test_calibrate_reads_every_generated_file_completely_or_refuses_it(
    capsys, tmp_path_factory, form, n, noise, seed, how, magnitude
):
    """Valid and broken measured files (cut, a line lost, text or nan for a number, another
    dataset type, real ordinates, a wrong count of points, empty, random bytes): the command fits
    them (exit 0 or a rejected fit, 3, with its outputs) or refuses them in one line naming the
    file, before anything is written."""
    import random

    folder = tmp_path_factory.mktemp("measured")
    path = _measured_file(folder, form, n, noise, seed)
    _break(path, how, random.Random(seed))
    event(f"{form}: {how}")
    out = folder / "out"
    argv = ["calibrate", "--fidelity", "paper", "--measured", str(path), "--fit", "carbody.material_damping"]
    argv += ["--max-evaluations", "3", "--quiet"]
    argv += ["--out", str(out)] + (["--magnitude-only"] if magnitude else [])
    try:
        code = main(argv)
    except BaseException as err:  # noqa: BLE001 (what escapes is the failure being looked for)
        pytest.fail(f"{how} {form}: {type(err).__name__}: {err}")
    _, err = capsys.readouterr()
    assert code in (0, 2, 3), (how, form, code, err)
    event(f"exit {code}")
    if code == 2:
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert path.name in err or "--measured" in err, err
        assert not out.exists()
    else:
        _check_calibration_outputs(out, argv, accepted=code == 0)
    if how == "none" and n >= 3:
        assert code != 2, err  # an intact file is read


_QUERY_KEYS = st.one_of(
    st.sampled_from(list(parameter_keys())),
    st.sampled_from(["fidelity", "bars", "excitation", "track", "weighting", "slider", "speeds", "modes"]),
    st.sampled_from(["elements", "preset", "carbody.mas", "fidelty", "", "speed"]),
    st.text(max_size=12),
)
_QUERY_VALUES = st.one_of(
    st.sampled_from(["fe", "modal", "beam", "none", "ore-low", "wb-iso", "inf", "unset", "80:200:13", "1e9"]),
    st.sampled_from(["2", "0", "-1", "1e308", "nan", "", " ", "3.5", "1e-300", "80,80", "bars.length", "antisym"]),
    st.floats(allow_nan=True).map(repr),
    st.text(max_size=20),
)


def _query_value(draw_value, as_bytes, as_list):
    value = draw_value.encode("utf-8", "surrogatepass") if as_bytes else draw_value
    return [value] if as_list else value


@settings(max_examples=300, deadline=None)
@given(
    query=st.dictionaries(_QUERY_KEYS, _QUERY_VALUES, max_size=5),
    as_bytes=st.booleans(),
    as_list=st.booleans(),
)
def test_every_query_string_gives_a_design_or_the_clis_error(query, as_bytes, as_list):
    """The explorer's URL as the server receives it (lists of bytes, or strings): a design, or
    one ParameterError as the command line words it; the design it gives has its own query."""
    from antibend.app.design import design_from_query, design_query

    try:
        sent = {k: _query_value(v, as_bytes, as_list) for k, v in query.items()}
    except UnicodeEncodeError:
        return
    try:
        design = design_from_query(sent)
    except ParameterError as err:
        event("refused")
        assert "\n" not in str(err)
        return
    except UnicodeDecodeError:  # a lone surrogate sent as bytes cannot be a URL's UTF-8
        event("undecodable")
        return
    event("design")
    assert design_from_query(design_query(design)) == design


@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(query=st.dictionaries(_QUERY_KEYS, _QUERY_VALUES, max_size=4))
def test_every_query_string_builds_a_page_that_shows_the_error(query):
    """A session opened with any query builds its page: a refused query shows the CLI's error
    and the server's design (never an exception in the session)."""
    pytest.importorskip("panel")
    from bokeh.document import Document
    from panel.io.state import set_curdoc

    from antibend.app.design import Design, design_from_query
    from antibend.app.page import ExplorePage

    base = Design(reference_vehicle())
    sent = {k: [v.encode("utf-8", "surrogatepass")] for k, v in query.items()}
    with set_curdoc(Document()):
        page = ExplorePage(base, None, sent)
    try:
        expected = design_from_query(sent, base)
    except (ParameterError, UnicodeDecodeError):
        assert page.design == base and (page.error.visible or not sent)
    else:
        assert page.design == expected


def test_a_fatigue_check_at_a_speed_the_response_lacks_names_the_speeds(vehicle):
    from types import SimpleNamespace

    from antibend.studies.strength import fatigue_check

    strength = SimpleNamespace(response=SimpleNamespace(speeds_kmh=np.array([80.0, 120.0])))
    with pytest.raises(ParameterError, match=r"speed_kmh = 100.*one of the response's speeds \(80, 120 km/h\)"):
        fatigue_check(vehicle, strength, None, None, 100.0)
