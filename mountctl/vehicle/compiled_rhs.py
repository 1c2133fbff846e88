r"""The closed loop's right-hand side as a CasADi function of the model's numbers.

A vehicle with its mounts' laws closed is the Lur'e system

.. math::

    \dot x = M_{dx} (x, w, \varphi), \qquad y = M_y (x, w), \qquad \varphi = \varphi(y),

with the excitation w = (sampled inputs, engine force). The compiled right-hand side fixes the
model's *structure* (which entries of M_dx and M_y are nonzero, the laws' kinds) and takes its
*numbers* (the entries, the laws' parameters) as one input vector theta, so that every design
of one structure shares one compiled function.

Rows of M_dx with many entries (the accelerations of a body carried by several mounts: its
inverse inertia times the mounts' forces) are factored. Their columns fall into groups that are
parallel on those rows (every column that acts through one force of one mount); a group's
contribution is its direction d_g times one weighted sum s_g = sum_j alpha_j v_j of its
variables, which turns some 370 products of the full vehicle into some 160.
"""

from __future__ import annotations

import os

import casadi as ca
import numpy as np

from ..nonlinear.static_law import StaticLaw

__all__ = ["DENSE_ROW", "model_numbers", "rhs_function"]

DENSE_ROW = 12
"""Rows of M_dx with more nonzeros than this are factored through their parallel columns."""

_PARALLEL = 1e-13  # relative difference (max norm) below which two columns are parallel


def _matrices(part, n_sampled: int, has_engine: bool):
    """(M_y, M_dx): y = M_y (x, s, F) and dx = M_dx (x, s, F, phi), the engine force's
    columns zero without an engine (w always ends with the force)."""
    nx, ny = part.a.shape[0], part.c_y.shape[0]
    b_e = part.b_w[:, n_sampled:] if has_engine else np.zeros((nx, 1))
    d_ne = part.d_yw[:, n_sampled:] if has_engine else np.zeros((ny, 1))
    m_y = np.hstack([part.c_y, part.d_yw[:, :n_sampled], d_ne])
    m_dx = np.hstack([part.a, part.b_w[:, :n_sampled], b_e, part.b_u])
    return np.asarray(m_y, dtype=float), np.asarray(m_dx, dtype=float)


def _column_groups(m_dx: np.ndarray):
    """(dense rows, groups): the rows of more than :data:`DENSE_ROW` nonzeros and the groups of
    columns parallel on them, each ``(columns, rows of its direction's nonzeros)``.

    Two columns are parallel when, each divided by its first nonzero entry on the dense rows,
    they differ by at most :data:`_PARALLEL` of their largest entry (and share the pattern).
    """
    dense = np.flatnonzero(np.count_nonzero(m_dx, axis=1) > DENSE_ROW)
    if dense.size == 0:
        return dense, []
    d = m_dx[dense]
    cols = np.flatnonzero(np.any(d != 0, axis=0))
    d = d[:, cols]
    unit = d / d[np.argmax(d != 0, axis=0), np.arange(cols.size)]
    diff = np.max(np.abs(unit[:, :, None] - unit[:, None, :]), axis=0, initial=0.0)
    same = (diff <= _PARALLEL * np.max(np.abs(unit), axis=0)[:, None]) & np.all(
        (d != 0)[:, :, None] == (d != 0)[:, None, :], axis=0
    )
    leaders: list = []
    members: dict = {}
    for j in range(cols.size):
        found = [k for k in leaders if same[j, k]]
        if found:
            members[found[0]].append(int(cols[j]))
        else:
            leaders.append(j)
            members[j] = [int(cols[j])]
    rows = [tuple(int(i) for i in dense[d[:, k] != 0]) for k in leaders]
    return dense, [(tuple(members[k]), r) for k, r in zip(leaders, rows, strict=True)]


def _law_structure(law):
    """What of a channel law the compiled code fixes: a :class:`StaticLaw`'s structure (its
    numbers are parameters), any other law itself."""
    return ("static", law.structure) if isinstance(law, StaticLaw) else ("fixed", law)


def model_numbers(part, n_sampled: int, has_engine: bool):
    """The structure a compiled right-hand side fixes, and the numbers it takes as parameters.

    The structure: the nonzero patterns of M_dx and M_y, the parallel column groups of M_dx's
    dense rows, the laws' structures, the excitation's layout and whether compiling is allowed
    (``MOUNTCTL_NO_COMPILE``). The numbers theta, in order: the nonzeros of M_dx outside the
    dense rows (row by row); per column group, the weights alpha_j of its columns after the
    first (whose weight is 1) and its direction on the dense rows (the first column's
    entries); the nonzeros of M_y; the parameters of the :class:`StaticLaw` channel laws.

    Parameters
    ----------
    part : LurePartition
        The model's Lur'e partition, excitation ``(*sampled inputs, engine input)``.
    n_sampled : int
        Number of sampled inputs.
    has_engine : bool
        Whether the excitation ends with the engine force.

    Returns
    -------
    structure : tuple or None
        Hashable; ``None`` where a law is unhashable.
    theta : ndarray
        The parameter vector, SI units of each entry.
    """
    m_y, m_dx = _matrices(part, n_sampled, has_engine)
    dense, groups = _column_groups(m_dx)
    sparse = m_dx.copy()
    sparse[dense] = 0.0
    values = [sparse[sparse != 0]]
    for cols, rows in groups:
        d = m_dx[list(rows), cols[0]]
        values.append(m_dx[np.ix_(rows, cols[1:])].T @ d / (d @ d))
        values.append(d)
    laws = [np.asarray(law.values) for law in part.laws if isinstance(law, StaticLaw)]
    theta = np.concatenate([*values, m_y[m_y != 0], *laws])
    structure = (
        m_dx.shape,
        np.packbits(m_dx != 0).tobytes(),
        m_y.shape,
        np.packbits(m_y != 0).tobytes(),
        tuple(groups),
        tuple(_law_structure(law) for law in part.laws),
        n_sampled,
        os.environ.get("MOUNTCTL_NO_COMPILE", ""),
    )
    try:
        hash(structure)
    except TypeError:
        structure = None
    return structure, theta


def _tree_sum(terms: list):
    """The sum of SX terms by pairs: short dependency chains for the compiled code."""
    if not terms:
        return ca.SX(0.0)
    while len(terms) > 1:
        pairs = [terms[i] + terms[i + 1] for i in range(0, len(terms) - 1, 2)]
        terms = pairs + ([terms[-1]] if len(terms) % 2 else [])
    return terms[0]


def rhs_function(part, n_sampled: int, has_engine: bool) -> ca.Function:
    """f(x, w, theta): the closed loop's right-hand side.

    Parameters
    ----------
    part : LurePartition
        The model's Lur'e partition, excitation ``(*sampled inputs, engine input)``.
    n_sampled : int
        Number of sampled inputs; w = (sampled inputs, engine force).
    has_engine : bool
        Whether the excitation ends with the engine force (else its columns are zero).

    Returns
    -------
    casadi.Function
        ``f(x, w, theta) -> dx/dt``, theta as :func:`model_numbers` gives it.
    """
    m_y, m_dx = _matrices(part, n_sampled, has_engine)
    dense, groups = _column_groups(m_dx)
    nx = part.a.shape[0]
    n_theta = model_numbers(part, n_sampled, has_engine)[1].size
    x, w = ca.SX.sym("x", nx), ca.SX.sym("w", n_sampled + 1)
    theta = ca.SX.sym("theta", n_theta)
    pos = [0]

    def take(n: int):
        k0 = pos[0]
        pos[0] += n
        return [theta[k0 + i] for i in range(n)]

    def matvec(pattern, v):
        return [
            _tree_sum([c * v[j] for c, j in zip(take(cols.size), cols, strict=True)])
            for cols in map(np.flatnonzero, pattern)
        ]

    # (a 1 x 1 SX sliced [:0] is 1 x 0, not 0 x 1: the inputs one by one)
    xs = [x[i] for i in range(nx)] + [w[i] for i in range(n_sampled + 1)]
    sparse = m_dx != 0
    sparse[dense] = False
    n_dx = int(np.count_nonzero(sparse)) + sum(len(c) - 1 + len(r) for c, r in groups)
    pos[0] = n_dx
    y = matvec(m_y != 0, xs)
    phi = []
    for k, law in enumerate(part.laws):
        if isinstance(law, StaticLaw):
            phi.append(law.evaluate(y[k], take(len(law.values))))
        else:
            phi.append(law(y[k]))
    v = xs + phi
    pos[0] = 0
    dx = matvec(sparse, v)
    terms: dict = {int(i): [] for i in dense}
    for cols, rows in groups:
        alpha = take(len(cols) - 1)
        s = _tree_sum([v[cols[0]], *[a * v[j] for a, j in zip(alpha, cols[1:], strict=True)]])
        for i, d in zip(rows, take(len(rows)), strict=True):
            terms[i].append(d * s)
    for i, t in terms.items():
        dx[i] = _tree_sum(t)
    return ca.Function("vehicle_rhs", [x, w, theta], [ca.vertcat(*dx)])
