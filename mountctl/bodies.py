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

import re
from collections.abc import Mapping

import control as ct
import numpy as np

from ._validate import inertia_tensor, nonnegative, positive

__all__ = ["point_mass", "rigid_body", "spring_damper", "tyre_spring"]

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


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
    translations: int = 1,
    loads=None,
    vertical: str | None = None,
    name: str = "body",
) -> ct.StateSpace:
    """A rigid body in small motion about its centre of mass, loaded at named points.

    The one rigid-body builder of the package: the vehicle bodies (heave with roll and
    pitch) and the 6-DOF powertrain (:func:`mountctl.powertrain.rigid_body_block`) are both
    made by it, with one signal vocabulary.

    .. math::

        M \\ddot q = \\sum_p J_p^T f_p + Q - m g\\, e_{vertical},\\qquad
        x_p = J_p q,\\qquad M = \\mathrm{diag}(m I_{translations}, J)

    Parameters
    ----------
    mass : float
        kg.
    inertia : sequence of float or 2-D array
        Inertia about the CG for the rotational coordinates, kg m^2: the principal moments
        (a diagonal J), or the full symmetric, positive definite matrix J (a 3 x 3 tensor has
        minus the products of inertia off its diagonal).
    coordinates : sequence of str
        Names of the generalized coordinates: ``translations`` displacements (m), then the
        rotations (rad), one per row of ``inertia``.
    points : mapping of str to array (len(directions), n)
        Point Jacobians: the displacement of point p along ``directions`` per unit q. Names
        are letters, digits and underscores.
    directions : str
        The force/displacement directions at every point, e.g. ``"z"`` or ``"xyz"``.
    translations : int
        Number of leading translational coordinates (mass ``mass`` each): 1 for a heave
        coordinate, 3 for a free body.
    loads : sequence of str, optional
        Names of inputs that load each coordinate directly (generalized forces: N on the
        translations, N m on the rotations), e.g. ``fx, fy, fz, mx, my, mz`` at the CG.
    vertical : str, optional
        The translational coordinate gravity acts along (default: the first).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs: ``f{d}_{p}`` for each direction d and point p (``f_{p}`` when
        ``directions == "z"``), N, then ``loads``, then ``g`` (m/s^2). Outputs: each
        coordinate, its rate ``d{q}`` and acceleration ``dd{q}``; at each point ``{d}_{p}``,
        ``v{d}_{p}`` and ``a{d}_{p}`` (``z_{p}``, ``v_{p}``, ``a_{p}`` for vertical points).
        States: the coordinates and their rates.

    Examples
    --------
    >>> body = rigid_body(1000.0, [1500.0], ["z", "pitch"], {"front": [1.0, -1.2]})
    >>> body.input_labels, body.output_labels[:3]
    (['f_front', 'g'], ['z', 'dz', 'ddz'])
    """
    m = positive("mass", mass)
    coords = list(coordinates)
    n = len(coords)
    nt = int(translations)
    if np.ndim(inertia) == 2:
        j = inertia_tensor("inertia", inertia, size=len(inertia))
    else:
        j = np.diag([positive(f"inertia[{i}]", v) for i, v in enumerate(inertia)])
    if n != nt + len(j):
        raise ValueError(f"{n} coordinates need {n - nt} inertias, got {len(j)}")
    mmat = np.zeros((n, n))
    mmat[:nt, :nt] = m * np.eye(nt)
    mmat[nt:, nt:] = j
    minv = np.linalg.inv(mmat)
    nd = len(directions)
    jac = {}
    for p, jp in points.items():
        if not isinstance(p, str) or not _NAME.match(p):
            raise ValueError(f"point name must be letters, digits and underscores, got {p!r}")
        jp = np.asarray(jp, dtype=float).reshape(nd, n) if np.size(jp) == nd * n else None
        if jp is None or not np.all(np.isfinite(jp)):
            raise ValueError(f"point {p!r}: Jacobian must be finite of shape ({nd}, {n})")
        jac[p] = jp
    loads = [] if loads is None else list(loads)
    if loads and len(loads) != n:
        raise ValueError(f"loads needs one name per coordinate ({n}), got {len(loads)}")
    down = coords.index(vertical) if vertical is not None else 0
    if down >= nt:
        raise ValueError(f"vertical {vertical!r} must be one of the translations {coords[:nt]}")

    def label(kind, d, p):
        if directions == "z":
            return f"{kind or 'z'}_{p}"
        return f"{kind}{d}_{p}"

    inputs = [label("f", d, p) for p in jac for d in directions] + loads + ["g"]
    # generalized force per input column: the point Jacobians, the direct loads, gravity
    cols = [jac[p][k] for p in jac for k in range(nd)] + list(np.eye(n)[: len(loads)])
    q_in = np.column_stack([*cols, -m * np.eye(n)[down]])
    acc = minv @ q_in
    a = np.block([[np.zeros((n, n)), np.eye(n)], [np.zeros((n, n)), np.zeros((n, n))]])
    b = np.vstack([np.zeros((n, len(inputs))), acc])
    rows_c, rows_d, outputs = [], [], []

    def add(signal, c_row, d_row):
        outputs.append(signal)
        rows_c.append(c_row)
        rows_d.append(d_row)

    zero_x, zero_u, eye = np.zeros(2 * n), np.zeros(len(inputs)), np.eye(2 * n)
    for i, q in enumerate(coords):
        add(q, eye[i], zero_u)
        add(f"d{q}", eye[n + i], zero_u)
        add(f"dd{q}", zero_x, acc[i])
    for p, jp in jac.items():
        for k, d in enumerate(directions):
            add(label("", d, p), np.concatenate([jp[k], np.zeros(n)]), zero_u)
            add(label("v", d, p), np.concatenate([np.zeros(n), jp[k]]), zero_u)
            add(label("a", d, p), zero_x, jp[k] @ acc)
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

    Parameters
    ----------
    mass : float
        m, kg.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``f`` (N), ``g`` (m/s^2); outputs ``z`` (m), ``v`` (m/s), ``a`` (m/s^2);
        states ``z, v``.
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
        System name.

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

    Tyre damping is neglected (it is an order below the suspension's).

    Parameters
    ----------
    stiffness : float
        Radial stiffness k, N/m.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``x_wheel, x_road`` (m); outputs ``f_wheel`` (N, on the wheel:
        -k (x_wheel - x_road)) and ``deflection`` (x_wheel - x_road, m; negative in
        compression).
    """
    k = positive("stiffness", stiffness)
    return _static([[-k, k], [1.0, -1.0]], ["x_wheel", "x_road"], ["f_wheel", "deflection"], name)
