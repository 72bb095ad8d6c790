"""antibend: vertical dynamics of railway carbodies with anti-bending bars.

The package's folders are its layers, each importing only those below it
(enforced by an import-linter contract in ``pyproject.toml``):

:mod:`~antibend.parameters` → :mod:`~antibend.model` → :mod:`~antibend.analysis`
→ :mod:`~antibend.ride` → :mod:`~antibend.studies` → :mod:`~antibend.output`
→ :mod:`~antibend.cli`.  See ``docs/architecture.md``.

Examples
--------
>>> from antibend import build_system, natural_modes, reference_vehicle
>>> modes = natural_modes(build_system(reference_vehicle(), bars="none"))
>>> round(float(modes.natural_frequency_hz[modes.find("carbody bending")]), 3)
8.058
"""

from antibend.analysis.frf import frequency_response
from antibend.analysis.modes import natural_modes
from antibend.analysis.peaks import response_peaks
from antibend.model.arrangements import build_system
from antibend.model.system import System
from antibend.parameters import (
    PRESETS,
    Bars,
    Carbody,
    Fastening,
    ParameterError,
    Suspension,
    Vehicle,
    reference_vehicle,
)

__all__ = [
    "PRESETS",
    "Bars",
    "Carbody",
    "Fastening",
    "ParameterError",
    "Suspension",
    "System",
    "Vehicle",
    "build_system",
    "frequency_response",
    "natural_modes",
    "reference_vehicle",
    "response_peaks",
]
