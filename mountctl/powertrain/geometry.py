"""Geometry of the powertrain's rigid body: coordinates, point maps, validated vectors.

Axes are ISO 8855 (x forward, y left, z up), centred at the powertrain's centre of gravity (CG).
The generalized coordinates are ``q = (x, y, z, rx, ry, rz)``: the CG displacement (m) and a
small rotation vector (rad). A point at ``r`` (m, from the CG) moves by ``x + theta x r``, i.e.
``u = T(r) q`` with ``T(r) = [I, -[r]_x]``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["COORDINATES", "point_transform", "skew"]

COORDINATES = ("x", "y", "z", "rx", "ry", "rz")
"""Names of the six generalized coordinates about the CG (m and rad)."""


def skew(r) -> np.ndarray:
    """The cross-product matrix ``[r]_x`` with ``[r]_x a = r x a``.

    Parameters
    ----------
    r : sequence of 3 float
        The vector (any unit, m for a position).

    Returns
    -------
    ndarray (3, 3)
    """
    x, y, z = np.asarray(r, dtype=float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def point_transform(r) -> np.ndarray:
    """3 x 6 map ``T(r) = [I, -[r]_x]`` from the CG coordinates q to the point's displacement.

    Parameters
    ----------
    r : sequence of 3 float
        Position of the point relative to the CG, m (powertrain axes).

    Returns
    -------
    ndarray (3, 6)
        m per m and m per rad.
    """
    return np.hstack([np.eye(3), -skew(r)])


def _vector3(name: str, value) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be three numbers, got {value!r}") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be three finite numbers, got {value!r}")
    return v


def _unit(name, v) -> np.ndarray:
    v = _vector3(name, v)
    n = np.linalg.norm(v)
    if n == 0 or not math.isfinite(n):
        raise ValueError(f"{name} must be a non-zero vector, got {v.tolist()!r}")
    return v / n


def _rotation(name: str, value) -> np.ndarray:
    try:
        r = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a 3 x 3 rotation matrix, got {value!r}") from None
    if r.shape != (3, 3) or not np.all(np.isfinite(r)):
        raise ValueError(f"{name} must be a finite 3 x 3 rotation matrix, got {value!r}")
    err = np.abs(r.T @ r - np.eye(3)).max()
    if err > 1e-8:
        raise ValueError(
            f"{name} is not a rotation matrix: R^T R differs from I by {err:.3g} "
            "(columns must be orthonormal)"
        )
    det = float(np.linalg.det(r))
    if det < 0:
        raise ValueError(f"{name} is a reflection (det = {det:.6f}), not a rotation")
    return r
