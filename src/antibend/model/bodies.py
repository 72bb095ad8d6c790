r"""Bodies: the parts of a model that carry coordinates.

A body owns a block of generalised coordinates with its own mass, stiffness and
damping matrices, and answers one question for the connectors: which linear
combination of its coordinates is the vertical displacement, or the rotation
(slope), at a point ``x`` along it.  Connectors (:mod:`antibend.model.connectors`) add
their terms through these rows, so the same assembly serves the article's
one-mode model, the multi-mode model, the finite-element model and the full
vehicle.

Bodies
------
:class:`ModalBeam`
    Free–free beam as rigid bounce and pitch plus ``n_modes`` free–free bending
    modes (a Ritz basis); ``n_modes=1`` is the article's model.
:class:`FiniteElementBeam`
    Free–free beam meshed with cubic Hermite Euler–Bernoulli elements.
:class:`RigidBody`
    Bounce and pitch only (a bogie, an equipment block), or bounce only (a point mass).
:class:`PrescribedInputs`
    Coordinates whose motion is imposed (bogie or wheelset displacements);
    the assembly moves them to the right-hand side.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np

from antibend.model.beam import free_free_roots, modal_integrals, mode_shape

__all__ = ["Body", "FiniteElementBeam", "ModalBeam", "Point", "PrescribedInputs", "RigidBody", "ShapeComponent"]


@dataclass(frozen=True)
class Point:
    """A point ``x`` [m] on ``body`` (from the body's left end); ``x`` is the input index for inputs.

    Parameters
    ----------
    body : Body
        The body.
    x : float
        Position from the body's left end [m] (the input index for prescribed inputs).
    """

    body: Body
    x: float


@dataclass(frozen=True)
class ShapeComponent:
    """Part of a mode held by one shape of one body (for labelling modes).

    Parameters
    ----------
    body : str
        Body name.
    shape : str
        Shape name (``bounce``, ``pitch``, ``bending`` …).
    symmetric : bool
        Whether the shape is symmetric about the body's centre.
    kinetic_energy : float
        ``M_ii |phi_i|²``, proportional to the mode's kinetic energy in this shape (not
        normalised: :func:`antibend.analysis.character.energy_shares` makes fractions).
    """

    body: str
    shape: str
    symmetric: bool
    kinetic_energy: float


def _shape_names(n_bending: int) -> tuple[str, ...]:
    """``bounce``, ``pitch``, then ``bending``, ``bending 2`` … for ``n_bending`` bending shapes."""
    return ("bounce", "pitch", *("bending" if n == 1 else f"bending {n}" for n in range(1, n_bending + 1)))


def _components(body: str, names, energy) -> list[ShapeComponent]:
    """One :class:`ShapeComponent` per shape name and its kinetic energy.

    The shapes are in the order bounce, pitch, bending 1, bending 2 …: bounce and the odd
    bending modes are symmetric, pitch and the even bending modes are not.
    """
    return [
        ShapeComponent(body, name, bool(i % 2 == 0 if i < 2 else (i - 2) % 2 == 0), float(e))
        for i, (name, e) in enumerate(zip(names, energy))
    ]


def _diagonal_energy(body: Body, phi) -> np.ndarray:
    """Kinetic energy ``M_ii |phi_i|²`` of each coordinate of a body with a diagonal mass matrix."""
    return np.diag(body.mass_matrix()) * np.abs(phi) ** 2


def _diagonal_projector(body: Body) -> np.ndarray:
    """``diag(sqrt(diag(M)))``: the shape projector of a body with a diagonal mass matrix."""
    return np.diag(np.sqrt(np.diag(body.mass_matrix())))


class Body:
    """Base class of bodies; see the module docstring for the protocol."""

    name: str
    length: float
    prescribed = False

    @property
    def n_dof(self) -> int:
        return len(self.coordinate_names)

    coordinate_names: tuple[str, ...] = ()

    def at(self, x: float) -> Point:
        """The point ``x`` [m] of this body.

        Parameters
        ----------
        x : float
            Position along the body [m], from its left end.

        Returns
        -------
        Point
            ``Point(self, x)``, with ``x`` as a float.
        """
        return Point(self, float(x))

    def mass_matrix(self) -> np.ndarray:
        """The body's mass matrix over its coordinates.

        Returns
        -------
        numpy.ndarray
            ``M`` (n_dof, n_dof), in the units of the coordinates ([kg] for a displacement,
            [kg m²] for a rotation).
        """
        raise NotImplementedError

    def stiffness_matrix(self) -> np.ndarray:
        """The body's own stiffness matrix over its coordinates.

        Returns
        -------
        numpy.ndarray
            ``K`` (n_dof, n_dof), in the units of the coordinates ([N/m] for a displacement,
            [N m/rad] for a rotation).
        """
        raise NotImplementedError

    def damping_matrix(self) -> np.ndarray:
        """The body's own damping matrix over its coordinates.

        Returns
        -------
        numpy.ndarray
            ``C`` (n_dof, n_dof), in the units of the coordinates ([N s/m] for a displacement,
            [N m s/rad] for a rotation).
        """
        raise NotImplementedError

    def displacement_rows(self, x) -> np.ndarray:
        """Rows (len(x), n_dof) giving the vertical displacement at ``x``.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end (an input index for
            prescribed inputs).

        Returns
        -------
        numpy.ndarray
            Rows ``r`` (len(x), n_dof), one per position: ``r · q`` is the vertical
            displacement [m] there.
        """
        raise NotImplementedError

    def rotation_rows(self, x) -> np.ndarray:
        """Rows (len(x), n_dof) giving the rotation (slope) at ``x``.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end (an input index for
            prescribed inputs).

        Returns
        -------
        numpy.ndarray
            Rows ``r`` (len(x), n_dof), one per position: ``r · q`` is the rotation [rad] there.
        """
        raise NotImplementedError

    def curvature_rows(self, x) -> np.ndarray:
        """Rows (len(x), n_dof) giving the curvature ``w''`` at ``x`` [1/m per unit coordinate].

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows ``r`` (len(x), n_dof), one per position: ``r · q`` is the curvature ``w''``
            [1/m] there.
        """
        raise NotImplementedError

    def translation(self) -> np.ndarray:
        """Coordinates (n_dof,) of a uniform unit vertical translation of the body [m/m].

        A body's consistent gravity load is ``-g M t`` with ``t`` this vector (for a beam
        of uniform mass per length, ``M t = rho ∫ rows(x)ᵀ dx``).

        Returns
        -------
        numpy.ndarray
            ``t`` (n_dof,) [m/m].
        """
        raise NotImplementedError

    def shape_components(self, phi: np.ndarray) -> list[ShapeComponent]:
        """Split the body's part ``phi`` of a mode into named shapes, by kinetic energy.

        Parameters
        ----------
        phi : numpy.ndarray
            The body's part of a mode shape (its coordinates) [-].

        Returns
        -------
        list of ShapeComponent
            One per shape of the body (bounce, pitch, bending …), whose ``kinetic_energy`` is
            that shape's part of ``phiᴴ M phi`` (not normalised to a fraction).
        """
        raise NotImplementedError


@dataclass(frozen=True, eq=False)
class RigidBody(Body):
    """A rigid beam-like body with bounce and pitch about its centre (or bounce only).

    Parameters
    ----------
    name : str
        Body name.
    length : float
        Length over which points are measured (pitch about ``length/2``) [m].
    mass : float
        Mass [kg].
    pitch_inertia : float
        Pitch moment of inertia about the centre [kg m²] (unused for a body in bounce only).
    coordinate_names : tuple of str
        Names of the coordinates: bounce [m] and pitch [rad], or one name for a body in
        bounce only (a point mass: every point moves with it, none rotates).
    """

    name: str
    length: float
    mass: float
    pitch_inertia: float
    coordinate_names: tuple[str, ...] = ("bounce", "pitch")

    def __post_init__(self):
        if len(self.coordinate_names) not in (1, 2):
            raise ValueError(f"a rigid body has bounce and pitch, or bounce only; got {self.coordinate_names}")

    def mass_matrix(self):
        """The mass and the pitch inertia on the diagonal.

        Returns
        -------
        numpy.ndarray
            ``diag(mass, pitch_inertia)`` (n_dof, n_dof) [kg, kg m²]; ``diag(mass)`` in bounce only.
        """
        return np.diag([self.mass, self.pitch_inertia][: self.n_dof])

    def stiffness_matrix(self):
        """A rigid body's own stiffness: none.

        Returns
        -------
        numpy.ndarray
            Zeros (n_dof, n_dof).
        """
        return np.zeros((self.n_dof, self.n_dof))

    def damping_matrix(self):
        """A rigid body's own damping: none.

        Returns
        -------
        numpy.ndarray
            Zeros (n_dof, n_dof).
        """
        return np.zeros((self.n_dof, self.n_dof))

    def displacement_rows(self, x):
        """Rows of the vertical displacement at ``x``: the bounce plus ``(x - length/2)`` × the pitch.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof) ``[1, x - length/2]`` (``[1]`` in bounce only): ``r · q`` is the
            displacement [m].
        """
        x = np.atleast_1d(np.asarray(x, float))
        return np.column_stack([np.ones_like(x), x - self.length / 2][: self.n_dof])

    def rotation_rows(self, x):
        """Rows of the rotation at ``x``: the pitch, the same at every point.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof) ``[0, 1]`` (``[0]`` in bounce only): ``r · q`` is the rotation [rad].
        """
        x = np.atleast_1d(np.asarray(x, float))
        return np.column_stack([np.zeros_like(x), np.ones_like(x)][: self.n_dof])

    def curvature_rows(self, x):
        """Rows of the curvature at ``x``: a rigid body does not bend.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Zeros (len(x), n_dof).
        """
        return np.zeros((np.size(x), self.n_dof))

    def translation(self):
        """Coordinates of a unit vertical translation: unit bounce, no pitch.

        Returns
        -------
        numpy.ndarray
            ``[1, 0]`` [m/m] (``[1]`` in bounce only).
        """
        return np.array([1.0, 0.0][: self.n_dof])

    def shape_projector(self) -> np.ndarray:
        """Rows ``p_c`` (n_components, n_dof): component ``c`` of ``phi`` holds kinetic energy ``(p_c · phi)²``.

        Returns
        -------
        numpy.ndarray
            ``diag(sqrt(diag(M)))`` (n_dof, n_dof) [sqrt(kg), sqrt(kg) m]: bounce and pitch.
        """
        return _diagonal_projector(self)

    def shape_components(self, phi):
        """Split the body's part ``phi`` of a mode into bounce and pitch, by kinetic energy.

        Parameters
        ----------
        phi : numpy.ndarray
            The body's part of a mode shape (its coordinates) [-].

        Returns
        -------
        list of ShapeComponent
            ``bounce`` (symmetric) and ``pitch`` (not; absent in bounce only), with
            ``kinetic_energy`` ``M_ii |phi_i|²`` (not normalised to a fraction).
        """
        return _components(self.name, ("bounce", "pitch")[: self.n_dof], _diagonal_energy(self, phi))


@dataclass(frozen=True, eq=False)
class ModalBeam(Body):
    r"""Free–free Euler–Bernoulli beam in a Ritz basis of rigid and bending modes.

    .. math::  u(x, t) = z + (x - L/2)\,\theta + \sum_n Y_n(x)\,T_n

    with :math:`Y_n` the free–free modes of :mod:`antibend.model.beam`.  Mass
    :math:`\mathrm{diag}(m, mL^2/12, \rho\!\int\!Y_n^2)`, stiffness
    :math:`EI\!\int\!Y_n''^2`, damping ``material_damping`` × stiffness
    (Kelvin–Voigt, stiffness-proportional).

    Parameters
    ----------
    name : str
        Body name.
    length : float
        Beam length :math:`L` [m].
    mass : float
        Beam mass :math:`m` [kg].
    bending_stiffness : float
        :math:`EI` [N m²].
    material_damping : float
        :math:`\mu/E` [s].
    n_modes : int
        Number of flexible modes kept (1 in the article).
    """

    name: str
    length: float
    mass: float
    bending_stiffness: float
    material_damping: float
    n_modes: int = 1

    @cached_property
    def roots(self) -> np.ndarray:
        return free_free_roots(self.n_modes)

    @cached_property
    def _integrals(self):
        return [modal_integrals(lam, self.length) for lam in self.roots]

    @property
    def coordinate_names(self):
        return _shape_names(self.n_modes)

    @property
    def n_dof(self) -> int:
        return 2 + self.n_modes

    @property
    def modal_masses(self) -> np.ndarray:
        """Modal masses :math:`\\rho\\int Y_n^2 dx` [kg]."""
        return self.mass / self.length * np.array([i["Y2"] for i in self._integrals])

    @property
    def modal_stiffnesses(self) -> np.ndarray:
        """Modal stiffnesses :math:`EI\\int Y_n''^2 dx` [N/m]."""
        return self.bending_stiffness * np.array([i["Ypp2"] for i in self._integrals])

    def mass_matrix(self):
        """Diagonal mass matrix of the bounce, the pitch and the bending modes.

        Returns
        -------
        numpy.ndarray
            ``diag(m, m L²/12, modal_masses)`` (n_dof, n_dof) [kg, kg m², kg].
        """
        return np.diag([self.mass, self.mass * self.length**2 / 12, *self.modal_masses])

    def stiffness_matrix(self):
        """Diagonal stiffness matrix: the bending modes' modal stiffnesses.

        Returns
        -------
        numpy.ndarray
            ``diag(0, 0, modal_stiffnesses)`` (n_dof, n_dof) [N/m] (the rigid modes have none).
        """
        return np.diag([0.0, 0.0, *self.modal_stiffnesses])

    def damping_matrix(self):
        """Stiffness-proportional (Kelvin–Voigt) damping matrix.

        Returns
        -------
        numpy.ndarray
            ``material_damping`` × :meth:`stiffness_matrix` (n_dof, n_dof) [N s/m].
        """
        return self.material_damping * self.stiffness_matrix()

    def _rows(self, x, derivative):
        if np.ndim(x) == 0:  # a connector's point: the same few points in every build of a sweep
            return _modal_rows(self.n_modes, float(self.length), float(x), derivative)
        x = np.atleast_1d(np.asarray(x, float))
        flexible = [mode_shape(lam, self.length, x, derivative) for lam in self.roots]
        return np.column_stack(_rigid_rows(x, self.length, derivative) + flexible)

    def displacement_rows(self, x):
        """Rows of the vertical displacement at ``x``: the rigid modes' and the mode shapes' values.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the beam [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof) ``[1, x - L/2, Y_1(x), …]``: ``r · q`` is the displacement [m].
            For a scalar ``x`` the (1, n_dof) row is cached and read-only.
        """
        return self._rows(x, 0)

    def rotation_rows(self, x):
        """Rows of the rotation (slope) at ``x``: the rigid modes' and the mode shapes' slopes.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the beam [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof) ``[0, 1, Y_1'(x), …]``: ``r · q`` is the rotation [rad].
            For a scalar ``x`` the (1, n_dof) row is cached and read-only.
        """
        return self._rows(x, 1)

    def curvature_rows(self, x):
        """Rows of ``w''`` at ``x``: the mode shapes' curvatures :math:`Y_n''(x)` (rigid modes have none).

        A free–free mode has no curvature at the beam's ends, so a modal beam carries no bending
        moment there whatever moment its fastenings apply: read an end's moment from its
        fastening (:mod:`antibend.ride.bars_loads`).

        Parameters
        ----------
        x : float or array_like
            Position(s) along the beam [m].

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof) ``[0, 0, Y_1''(x), …]``: ``r · q`` is the curvature [1/m].
            For a scalar ``x`` the (1, n_dof) row is cached and read-only.
        """
        return self._rows(x, 2)

    def translation(self):
        """Coordinates of a unit vertical translation: unit bounce.

        Returns
        -------
        numpy.ndarray
            ``[1, 0, 0, …]`` (n_dof,) [m/m].
        """
        t = np.zeros(self.n_dof)
        t[0] = 1.0
        return t

    def shape_projector(self) -> np.ndarray:
        """Rows ``p_c`` (n_components, n_dof): component ``c`` of ``phi`` holds kinetic energy ``(p_c · phi)²``.

        Returns
        -------
        numpy.ndarray
            ``diag(sqrt(diag(M)))`` (n_dof, n_dof) [sqrt(kg), sqrt(kg) m, sqrt(kg)]: one row per
            coordinate (bounce, pitch, bending 1, …).
        """
        return _diagonal_projector(self)

    def shape_components(self, phi):
        """Split the body's part ``phi`` of a mode into its coordinates' shapes, by kinetic energy.

        Parameters
        ----------
        phi : numpy.ndarray
            The body's part of a mode shape (its coordinates) [-].

        Returns
        -------
        list of ShapeComponent
            One per coordinate (``bounce``, ``pitch``, ``bending``, ``bending 2`` …); bounce and
            the odd bending modes are symmetric; ``kinetic_energy`` is ``M_ii |phi_i|²`` (not
            normalised to a fraction).
        """
        return _components(self.name, self.coordinate_names, _diagonal_energy(self, phi))


def _rigid_rows(x, length: float, derivative: int) -> list:
    """Bounce and pitch columns of a beam's rows: ``1, x - L/2`` and their derivatives."""
    x = np.asarray(x, float)
    if derivative == 0:
        return [np.ones_like(x), x - length / 2]
    if derivative == 1:
        return [np.zeros_like(x), np.ones_like(x)]
    return [np.zeros_like(x), np.zeros_like(x)]


def _read_only(arr: np.ndarray) -> np.ndarray:
    """``arr`` made read-only: a cached matrix handed to every caller cannot be changed by one."""
    arr.flags.writeable = False
    return arr


@lru_cache(maxsize=4096)
def _modal_rows(n_modes: int, length: float, x: float, derivative: int) -> np.ndarray:
    """Row (1, 2 + n_modes) of :meth:`ModalBeam._rows` at one point, cached and read-only."""
    rigid = [float(r) for r in _rigid_rows(x, length, derivative)]
    flexible = [float(mode_shape(lam, length, x, derivative)) for lam in free_free_roots(n_modes)]
    return _read_only(np.array([rigid + flexible]))


def _hermite(xi: np.ndarray, h: float, derivative: int) -> np.ndarray:
    """Cubic Hermite shape functions on [0, h] at local ``xi`` (columns w1, t1, w2, t2)."""
    s = xi / h
    if derivative == 0:
        return np.column_stack(
            [1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3, h * (-(s**2) + s**3)]
        )
    if derivative == 1:
        return np.column_stack(
            [(-6 * s + 6 * s**2) / h, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / h, -2 * s + 3 * s**2]
        )
    return np.column_stack([(-6 + 12 * s) / h**2, (-4 + 6 * s) / h, (6 - 12 * s) / h**2, (-2 + 6 * s) / h])


#: Cubic Hermite Euler–Bernoulli element on [0, h], DOFs (w1, h t1, w2, h t2): consistent mass
#: ``rho h / 420 *`` and stiffness ``EI / h^3 *`` these (Przemieniecki, *Theory of Matrix
#: Structural Analysis*, McGraw-Hill, 1968, beam element stiffness and consistent mass).
_HERMITE_MASS = np.array([[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]], float)
_HERMITE_STIFFNESS = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], float)
#: Its consistent geometric stiffness per unit axial compression, ``1 / (30 h) *`` this on the same
#: DOFs (Przemieniecki 1968, the beam element's geometric stiffness; Cook, Malkus, Plesha & Witt,
#: *Concepts and Applications of Finite Element Analysis*, 4th ed., Wiley, 2002, §18.2).
_HERMITE_GEOMETRIC = np.array([[36, 3, -36, 3], [3, 4, -3, -1], [-36, -3, 36, -3], [3, -1, -3, 4]], float)


#: Least distance between two nodes of a mesh, as a fraction of the element size [-].
MIN_NODE_GAP = 0.1


@dataclass(frozen=True, eq=False)
class FiniteElementBeam(Body):
    r"""Free–free Euler–Bernoulli beam meshed with cubic Hermite elements.

    Nodes are placed at every position in ``nodes_at`` (the connection points) and
    the intervals between them are split into equal elements no longer than
    ``element_size``.  Coordinates are the nodal displacement and rotation.
    Consistent mass matrix; stiffness-proportional (Kelvin–Voigt) damping
    ``material_damping`` × K.

    Parameters
    ----------
    name : str
        Body name.
    length : float
        Beam length [m].
    mass : float
        Beam mass [kg].
    bending_stiffness : float
        :math:`EI` [N m²].
    material_damping : float
        :math:`\mu/E` [s].
    element_size : float
        Largest element length [m].
    nodes_at : tuple of float
        Positions that must be nodes [m] (ends are always nodes).
    """

    name: str
    length: float
    mass: float
    bending_stiffness: float
    material_damping: float
    element_size: float
    nodes_at: tuple[float, ...] = field(default=())

    @cached_property
    def nodes(self) -> np.ndarray:
        """Node positions [m]."""
        fixed = np.unique(np.clip(np.r_[0.0, self.length, np.asarray(self.nodes_at, float)], 0, self.length))
        # A connection closer than a tenth of an element to another node is not a node of its own:
        # an element that short would make K ill-conditioned by (h / gap)^3; the connection is
        # then inside an element, where the Hermite shape functions still place it exactly.
        gap = max(1e-9 * self.length, MIN_NODE_GAP * min(self.element_size, self.length))
        fixed = fixed[np.r_[True, np.diff(fixed) > gap]]
        fixed[-1] = self.length
        pieces = [fixed[:1]]
        for a, b in zip(fixed[:-1], fixed[1:]):
            n = max(1, int(np.ceil((b - a) / self.element_size - 1e-9)))
            pieces.append(np.linspace(a, b, n + 1)[1:])
        return np.concatenate(pieces)

    @property
    def n_elements(self) -> int:
        return len(self.nodes) - 1

    @property
    def coordinate_names(self):
        return tuple(f"{kind} {i}" for i in range(len(self.nodes)) for kind in ("w", "theta"))

    def _assemble(self, kind: str) -> np.ndarray:
        """Consistent mass (``kind="mass"``), stiffness or geometric stiffness matrix, all elements at once."""
        h = np.diff(self.nodes)
        scale = np.ones((len(h), 4))
        scale[:, 1::2] = h[:, None]  # rotation DOFs carry a length: D = diag(1, h, 1, h)
        if kind == "mass":
            blocks = (self.mass / self.length * h / 420)[:, None, None] * _HERMITE_MASS
        elif kind == "geometric":
            blocks = (1.0 / (30 * h))[:, None, None] * _HERMITE_GEOMETRIC
        else:
            blocks = (self.bending_stiffness / h**3)[:, None, None] * _HERMITE_STIFFNESS
        blocks = scale[:, :, None] * blocks * scale[:, None, :]
        dofs = 2 * np.arange(len(h))[:, None] + np.arange(4)
        out = np.zeros((2 * len(self.nodes),) * 2)
        np.add.at(out, (dofs[:, :, None], dofs[:, None, :]), blocks)
        return out

    @cached_property
    def _mass(self):
        return _read_only(self._assemble("mass"))

    @cached_property
    def _stiffness(self):
        return _read_only(self._assemble("stiffness"))

    def mass_matrix(self):
        """Consistent mass matrix of the mesh, over the nodal displacements and rotations.

        Returns
        -------
        numpy.ndarray
            ``M`` (n_dof, n_dof) [kg, kg m, kg m²]: the cached, read-only array, the same object on every call.
        """
        return self._mass

    def stiffness_matrix(self):
        """Bending stiffness matrix of the mesh, over the nodal displacements and rotations.

        Returns
        -------
        numpy.ndarray
            ``K`` (n_dof, n_dof) [N/m, N, N m] (singular: the free beam's rigid motions); the
            cached, read-only array, the same object on every call.
        """
        return self._stiffness

    def damping_matrix(self):
        """Stiffness-proportional (Kelvin–Voigt) damping matrix.

        Returns
        -------
        numpy.ndarray
            ``material_damping`` × :meth:`stiffness_matrix` (n_dof, n_dof) [N s/m, N s, N m s].
        """
        return self.material_damping * self._stiffness

    def geometric_stiffness_matrix(self) -> np.ndarray:
        r"""Consistent geometric stiffness per unit axial compression (n_dof, n_dof) [1/m].

        Under a compressive axial force :math:`P` [N] the beam's stiffness is
        :math:`K - P K_G`; the critical (buckling) load is the least :math:`P` that makes it
        singular.  :math:`K_G = \int N'^T N' dx` with the Hermite shape functions ``N``
        (Przemieniecki 1968; Cook et al. 2002, §18.2).

        Returns
        -------
        numpy.ndarray
            :math:`K_G` (n_dof, n_dof) [1/m] over the nodal displacements and rotations.
        """
        return self._assemble("geometric")

    def _element(self, x: np.ndarray, side: str = "right") -> np.ndarray:
        """Index of the element holding each ``x`` (at a node: the element to its ``side``)."""
        return np.clip(np.searchsorted(self.nodes, x, side=side) - 1, 0, self.n_elements - 1)

    def _rows(self, x, derivative, side="right"):
        x = np.atleast_1d(np.asarray(x, float))
        e = self._element(x, side)
        h = np.diff(self.nodes)[e]
        local = _hermite(x - self.nodes[e], h, derivative)
        rows = np.zeros((len(x), self.n_dof))
        cols = 2 * e[:, None] + np.arange(4)
        np.put_along_axis(rows, cols, local, axis=1)
        return rows

    def displacement_rows(self, x):
        """Rows of the vertical displacement at ``x``: the Hermite shape functions of its element.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the beam [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof), nonzero only on the four coordinates of the element holding each
            ``x``: ``r · q`` is the displacement [m].
        """
        return self._rows(x, 0)

    def rotation_rows(self, x):
        """Rows of the rotation (slope) at ``x``: the Hermite shape functions' first derivatives.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the beam [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof), nonzero only on the four coordinates of the element holding each
            ``x``: ``r · q`` is the rotation [rad].
        """
        return self._rows(x, 1)

    def curvature_rows(self, x):
        """Rows of ``w''`` at ``x`` from the Hermite shape functions' second derivatives.

        The curvature of cubic elements is linear in each element and jumps at a node.  Each node
        gets the mean of its two elements' values (the nodal average, whose error falls as the
        square of the element size where each element's own value falls as its first power; an
        end node has its one element's), and between nodes the rows are interpolated linearly.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the beam [m].

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof): ``r · q`` is the curvature [1/m], nodal averages interpolated
            linearly between nodes.
        """
        x = np.atleast_1d(np.asarray(x, float))
        nodal = self._nodal_curvature
        e = self._element(x)
        s = ((x - self.nodes[e]) / np.diff(self.nodes)[e])[:, None]
        return (1 - s) * nodal[e] + s * nodal[e + 1]

    @cached_property
    def _nodal_curvature(self) -> np.ndarray:
        """Curvature rows at the nodes (n_nodes, n_dof): the mean of the adjacent elements'."""
        return 0.5 * (self._rows(self.nodes, 2, "right") + self._rows(self.nodes, 2, "left"))

    def translation(self):
        """Coordinates of a unit vertical translation: every node moves by one, none rotates.

        Returns
        -------
        numpy.ndarray
            (n_dof,) [m/m]: 1 at each nodal displacement, 0 at each nodal rotation.
        """
        t = np.zeros(self.n_dof)
        t[0::2] = 1.0
        return t

    @cached_property
    def _shape_basis(self):
        """M-orthonormal basis of the free body: bounce, pitch, bending 1, 2, …"""
        import scipy.linalg

        m, k = self._mass, self._stiffness
        w = np.zeros((self.n_dof, 2))
        w[0::2, 0] = 1.0
        w[0::2, 1] = self.nodes - self.length / 2
        w[1::2, 1] = 1.0
        vals, vecs = scipy.linalg.eigh(k, m)
        flexible = vecs[:, 2:]
        basis = np.column_stack([w, flexible])
        norms = np.sqrt(np.einsum("ij,ik,kj->j", basis, m, basis))
        names = _shape_names(flexible.shape[1])
        return basis / norms, names

    def shape_projector(self) -> np.ndarray:
        """Rows ``p_c`` (n_components, n_dof): component ``c`` of ``phi`` holds kinetic energy ``(p_c · phi)²``.

        Returns
        -------
        numpy.ndarray
            ``Bᵀ M`` (n_dof, n_dof) with ``B`` the M-orthonormal shapes of the free beam (bounce,
            pitch, then its bending modes in ascending order), one row per shape.
        """
        return self._shape_basis[0].T @ self._mass

    def shape_components(self, phi):
        """Split the body's part ``phi`` of a mode into the free beam's shapes, by kinetic energy.

        Parameters
        ----------
        phi : numpy.ndarray
            The body's part of a mode shape (its coordinates) [-].

        Returns
        -------
        list of ShapeComponent
            One per shape of :meth:`shape_projector` (``bounce``, ``pitch``, ``bending``,
            ``bending 2`` …, n_dof of them); bounce and the odd bending modes are symmetric;
            ``kinetic_energy`` is ``|p_c · phi|²`` (not normalised to a fraction).
        """
        basis, names = self._shape_basis
        coeff = basis.T @ (self._mass @ phi)
        return _components(self.name, names, np.abs(coeff) ** 2)


@dataclass(frozen=True, eq=False)
class PrescribedInputs(Body):
    """Coordinates with imposed motion (e.g. the two bogies' vertical displacements).

    ``Point(inputs, j)`` is input ``j``; the assembly puts these coordinates on the
    right-hand side: a connector of stiffness ``k`` and damping ``c`` to input
    ``j`` adds ``(k + i w c) r_j`` to the force.

    Parameters
    ----------
    name : str
        Body name.
    coordinate_names : tuple of str
        One name per prescribed coordinate (input).
    length : float
        Unused length [m] (0: inputs have no extent).
    """

    name: str
    coordinate_names: tuple[str, ...]
    length: float = 0.0
    prescribed = True

    def displacement_rows(self, x):
        """Rows selecting inputs ``x``.

        Parameters
        ----------
        x : int or array_like of int
            Input index(es).

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_dof) of the identity: row ``i`` is 1 at input ``x[i]``, 0 elsewhere.
        """
        idx = np.atleast_1d(np.asarray(x, int))
        return np.eye(self.n_dof)[idx]

    def rotation_rows(self, x):
        """Not defined: a prescribed input has no rotation.

        Parameters
        ----------
        x : int or array_like of int
            Input index(es).

        Returns
        -------
        numpy.ndarray
            Never: the call always raises.

        Raises
        ------
        TypeError
            Always.
        """
        raise TypeError(f"prescribed input {self.name!r} has no rotation")

    def curvature_rows(self, x):
        """Not defined: a prescribed input has no curvature.

        Parameters
        ----------
        x : int or array_like of int
            Input index(es).

        Returns
        -------
        numpy.ndarray
            Never: the call always raises.

        Raises
        ------
        TypeError
            Always.
        """
        raise TypeError(f"prescribed input {self.name!r} has no curvature")

    def mass_matrix(self):
        """Inputs carry no mass, stiffness or damping (this is also ``stiffness_matrix`` and ``damping_matrix``).

        Returns
        -------
        numpy.ndarray
            Zeros (n_dof, n_dof), a new array on every call.
        """
        return np.zeros((self.n_dof, self.n_dof))

    stiffness_matrix = damping_matrix = mass_matrix
