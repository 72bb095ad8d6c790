"""The package's layering rules, checked: the numeric core imports no plotting, CLI or file-format code."""

import subprocess
import sys

import click

from antibend.cli import cli

CORE = [
    "antibend",
    "antibend.parameters",
    "antibend.presets",
    "antibend.beam",
    "antibend.bodies",
    "antibend.connectors",
    "antibend.assembly",
    "antibend.models",
    "antibend.analysis",
    "antibend.results",
    "antibend.studies",
]
FORBIDDEN = ["matplotlib", "click", "tomli_w", "tomllib", "pandas", "xarray", "netCDF4", "h5netcdf", "tqdm"]


def test_core_imports_nothing_outside_the_core():
    code = (
        "import sys\n"
        + "".join(f"import {m}\n" for m in CORE)
        + f"print(','.join(m for m in {FORBIDDEN!r} if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "", f"the numeric core imported {out}"


def _commands(group):
    for name, cmd in group.commands.items():
        if isinstance(cmd, click.Group):
            yield from _commands(cmd)
        else:
            yield name, cmd


def test_every_command_and_option_is_documented():
    for name, cmd in _commands(cli):
        assert cmd.help, f"command {name} has no help"
        for p in cmd.params:
            if isinstance(p, click.Option):
                assert p.help, f"{name} {p.opts[0]} has no help"
