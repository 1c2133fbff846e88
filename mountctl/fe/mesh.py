"""Structured triangle meshes of the quadrilateral meridian sections.

A section (r, z) is meshed by a transfinite (bilinear) map of a structured grid on the unit
square, each cell split into two triangles, the cells graded towards the corners (where the
bonds end and the stresses concentrate). All lengths are in m.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .._validate import positive

__all__ = ["DEFAULT_GRADING", "mapped_quad_mesh"]

#: Default mesh grading towards the corners of the section (where the bonds end).
DEFAULT_GRADING = 0.5


def _graded(n: int, grading: float) -> np.ndarray:
    """n + 1 points on [0, 1] clustered at both ends: x = t - g sin(2 pi t) / (2 pi)."""
    t = np.linspace(0.0, 1.0, n + 1)
    return t - grading * np.sin(2 * np.pi * t) / (2 * np.pi)


def mapped_quad_mesh(corners, n_xi: int, n_eta: int, grading: float = 0.0):
    """Structured triangle mesh of a quadrilateral by a bilinear map of the unit square.

    Parameters
    ----------
    corners : array_like (4, 2)
        Corners P1, P2, P3, P4 in (r, z), m, counter-clockwise; xi runs P1 -> P2, eta P1 -> P4.
    n_xi, n_eta : int
        Cells along xi and eta (each cell is split into two triangles).
    grading : float
        In [0, 1): cells shrink towards the corners by the factor ``1 - grading`` (0: uniform).

    Returns
    -------
    skfem.MeshTri
        With boundaries ``"eta0"`` (P1-P2), ``"xi1"`` (P2-P3), ``"eta1"`` (P4-P3) and
        ``"xi0"`` (P1-P4).
    """
    from skfem import MeshTri

    c = np.asarray(corners, dtype=float)
    if c.shape != (4, 2) or not np.all(np.isfinite(c)):
        raise ValueError(f"corners must be a finite (4, 2) array, got {corners!r}")
    for name, n in (("n_xi", n_xi), ("n_eta", n_eta)):
        if int(n) != n or n < 1:
            raise ValueError(f"{name} must be a positive integer, got {n!r}")
    if not 0.0 <= grading < 1.0:
        raise ValueError(f"grading must lie in [0, 1), got {grading!r}")
    _check_convex(c)
    ref = MeshTri.init_tensor(_graded(int(n_xi), grading), _graded(int(n_eta), grading))
    tol = 1e-12
    ref = ref.with_boundaries(
        {
            "eta0": lambda x: x[1] < tol,
            "xi1": lambda x: x[0] > 1 - tol,
            "eta1": lambda x: x[1] > 1 - tol,
            "xi0": lambda x: x[0] < tol,
        }
    )
    xi, eta = ref.p
    p = (
        np.outer(c[0], (1 - xi) * (1 - eta))
        + np.outer(c[1], xi * (1 - eta))
        + np.outer(c[2], xi * eta)
        + np.outer(c[3], (1 - xi) * eta)
    )
    return replace(ref, doflocs=p)


def _check_convex(c: np.ndarray) -> None:
    for i in range(4):
        e1 = c[(i + 1) % 4] - c[i]
        e2 = c[(i + 2) % 4] - c[(i + 1) % 4]
        if e1[0] * e2[1] - e1[1] * e2[0] <= 0.0:
            raise ValueError(
                f"the section with corners {c.tolist()} (m) is not a convex counter-clockwise "
                f"quadrilateral (turn at corner {(i + 1) % 4 + 1})"
            )


def _side_lengths(c: np.ndarray) -> list[float]:
    """Lengths of the sides P1P2, P2P3, P3P4, P4P1 of a quadrilateral, m."""
    return [float(np.linalg.norm(c[(i + 1) % 4] - c[i])) for i in range(4)]


def _mesh_size(value, default: float) -> float:
    """Validate an element size (m) against the geometry's default size.

    Sizes above 4 x the default (less than about two elements across the rubber: a size
    given in mm is the usual cause) or below 1/25 of it (hundreds of thousands of elements)
    are rejected.
    """
    if value is None:
        return default
    h = positive("mesh_size", value)
    if h > 4.0 * default:
        raise ValueError(
            f"mesh_size = {value!r} m is coarser than 4 x the default {default:.3g} m "
            "(sizes are in metres)"
        )
    if h < default / 25.0:
        raise ValueError(
            f"mesh_size = {value!r} m is finer than 1/25 of the default {default:.3g} m "
            "(the mesh would have hundreds of thousands of elements)"
        )
    return h


def _section_mesh(corners, names, mesh_size, grading: float, divisions=None):
    """Mesh of a quadrilateral section with its sides named.

    ``names`` are those of the sides xi0 (P1-P4), xi1 (P2-P3), eta0 (P1-P2) and eta1 (P4-P3)
    of :func:`mapped_quad_mesh`. Without ``divisions``, each direction gets cells of about
    ``mesh_size`` (m) along the longer of its two sides.
    """
    c = np.asarray(corners, dtype=float)
    if divisions is None:
        s = _side_lengths(c)
        n_xi, n_eta = (
            max(1, math.ceil(d / mesh_size - 1e-9)) for d in (max(s[0], s[2]), max(s[1], s[3]))
        )
    else:
        n_xi, n_eta = divisions
    mesh = mapped_quad_mesh(c, n_xi, n_eta, grading)
    rename = dict(zip(("xi0", "xi1", "eta0", "eta1"), names, strict=True))
    return replace(mesh, _boundaries={rename[k]: v for k, v in mesh.boundaries.items()})
