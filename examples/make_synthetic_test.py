"""Make the example measured dataset: a SYNTHETIC hammer test of the reference carbody with bars.

The "measurement" is the finite-element model (20 carbody elements) of the
reference vehicle (Apostol, Mazilu & Dumitriu, Technologies 2025, 13(1), 31) with
three parameters changed to stand for the unknown real carbody:

* ``fastening.vertical_stiffness`` = 8e9 N/m (the preset has 10e9),
* ``carbody.material_damping`` = 7.0e-4 s (preset 5.968e-4),
* ``suspension.vertical_damping`` = 30e3 N s/m (preset 34.28e3),

driven by a unit vertical force at the carbody centre (node 3) and seen as
accelerances at four nodes, 0.1 to 30 Hz in 0.1 Hz steps, with 1 % relative
complex Gaussian noise from seed 2026 (:mod:`antibend.calibration.synthetic`).
The files are written as UFF dataset 58 (ASCII) with the words SYNTHETIC in every
record's header, and a layout TOML::

    python examples/make_synthetic_test.py [OUT_DIR]   # default: examples/data
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from antibend.calibration import read_layout, synthetic_test, write_uff
from antibend.model.arrangements import ModelChoice
from antibend.parameters import reference_vehicle, update_vehicle

#: The parameters of the synthetic carbody (the "truth" a calibration should find).
TRUTH = {
    "fastening.vertical_stiffness": 8e9,
    "carbody.material_damping": 7.0e-4,
    "suspension.vertical_damping": 30e3,
}
NOISE = 0.01
SEED = 2026
MODEL = ModelChoice("fe", elements=20)
FREQUENCY_HZ = np.round(np.arange(1, 301) * 0.1, 10)

LAYOUT = """\
# Layout of the SYNTHETIC test in synthetic_carbody.uff (made by make_synthetic_test.py)
[nodes]              # UFF node number = a model point, as --point takes it
1 = "carbody:2.0"
2 = "carbody:8.0"
3 = "carbody centre"
11 = "bars middle"
[excitation]
type = "force"       # a force at a node (hammer, shaker); or "bogies" for a base-excitation rig
node = 3
"""

HEADER = (
    "SYNTHETIC test data made by antibend, not a measurement",
    "reference carbody with bars, FE model 20 elements",
    "k_z=8e9 N/m, mu_c/E_c=7.0e-4 s, c_susp=30e3 N s/m",
    f"1 % relative complex Gaussian noise, seed {SEED}",
    "force at node 3 (carbody centre), accelerance",
)


def make(out_dir: Path) -> tuple[Path, Path]:
    """Write ``synthetic_carbody.uff`` and ``synthetic_carbody_layout.toml`` into ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    layout_path = out_dir / "synthetic_carbody_layout.toml"
    layout_path.write_text(LAYOUT, encoding="utf-8")
    layout = read_layout(layout_path)
    truth = update_vehicle(reference_vehicle(), TRUTH)
    data = synthetic_test(truth, layout, FREQUENCY_HZ, noise=NOISE, seed=SEED, model=MODEL, frf_type="accelerance")
    uff_path = write_uff(data, out_dir / "synthetic_carbody.uff", header=HEADER)
    return uff_path, layout_path


if __name__ == "__main__":
    paths = make(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent / "data")
    print("wrote", *paths)
