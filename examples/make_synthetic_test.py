"""Make the example measured dataset: a SYNTHETIC hammer test of the reference carbody with bars.

The "measurement" is the finite-element model (20 carbody elements) of the
reference vehicle (Apostol, Mazilu & Dumitriu, Technologies 2025, 13(1), 31) with
three parameters changed to stand for the unknown real carbody
(:data:`antibend.calibration.synthetic.EXAMPLE_TRUTH`):

* ``fastening.vertical_stiffness`` = 8e9 N/m (the preset has 10e9),
* ``carbody.material_damping`` = 7.0e-4 s (preset 5.968e-4),
* ``suspension.vertical_damping`` = 30e3 N s/m (preset 34.28e3),

driven by a unit vertical force at the carbody centre (node 3) and seen as
accelerances at four nodes, 0.1 to 30 Hz in 0.1 Hz steps, with 1 % relative
complex Gaussian noise from seed 2026 (:mod:`antibend.calibration.synthetic`).
The files are written as UFF dataset 58 (ASCII) with the word SYNTHETIC in every
record's header, and a layout TOML::

    python examples/make_synthetic_test.py [OUT_DIR]   # default: examples/data
"""

from __future__ import annotations

import sys
from pathlib import Path

from antibend.calibration.synthetic import write_example_test

if __name__ == "__main__":
    paths = write_example_test(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent / "data")
    print("wrote", *paths)
