"""Linear building blocks shared by the mount, the powertrain and the vehicle.

Rigid bodies, point masses, spring-dampers and tyres.

Every block is a python-control ``StateSpace`` with named signals, combined by
``control.interconnect`` in :mod:`mountctl.vehicle.quarter`, :mod:`~mountctl.vehicle.half` and
:mod:`~mountctl.vehicle.full`; users swap a block by building the vehicle the same way with
another one. Conventions (ISO 8855): x forward, y left, z up; small rotations (roll about x,
pitch about y) act by the cross product, so a point at (x, y, z) of a body with heave w, roll
phi and pitch theta rises by ``w + phi y - theta x`` (positive pitch lowers the nose).

Each body also has an input ``g`` (m/s^2): the gravity load, a force -m g on its centre of
mass. The vehicles sum them into one input ``gravity``: zero for motion about static
equilibrium, 9.81 for the static deflections.
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from ._validate import nonnegative, positive

__all__ = ["point_mass", "rigid_body", "spring_damper", "tyre_spring"]


def _static(d, inputs, outputs, name) -> ct.StateSpace:
    d = np.atleast_2d(np.asarray(d, dtype=float))
    return ct.ss(
        np.zeros((0, 0)),
        np.zeros((0, d.shape[1])),
        np.zeros((d.shape[0], 0)),
        d,
        inputs=inputs,
        outputs=outputs,
        name=name,
    )


def rigid_body(
    mass: float,
    inertia,
    coordinates,
    points: Mapping[str, np.ndarray],
    *,
    directions: str = "z",
    name: str = "body",
) -> ct.StateSpace:
    """A rigid body in small motion about its centre of mass, loaded at named points.

    .. math::

        M \\ddot q = \\sum_p J_p^T f_p - m g\\, e_{heave},\\qquad
        x_p = J_p q

    Parameters
    ----------
    mass : float
        kg.
    inertia : sequence of float
        Moments of inertia about the CG for the rotational coordinates, kg m^2 (diagonal;
        the first coordinate is the heave).
    coordinates : sequence of str
        Names of the generalized coordinates, heave first (m), then rotations (rad).
    points : mapping of str to array (len(directions), n)
        Point Jacobians: the displacement of point p along ``directions`` per unit q.
    directions : str
        The force/displacement directions at every point, e.g. ``"z"`` or ``"xyz"``.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs: ``f{d}_{p}`` for each direction d and point p (``f_{p}`` when
        ``directions == "z"``), N, and ``g`` (m/s^2). Outputs: each coordinate, its rate
        ``d{q}`` and acceleration ``dd{q}``; at each point ``{d}_{p}``, ``v{d}_{p}`` and
        ``a{d}_{p}`` (``z_{p}``, ``v_{p}``, ``a_{p}`` for vertical points). States: the
        coordinates and their rates.
    """
    m = positive("mass", mass)
    inertia = [positive(f"inertia[{i}]", v) for i, v in enumerate(inertia)]
    coords = list(coordinates)
    n = len(coords)
    if n != 1 + len(inertia):
        raise ValueError(
            f"{len(coords)} coordinates need {len(coords) - 1} inertias, got {len(inertia)}"
        )
    mmat = np.diag([m, *inertia])
    minv = np.diag(1.0 / np.diag(mmat))
    nd = len(directions)
    jac = {}
    for p, j in points.items():
        j = np.asarray(j, dtype=float).reshape(nd, n) if np.size(j) == nd * n else None
        if j is None or not np.all(np.isfinite(j)):
            raise ValueError(f"point {p!r}: Jacobian must be finite of shape ({nd}, {n})")
        jac[p] = j

    def label(kind, d, p):
        if directions == "z":
            return f"{kind or 'z'}_{p}"
        return f"{kind}{d}_{p}"

    inputs = [label("f", d, p) for p in jac for d in directions] + ["g"]
    # generalized force per input column
    q_in = np.zeros((n, len(inputs)))
    col = 0
    for p in jac:
        for k in range(nd):
            q_in[:, col] = jac[p][k]
            col += 1
    q_in[0, -1] = -m  # gravity on the heave coordinate (CG at the origin)
    acc = minv @ q_in
    a = np.block([[np.zeros((n, n)), np.eye(n)], [np.zeros((n, n)), np.zeros((n, n))]])
    b = np.vstack([np.zeros((n, len(inputs))), acc])
    rows_c, rows_d, outputs = [], [], []

    def add(signal, c_row, d_row):
        outputs.append(signal)
        rows_c.append(c_row)
        rows_d.append(d_row)

    zero_x, zero_u = np.zeros(2 * n), np.zeros(len(inputs))
    for i, q in enumerate(coords):
        e = np.zeros(2 * n)
        e[i] = 1.0
        add(q, e, zero_u)
        e = np.zeros(2 * n)
        e[n + i] = 1.0
        add(f"d{q}", e, zero_u)
        add(f"dd{q}", zero_x, acc[i])
    for p, j in jac.items():
        for k, d in enumerate(directions):
            add(label("", d, p), np.concatenate([j[k], np.zeros(n)]), zero_u)
            add(label("v", d, p), np.concatenate([np.zeros(n), j[k]]), zero_u)
            add(label("a", d, p), zero_x, j[k] @ acc)
    states = coords + [f"d{q}" for q in coords]
    return ct.ss(
        a,
        b,
        np.array(rows_c),
        np.array(rows_d),
        inputs=inputs,
        outputs=outputs,
        states=states,
        name=name,
    )


def point_mass(mass: float, *, name: str = "mass") -> ct.StateSpace:
    """A vertical point mass: input ``f`` (N) and ``g`` (m/s^2); outputs ``z, v, a``.

    .. math::

        m \\ddot z = f - m g
    """
    m = positive("mass", mass)
    return ct.ss(
        [[0.0, 1.0], [0.0, 0.0]],
        [[0.0, 0.0], [1.0 / m, -1.0]],
        [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]],
        [[0.0, 0.0], [0.0, 0.0], [1.0 / m, -1.0]],
        inputs=["f", "g"],
        outputs=["z", "v", "a"],
        states=["z", "v"],
        name=name,
    )


def spring_damper(stiffness: float, damping: float, *, name: str = "suspension") -> ct.StateSpace:
    """A linear spring and viscous damper in parallel, as a two-port (no states).

    Parameters
    ----------
    stiffness : float
        k, N/m.
    damping : float
        c, N s/m.
    name : str

    Returns
    -------
    control.StateSpace
        Inputs ``x_top, v_top, x_base, v_base`` (m, m/s); outputs ``f_top`` (N, on the top
        body: -k (x_top - x_base) - c (v_top - v_base)), ``f_base = -f_top`` and ``travel``
        (x_top - x_base, m).
    """
    k = positive("stiffness", stiffness)
    c = nonnegative("damping", damping)
    d = [[-k, -c, k, c], [k, c, -k, -c], [1.0, 0.0, -1.0, 0.0]]
    return _static(d, ["x_top", "v_top", "x_base", "v_base"], ["f_top", "f_base", "travel"], name)


def tyre_spring(stiffness: float, *, name: str = "tyre") -> ct.StateSpace:
    """A point-contact tyre: a linear radial spring that never leaves the road.

    Inputs ``x_wheel, x_road`` (m); outputs ``f_wheel`` (N, on the wheel:
    -k (x_wheel - x_road)) and ``deflection`` (x_wheel - x_road, m; negative in compression).
    Tyre damping is neglected (it is an order below the suspension's).
    """
    k = positive("stiffness", stiffness)
    return _static([[-k, k], [1.0, -1.0]], ["x_wheel", "x_road"], ["f_wheel", "deflection"], name)
