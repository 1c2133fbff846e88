"""Parametric axisymmetric rubber bodies.

Every body here is a solid of revolution about the z axis; its meridian section (r, z) is a
convex quadrilateral with straight sides, meshed by :mod:`~mountctl.fe.mesh`; the sides are
named boundaries of the :class:`skfem.MeshTri` (``mesh.boundaries``). All lengths are in m.

* :class:`MainRubber`: the main rubber of the hydraulic mount (paper Figs. 2-3), bonded to the
  core (top, driven) and to the can (base, fixed), wetted by the upper chamber underneath.
* :class:`AnnularBush`: validation body, rubber bonded between two coaxial cylinders, ends free.
* :class:`ThickTube`: validation body for the pressure-volume check (Lame).
"""

from __future__ import annotations

import math
from dataclasses import MISSING, dataclass

import numpy as np

from .._fields import checked, field_spec, parameter_set
from .._validate import positive
from .mesh import (
    DEFAULT_GRADING,
    _check_convex,
    _mesh_size,
    _section_mesh,
    _side_lengths,
    mapped_quad_mesh,
)


def _length(doc: str, default, check="positive"):
    """A dimension of the body, m: above 1 m it is almost surely in mm."""
    return field_spec("m", doc, check, plausible=(0.0, 1.0), paper_unit="mm", default=default)


__all__ = ["DEFAULT_GRADING", "AnnularBush", "MainRubber", "ThickTube", "mapped_quad_mesh"]


class _Annulus:
    """Shared rules and mesh of the rectangular annular sections (bush, tube)."""

    def __post_init__(self):
        with checked(self):
            if self.outer_radius <= self.inner_radius:
                raise ValueError(
                    f"outer_radius ({self.outer_radius!r} m) must exceed inner_radius "
                    f"({self.inner_radius!r} m)"
                )

    @property
    def thickness(self) -> float:
        """Radial wall thickness b - a, m."""
        return self.outer_radius - self.inner_radius

    @property
    def default_mesh_size(self) -> float:
        """Default element size: a sixth of the wall thickness, m."""
        return self.thickness / 6

    def mesh(self, mesh_size=None, grading: float = DEFAULT_GRADING):
        """Triangle mesh of the section; boundaries ``inner``, ``outer``, ``bottom``, ``top``.

        Parameters
        ----------
        mesh_size : float, optional
            Element size, m (default :attr:`default_mesh_size`).
        grading : float
            Cells shrink towards the corners by ``1 - grading``, in [0, 1).
        """
        a, b, L = self.inner_radius, self.outer_radius, self.length
        return _section_mesh(
            [(a, 0.0), (b, 0.0), (b, L), (a, L)],
            ("inner", "outer", "bottom", "top"),
            _mesh_size(mesh_size, self.default_mesh_size),
            grading,
        )


@parameter_set
@dataclass(frozen=True)
class AnnularBush(_Annulus):
    """Rubber bonded between an inner and an outer rigid cylinder, both ends free.

    The inner cylinder (radius ``inner_radius``) is driven, the outer one (``outer_radius``) is
    fixed. Cases: ``"axial"`` (inner cylinder slides along z), ``"radial"`` (translates along
    x, Fourier harmonic n = 1) and ``"torsional"`` (turns about z).
    """

    inner_radius: float = _length("Radius a of the inner (driven) cylinder.", MISSING)
    outer_radius: float = _length("Radius b > a of the outer (fixed) cylinder.", MISSING)
    length: float = _length("Axial length L of the rubber.", MISSING)

    cases = ("axial", "radial", "torsional")


@parameter_set
@dataclass(frozen=True)
class ThickTube(_Annulus):
    """A thick-walled tube under internal pressure, in plane strain (Lame's problem).

    The ends slide on rigid smooth plates (``u_z = 0``), the outer surface is free and the
    inner surface carries the pressure. Case ``"pressure"``: the result's compliance is the
    change of the enclosed volume per unit pressure, m^3/Pa.
    """

    inner_radius: float = _length("Inner radius a, loaded by the pressure.", MISSING)
    outer_radius: float = _length("Outer radius b > a, free.", MISSING)
    length: float = _length("Axial length, the ends sliding on smooth plates.", MISSING)

    cases = ("pressure",)


@parameter_set
@dataclass(frozen=True)
class MainRubber:
    """The main rubber of a hydraulic mount: a conical rubber wall between core and can.

    Meridian section (r, z), z up, z = 0 at the lower end of the can bond; a convex
    quadrilateral with straight sides:

    * the bond to the core, a cone from ``(core_radius, core_height)`` up to
      ``(core_top_radius, core_height + core_bond_length)``;
    * the bond to the can (the base ring), a cone from ``(can_radius, 0)`` up to
      ``(can_top_radius, can_bond_length)``;
    * the free upper surface, from the top of the core bond to the top of the can bond;
    * the wetted lower surface, from the bottom of the core bond to the bottom of the can
      bond, which closes the upper chamber. The core's flat lower face (area
      ``pi core_radius^2``) is wetted too; it moves with the core and counts in the
      equivalent piston area.

    **Default shape.** With Table 1's material (G = 0.98 MPa, nu = 0.5) it gives, within
    0.5 % (converged meshes, see :mod:`mountctl.fe.shape_search`), Table 2's vertical
    (393 N/mm), bulge (110 N/mm) and horizontal (116 N/mm) stiffnesses and Table 3's piston
    area (1250 mm^2). It is the conical ring of rectangular section (mm)
    ``conical_ring(core_radius=9.684, bond_width=21.267, wall_length=31.703,
    bond_angle=26.017 deg)`` rounded to 0.1 mm: a 21 mm thick wall, 32 mm long, leaning
    64 deg from the horizontal, bonded at its ends to a flared core and a flared ring whose
    faces are square to the wall; overall diameter 85 mm, height 38 mm. Of the many shapes of
    this family that meet the four targets it is the one whose smallest corner angle is
    largest (no thin rubber wedges at the bond edges); the search is
    :func:`mountctl.fe.shape_search.fit_main_rubber`.

    Raises
    ------
    ValueError
        A length that is not a finite number (radii and bond lengths: > 0), a core that does
        not lie inside the can at both ends of the bonds (naming both radii), or a section
        that is not a convex quadrilateral.

    Warns
    -----
    UserWarning
        For a radius or height over 1 m, naming the field: the shape was most likely given
        in mm (a body in mm is valid, as every check is scale-free; its stiffnesses come out
        1000 times too large).
    """

    core_radius: float = _length(
        "Core radius at the lower (wetted) end of its bond; less than ``can_radius``.", 9.7e-3
    )
    core_top_radius: float = _length(
        "Core radius at the upper end of its bond; less than ``can_top_radius``.", 28.8e-3
    )
    core_bond_length: float = _length("Axial length of the core bond.", 9.3e-3)
    core_height: float = _length(
        "Height of the core's lower bond end above the can's lower bond end (negative: a core "
        "hanging below the can's bond).",
        28.5e-3,
        "finite",
    )
    can_radius: float = _length("Can (ring) radius at the lower end of its bond.", 23.6e-3)
    can_bond_length: float = _length("Axial length of the can bond.", 9.3e-3)
    can_top_radius: float = _length(
        "Can radius at the upper end of its bond (``can_radius``: a cylindrical can).", 42.7e-3
    )

    cases = ("vertical", "bulge", "horizontal")

    def __post_init__(self):
        with checked(self):
            for inner, outer in (
                ("core_radius", "can_radius"),
                ("core_top_radius", "can_top_radius"),
            ):
                a, b = getattr(self, inner), getattr(self, outer)
                if a >= b:
                    raise ValueError(
                        f"{inner} = {a!r} m must be less than {outer} = {b!r} m: the core "
                        "must lie inside the can, with the rubber between them"
                    )
            _check_convex(self.corners)

    @classmethod
    def conical_ring(
        cls, core_radius: float, bond_width: float, wall_length: float, bond_angle: float
    ) -> MainRubber:
        """A wall of rectangular section bonded at its two ends (the default's family).

        Parameters
        ----------
        core_radius : float
            Radius of the wall's lower inner corner on the core, m.
        bond_width : float
            Width of each bond face (the wall's thickness), m.
        wall_length : float
            Length of the wall from core bond to can bond, m.
        bond_angle : float
            Inclination of the bond faces above the horizontal, rad (the wall leans
            ``pi/2 - bond_angle`` from the horizontal, outward and down).
        """
        a = positive("core_radius", core_radius)
        w = positive("bond_width", bond_width)
        length = positive("wall_length", wall_length)
        phi = float(bond_angle)
        if not 0.0 < phi < math.pi / 2:
            raise ValueError(f"bond_angle must lie in (0, pi/2) rad, got {bond_angle!r}")
        c, s = math.cos(phi), math.sin(phi)
        return cls(
            core_radius=a,
            core_top_radius=a + w * c,
            core_bond_length=w * s,
            core_height=length * c,
            can_radius=a + length * s,
            can_bond_length=w * s,
            can_top_radius=a + length * s + w * c,
        )

    @property
    def corners(self) -> np.ndarray:
        """Section corners (4, 2), m: core bottom, can bottom, can top, core top."""
        return np.array(
            [
                (self.core_radius, self.core_height),
                (self.can_radius, 0.0),
                (self.can_top_radius, self.can_bond_length),
                (self.core_top_radius, self.core_height + self.core_bond_length),
            ]
        )

    @property
    def core_face_area(self) -> float:
        """Area of the core's wetted lower face, pi core_radius^2, m^2."""
        return math.pi * self.core_radius**2

    @property
    def shortest_side(self) -> float:
        """Length of the shortest side of the section, m."""
        return min(_side_lengths(self.corners))

    @property
    def corner_angles(self) -> np.ndarray:
        """Interior angles of the section at its four corners, degrees."""
        c = self.corners
        out = []
        for i in range(4):
            u, v = c[i - 1] - c[i], c[(i + 1) % 4] - c[i]
            cosang = u @ v / (np.linalg.norm(u) * np.linalg.norm(v))
            out.append(math.degrees(math.acos(max(-1.0, min(1.0, cosang)))))
        return np.array(out)

    @property
    def default_mesh_size(self) -> float:
        """Default element size, a tenth of the shortest side, m (about 0.4 % from the
        converged stiffnesses of the default shape with the default grading)."""
        return self.shortest_side / 10

    def mesh(self, mesh_size=None, grading: float = DEFAULT_GRADING, divisions=None):
        """Triangle mesh of the section; boundaries ``core``, ``can``, ``wetted``, ``free``.

        Parameters
        ----------
        mesh_size : float, optional
            Element size, m (default :attr:`default_mesh_size`).
        grading : float
            Cells shrink towards the corners by ``1 - grading``, in [0, 1).
        divisions : (int, int), optional
            Cells from core to can and from the wetted to the free surface; overrides
            ``mesh_size`` (a mesh whose topology does not change with the shape).
        """
        h = None if divisions is not None else _mesh_size(mesh_size, self.default_mesh_size)
        return _section_mesh(
            self.corners, ("core", "can", "wetted", "free"), h, grading, divisions
        )
