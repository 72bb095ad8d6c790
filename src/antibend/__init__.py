"""antibend: vertical dynamics of railway carbodies with anti-bending bars.

Layers: parameters (:mod:`~antibend.parameters`, :mod:`~antibend.presets`) →
bodies and connectors (:mod:`~antibend.bodies`, :mod:`~antibend.connectors`) →
one assembly (:mod:`~antibend.assembly`, arranged by :mod:`~antibend.models`) →
analyses (:mod:`~antibend.analysis`) → results (:mod:`~antibend.results`) →
studies, plots, reports and the CLI.

Examples
--------
>>> from antibend import build_system, natural_modes, reference_vehicle
>>> modes = natural_modes(build_system(reference_vehicle(), bars="none"))
>>> round(float(modes.natural_frequency_hz[modes.find("carbody bending")]), 3)
8.058
"""

from .analysis import frequency_response, natural_modes, response_peaks
from .assembly import System
from .models import build_system
from .parameters import Bars, Carbody, Fastening, ParameterError, Suspension, Vehicle
from .presets import PRESETS, reference_vehicle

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
