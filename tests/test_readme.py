"""The README's quoted numbers against a run of the commands it shows (docs/make_figures.py).

The README's generated blocks (between ``<!-- generated: NAME -->`` and ``<!-- end generated -->``)
are what ``python docs/make_figures.py`` writes from ``antibend reproduce`` and the README's
``antibend comfort`` command; these tests run the same commands and fail when a block differs
(the reproduce blocks are checked by ``tests/test_cli.py::test_reproduce_writes_every_output``, on
the run it makes anyway).
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

from antibend.cli import main

ROOT = Path(__file__).resolve().parent.parent


def _script():
    spec = importlib.util.spec_from_file_location("make_figures", ROOT / "docs" / "make_figures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_generated_blocks_round_trip():
    mf = _script()
    text = "a\n<!-- generated: x -->\nold\n<!-- end generated -->\nb\n<!-- generated: y -->\nkeep\n<!-- end generated -->\n"
    new = mf.replace_blocks(text, {"x": "| new |"})
    assert mf.readme_blocks(new) == {"x": "| new |", "y": "keep"}
    assert new.startswith("a\n") and new.endswith("<!-- end generated -->\n")


def test_readme_has_the_generated_blocks():
    blocks = _script().readme_blocks((ROOT / "README.md").read_text(encoding="utf-8"))
    assert set(blocks) == {
        "reproduce-numbers",
        "verdicts",
        "table3-excerpt",
        "comfort-table",
        "design-table",
        "design-findings",
        "uncertainty-table",
        "uncertainty-findings",
    }


def _readme_commands() -> list[str]:
    """Every ``antibend`` command line of the README's bash blocks, continuation lines joined."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = " ".join(line.split("#")[0].split())
            if line.startswith("antibend "):
                commands.append(line)
    return commands


@pytest.mark.parametrize("name, out", [("DESIGN_ARGS", "design-ore-low"), ("UNCERTAINTY_ARGS", "uncertainty-fe")])
def test_the_readme_shows_the_commands_its_numbers_come_from(name, out):
    mf = _script()
    assert mf.command_text(getattr(mf, name), out) in _readme_commands()


@pytest.mark.slow
@pytest.mark.parametrize("name, blocks", [("DESIGN_ARGS", "design_blocks"), ("UNCERTAINTY_ARGS", "uncertainty_blocks")])
def test_readme_design_and_uncertainty_numbers_match_a_run(tmp_path, capsys, name, blocks):
    # The README's own command (checked above), run here rather than by the documentation
    # tests: its table and the numbers of its findings are made from the run's outputs.
    mf = _script()
    args = [*getattr(mf, name)]
    if "--quiet" not in args:
        args.append("--quiet")
    assert main([*args, "--out", str(tmp_path / "run")]) == 0
    capsys.readouterr()
    quoted = mf.readme_blocks((ROOT / "README.md").read_text(encoding="utf-8"))
    for block, text in getattr(mf, blocks)(tmp_path / "run").items():
        assert quoted[block] == text, f"README block {block} is stale: run python docs/make_figures.py"


@pytest.mark.slow
def test_readme_comfort_table_matches_a_run(tmp_path, capsys):
    mf = _script()
    # The README's command at the three speeds its table quotes: every speed is its own run on the
    # same seeded profile, so these rows are those of the full 13-speed command (a quarter of its time).
    args = list(mf.COMFORT_ARGS)
    args[args.index("--speeds") + 1] = "80,160,200"
    assert main([*args, "--out", str(tmp_path / "c")]) == 0
    capsys.readouterr()
    quoted = mf.readme_blocks((ROOT / "README.md").read_text(encoding="utf-8"))
    assert quoted["comfort-table"] == mf.comfort_block(tmp_path / "c"), (
        "README comfort table is stale: run python docs/make_figures.py"
    )
