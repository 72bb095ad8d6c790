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

__all__ = ["DEFAULT_CUTOFF_HZ", "ReducedBody", "craig_bampton", "fixed_interface_counts", "reduce_system"]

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
    """
    m, k = body.mass_matrix(), body.stiffness_matrix()
    n = body.n_dof
    boundary = np.asarray(sorted(set(int(i) for i in boundary)))
    interior = np.setdiff1d(np.arange(n), boundary)
    t = np.zeros((n, len(boundary)))
    t[boundary, np.arange(len(boundary))] = 1.0
    if interior.size == 0:
        return t, [f"boundary {body.coordinate_names[i]}" for i in boundary]
    kii = k[np.ix_(interior, interior)]
    t[interior] = -scipy.linalg.solve(kii, k[np.ix_(interior, boundary)], assume_a="pos")
    w2, phi = scipy.linalg.eigh(kii, m[np.ix_(interior, interior)])
    if n_modes is None:
        n_modes = max(1, int(np.sum(w2 < (2 * np.pi * cutoff_hz) ** 2)))
    n_modes = min(n_modes, interior.size)
    fixed = np.zeros((n, n_modes))
    fixed[interior] = phi[:, :n_modes]
    names = [f"boundary {body.coordinate_names[i]}" for i in boundary] + [
        f"fixed-interface {j + 1}" for j in range(n_modes)
    ]
    return np.column_stack([t, fixed]), names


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
        return (m + m.T) / 2, (k + k.T) / 2, (c + c.T) / 2

    def mass_matrix(self):
        return self._matrices[0]

    def damping_matrix(self):
        return self._matrices[2]

    def stiffness_matrix(self):
        return self._matrices[1]

    def displacement_rows(self, x):
        return self.full.displacement_rows(x) @ self.transform

    def rotation_rows(self, x):
        return self.full.rotation_rows(x) @ self.transform

    def shape_components(self, phi):
        return self.full.shape_components(self.transform @ np.asarray(phi))

    def shape_projector(self) -> np.ndarray | None:
        """Rows ``p_c`` with component ``c``'s kinetic energy ``(p_c · phi)²`` (FE beams: M-orthonormal shapes)."""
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
