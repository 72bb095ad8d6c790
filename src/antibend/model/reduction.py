r"""Reduced-order finite-element models: Craig–Bampton component mode synthesis.

Each :class:`~antibend.model.bodies.FiniteElementBeam` of a system is replaced by a
:class:`ReducedBody` whose coordinates are the *boundary* nodal displacements and
rotations (every node a connector or an output point touches) and the amplitudes
of the lowest *fixed-interface* modes (the beam's modes with its boundary nodes
clamped):

.. math::

    \begin{bmatrix} q_b \\ q_i \end{bmatrix} =
    \begin{bmatrix} I & 0 \\ -K_{ii}^{-1} K_{ib} & \Phi_i \end{bmatrix}
    \begin{bmatrix} q_b \\ \xi \end{bmatrix},
    \qquad M_r = T^T M T,\ K_r = T^T K T .

The constraint modes :math:`-K_{ii}^{-1}K_{ib}` make the reduction exact in
statics (the static correction of every truncated mode); the fixed-interface
modes carry the dynamics up to their cut-off.  The reduced body is an ordinary
body: the same connectors and the same assembly act on it.  The basis depends on
the body's own mass and stiffness only up to scale, so one reduction serves every
value of a connector parameter (a sweep's stiffness axes).

Reference: Craig, R. R. & Bampton, M. C. C., *Coupling of substructures for
dynamic analyses*, AIAA Journal 6(7), 1313–1319 (1968).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg

from antibend.model.bodies import Body, FiniteElementBeam, Point
from antibend.model.system import System

__all__ = [
    "CLUSTER_RTOL",
    "DEFAULT_CUTOFF_HZ",
    "ReducedBody",
    "canonical_modes",
    "craig_bampton",
    "fixed_interface_counts",
    "reduce_system",
]

#: Fixed-interface modes are kept up to this frequency [Hz] (well above the 0.1–100 Hz band).
DEFAULT_CUTOFF_HZ = 600.0


def craig_bampton(
    body: FiniteElementBeam, boundary: np.ndarray, cutoff_hz: float = DEFAULT_CUTOFF_HZ, n_modes: int | None = None
):
    """Craig–Bampton basis ``T`` (n_dof, n_boundary + n_kept) of ``body`` and its coordinate names.

    Parameters
    ----------
    body : FiniteElementBeam
        The meshed beam.
    boundary : numpy.ndarray
        Indices of the boundary coordinates.
    cutoff_hz : float
        Keep the fixed-interface modes below this frequency [Hz] (at least one).
    n_modes : int, optional
        Keep exactly this many fixed-interface modes instead.

    Returns
    -------
    t : numpy.ndarray
        The basis (n_dof, n_boundary + n_kept): full coordinates = ``t @`` reduced ones; first
        the constraint modes (the identity on the boundary), then the kept fixed-interface modes
        (none when every coordinate is a boundary one).
    names : list of str
        The reduced coordinates' names: ``"boundary <name>"`` per boundary coordinate, then
        ``"fixed-interface j"`` (j from 1).
    """
    m, k = body.mass_matrix(), body.stiffness_matrix()
    n = body.n_dof
    boundary = np.asarray(sorted(set(int(i) for i in boundary)))
    interior = np.setdiff1d(np.arange(n), boundary)
    t = np.zeros((n, len(boundary)))
    t[boundary, np.arange(len(boundary))] = 1.0
    names = [f"boundary {body.coordinate_names[i]}" for i in boundary]
    if interior.size == 0:
        return t, names
    kii = k[np.ix_(interior, interior)]
    t[interior] = -scipy.linalg.solve(kii, k[np.ix_(interior, boundary)], assume_a="pos")
    w2, phi = scipy.linalg.eigh(kii, m[np.ix_(interior, interior)])
    if n_modes is None:
        n_modes = max(1, int(np.sum(w2 < (2 * np.pi * cutoff_hz) ** 2)))
    n_modes = min(n_modes, interior.size)
    fixed = np.zeros((n, n_modes))
    fixed[interior] = canonical_modes(w2, phi)[:, :n_modes]
    return np.column_stack([t, fixed]), names + [f"fixed-interface {j + 1}" for j in range(n_modes)]


#: Fixed-interface eigenvalues closer than this (relative) are one degenerate cluster.
CLUSTER_RTOL = 1e-6


def canonical_modes(w2: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Fixed-interface modes in a basis that depends only on the eigenspaces, not on their scaling.

    ``eigh`` returns mass-normalised modes, and within a degenerate cluster (the identical interior
    segments of a symmetric beam have equal eigenvalues) an arbitrary rotation of them.  Here each
    cluster's subspace is spanned by its cardinal vectors at pivot rows (``Φ Φ[idx]⁻¹``, the same for
    any rotation of ``Φ``; rows by pivoted QR, sorted), and every column is scaled to unit length with
    its sign fixed by its projection on a fixed generic vector.  So the basis does not change when the
    beam's mass or stiffness is scaled as a whole, and the reduced parts scale with it exactly: a
    sweep or sample of such a parameter needs one reduction, not one per value.

    Parameters
    ----------
    w2 : numpy.ndarray
        Eigenvalues, ascending [rad²/s²].
    phi : numpy.ndarray
        Eigenvectors (n, n_modes), one column per eigenvalue.

    Returns
    -------
    numpy.ndarray
        The modes (n, n_modes), in the order of ``w2``: columns of unit Euclidean length [-], each
        with a fixed sign.
    """
    out = np.array(phi, dtype=float)
    start = 0
    while start < len(w2):
        stop = start + 1
        while stop < len(w2) and w2[stop] - w2[start] <= CLUSTER_RTOL * max(abs(w2[stop]), 1e-300):
            stop += 1
        if stop - start > 1:
            block = phi[:, start:stop]
            _, _, piv = scipy.linalg.qr(block.T, pivoting=True, mode="economic")
            idx = np.sort(piv[: stop - start])
            out[:, start:stop] = block @ np.linalg.inv(block[idx])
        start = stop
    sign = np.sign(np.random.default_rng(0).standard_normal(len(out)) @ out)
    return out * (np.where(sign == 0, 1.0, sign) / np.linalg.norm(out, axis=0))


@dataclass(frozen=True, eq=False)
class ReducedBody(Body):
    """A body reduced onto a basis ``transform`` of its full coordinates.

    Parameters
    ----------
    full : Body
        The full body (its name, length and shapes are used).
    transform : numpy.ndarray
        Basis (full.n_dof, n_reduced): full coordinates = ``transform @`` reduced ones.
    names : tuple of str
        Names of the reduced coordinates.
    """

    full: Body
    transform: np.ndarray
    names: tuple[str, ...]

    @property
    def name(self):
        return self.full.name

    @property
    def length(self):
        return self.full.length

    @property
    def coordinate_names(self):
        return self.names

    @cached_property
    def _matrices(self):
        t = self.transform
        m = t.T @ self.full.mass_matrix() @ t
        k = t.T @ self.full.stiffness_matrix() @ t
        c = t.T @ self.full.damping_matrix() @ t
        out = tuple((a + a.T) / 2 for a in (m, k, c))
        for a in out:  # handed to every caller: none may change them
            a.flags.writeable = False
        return out

    def mass_matrix(self):
        """The reduced mass matrix ``Tᵀ M T``.

        Returns
        -------
        numpy.ndarray
            (n_reduced, n_reduced), symmetrised; the cached, read-only array, the same object on every call.
        """
        return self._matrices[0]

    def damping_matrix(self):
        """The reduced damping matrix ``Tᵀ C T``.

        Returns
        -------
        numpy.ndarray
            (n_reduced, n_reduced), symmetrised; the cached, read-only array, the same object on every call.
        """
        return self._matrices[2]

    def stiffness_matrix(self):
        """The reduced stiffness matrix ``Tᵀ K T``.

        Returns
        -------
        numpy.ndarray
            (n_reduced, n_reduced), symmetrised; the cached, read-only array, the same object on every call.
        """
        return self._matrices[1]

    def displacement_rows(self, x):
        """Rows of the vertical displacement at ``x``: the full body's rows times ``transform``.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_reduced): ``r · q`` is the displacement [m].
        """
        return self.full.displacement_rows(x) @ self.transform

    def rotation_rows(self, x):
        """Rows of the rotation (slope) at ``x``: the full body's rows times ``transform``.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows (len(x), n_reduced): ``r · q`` is the rotation [rad].
        """
        return self.full.rotation_rows(x) @ self.transform

    def curvature_rows(self, x):
        """Rows of the curvature ``w''`` at ``x``: the full body's rows times ``transform``.

        The truncated modes' correction is :meth:`residual_curvature_rows`.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m], from its left end.

        Returns
        -------
        numpy.ndarray
            Rows ``r_0`` (len(x), n_reduced): ``r_0 · q`` is the curvature [1/m] in the basis.
        """
        return self.full.curvature_rows(x) @ self.transform

    @cached_property
    def _partition(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Boundary and interior indices of the full coordinates, and the fixed-interface columns."""
        index = {name: i for i, name in enumerate(self.full.coordinate_names)}
        boundary = np.array([index[n[len("boundary ") :]] for n in self.names if n.startswith("boundary ")], int)
        interior = np.setdiff1d(np.arange(self.full.n_dof), boundary)
        fixed = np.array([j for j, n in enumerate(self.names) if n.startswith("fixed-interface")], int)
        return boundary, interior, fixed

    def residual_curvature_rows(self, x) -> np.ndarray:
        r"""Rows ``r_1`` (len(x), n_reduced) of the curvature the truncated fixed-interface modes add, per unit ω².

        In harmonic motion the interior coordinates obey
        :math:`(K_{ii} - \omega^2 M_{ii}) q_i = -(K_{ib} - \omega^2 M_{ib}) q_b`; the modes left out of the
        basis respond statically to the interior inertia, :math:`\omega^2 G\,M_{i:} T q_r` with the residual
        flexibility :math:`G = K_{ii}^{-1} - \Phi(\Phi^T K_{ii}\Phi)^{-1}\Phi^T` of the kept modes
        :math:`\Phi` (the mode-acceleration method, Craig & Kurdila, *Fundamentals of Structural Dynamics*,
        2nd ed., Wiley, 2006, §14.6).  So the curvature is :math:`(r_0 + \omega^2 r_1) q_r` with
        :math:`r_0` = :meth:`curvature_rows`: a displacement is converged by the basis long before a
        curvature, whose error falls only as the first power of the truncated modes' frequencies.  The
        body's own damping (``material_damping`` × K, ωμ/E ~ 1e-3 in the band) is left out of the correction.

        Parameters
        ----------
        x : float or array_like
            Position(s) along the body [m].

        Returns
        -------
        numpy.ndarray
            ``r_1`` (len(x), n_reduced) [s²/m per unit coordinate]: ``ω² r_1 · q`` is the curvature
            [1/m] the truncated modes add; zeros when the body has no interior coordinates.
        """
        boundary, interior, fixed = self._partition
        x = np.atleast_1d(np.asarray(x, float))
        if interior.size == 0:
            return np.zeros((len(x), len(self.names)))
        k, m = self.full.stiffness_matrix(), self.full.mass_matrix()
        kii = k[np.ix_(interior, interior)]
        phi = self.transform[np.ix_(interior, fixed)]
        g = np.linalg.inv(kii) - phi @ np.linalg.solve(phi.T @ kii @ phi, phi.T)
        c = self.full.curvature_rows(x)[:, interior]
        return c @ g @ (m[interior] @ self.transform)

    def translation(self):
        """The reduced coordinates of the full body's unit translation (exact: the constraint modes
        reproduce every static shape of the boundary, rigid motions included).

        Returns
        -------
        numpy.ndarray
            (n_reduced,) [m/m], the least-squares solution of ``transform @ t = full.translation()``.
        """
        return np.linalg.lstsq(self.transform, self.full.translation(), rcond=None)[0]

    def shape_components(self, phi):
        """Split the body's part ``phi`` of a mode into the full body's shapes, by kinetic energy.

        Parameters
        ----------
        phi : numpy.ndarray
            The body's part of a mode shape (its reduced coordinates) [-].

        Returns
        -------
        list of ShapeComponent
            The full body's :meth:`~antibend.model.bodies.Body.shape_components` of
            ``transform @ phi``.
        """
        return self.full.shape_components(self.transform @ np.asarray(phi))

    def shape_projector(self) -> np.ndarray | None:
        """Rows ``p_c`` with component ``c``'s kinetic energy ``(p_c · phi)²`` (FE beams: M-orthonormal shapes).

        Returns
        -------
        numpy.ndarray or None
            The full body's projector times ``transform`` (n_components, n_reduced), or None if the
            full body has no ``shape_projector``.
        """
        full = getattr(self.full, "shape_projector", None)
        return None if full is None else full() @ self.transform


def _points_on(system: System, body: Body) -> list[Point]:
    pts = [p for con in system.connectors for p in con.points() if p.body is body]
    pts += [p for p in system.points.values() if p.body is body]
    return pts


def fixed_interface_counts(system: System) -> dict[str, int]:
    """Fixed-interface modes kept per reduced body of ``system`` (by body name).

    Parameters
    ----------
    system : System
        A model, typically from :func:`reduce_system`.

    Returns
    -------
    dict
        Body name → number of fixed-interface coordinates, for each :class:`ReducedBody`
        (empty if there is none).
    """
    return {
        b.name: sum(n.startswith("fixed-interface") for n in b.coordinate_names)
        for b in system.bodies
        if isinstance(b, ReducedBody)
    }


def reduce_system(
    system: System, cutoff_hz: float = DEFAULT_CUTOFF_HZ, n_modes: int | dict[str, int] | None = None
) -> System:
    """``system`` with every finite-element beam replaced by its Craig–Bampton reduction.

    The boundary of a beam is every node where a connector or a named output point
    acts (both the displacement and the rotation of that node).  Systems without
    finite-element beams are returned unchanged.

    Parameters
    ----------
    system : System
        The full model.
    cutoff_hz : float
        Fixed-interface modes kept up to this frequency [Hz].
    n_modes : int or dict, optional
        Fixed-interface modes kept per beam, or per beam name (overrides ``cutoff_hz``;
        a sweep keeps the counts of its base design so that every design has the same size).

    Returns
    -------
    System
    """
    replaced = {}
    for body in system.bodies:
        if not isinstance(body, FiniteElementBeam):
            continue
        boundary = set()
        for p in _points_on(system, body):
            for rows in (body.displacement_rows(p.x), body.rotation_rows(p.x)):
                for j in np.flatnonzero(np.abs(rows[0]) > 1e-12):
                    node = j // 2
                    boundary |= {2 * node, 2 * node + 1}
        count = n_modes.get(body.name) if isinstance(n_modes, dict) else n_modes
        t, names = craig_bampton(body, np.array(sorted(boundary)), cutoff_hz, count)
        replaced[id(body)] = ReducedBody(body, t, tuple(names))
    if not replaced:
        return system

    def move(p):
        return Point(replaced[id(p.body)], p.x) if isinstance(p, Point) and id(p.body) in replaced else p

    connectors = []
    for con in system.connectors:
        changes = {f.name: move(getattr(con, f.name)) for f in dataclasses.fields(con)}
        connectors.append(dataclasses.replace(con, **changes))
    points = {name: move(p) for name, p in system.points.items()}
    bodies = tuple(replaced.get(id(b), b) for b in system.bodies)
    # replace keeps the system's type (a full vehicle stays one, with its wheelset delays)
    return dataclasses.replace(
        system, bodies=bodies, connectors=tuple(connectors), name=system.name + ", Craig–Bampton", points=points
    )
