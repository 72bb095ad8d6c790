"""Shared fixtures."""

import matplotlib
import pytest

from antibend import reference_vehicle

# Tests draw off-screen; matplotlib's object API needs no backend, pyplot would.
matplotlib.use("Agg")


@pytest.fixture(scope="session")
def vehicle():
    """The built-in reference vehicle (Apostol, Mazilu & Dumitriu)."""
    return reference_vehicle()
