r"""Parameter sweeps: modes and the carbody bending peak of every design of a grid, batched.

A design's matrices are sums of parts (:meth:`antibend.assembly.System.terms`):
each body's blocks and each connector's :math:`k\,r r^T`.  Changing one
parameter either scales parts (a stiffness, a mass, a damping: the part's
matrix is the same up to a factor) or changes their shape (a length, a
position: new rows).  :func:`plan_sweep` finds out which, for every grid axis,
by building the one-parameter variations with the ordinary model builder:

* *scaling* axes give, per value, one factor per part; the factors of several
  axes multiply (every part's coefficient is a product of per-parameter terms:
  ``2 k_theta = 2 k_z (b/d)^2 d^2 / 12``, ``k_e = (E A / l) K/(K + 2)``, …);
* *shape* axes (few values) are built once per combination of their values.

The plan checks the product rule on sample designs against the builder before
it is used, sums the parts that always share a coefficient, and splits the
coordinates into the blocks that no part couples (the symmetric and
antisymmetric motions of a symmetric design).  Each chunk of designs is then
assembled block by block as one matrix product (coefficients × parts), and
solved by stacked eigen-decompositions (:func:`numpy.linalg.eigh` for the
undamped modes, :func:`numpy.linalg.eig` of the balanced modal state matrix for
the damped poles, as in :mod:`antibend.fast`); a block that an axis does not
change is solved once along it.  The carbody-centre peak of the carbody bending
mode is the root of :math:`d|H|^2/d\omega` by a vectorised Newton iteration on
the pole–residue form, started from that mode's damped pole, with a bracketing
scan of the pole's window where Newton does not land on a maximum in it — the
quantity of :func:`antibend.studies.carbody_bending_peak`.

Chunks run on one thread per core, or on a dask.distributed cluster
(``scheduler=ADDRESS``).
"""

from __future__ import annotations

import itertools
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from .config import update_vehicle
from .parameters import ParameterError, Vehicle, parameter_keys, unknown_key
from .studies import PEAK_WINDOW, ModelChoice

__all__ = ["GridAxis", "SweepPlan", "SweepResult", "parse_grid", "plan_sweep", "run_sweep", "sweep"]

#: Designs per chunk of the batched solve (bounds memory to ~ a few hundred MB).
DEFAULT_CHUNK = 20_000
#: State-matrix entries per chunk at most (caps the chunk of large models: FE).
_STATE_ENTRIES = 2_000_000
#: Relative tolerance of the proportionality and product-rule checks.
_RTOL = 1e-11
#: Most combinations of shape-changing values built one by one.
MAX_SHAPE_COMBINATIONS = 100_000


@dataclass(frozen=True)
class GridAxis:
    """One axis of a sweep grid.

    Attributes
    ----------
    key : str
        Parameter key ``section.field`` (a dimension name of the result).
    values : numpy.ndarray
        The values along the axis [SI unit of the key].
    """

    key: str
    values: np.ndarray

    @property
    def size(self) -> int:
        return len(self.values)


def _check_key(key: str, option: str = "--grid") -> str:
    keys = parameter_keys()
    if key not in keys:
        raise unknown_key(key, keys, option)
    return key


def parse_grid(text: str) -> GridAxis:
    """Parse ``KEY=START:STOP:N[:log]`` into a :class:`GridAxis`.

    ``N`` equally spaced values from ``START`` to ``STOP`` (both included),
    geometrically spaced with ``:log``; ``N = 1`` gives ``START`` alone.
    """
    form = "must be KEY=START:STOP:N or KEY=START:STOP:N:log, e.g. fastening.vertical_stiffness=1e6:1e11:50:log"
    if "=" not in text:
        raise ParameterError("--grid", text, form)
    key, spec = (p.strip() for p in text.split("=", 1))
    _check_key(key)
    parts = [p.strip() for p in spec.split(":")]
    if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3].lower() != "log"):
        raise ParameterError("--grid", text, form)
    try:
        start, stop = float(parts[0]), float(parts[1])
    except ValueError:
        raise ParameterError("--grid", text, "START and STOP must be numbers") from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise ParameterError("--grid", text, "START and STOP must be finite numbers")
    try:
        n = int(parts[2])
    except ValueError:
        raise ParameterError("--grid", text, "N must be a whole number >= 1") from None
    if n < 1:
        raise ParameterError("--grid", text, "N must be a whole number >= 1")
    if len(parts) == 4:
        if start <= 0 or stop <= 0:
            raise ParameterError("--grid", text, "a log grid needs START > 0 and STOP > 0")
        values = np.geomspace(start, stop, n)
    else:
        values = np.linspace(start, stop, n)
    if n == 1:
        values = np.array([start])
    return GridAxis(key, values)


# Parts --------------------------------------------------------------------------------
_KINDS = ("mass", "damping", "stiffness")


def _parts(system) -> tuple[tuple, np.ndarray]:
    """Signature (kinds, sources, n_dof, n_inputs) and the stacked part matrices of ``system``."""
    terms = system.terms()
    sig = (tuple(t[0] for t in terms), tuple(t[1] for t in terms), system.n_dof, system.n_inputs)
    return sig, np.stack([t[2] for t in terms])


def _ratios(base: np.ndarray, other: np.ndarray) -> np.ndarray | None:
    """Per-part factor ``other_j = rho_j base_j``; None if some part is not a multiple of its base."""
    b = base.reshape(len(base), -1)
    o = other.reshape(len(other), -1)
    nb = np.einsum("ij,ij->i", b, b)
    rho = np.where(nb > 0, np.einsum("ij,ij->i", o, b) / np.where(nb > 0, nb, 1.0), 0.0)
    resid = np.abs(o - rho[:, None] * b).max(axis=1)
    scale = np.maximum(np.abs(o).max(axis=1), np.abs(b).max(axis=1))
    if np.any(resid > _RTOL * scale):
        return None
    return rho


def _group_parts(kinds: np.ndarray, factors: list[np.ndarray]) -> np.ndarray:
    """Group index of every part: parts of one kind whose factors agree at every grid value
    always get the same coefficient, so their sum is one part (e.g. the two fastenings)."""
    signature = np.concatenate(factors, axis=0) if factors else np.ones((1, len(kinds)))
    firsts: list[int] = []  # first part of each group
    group = np.empty(len(kinds), int)
    for j, kind in enumerate(kinds):
        # Factors are ratios of computed matrices: equal ones agree to rounding, not to the bit.
        same = [
            i
            for i, f in enumerate(firsts)
            if kinds[f] == kind and np.allclose(signature[:, j], signature[:, f], rtol=_RTOL, atol=0.0)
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
    """

    coords: np.ndarray
    axes: tuple[int, ...]
    parts: tuple[np.ndarray, np.ndarray, np.ndarray]
    matrices: tuple[np.ndarray, np.ndarray, np.ndarray]
    forcing: tuple[np.ndarray, np.ndarray]
    output: np.ndarray
    projector: np.ndarray


def _blocks(parts: np.ndarray, kinds: np.ndarray, factors, n_dof: int, output, projector) -> tuple[Block, ...]:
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
    out = []
    for i in range(n_comp):
        blk = np.flatnonzero(comp == i)
        inner = parts[:, blk][:, :, blk]
        inputs = -parts[:, blk, n_dof:] @ unit
        touching = np.any(inner != 0, axis=(1, 2)) | np.any(inputs != 0, axis=1)
        sel = [np.flatnonzero(touching & (kinds == k)) for k in range(3)]
        out.append(
            Block(
                coords=blk,
                axes=tuple(ia for ia, f in enumerate(factors) if np.any(f[:, touching] != f[:1, touching])),
                parts=tuple(sel),
                matrices=tuple(inner[j].reshape(len(j), len(blk) ** 2) for j in sel),
                forcing=(inputs[sel[1]], inputs[sel[2]]),
                output=output[blk],
                projector=projector[:, blk],
            )
        )
    return tuple(out)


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
        Mode labels ("carbody bending", "bars bounce", …).
    bending_label : int
        Index of ``"carbody bending"`` in ``labels`` (-1 if absent).
    n_modes : int
        Modes reported per design (the lowest).
    damped : bool
        Whether damping is kept.
    blocks : tuple of tuple of Block
        Per shape combination, the sets of coordinates that no design couples, and the
        parts each is made of.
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
        """Chunks ``(shape combination, first, last + 1)`` over the scaling designs."""
        n = self.n_scaling_designs
        return [(g, a, min(a + chunk, n)) for g in range(len(self.parts)) for a in range(0, n, chunk)]


# Mode labels without a Python loop over designs ------------------------------------
def _body_projector(body) -> np.ndarray | None:
    """Rows ``p_c`` with ``shape_components(phi)[c].kinetic_energy == (p_c · phi)²``, by polarisation.

    Bodies may provide ``shape_projector()`` directly; otherwise the quadratic
    forms are recovered from ``shape_components`` at unit vectors and their sums,
    and checked at a random vector.  None if the body's energies are not of that form.
    """
    if hasattr(body, "shape_projector"):
        return body.shape_projector()
    n = body.n_dof
    eye = np.eye(n)

    def energies(v):
        return np.array([c.kinetic_energy for c in body.shape_components(v)])

    diag = np.array([energies(eye[i]) for i in range(n)]).T  # (n_comp, n): p_ci²
    pairs: dict[int, np.ndarray] = {}
    p = np.zeros_like(diag)
    for c in range(len(diag)):
        i0 = int(np.argmax(diag[c]))
        if diag[c, i0] <= 0:
            continue
        if i0 not in pairs:  # energies at e_i0 + e_i, all components at once
            pairs[i0] = np.array([energies(eye[i0] + eye[i]) for i in range(n)]).T
        p0 = math.sqrt(diag[c, i0])
        p[c] = (pairs[i0][c] - diag[c, i0] - diag[c]) / (2 * p0)
        p[c, i0] = p0
    v = np.random.default_rng(0).standard_normal(n)
    if not np.allclose((p @ v) ** 2, energies(v), rtol=1e-8, atol=1e-12 * max(energies(v).max(), 1e-300)):
        return None
    return p


def _labelling(system):
    """Projectors over the free coordinates, and the body and label of each component."""
    rows, bodies, labels = [], [], []
    for ib, body in enumerate(system.free_bodies):
        p = _body_projector(body)
        comps = body.shape_components(np.zeros(body.n_dof))
        if p is None:
            return None
        full = np.zeros((len(p), system.n_dof))
        full[:, system.slice(body)] = p
        rows.append(full)
        bodies += [ib] * len(p)
        labels += [f"{body.name} {c.shape}" for c in comps]
    return np.concatenate(rows), np.array(bodies), labels


# Planning ------------------------------------------------------------------------------
def _builder(vehicle: Vehicle, bars: str, model: ModelChoice, damped: bool):
    counts = None
    if model.fidelity == "fe":  # every design keeps the base design's fixed-interface mode counts
        from .rom import fixed_interface_counts, reduce_system

        counts = fixed_interface_counts(reduce_system(model.build(vehicle, bars, damped)))

    def build(values: dict):
        v = update_vehicle(vehicle, values) if values else vehicle
        system = model.build(v, bars, damped)
        if counts is not None:
            system = reduce_system(system, n_modes=counts)
        return system

    return build


def plan_sweep(
    vehicle: Vehicle,
    axes,
    bars: str = "beam",
    model: ModelChoice = ModelChoice(),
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
    bars, model : str, ModelChoice
        Bars variant and beam model (``fe`` sweeps use the reduced-order model of
        :mod:`antibend.rom`).
    damped : bool
        Keep damping.
    n_modes : int, optional
        Lowest modes to report (default: all of ``paper``/``modal``, 12 for ``fe``).
    n_checks : int
        Sample designs on which the product rule is checked against the builder.
    """
    axes = tuple(axes)
    keys = [a.key for a in axes]
    if not axes:
        raise ParameterError("--grid", "(none)", "give at least one KEY=START:STOP:N")
    if len(set(keys)) != len(keys):
        dup = next(k for k in keys if keys.count(k) > 1)
        raise ParameterError("--grid", dup, "each key may appear on one axis only")
    build = _builder(vehicle, bars, model, damped)
    base = build({})
    sig0, parts0 = _parts(base)

    scaling, shape, factors = [], [], []
    for ia, axis in enumerate(axes):
        rhos = []
        for value in axis.values:
            sig, parts = _parts(build({axis.key: float(value)}))
            rho = _ratios(parts0, parts) if sig == sig0 else None
            if rho is None:
                break
            rhos.append(rho)
        if len(rhos) == axis.size:
            scaling.append(ia)
            factors.append(np.array(rhos))
        else:
            shape.append(ia)
    n_shape = int(np.prod([axes[i].size for i in shape], dtype=np.int64))
    if n_shape > MAX_SHAPE_COMBINATIONS:
        raise ParameterError(
            "--grid",
            " × ".join(axes[i].key for i in shape),
            f"these keys change the model's geometry: at most {MAX_SHAPE_COMBINATIONS} combinations of them",
        )
    combos = list(itertools.product(*[axes[i].values for i in shape]))
    systems = [build({axes[i].key: float(v) for i, v in zip(shape, combo)}) for combo in combos]
    parts_list, rows, labellings = [], [], []
    for s in systems:
        sig, parts = _parts(s)
        if sig[0] != sig0[0] or sig[2:] != sig0[2:]:
            raise ParameterError("--grid", ", ".join(axes[i].key for i in shape), "changes the model's size")
        parts_list.append(parts)
        rows.append(s.output_rows([s.metadata["points"]["carbody centre"]])[0])
        lab = _labelling(s)
        if lab is None:
            raise ParameterError("--fidelity", model.fidelity, "mode labels cannot be computed for this model")
        labellings.append(lab)
    kinds = np.array([_KINDS.index(k) for k in sig0[0]])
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
    group = _group_parts(kinds, factors)
    first = np.array([np.flatnonzero(group == i)[0] for i in range(group.max() + 1)])
    parts = np.zeros((len(systems), len(first), *parts0.shape[1:]))
    for g, p in enumerate(parts_list):
        np.add.at(parts[g], group, p)
    factors, kinds, comp_mass = [f[:, first] for f in factors], kinds[first], group[comp_mass]
    output_row = np.stack(rows)
    blocks = tuple(_blocks(parts[g], kinds, factors, n_dof, output_row[g], projectors[g]) for g in range(len(systems)))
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
        actual_kinds = np.array([_KINDS.index(t[0]) for t in terms])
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
                    "--grid",
                    ", ".join(plan.axes[i].key for i in plan.scaling_axes),
                    "these keys do not combine as products of per-key factors; sweep them one at a time",
                )


# Evaluation ----------------------------------------------------------------------------
def _coefficients(plan: SweepPlan, start: int, stop: int) -> np.ndarray:
    """Factor of every part (B, n_parts) for designs ``start:stop``: products of per-axis factors."""
    sizes = [plan.axes[i].size for i in plan.scaling_axes]
    flat = np.arange(start, stop)
    coef = np.ones((len(flat), len(plan.kinds)))
    if sizes:
        for f, idx in zip(plan.factors, np.unravel_index(flat, sizes)):
            coef *= f[idx]
    return coef


def _distinct(block: Block, multi, sizes, n: int):
    """Designs of a chunk that differ in ``block`` (first of each) and the map back, or None."""
    if len(block.axes) == len(sizes):
        return np.arange(n), None
    if block.axes:
        key = np.ravel_multi_index([multi[ia] for ia in block.axes], [sizes[ia] for ia in block.axes])
    else:
        key = np.zeros(n, np.int64)
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    return first, inverse


def _solve_block(block: Block, cu: np.ndarray, damped: bool) -> dict[str, np.ndarray]:
    """Undamped modes, damped poles and carbody-centre residues of one block, for part factors ``cu``.

    Undamped modes: ``M = L Lᵀ``, ``eigh`` of ``K̃ = L⁻¹ K L⁻ᵀ`` (eigenvectors ``y``, shapes
    ``φ = L⁻ᵀ y``) and Rayleigh quotients ``φᵀKφ / φᵀMφ``, as :mod:`antibend.fast`; a mass that no
    design of the chunk changes is factorised once and the parts are transformed instead of the
    designs.  Damped poles: ``eig`` of the balanced modal state matrix, paired with the modes by
    MAC.  Returns per design: ``omega`` (B, nb), ``energy`` (B, n_components, nb), and when
    damped ``s`` (B, nb, the pole of each mode), ``partner`` (the second real pole of an
    overdamped mode, else NaN) and, if the block carries the output, ``poles`` and
    ``residues`` (B, 2 nb).
    """
    from scipy.optimize import linear_sum_assignment

    n = len(block.coords)
    (sel_m, sel_c, sel_k), (mat_m, mat_c, mat_k) = block.parts, block.matrices
    cm = cu[:, sel_m]
    shared = bool(np.all(cm == cm[:1]))
    m = ((cm[:1] if shared else cm) @ mat_m).reshape(-1, n, n)
    t = np.linalg.inv(np.linalg.cholesky(m)).transpose(0, 2, 1)  # L⁻ᵀ: M⁻¹ = T Tᵀ

    def normalised(sel, mats):
        """``Tᵀ A T`` (B, n, n) of the parts ``sel`` combined."""
        if shared:
            parts = t[0].T @ mats.reshape(-1, n, n) @ t[0]
            return (cu[:, sel] @ parts.reshape(len(sel), n * n)).reshape(-1, n, n)
        return t.transpose(0, 2, 1) @ (cu[:, sel] @ mats).reshape(-1, n, n) @ t

    _, y = np.linalg.eigh(normalised(sel_k, mat_k))
    # Rayleigh quotients in the physical coordinates: the low modes of a stiff design to ~1e-11,
    # where eigh's eigenvalues carry ~eps·ω_max²/ω² (4e-9 at 100 GN/m).
    phi = t @ y
    kk = (phi * ((cu[:, sel_k] @ mat_k).reshape(-1, n, n) @ phi)).sum(axis=1)
    omega = np.sqrt(np.clip(kk / (phi * (m @ phi)).sum(axis=1), 0.0, None))
    out = {"omega": omega, "energy": ((block.projector @ t) @ y) ** 2}
    if not damped:
        return out
    if np.any(omega <= 1e-6 * omega.max(axis=1, keepdims=True)):
        # The balanced state form below has no room for a rigid-body mode.
        raise ParameterError(
            "--grid",
            "a design with a free body",
            "a damped sweep needs every body held (a zero-frequency mode, e.g. fastening.vertical_stiffness = 0 "
            "with --bars beam); start the grid above zero or sweep --undamped",
        )
    ct = y.transpose(0, 2, 1) @ normalised(sel_c, mat_c) @ y
    a = np.zeros((len(y), 2 * n, 2 * n))
    idx = np.arange(n)
    a[:, idx, n + idx] = omega
    a[:, n + idx, idx] = -omega
    a[:, n:, n:] = -ct
    lam, v = np.linalg.eig(a)
    # LAPACK lists a complex pair as (upper, lower) neighbours, the lower the exact conjugate: when
    # every pole of the chunk is in such a pair, the upper ones carry everything.
    paired = bool(np.all(lam[:, 1::2] == lam[:, ::2].conj()) and np.all(lam[:, ::2].imag > 0))
    if paired:
        lam, v = lam[:, ::2], v[:, :, ::2]
    x = v[:, :n, :] / omega[:, :, None]  # modal displacements of each pole
    eta2 = x.real**2 + x.imag**2
    keep = lam.imag >= -1e-12 * np.maximum(1.0, np.abs(lam))
    mac = np.where(keep[:, None, :], eta2 / eta2.sum(axis=1, keepdims=True), -1.0)
    choice = mac.argmax(axis=2)  # (B, n)
    srt = np.sort(choice, axis=1)
    for b in np.flatnonzero(np.any(srt[:, 1:] == srt[:, :-1], axis=1)):  # a tie: optimal assignment
        cols = np.flatnonzero(keep[b])
        r, cc = linear_sum_assignment(-mac[b][:, cols])
        choice[b, r] = cols[cc]
    s = np.take_along_axis(lam, choice, axis=1)
    # An overdamped mode has two real poles (s1 s2 = w², s1 + s2 = -2 zeta w): as natural_modes
    # does, pair the assigned one with the best-matching unassigned real pole (rare: a loop).
    partner = np.full(s.shape, np.nan)
    real_assigned = (s.imag == 0) & (omega > 0)
    for b in np.flatnonzero(real_assigned.any(axis=1)):
        used = set(choice[b].tolist())
        spare = [j for j in np.flatnonzero(keep[b] & (lam[b].imag == 0)) if j not in used]
        for i in np.flatnonzero(real_assigned[b]):
            if not spare:
                break
            j = spare.pop(int(np.argmax(mac[b, i, spare])))
            partner[b, i] = lam[b, j].real
    out.update(s=s, partner=partner)
    out_modal = (block.output @ t)[:, None, :] @ y
    f0 = ((cu[:, sel_k] @ block.forcing[1])[:, None, :] @ t) @ y
    f1 = ((cu[:, sel_c] @ block.forcing[0])[:, None, :] @ t) @ y
    if np.any(out_modal) and (np.any(f0) or np.any(f1)):
        # Residues of the carbody-centre displacement per unit symmetric input, from the
        # symmetric pencil s²I + sC̃ + Ω² (no inverse of V):
        #   R_k = (c·x_k)(x_k·(f0 + λ_k f1)) / (x_kᵀ(2λ_k I + C̃)x_k).
        ctx = (ct @ x.real) + 1j * (ct @ x.imag)
        norm = 2 * lam * np.einsum("bij,bij->bj", x, x) + np.einsum("bij,bij->bj", x, ctx)
        residues = (out_modal @ x)[:, 0] * ((f0 @ x)[:, 0] + lam * (f1 @ x)[:, 0]) / norm
        if paired:
            lam, residues = (
                np.concatenate([lam, lam.conj()], axis=1),
                np.concatenate([residues, residues.conj()], axis=1),
            )
        out.update(poles=lam, residues=residues)
    return out


def _response(poles, residues, w):
    """``H``, ``dH/dω`` and ``d²H/dω²`` of the pole–residue form at ``w`` (one per design)."""
    d = 1.0 / (1j * w[:, None] - poles)
    t1 = d * residues
    t2 = t1 * d
    one = np.ones(poles.shape[1])  # sums as products: much faster than .sum over a short axis
    return t1 @ one, -1j * (t2 @ one), -2 * ((t2 * d) @ one)


def _slope(poles, residues, w):
    """``d|H|²/dω / 2`` and its derivative at ``w``, and ``|H|``."""
    h, dh, d2h = _response(poles, residues, w)
    return np.real(np.conj(h) * dh), np.abs(dh) ** 2 + np.real(np.conj(h) * d2h), np.abs(h)


def _newton_peak(poles, residues, w0, width, iterations=8):
    """Stationary point of |H|² reached from ``w0`` (vectorised Newton, steps ≤ ``width``); NaN
    where it has not converged to a maximum within ``iterations``."""
    w = w0.copy()
    active = np.arange(len(w))  # designs still moving
    for _ in range(iterations):
        g, gp, _ = _slope(poles[active], residues[active], w[active])
        step = np.where(gp < 0, -g / np.where(gp < 0, gp, -1.0), np.sign(g) * width[active])
        step = np.clip(step, -width[active], width[active])
        w[active] += step
        active = active[np.abs(step) > 1e-14 * np.abs(w[active])]
        if not len(active):
            break
    g, gp, mag = _slope(poles, residues, w)
    ok = (gp < 0) & (np.abs(g) <= 1e-8 * np.abs(gp) * np.abs(w))
    return np.where(ok, w, np.nan), np.where(ok, mag, np.nan)


#: Points per window of the bracketing scan (as dense as the single-design grid of
#: :func:`antibend.analysis.response_peaks`: 10 per half-bandwidth).
_SCAN_POINTS = 21


def _bracketed_peak(poles, residues, w0, width):
    """The maximum of |H| nearest ``w0`` within ``w0 ± width``: a scan of the slope's sign
    brackets each maximum, then Newton steps kept inside the bracket (else bisection)."""
    grid = w0[:, None] + width[:, None] * np.linspace(-1.0, 1.0, _SCAN_POINTS)
    b, p = grid.shape
    g = _slope(np.repeat(poles, p, axis=0), np.repeat(residues, p, axis=0), grid.ravel())[0].reshape(b, p)
    falls = (g[:, :-1] > 0) & (g[:, 1:] <= 0)
    middle = 0.5 * (grid[:, :-1] + grid[:, 1:])
    distance = np.where(falls, np.abs(middle - w0[:, None]), np.inf)
    i = distance.argmin(axis=1)
    found = np.isfinite(distance[np.arange(b), i])
    lo, hi = grid[np.arange(b), i], grid[np.arange(b), i + 1]
    w = 0.5 * (lo + hi)
    for _ in range(100):
        gw, gp, _ = _slope(poles, residues, w)
        lo, hi = np.where(gw > 0, w, lo), np.where(gw > 0, hi, w)
        newton = w - gw / np.where(gp < 0, gp, -1.0)
        w_new = np.where((gp < 0) & (newton > lo) & (newton < hi), newton, 0.5 * (lo + hi))
        settled = (np.abs(w_new - w) <= 1e-14 * w) | (hi - lo <= 1e-13 * hi) | ~found
        w = w_new
        if np.all(settled):
            break
    mag = _slope(poles, residues, w)[2]
    return np.where(found, w, np.nan), np.where(found, mag, np.nan)


def _bending_peak(poles, residues, w0, width):
    """The carbody bending peak of :func:`antibend.studies.carbody_bending_peak`, per design: a
    maximum of |H| within ``PEAK_WINDOW`` × ``width`` of ``w0``; NaN where there is none.

    Newton from the damped pole finds it in a few steps; where it does not (heavy damping,
    a maximum outside the window) a bracketing scan of the window decides.
    """
    w, mag = _newton_peak(poles, residues, w0, width)
    window = PEAK_WINDOW * width
    retry = ~(np.abs(w - w0) <= window)  # also NaN
    if np.any(retry):
        w[retry], mag[retry] = _bracketed_peak(poles[retry], residues[retry], w0[retry], window[retry])
    return w, mag


def evaluate_chunk(plan: SweepPlan, task: tuple[int, int, int]) -> dict[str, np.ndarray]:
    """Modes and peak of the designs of one task (see :meth:`SweepPlan.tasks`)."""
    g, start, stop = task
    coef = _coefficients(plan, start, stop)
    bsz = len(coef)
    damping_parts = np.flatnonzero((plan.kinds == 1) & np.any(plan.parts[g] != 0, axis=(1, 2)))
    damped = plan.damped and bool(np.any(coef[:, damping_parts]))
    sizes = [plan.axes[i].size for i in plan.scaling_axes]
    multi = np.unravel_index(np.arange(start, stop), sizes) if sizes else ()
    solved = []
    for block in plan.blocks[g]:
        # A block that some axis does not change is solved once along that axis.
        rows, inverse = _distinct(block, multi, sizes, bsz)
        res = _solve_block(block, coef[rows], damped)
        solved.append(res if inverse is None else {name: arr[inverse] for name, arr in res.items()})

    def joined(name, axis=1):
        return np.concatenate([r[name] for r in solved if name in r], axis=axis)

    poles = [r["poles"] for r in solved if "poles" in r]
    residues = [r["residues"] for r in solved if "residues" in r]
    omega, energy = joined("omega"), joined("energy", axis=2)
    if damped:
        s, partner = joined("s"), joined("partner")
    order = np.argsort(omega, axis=1, kind="stable")
    omega = np.take_along_axis(omega, order, axis=1)
    # Labels: dominant body by kinetic energy, then its dominant shape; a component's energy
    # scales with its body's mass factor (the projectors are those of the base masses).
    energy *= coef[:, plan.component_mass_part[g], None]
    comp_body, comp_label = plan.component_body[g], plan.component_label[g]
    n_bodies = comp_body.max() + 1
    body_energy = np.stack([energy[:, comp_body == ib].sum(axis=1) for ib in range(n_bodies)], axis=1)
    dominant = body_energy.argmax(axis=1)  # (B, n_modes)
    masked = np.where(comp_body[None, :, None] == dominant[:, None, :], energy, -1.0)
    label = np.take_along_axis(comp_label[masked.argmax(axis=1)], order, axis=1)
    if damped:
        s = np.take_along_axis(s, order, axis=1)
        fd = np.abs(s.imag) / (2 * np.pi)
        mag = np.abs(s)
        with np.errstate(invalid="ignore", divide="ignore"):
            zeta = np.where(mag > 1e-9 * np.maximum(1.0, mag.max(axis=1, keepdims=True)), -s.real / mag, np.nan)
            partner = np.take_along_axis(partner, order, axis=1)
            over = np.isfinite(partner) & (s.real * partner > 0)
            zeta = np.where(over, -(s.real + partner) / (2 * np.sqrt(np.abs(s.real * partner))), zeta)
    else:
        fd = omega / (2 * np.pi)
        zeta = np.where(omega > 0, 0.0, np.nan)
    # The carbody bending peak.
    is_bending = label == plan.bending_label
    has = is_bending.any(axis=1)
    r_b = is_bending.argmax(axis=1)
    rows_b = np.arange(bsz)
    if not damped:
        peak_w = np.where(has, omega[rows_b, r_b], np.nan)
        peak_mag = np.where(has, np.inf, np.nan)
    elif poles:
        pole = s[rows_b, r_b]
        width = np.maximum(np.abs(pole.real), 1e-9)
        peak_w = np.full(bsz, np.nan)
        peak_mag = np.full(bsz, np.nan)
        lam_all, res_all = np.concatenate(poles, axis=1)[has], np.concatenate(residues, axis=1)[has]
        peak_w[has], peak_mag[has] = _bending_peak(lam_all, res_all, np.abs(pole.imag[has]), width[has])
    else:
        peak_w = peak_mag = np.full(bsz, np.nan)
    nm = plan.n_modes
    return {
        "natural_frequency_hz": omega[:, :nm] / (2 * np.pi),
        "damped_frequency_hz": fd[:, :nm],
        "damping_ratio": zeta[:, :nm],
        "mode_label": label[:, :nm].astype(np.int16),
        "peak_frequency_hz": peak_w / (2 * np.pi),
        "peak_magnitude": peak_mag,
    }


@dataclass(frozen=True)
class SweepResult:
    """Results of a sweep over a grid.

    Attributes
    ----------
    axes : tuple of GridAxis
        The grid (dimension names are the keys).
    natural_frequency_hz, damped_frequency_hz, damping_ratio : numpy.ndarray
        (grid shape..., n_modes), modes ascending in undamped frequency [Hz, Hz, -].
    mode_label : numpy.ndarray
        Index into ``labels`` of each mode's label (grid shape..., n_modes).
    labels : tuple of str
        Mode labels.
    peak_frequency_hz : numpy.ndarray
        Frequency of the carbody-centre FRF peak of the carbody bending mode
        (grid shape) [Hz]; NaN where there is none.
    peak_magnitude : numpy.ndarray
        ``|H_c(l_c/2)|`` at that peak [m/m] (inf without damping).
    attrs : dict
        Description of the model.
    """

    axes: tuple[GridAxis, ...]
    natural_frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    mode_label: np.ndarray
    labels: tuple[str, ...]
    peak_frequency_hz: np.ndarray
    peak_magnitude: np.ndarray
    attrs: dict = field(default_factory=dict)

    def to_xarray(self):
        """An :class:`xarray.Dataset` with the grid keys as dimensions and a ``mode`` dimension."""
        import xarray as xr

        dims = [a.key for a in self.axes]
        coords = {a.key: a.values for a in self.axes}
        coords["mode"] = np.arange(1, self.natural_frequency_hz.shape[-1] + 1)
        md = [*dims, "mode"]
        flags = " ".join(lab.replace(" ", "_") for lab in self.labels)
        ds = xr.Dataset(
            {
                "natural_frequency_hz": (md, self.natural_frequency_hz, {"units": "Hz", "long_name": "undamped"}),
                "damped_frequency_hz": (md, self.damped_frequency_hz, {"units": "Hz"}),
                "damping_ratio": (md, self.damping_ratio, {"units": "1"}),
                "mode_label": (
                    md,
                    self.mode_label,
                    {"flag_values": np.arange(len(self.labels), dtype=np.int16), "flag_meanings": flags},
                ),
                "peak_frequency_hz": (
                    dims,
                    self.peak_frequency_hz,
                    {"units": "Hz", "long_name": "carbody bending peak"},
                ),
                "peak_magnitude": (
                    dims,
                    self.peak_magnitude,
                    {"units": "m/m", "long_name": "|H_c(l_c/2)| at the peak"},
                ),
            },
            coords=coords,
            attrs=dict(self.attrs),
        )
        return ds

    def label_of(self, index) -> np.ndarray:
        """The mode labels as strings, for ``mode_label[index]``."""
        return np.asarray(self.labels, dtype=object)[self.mode_label[index]]


_FIELDS = ("natural_frequency_hz", "damped_frequency_hz", "damping_ratio", "mode_label")


def run_sweep(
    plan: SweepPlan,
    *,
    chunk: int = DEFAULT_CHUNK,
    scheduler: str | None = None,
    progress=None,
    workers: int | None = None,
) -> SweepResult:
    """Evaluate every design of ``plan``, locally or on the dask.distributed cluster at ``scheduler``.

    Locally the chunks run on ``workers`` threads (default: one per core).

    ``progress`` is a callable taking the number of designs just finished (e.g. a
    tqdm bar's ``update``), or None.
    """
    # Bound the work arrays: ~_STATE_ENTRIES state-matrix entries per chunk (a few hundred MB in all).
    chunk = max(1, min(chunk, _STATE_ENTRIES // (2 * plan.n_dof) ** 2))
    tasks = plan.tasks(chunk)
    n_scal = plan.n_scaling_designs
    n_shape = len(plan.parts)
    nm = plan.n_modes
    flat = {
        "natural_frequency_hz": np.full((n_shape, n_scal, nm), np.nan),
        "damped_frequency_hz": np.full((n_shape, n_scal, nm), np.nan),
        "damping_ratio": np.full((n_shape, n_scal, nm), np.nan),
        "mode_label": np.zeros((n_shape, n_scal, nm), np.int16),
        "peak_frequency_hz": np.full((n_shape, n_scal), np.nan),
        "peak_magnitude": np.full((n_shape, n_scal), np.nan),
    }

    def store(task, res):
        g, a, b = task
        for name, arr in res.items():
            flat[name][g, a:b] = arr
        if progress is not None:
            progress(b - a)

    if scheduler is None:
        # numpy's stacked LAPACK calls release the GIL: chunks run on ``workers`` threads.
        workers = max(1, min(workers or os.cpu_count() or 1, len(tasks)))
        if workers == 1:
            for task in tasks:
                store(task, evaluate_chunk(plan, task))
        else:
            from threadpoolctl import threadpool_limits

            # The chunks are the parallelism: BLAS threads inside each would only oversubscribe.
            with threadpool_limits(1), ThreadPoolExecutor(workers) as pool:
                for task, res in zip(tasks, pool.map(lambda t: evaluate_chunk(plan, t), tasks)):
                    store(task, res)
    else:
        try:
            from distributed import Client, as_completed
        except ImportError:  # pragma: no cover - depends on the installation
            raise ParameterError(
                "--scheduler", scheduler, "needs dask.distributed: pip install 'antibend[sweep]'"
            ) from None
        try:
            client = Client(scheduler, timeout="4s")
        except (OSError, TimeoutError, ValueError) as err:
            raise ParameterError("--scheduler", scheduler, f"no dask scheduler answers there ({err})") from None
        with client:
            shared = client.scatter(plan, broadcast=True)
            futures = {client.submit(evaluate_chunk, shared, t, pure=False): t for t in tasks}
            for fut in as_completed(futures):
                store(futures[fut], fut.result())
    # (shape combos, scaling designs) -> grid order
    shape_sizes = [plan.axes[i].size for i in plan.shape_axes]
    scal_sizes = [plan.axes[i].size for i in plan.scaling_axes]
    order = list(plan.shape_axes) + list(plan.scaling_axes)
    perm = np.argsort(order)

    def to_grid(arr, extra):
        arr = arr.reshape(*shape_sizes, *scal_sizes, *extra)
        return np.transpose(arr, [*perm, *range(len(order), len(order) + len(extra))])

    return SweepResult(
        axes=plan.axes,
        natural_frequency_hz=to_grid(flat["natural_frequency_hz"], (nm,)),
        damped_frequency_hz=to_grid(flat["damped_frequency_hz"], (nm,)),
        damping_ratio=to_grid(flat["damping_ratio"], (nm,)),
        mode_label=to_grid(flat["mode_label"], (nm,)),
        labels=plan.labels,
        peak_frequency_hz=to_grid(flat["peak_frequency_hz"], ()),
        peak_magnitude=to_grid(flat["peak_magnitude"], ()),
        attrs=dict(plan.description),
    )


def sweep(
    vehicle: Vehicle,
    axes,
    bars: str = "beam",
    model: ModelChoice = ModelChoice(),
    *,
    damped: bool = True,
    n_modes: int | None = None,
    chunk: int = DEFAULT_CHUNK,
    scheduler: str | None = None,
    progress=None,
    workers: int | None = None,
) -> SweepResult:
    """Natural frequencies, damping ratios, labels and the carbody bending peak over a grid.

    Parameters
    ----------
    vehicle : Vehicle
        Base design.
    axes : sequence of GridAxis or str
        Grid axes (``KEY=START:STOP:N[:log]`` strings are parsed).
    bars : {"none", "spring", "beam"}
        Bars variant.
    model : ModelChoice
        Beam model; ``fe`` uses the reduced-order model of :mod:`antibend.rom`.
    damped : bool
        Keep damping.
    n_modes : int, optional
        Lowest modes to report.
    chunk : int
        Designs per batched solve.
    scheduler : str, optional
        Address of a running dask.distributed scheduler; None runs here.
    progress : callable, optional
        Called with the number of designs finished after each chunk.
    workers : int, optional
        Threads for local chunks (default: one per core).

    Returns
    -------
    SweepResult
    """
    axes = [parse_grid(a) if isinstance(a, str) else a for a in axes]
    plan = plan_sweep(vehicle, axes, bars, model, damped=damped, n_modes=n_modes)
    return run_sweep(plan, chunk=chunk, scheduler=scheduler, progress=progress, workers=workers)
