"""Named, cited parameter sets.

Each preset is a :class:`~antibend.parameters.Vehicle` built from one published
source; :data:`PRESETS` is the registry the CLI's ``--preset`` chooses from.
"""

from __future__ import annotations

from collections.abc import Callable

from .parameters import Bars, Bogie, Carbody, Fastening, Suspension, Vehicle

__all__ = ["PRESETS", "get_preset", "manchester_benchmark_bogie", "reference_vehicle"]


def manchester_benchmark_bogie() -> Bogie:
    """The bogie of the Manchester Benchmark passenger coach, the full vehicle's default.

    Source: S. Iwnicki, *Manchester benchmarks for rail vehicle simulation*,
    Vehicle System Dynamics 30(3–4), 295–313 (1998), vehicle 1 (whose bogie
    spacing, 19 m, is also the article's); values as given in
    ``shared/spec/vehicle.md`` §1: frame mass 2 615 kg, pitch inertia
    1 476 kg m², wheelbase 2.56 m, per axle box 1.2 MN/m and 4 kN s/m.
    A cited default, not the article group's own bogie: replace it with
    ``--set bogie.KEY=VALUE`` or a ``[bogie]`` TOML table.
    """
    return Bogie(mass=2_615.0, pitch_inertia=1_476.0, wheelbase=2.56, axle_box_stiffness=1.2e6, axle_box_damping=4.0e3)


def reference_vehicle() -> Vehicle:
    """The reference carbody and bars of Apostol, Mazilu & Dumitriu.

    Source: M. Apostol, T. Mazilu, M. Dumitriu, *Study on the dynamic response of
    the carbody–anti-bending bars system*, University Politehnica of Bucharest
    (tables of the reference vehicle; ``shared/spec/model.md`` §2).  The
    structural damping ratios ``mu/E`` are the article's modal damping over
    modal stiffness, ``c_mc / k_mc = 53.117 kN s/m / 88.998 MN/m`` and
    ``c_m / k_m = 860 N s/m / 30.33 MN/m``.  The article sweeps the fastening
    and fixes no reference value for it: ``k_z = 10 GN/m``, ``K = inf`` and
    ``k_theta = k_z b²/12`` with ``b = 1.3 d`` are this package's defaults.
    The bogies (used only by the full-vehicle model) are
    :func:`manchester_benchmark_bogie`, a cited default from another source.
    """
    return Vehicle(
        carbody=Carbody(mass=34_000.0, length=26.4, bending_stiffness=3.158e9, material_damping=53.117e3 / 88.998e6),
        suspension=Suspension(vertical_stiffness=1.2e6, vertical_damping=34.28e3, position_1=22.7, position_2=3.7),
        bars=Bars(
            length=5.28,
            diameter=0.17,
            youngs_modulus=210e9,
            density=7850.0,
            material_damping=860.0 / 30.33e6,
            lever_arm=1.2,
        ),
        fastening=Fastening(vertical_stiffness=10e9, longitudinal_factor=float("inf"), width_ratio=1.3),
        bogie=manchester_benchmark_bogie(),
        name="apostol-mazilu-dumitriu",
    )


#: Registry of presets by name.
PRESETS: dict[str, Callable[[], Vehicle]] = {"apostol-mazilu-dumitriu": reference_vehicle}


def get_preset(name: str) -> Vehicle:
    """The preset called ``name``; :class:`ParameterError` lists the choices otherwise."""
    from .parameters import check_choice

    return PRESETS[check_choice("preset", name, tuple(PRESETS))]()
