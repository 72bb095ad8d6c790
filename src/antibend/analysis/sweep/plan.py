r"""Parameter sweeps: modes and the carbody bending peak of every design of a grid, batched.

A design's matrices are sums of parts (:meth:`antibend.model.system.System.terms`):
each body's blocks and each connector's :math:`k\,r r^T`.  Changing one
parameter either scales parts (a stiffness, a mass, a damping: the part's
matrix is the same up to a factor) or changes their shape (a length, a
position: new rows).  :func:`plan_sweep` finds out which, for every grid axis,
by building the one-parameter variations with the ordinary model builder:

* *scaling* axes give, per value, one factor per part (an axis of more than 24 values
  is built at 15 of them and its factors fitted, :func:`~antibend.analysis.sweep.factors.axis_factors`,
  every value built where no fit meets each of them to 1e-12); the factors of several
  axes multiply (every part's coefficient is a product of per-parameter terms:
  ``2 k_theta = 2 k_z (b/d)^2 d^2 / 12``, ``k_e = (E A / l) K/(K + 2)``, …);
* *shape* axes (few values) are built once per combination of their values.

The plan checks the product rule on sample designs against the builder before
it is used, sums the parts that always share a coefficient, and splits the
coordinates into the blocks that no part couples (the symmetric and
antisymmetric motions of a symmetric design).  Each chunk of designs is then
assembled block by block as one matrix product (coefficients × parts), and
solved over the stack: the undamped modes by :func:`antibend.analysis.jacobi.symmetric_eigh`
(Jacobi rotations for small blocks, :func:`numpy.linalg.eigh` otherwise), the damped poles
by :func:`antibend.analysis.modes.mode_poles` (Newton refinement from the undamped modes for
small blocks, :func:`numpy.linalg.eig` of the balanced modal state matrix of
:mod:`antibend.analysis.modal` otherwise and where Newton declines); a block that an axis does not
change is solved once along it (``docs/performance.md``).  The carbody-centre peak of the carbody bending
mode is the root of :math:`d|H|^2/d\omega` by a vectorised Newton iteration on
the pole–residue form, started from that mode's damped pole, with a bracketing
scan of the pole's window where Newton does not land on a maximum in it — the
quantity of :func:`antibend.analysis.peaks.carbody_bending_peak`.

Chunks run on one thread per core, or on a dask.distributed cluster
(``scheduler=ADDRESS``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from antibend.analysis.character import characters
from antibend.analysis.identity import BARS_BODY
from antibend.analysis.sweep.factors import RATIO_RTOL, axis_factors, part_matrices, part_ratios  # noqa: F401 (re-exported)
from antibend.analysis.sweep.grid import GridAxis
from antibend.model.arrangements import ModelChoice
from antibend.parameters import ParameterError, Vehicle, check_integer, check_memory
from antibend.parameters.config import update_vehicle

__all__ = [
    "DEFAULT_CHUNK",
    "KINDS",
    "Block",
    "SweepPlan",
    "part_matrices",
    "part_ratios",
    "plan_scattered",
    "plan_sweep",
    "system_builder",
]

#: Designs per chunk of the batched solve (bounds memory to ~ a few hundred MB).
DEFAULT_CHUNK = 20_000
#: State-matrix entries per chunk at most (caps the chunk of large models: FE).
_STATE_ENTRIES = 2_000_000
#: Most combinations of shape-changing values built one by one.
MAX_SHAPE_COMBINATIONS = 100_000


# Parts --------------------------------------------------------------------------------
#: The kinds of part matrices, in the order of their codes.
KINDS = ("mass", "damping", "stiffness")


def _group_parts(kinds: np.ndarray, factors: list[np.ndarray], apart=()) -> np.ndarray:
    """Group index of every part: parts of one kind whose factors agree at every grid value
    always get the same coefficient, so their sum is one part (e.g. the two fastenings).  The
    parts ``apart`` (the bars' own stiffness, whose strain energy names the bars' flexure) keep
    a group of their own."""
    signature = np.concatenate(factors, axis=0) if factors else np.ones((1, len(kinds)))
    firsts: list[int] = []  # first part of each group
    group = np.empty(len(kinds), int)
    apart = set(int(j) for j in apart)
    for j, kind in enumerate(kinds):
        # Factors are ratios of computed matrices: equal ones agree to rounding, not to the bit.
        same = [
            i
            for i, f in enumerate(firsts)
            if j not in apart
            and f not in apart
            and kinds[f] == kind
            and np.allclose(signature[:, j], signature[:, f], rtol=RATIO_RTOL, atol=0.0)
        ]
        group[j] = same[0] if same else len(firsts)
        if not same:
            firsts.append(j)
    return group


@dataclass(frozen=True)
class Block:
    """Free coordinates that no design couples to the others, and the parts that make them.

    Attributes
    ----------
    coords : numpy.ndarray
        Indices of the block's free coordinates (nb,).
    axes : tuple of int
        Scaling axes (indices into :attr:`SweepPlan.factors`) along which the block changes;
        along the others it is solved once.
    parts : tuple of numpy.ndarray
        Per kind (mass, damping, stiffness), the indices of the parts with entries in the block.
    matrices : tuple of numpy.ndarray
        Per kind, those parts' blocks, flattened (n_sel, nb²).
    forcing : tuple of numpy.ndarray
        For damping and stiffness, the force per unit symmetric input of each of those parts
        (n_sel, nb): ``-P[coords, inputs] @ (1, 1)``.
    output : numpy.ndarray
        Carbody-centre displacement row over the block (nb,).
    projector : numpy.ndarray
        Shape-energy projectors over the block (n_components, nb).
    bars : numpy.ndarray
        Indices into the block's coordinates of the bars' own (empty without bars).
    bars_part : int
        Index into ``parts[2]`` (the block's stiffness parts) of the bars' own stiffness, -1 if none.
    """

    coords: np.ndarray
    axes: tuple[int, ...]
    parts: tuple[np.ndarray, np.ndarray, np.ndarray]
    matrices: tuple[np.ndarray, np.ndarray, np.ndarray]
    forcing: tuple[np.ndarray, np.ndarray]
    output: np.ndarray
    projector: np.ndarray
    bars: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    bars_part: int = -1


def _blocks(
    parts: np.ndarray, kinds: np.ndarray, factors, n_dof: int, output, projector, bars=None, bars_part: int = -1
) -> tuple[Block, ...]:
    """The blocks of one shape combination: connected components of the coupling graph of the
    parts' free blocks (every design is a combination of the parts, so what no part couples no
    design couples); a coupling below 1e-13 of a part's diagonal is rounding (its parts are
    positive semi-definite: ``|a_ij| <= sqrt(a_ii a_jj)``)."""
    from scipy.sparse.csgraph import connected_components

    free = np.abs(parts[:, :n_dof, :n_dof])
    d = np.sqrt(np.einsum("pii->pi", free))
    coupled = (free > 1e-13 * d[:, :, None] * d[:, None, :]).any(axis=0) | np.eye(n_dof, dtype=bool)
    n_comp, comp = connected_components(coupled, directed=False)
    unit = np.ones(parts.shape[-1] - n_dof)
    is_bar = np.zeros(n_dof, bool)
    if bars is not None:
        is_bar[bars] = True
    out = []
    for i in range(n_comp):
        blk = np.flatnonzero(comp == i)
        inner = parts[:, blk][:, :, blk]
        inputs = -parts[:, blk, n_dof:] @ unit
        touching = np.any(inner != 0, axis=(1, 2)) | np.any(inputs != 0, axis=1)
        sel = [np.flatnonzero(touching & (kinds == k)) for k in range(3)]
        local_part = np.flatnonzero(sel[2] == bars_part)
        out.append(
            Block(
                coords=blk,
                axes=tuple(ia for ia, f in enumerate(factors) if np.any(f[:, touching] != f[:1, touching])),
                parts=tuple(sel),
                matrices=tuple(inner[j].reshape(len(j), len(blk) ** 2) for j in sel),
                forcing=(inputs[sel[1]], inputs[sel[2]]),
                output=output[blk],
                projector=projector[:, blk],
                bars=np.flatnonzero(is_bar[blk]),
                bars_part=int(local_part[0]) if len(local_part) else -1,
            )
        )
    return tuple(out)


def _bars_layout(system, sig) -> tuple[np.ndarray | None, int]:
    """The bars' free coordinates of ``system`` and the index of their own stiffness among its parts."""
    if not any(b.name == BARS_BODY for b in system.free_bodies):
        return None, -1
    sl = system.slice(BARS_BODY)
    part = [j for j, (kind, src) in enumerate(zip(sig[0], sig[1])) if kind == "stiffness" and src == BARS_BODY]
    return np.arange(sl.start, sl.stop), (part[0] if part else -1)


@dataclass(frozen=True)
class SweepPlan:
    """Everything a chunk of designs needs: parts, factors, outputs (plain arrays, picklable).

    Attributes
    ----------
    axes : tuple of GridAxis
        The grid, in the order of the result's dimensions.
    scaling_axes, shape_axes : tuple of int
        Indices into ``axes`` of the axes that scale parts and of those that change them.
    factors : tuple of numpy.ndarray
        For each scaling axis, the part factors (n_values, n_parts).
    parts : numpy.ndarray
        Part matrices for each combination of shape values (n_shape, n_parts, N, N); the
        builder's parts that always share a coefficient are summed into one.
    kinds : numpy.ndarray
        Index into ``("mass", "damping", "stiffness")`` of each part.
    n_dof : int
        Free coordinates (the rest of ``N`` are inputs).
    component_body, component_label : numpy.ndarray
        Body index of each component, and its label index into ``labels``
        (n_shape, n_components).
    component_mass_part : numpy.ndarray
        Index of the part holding each component's body mass (n_shape, n_components):
        the blocks' projectors are those of the base masses, and a component's energy scales
        with its body's mass factor (a body's mass matrix only ever scales as a whole).
    labels : tuple of str
        The characters ("carbody bending", "bars bounce", …) of every shape combination.
    bending_label : int
        Index of ``"carbody bending"`` in ``labels`` (-1 if absent).
    n_modes : int
        Modes reported per design (the lowest).
    damped : bool
        Whether damping is kept.
    blocks : tuple of tuple of Block
        Per shape combination, the sets of coordinates that no design couples, and the
        parts each is made of.
    description : dict
        Vehicle, bars, model and damping of the sweep (for the result's attributes).
    """

    axes: tuple[GridAxis, ...]
    scaling_axes: tuple[int, ...]
    shape_axes: tuple[int, ...]
    factors: tuple[np.ndarray, ...]
    parts: np.ndarray
    kinds: np.ndarray
    n_dof: int
    component_body: np.ndarray
    component_label: np.ndarray
    component_mass_part: np.ndarray
    labels: tuple[str, ...]
    bending_label: int
    n_modes: int
    damped: bool
    blocks: tuple[tuple[Block, ...], ...] = ()
    description: dict = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.size for a in self.axes)

    @property
    def n_scaling_designs(self) -> int:
        return int(np.prod([self.axes[i].size for i in self.scaling_axes], dtype=np.int64))

    @property
    def n_designs(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    def tasks(self, chunk: int = DEFAULT_CHUNK) -> list[tuple[int, int, int]]:
        """Chunks ``(shape combination, first, last + 1)`` over the scaling designs.

        Parameters
        ----------
        chunk : int
            Designs per task [-].

        Returns
        -------
        list of tuple of int
            ``(g, first, stop)`` for every shape combination ``g`` and every run of at most
            ``chunk`` consecutive scaling designs, ``first`` to ``stop - 1``.
        """
        n = self.n_scaling_designs
        return [(g, a, min(a + chunk, n)) for g in range(len(self.parts)) for a in range(0, n, chunk)]


# Mode character without a Python loop over designs ------------------------------------
def _labelling(system):
    """Projectors over the free coordinates, and the body and name of each character
    (:func:`antibend.analysis.character.characters`)."""
    chars = characters(system)
    return chars.projector, chars.body, list(chars.names)


# Planning ------------------------------------------------------------------------------
def _builder(vehicle: Vehicle, bars: str, model: ModelChoice, damped: bool, full_vehicle: bool = False):
    if full_vehicle:
        from antibend.model.vehicle import build_vehicle_system

        def make(v):
            return build_vehicle_system(
                v, bars, model.fidelity, modes=model.modes, elements=model.elements, damped=damped
            )
    else:

        def make(v):
            return model.build(v, bars, damped)

    counts = None
    if model.fidelity == "fe":  # every design keeps the base design's fixed-interface mode counts
        from antibend.model.reduction import fixed_interface_counts, reduce_system

        counts = fixed_interface_counts(reduce_system(make(vehicle)))

    def build(values: dict):
        v = update_vehicle(vehicle, values) if values else vehicle
        system = make(v)
        if counts is not None:
            system = reduce_system(system, n_modes=counts)
        return system

    return build


def system_builder(vehicle: Vehicle, bars: str, model: ModelChoice, damped: bool = True, *, full_vehicle: bool = False):
    """``build(values: dict) -> System``: ``vehicle`` updated with ``values``, as the sweeps build it.

    ``fe`` models are the Craig–Bampton reductions of :mod:`antibend.model.reduction` with the
    base design's fixed-interface mode counts (every design has the same size);
    ``full_vehicle`` builds :func:`antibend.model.vehicle.build_vehicle_system` instead of
    the carbody–bars system.

    Parameters
    ----------
    vehicle : Vehicle
        Base design (every key not in ``values``).
    bars : str
        Bars variant.
    model : ModelChoice
        Beam model.
    damped : bool
        Keep damping.
    full_vehicle : bool
        Build the full vehicle instead of the carbody–bars system.

    Returns
    -------
    callable
        ``build(values: dict) -> System``; ``build({})`` is the base design.
    """
    return _builder(vehicle, bars, model, damped, full_vehicle)


def plan_sweep(
    vehicle: Vehicle,
    axes,
    bars: str = "beam",
    model: ModelChoice | None = None,
    *,
    damped: bool = True,
    n_modes: int | None = None,
    n_checks: int = 4,
) -> SweepPlan:
    """Work out how the grid's parameters enter the matrices (see the module docstring).

    Parameters
    ----------
    vehicle : Vehicle
        Base design (values of every key not on the grid).
    axes : sequence of GridAxis
        The grid.
    bars : {"none", "spring", "beam"}
        Bars variant.
    model : ModelChoice, optional
        Beam model (None: the article's, ``ModelChoice("paper")``); ``fe`` sweeps use
        the reduced-order model of :mod:`antibend.model.reduction`.
    damped : bool
        Keep damping.
    n_modes : int, optional
        Lowest modes to report (default: all of ``paper``/``modal``, 12 for ``fe``).
    n_checks : int
        Sample designs on which the product rule is checked against the builder.

    Returns
    -------
    SweepPlan
        The axes split into scaling and shape axes, with the parts, factors, blocks and
        mode-character projectors of every shape combination.

    Raises
    ------
    ParameterError
        No axes or a key on two axes, a result too large for memory, more than
        :data:`MAX_SHAPE_COMBINATIONS` combinations of shape values, shape values that
        change the model's size, or axes whose factors do not combine as products.
    """
    model = ModelChoice() if model is None else model
    axes = tuple(axes)
    keys = [a.key for a in axes]
    if not axes:
        raise ParameterError("axes", "(none)", "give at least one KEY=START:STOP:N")
    if len(set(keys)) != len(keys):
        dup = next(k for k in keys if keys.count(k) > 1)
        raise ParameterError("axes", dup, "each key may appear on one axis only")
    if n_modes is not None:
        n_modes = check_integer("n_modes", n_modes, low=1)
    n_designs = math.prod(float(a.size) for a in axes)
    # Each design keeps ~3 floats and a label per mode, and two peak values: >= 40 bytes even
    # for one mode; the full estimate follows once the base model's size is known.
    check_memory("axes", " × ".join(str(a.size) for a in axes), 40 * n_designs, "the sweep's result arrays")
    build = _builder(vehicle, bars, model, damped)
    base = build({})
    reported = min(n_modes or base.n_dof, base.n_dof)
    check_memory(
        "grid", " × ".join(str(a.size) for a in axes), n_designs * (26 * reported + 16), "the sweep's result arrays"
    )
    sig0, parts0 = part_matrices(base)

    scaling, shape, factors = [], [], []
    for ia, axis in enumerate(axes):
        rhos = axis_factors(build, axis.key, axis.values, sig0, parts0)
        if rhos is None:
            shape.append(ia)
        else:
            scaling.append(ia)
            factors.append(rhos)
    n_shape = int(np.prod([axes[i].size for i in shape], dtype=np.int64))
    if n_shape > MAX_SHAPE_COMBINATIONS:
        raise ParameterError(
            "axes",
            " × ".join(axes[i].key for i in shape),
            f"these keys change the model's geometry: at most {MAX_SHAPE_COMBINATIONS} combinations of them",
        )
    combos = list(itertools.product(*[axes[i].values for i in shape]))
    systems = [build({axes[i].key: float(v) for i, v in zip(shape, combo)}) for combo in combos]
    parts_list, rows, labellings, bars_coords = [], [], [], []
    for s in systems:
        sig, parts = part_matrices(s)
        if sig[0] != sig0[0] or sig[2:] != sig0[2:]:
            raise ParameterError("axes", ", ".join(axes[i].key for i in shape), "changes the model's size")
        parts_list.append(parts)
        rows.append(s.output_rows([s.points["carbody centre"]])[0])
        labellings.append(_labelling(s))
        bars_coords.append(_bars_layout(s, sig))
    kinds = np.array([KINDS.index(k) for k in sig0[0]])
    mass_part = {src: j for j, (kind, src) in enumerate(zip(sig0[0], sig0[1])) if kind == "mass"}
    body_names = [b.name for b in base.free_bodies]
    # Shape components per combination (a FE mesh may have more of them for a longer bar):
    # padded with zero rows, which hold no energy.
    vocab = tuple(dict.fromkeys(lab for _, _, labs in labellings for lab in labs))
    n_comp = max(len(p) for p, _, _ in labellings)
    n_dof = sig0[2]
    projectors = np.zeros((len(systems), n_comp, n_dof))
    comp_body = np.zeros((len(systems), n_comp), int)
    comp_label = np.zeros((len(systems), n_comp), int)
    comp_mass = np.zeros((len(systems), n_comp), int)
    for g, (p, bodies, labs) in enumerate(labellings):
        projectors[g, : len(p)] = p
        comp_body[g, : len(p)] = bodies
        comp_mass[g, : len(p)] = [mass_part[body_names[ib]] for ib in bodies]
        comp_label[g, : len(p)] = [vocab.index(lab) for lab in labs]
    default_modes = 12 if model.fidelity == "fe" else n_dof
    n_modes = min(n_dof, n_modes or default_modes)
    # Parts that always get the same coefficient are summed into one.
    bars_part = bars_coords[0][1]
    group = _group_parts(kinds, factors, apart=[bars_part] if bars_part >= 0 else [])
    first = np.array([np.flatnonzero(group == i)[0] for i in range(group.max() + 1)])
    parts = np.zeros((len(systems), len(first), *parts0.shape[1:]))
    for g, p in enumerate(parts_list):
        np.add.at(parts[g], group, p)
    factors, kinds, comp_mass = [f[:, first] for f in factors], kinds[first], group[comp_mass]
    bars_part = int(group[bars_part]) if bars_part >= 0 else -1
    output_row = np.stack(rows)
    blocks = tuple(
        _blocks(parts[g], kinds, factors, n_dof, output_row[g], projectors[g], bars_coords[g][0], bars_part)
        for g in range(len(systems))
    )
    plan = SweepPlan(
        axes=axes,
        scaling_axes=tuple(scaling),
        shape_axes=tuple(shape),
        factors=tuple(factors),
        parts=parts,
        kinds=kinds,
        n_dof=n_dof,
        component_body=comp_body,
        component_label=comp_label,
        component_mass_part=comp_mass,
        labels=vocab,
        bending_label=vocab.index("carbody bending") if "carbody bending" in vocab else -1,
        n_modes=n_modes,
        damped=damped,
        blocks=blocks,
        description={"vehicle": vehicle.name, "bars": bars, "model": model.description, "damped": str(damped)},
    )
    _check_products(plan, build, n_checks)
    return plan


def _check_products(plan: SweepPlan, build, n_checks: int) -> None:
    """The product rule at the grid's corners and random designs, against the builder."""
    rng = np.random.default_rng(12345)
    shape = plan.shape
    picks = {tuple(0 for _ in shape), tuple(n - 1 for n in shape)}
    while len(picks) < min(n_checks, plan.n_designs):
        picks.add(tuple(int(rng.integers(n)) for n in shape))
    for idx in picks:
        values = {a.key: float(a.values[i]) for a, i in zip(plan.axes, idx)}
        terms = build(values).terms()
        actual = np.stack([t[2] for t in terms])
        actual_kinds = np.array([KINDS.index(t[0]) for t in terms])
        g = int(np.ravel_multi_index([idx[i] for i in plan.shape_axes], [shape[i] for i in plan.shape_axes]))
        coef = np.ones(len(plan.kinds))
        for a, f in zip(plan.scaling_axes, plan.factors):
            coef *= f[idx[a]]
        predicted = coef[:, None, None] * plan.parts[g]
        for k in range(3):
            sel = plan.kinds == k
            got, want = predicted[sel].sum(axis=0), actual[actual_kinds == k].sum(axis=0)
            if np.abs(got - want).max() > 1e-9 * max(np.abs(want).max(), 1e-300):
                raise ParameterError(
                    "axes",
                    ", ".join(plan.axes[i].key for i in plan.scaling_axes),
                    "these keys do not combine as products of per-key factors; sweep them one at a time",
                )


def plan_scattered(
    system, coefficients: np.ndarray, *, n_modes: int | None = None, fidelity: str = "paper", damped: bool = True
) -> SweepPlan:
    """A plan whose one axis is a list of scattered designs of one shape (see :mod:`.designs`).

    Parameters
    ----------
    system : System
        The designs' common shape, built with the scaling keys at the base values.
    coefficients : numpy.ndarray
        Factor of each of ``system.terms()`` for every design (n, n_parts).
    n_modes : int, optional
        Lowest modes to report (default as :func:`plan_sweep`).
    fidelity : str
        Model fidelity (sets the default ``n_modes``).
    damped : bool
        Keep damping.

    Returns
    -------
    SweepPlan
        One scaling axis ``design`` (values ``0 … n-1``) whose factors are the
        ``coefficients`` (parts that always share a coefficient summed), and one shape
        combination: ``system``'s.
    """
    sig0, parts0 = part_matrices(system)
    coefficients = np.asarray(coefficients, dtype=float)
    axis = GridAxis("design", np.arange(len(coefficients)))
    kinds = np.array([KINDS.index(k) for k in sig0[0]])
    lab = _labelling(system)
    if lab is None:
        raise ParameterError("fidelity", fidelity, "mode labels cannot be computed for this model")
    projector, bodies, labs = lab
    vocab = tuple(dict.fromkeys(labs))
    mass_part = {src: j for j, (kind, src) in enumerate(zip(sig0[0], sig0[1])) if kind == "mass"}
    body_names = [b.name for b in system.free_bodies]
    n_dof = sig0[2]
    default_modes = 12 if fidelity == "fe" else n_dof
    n_modes = min(n_dof, n_modes or default_modes)
    bars_coords, bars_part = _bars_layout(system, sig0)
    group = _group_parts(kinds, [coefficients], apart=[bars_part] if bars_part >= 0 else [])
    first = np.array([np.flatnonzero(group == i)[0] for i in range(group.max() + 1)])
    parts = np.zeros((1, len(first), *parts0.shape[1:]))
    np.add.at(parts[0], group, parts0)
    factors, kinds = [coefficients[:, first]], kinds[first]
    comp_mass = group[np.array([mass_part[body_names[ib]] for ib in bodies])]
    bars_part = int(group[bars_part]) if bars_part >= 0 else -1
    output_row = system.output_rows([system.points["carbody centre"]])[0]
    blocks = (_blocks(parts[0], kinds, factors, n_dof, output_row, projector, bars_coords, bars_part),)
    return SweepPlan(
        axes=(axis,),
        scaling_axes=(0,),
        shape_axes=(),
        factors=tuple(factors),
        parts=parts,
        kinds=kinds,
        n_dof=n_dof,
        component_body=np.asarray(bodies)[None],
        component_label=np.array([vocab.index(x) for x in labs])[None],
        component_mass_part=comp_mass[None],
        labels=vocab,
        bending_label=vocab.index("carbody bending") if "carbody bending" in vocab else -1,
        n_modes=n_modes,
        damped=damped,
        blocks=blocks,
        description={"bars": system.name, "damped": str(damped)},
    )
