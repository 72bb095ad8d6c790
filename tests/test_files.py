"""Outputs are never damaged: staged folders swap in whole or not at all."""

import os

import pytest

from antibend.output.files import TMP_PREFIX, atomic_write, check_output_folder, staged_folder
from antibend.parameters import ParameterError


def _tree(folder):
    return {p.name: p.read_text() for p in folder.iterdir()}


def test_a_staged_folder_replaces_the_old_one_whole(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    atomic_write(out / "old.txt", "old")
    with staged_folder(out) as stage:
        atomic_write(stage / "new.txt", "new")
        assert _tree(out) == {"old.txt": "old"}  # nothing visible before the swap
    assert _tree(out) == {"new.txt": "new"}
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(TMP_PREFIX)]


@pytest.mark.parametrize("fault", [KeyboardInterrupt, OSError, RuntimeError])
def test_an_interrupted_run_leaves_the_previous_folder_exactly_as_it_was(tmp_path, fault):
    out = tmp_path / "run"
    out.mkdir()
    atomic_write(out / "a.csv", "1,2\n")
    with pytest.raises(fault), staged_folder(out) as stage:
        atomic_write(stage / "a.csv", "half")
        raise fault
    assert _tree(out) == {"a.csv": "1,2\n"}
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(TMP_PREFIX)]


def test_stale_temporaries_of_a_killed_run_are_removed(tmp_path):
    (tmp_path / f"{TMP_PREFIX}run.abc").mkdir()
    (tmp_path / f"{TMP_PREFIX}run.abc" / "x").write_text("x")
    (tmp_path / f"{TMP_PREFIX}run.old.def").write_text("x")
    (tmp_path / f"{TMP_PREFIX}other.ghi").write_text("kept: another output's")
    with staged_folder(tmp_path / "run") as stage:
        (stage / "done").write_text("")
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [f"{TMP_PREFIX}other.ghi", "run"]


@pytest.mark.parametrize("kind", ["file", "link", "missing parent", "empty"])
def test_an_output_folder_that_is_not_a_folder_is_refused_before_anything_is_written(tmp_path, kind):
    target = tmp_path / "x"
    if kind == "file":
        target.write_text("keep")
    elif kind == "link":
        (tmp_path / "real").mkdir()
        target.symlink_to(tmp_path / "real")
    elif kind == "missing parent":
        target = tmp_path / "no" / "x"
    else:
        target = ""
    before = sorted(p.name for p in tmp_path.iterdir())
    with pytest.raises(ParameterError) as err:
        check_output_folder(target)
    assert err.value.key == "path"
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_an_interrupt_in_an_unsplittable_step_is_raised_at_its_end(tmp_path, monkeypatch):
    """The handler defers an interrupt that arrives while a temporary is made or a folder swapped
    in: the step completes, then KeyboardInterrupt is raised, and what the step made is cleaned up."""
    import tempfile

    import pytest

    from antibend.output import files

    made = []
    real = tempfile.mkdtemp

    def mkdtemp_then_signal(*args, **kwargs):
        made.append(real(*args, **kwargs))  # the folder exists ...
        files.interrupt()  # ... and the signal arrives before its name is returned
        return made[-1]

    monkeypatch.setattr(tempfile, "mkdtemp", mkdtemp_then_signal)
    out = tmp_path / "out"
    atomic_write(tmp_path / "keep.txt", "old")
    with pytest.raises(KeyboardInterrupt), staged_folder(out) as stage:
        (stage / "a.txt").write_text("never")
    assert made and not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]  # no stage, no lock left

    monkeypatch.setattr(
        tempfile, "mkstemp", lambda *a, real=tempfile.mkstemp, **k: (real(*a, **k), files.interrupt())[0]
    )
    with pytest.raises(KeyboardInterrupt):
        atomic_write(tmp_path / "keep.txt", "new")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"] and (tmp_path / "keep.txt").read_text() == "old"
    with pytest.raises(KeyboardInterrupt):
        files.interrupt()  # outside a step: at once


def test_an_interrupt_during_the_swap_leaves_the_new_folder_in_place_and_nothing_aside(tmp_path, monkeypatch):
    import pytest

    from antibend.output import files

    out = tmp_path / "out"
    with staged_folder(out) as stage:
        (stage / "a.txt").write_text("old")
    real = os.replace

    def replace_then_signal(src, dst):
        real(src, dst)
        files.interrupt()  # between moving the previous folder aside and moving the stage in

    monkeypatch.setattr(os, "replace", replace_then_signal)
    with pytest.raises(KeyboardInterrupt), staged_folder(out) as stage:
        (stage / "a.txt").write_text("new")
    assert (out / "a.txt").read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_streamed_write_is_atomic_too(tmp_path):
    """``atomic_write(path, write)``: what ``write(fh)`` streams replaces the file only when it completes."""
    import errno

    from antibend.output.files import OutputError

    target = tmp_path / "data.bin"
    atomic_write(target, lambda fh: fh.write(b"old"))
    assert target.read_bytes() == b"old"

    def half_then_fail(fh):
        fh.write(b"half")
        raise RuntimeError("the writer failed")

    def disk_full(fh):
        fh.write(b"half")
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(RuntimeError, match="the writer failed"):
        atomic_write(target, half_then_fail)
    with pytest.raises(OutputError, match="No space left"):
        atomic_write(target, disk_full)
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.bin"]  # no temporary left
