r"""Connectors: massless elements that couple bodies through their point rows.

Every connector here is linear and acts on one *relative row* ``r`` over the
system's coordinates (prescribed inputs included): a spring of stiffness ``k``
adds :math:`k\,r r^T` to the stiffness, a damper :math:`c\,r r^T` to the damping.
What distinguishes the kinds is only how ``r`` is formed from the bodies' rows:

* :class:`Spring`, :class:`KelvinVoigt` — vertical, between the
  displacements of two points (``b=None``: to the ground);
* :class:`RotationalSpring` — between the rotations (slopes) of two points;
* :class:`LeverArmBar` — an axial bar fixed at lever arm ``h`` below the neutral
  axis of a beam between two of its sections: its elongation is
  :math:`h\,(u'(x_a) - u'(x_b))` (the anti-bending bars' longitudinal action,
  docs/model.md, forces in the connections).

:class:`RigidMass` is the one connector that adds mass instead: a rigid block bolted to
a body at one point or two, whose bounce and pitch follow that body (the limit of
infinitely stiff mounts); it adds :math:`m\,r_z r_z^T + J\,r_\theta r_\theta^T` to the
mass matrix.  Every connector lists what it adds in :meth:`Connector.parts`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from antibend.model.bodies import Point

__all__ = ["Connector", "KelvinVoigt", "LeverArmBar", "RigidMass", "RotationalSpring", "Spring"]


class Connector:
    """Base class: a linear element with one relative row."""

    stiffness: float = 0.0
    damping: float = 0.0
    name: str = ""

    def relative_row(self, row) -> np.ndarray:
        """The row ``r`` given ``row(point, kind)`` → global row over all coordinates.

        Parameters
        ----------
        row : callable
            ``row(point, kind)`` → the global row over all coordinates of a point's
            displacement or rotation (``kind``), supplied by the assembly.

        Returns
        -------
        numpy.ndarray
            ``r`` over all coordinates (free and prescribed): ``r · q`` is the connector's
            deflection (a relative displacement [m], a relative rotation [rad] or an elongation [m]).
        """
        raise NotImplementedError

    def points(self) -> tuple[Point, ...]:
        """The points the connector attaches to.

        Returns
        -------
        tuple of Point
            Its one or two points (every connector here): ``(a, b)``, or ``(a,)`` when ``b`` is
            None (to the ground, or a block carried at one point).
        """
        return (self.a,) if self.b is None else (self.a, self.b)

    def parts(self, row) -> list[tuple[str, float, np.ndarray]]:
        """What the connector adds to the matrices: ``(kind, coefficient, r)``, each ``coefficient r rᵀ``.

        A spring–damper adds ``("stiffness", k, r)`` and ``("damping", c, r)`` on its one
        relative row.

        Parameters
        ----------
        row : callable
            ``row(point, kind)`` → the global row of a point's displacement or rotation, as
            for :meth:`relative_row`.

        Returns
        -------
        list of tuple
            ``(kind, coefficient, r)``, ``kind`` one of ``"mass"``, ``"damping"``, ``"stiffness"``.
        """
        r = self.relative_row(row)
        return [("stiffness", self.stiffness, r), ("damping", self.damping, r)]


def _difference(row, a: Point, b: Point | None, kind: str) -> np.ndarray:
    r = row(a, kind)
    return r if b is None else r - row(b, kind)


@dataclass(frozen=True, eq=False)
class KelvinVoigt(Connector):
    """Vertical spring and damper in parallel between points ``a`` and ``b``.

    Parameters
    ----------
    a, b : Point
        End points (``b=None``: the ground).
    stiffness : float
        Spring stiffness [N/m].
    damping : float
        Viscous damping [N s/m].
    name : str
        Label.
    """

    a: Point
    b: Point | None
    stiffness: float = 0.0
    damping: float = 0.0
    name: str = ""

    def relative_row(self, row):
        """The row of the relative vertical displacement of ``a`` and ``b``.

        Parameters
        ----------
        row : callable
            ``row(point, kind)`` → global row, as for :meth:`Connector.relative_row`.

        Returns
        -------
        numpy.ndarray
            ``r_a - r_b`` of the points' displacement rows (``r_a`` alone to the ground): ``r · q``
            is the spring's deflection [m].
        """
        return _difference(row, self.a, self.b, "displacement")


def Spring(a: Point, b: Point | None, stiffness: float, name: str = "") -> KelvinVoigt:
    """Vertical spring of ``stiffness`` [N/m] between ``a`` and ``b``.

    Parameters
    ----------
    a : Point
        First point.
    b : Point or None
        Second point (None: the ground).
    stiffness : float
        Vertical stiffness [N/m].
    name : str
        Connector name.

    Returns
    -------
    KelvinVoigt
        The spring, with no damping (``damping=0``).
    """
    return KelvinVoigt(a, b, stiffness=stiffness, name=name)


@dataclass(frozen=True, eq=False)
class RotationalSpring(Connector):
    """Rotational spring of ``stiffness`` [N m/rad] between the slopes at ``a`` and ``b``.

    Parameters
    ----------
    a : Point
        First point.
    b : Point or None
        Second point (None: the ground).
    stiffness : float
        Rotational stiffness [N m/rad].
    name : str
        Connector name.
    """

    a: Point
    b: Point | None
    stiffness: float
    name: str = ""

    def relative_row(self, row):
        """The row of the relative rotation (slope) of ``a`` and ``b``.

        Parameters
        ----------
        row : callable
            ``row(point, kind)`` → global row, as for :meth:`Connector.relative_row`.

        Returns
        -------
        numpy.ndarray
            ``r_a - r_b`` of the points' rotation rows (``r_a`` alone to the ground): ``r · q`` is
            the spring's deflection [rad].
        """
        return _difference(row, self.a, self.b, "rotation")


@dataclass(frozen=True, eq=False)
class LeverArmBar(Connector):
    r"""Axial bar at lever arm ``h`` under a beam, fixed to its sections ``a`` and ``b``.

    The bar's elongation is :math:`h\,(u'(x_a) - u'(x_b))`; its axial force acts
    on the beam as two opposite moments :math:`\pm k h^2 (u'(x_a) - u'(x_b))`.

    Parameters
    ----------
    a, b : Point
        The two sections the bar is fixed to (on the same or different bodies).
    lever_arm : float
        ``h`` [m].
    stiffness : float
        Axial stiffness of the bar with its fastenings in series [N/m].
    name : str
        Label.
    """

    a: Point
    b: Point
    lever_arm: float
    stiffness: float
    name: str = ""

    def relative_row(self, row):
        """The row of the bar's elongation, ``h`` × the relative rotation of its sections.

        Parameters
        ----------
        row : callable
            ``row(point, kind)`` → global row, as for :meth:`Connector.relative_row`.

        Returns
        -------
        numpy.ndarray
            ``h (r_a - r_b)`` of the sections' rotation rows: ``r · q`` is the bar's elongation [m].
        """
        return self.lever_arm * _difference(row, self.a, self.b, "rotation")


@dataclass(frozen=True, eq=False)
class RigidMass(Connector):
    r"""A rigid block carried by a body at point ``a`` alone, or at ``a`` and ``b``.

    With one point the block moves with it in bounce; with two (on one body) it follows
    the chord between them: bounce :math:`(u_a + u_b)/2` at its centre and pitch
    :math:`(u_b - u_a)/(x_b - x_a)`.  Its kinetic energy adds
    :math:`m\,r_z r_z^T + J\,r_	heta r_	heta^T` to the mass matrix, the exact limit of the
    block as a :class:`~antibend.model.bodies.RigidBody` on Kelvin–Voigt mounts at those
    points as their stiffness grows without bound.

    Parameters
    ----------
    a : Point
        First (or only) carrying point.
    b : Point or None
        Second carrying point, on the same body (None: the block is carried at ``a`` only).
    mass : float
        Mass of the block [kg].
    pitch_inertia : float
        Its pitch inertia about its centre [kg m²] (only with ``b``).
    name : str
        Label.
    """

    a: Point
    b: Point | None
    mass: float
    pitch_inertia: float = 0.0
    name: str = ""

    def relative_row(self, row):
        """The row of the block's bounce (the mean of its carrying points' displacements).

        Parameters
        ----------
        row : callable
            ``row(point, kind)`` → global row, as for :meth:`Connector.relative_row`.

        Returns
        -------
        numpy.ndarray
            ``r_a`` of ``a``'s displacement row, or ``(r_a + r_b) / 2`` with ``b``: ``r · q`` is
            the block's bounce [m].
        """
        r = row(self.a, "displacement")
        return r if self.b is None else 0.5 * (r + row(self.b, "displacement"))

    def parts(self, row):
        out = [("mass", self.mass, self.relative_row(row))]
        if self.b is not None:
            span = self.b.x - self.a.x
            pitch = (row(self.b, "displacement") - row(self.a, "displacement")) / span
            out.append(("mass", self.pitch_inertia, pitch))
        return out
