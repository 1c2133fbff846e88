r"""Frequency responses of a state-space family affine in one parameter, from one
eigen-decomposition (the gains of :class:`~mountctl.nonlinear.lure.LurePlant`).

The plant's matrices at each harmonic are affine in d = 1/f_ref - 1/f_0 (a rubber matched
at that harmonic's frequency), A(d) = A_0 + d A_1 and B(d) = B_0 + d B_1, and A_1 = U W has a
low rank r (one term per damper inside the dynamics). With A_0 = V Lambda V^-1 and
M_0 = i omega I - A_0, Woodbury's identity gives

.. math::

    (i\omega I - A(d))^{-1} = M_0^{-1} + d\, M_0^{-1} U (I_r - d\, W M_0^{-1} U)^{-1} W M_0^{-1},
    \qquad M_0^{-1} = V (i\omega I - \Lambda)^{-1} V^{-1},

so X = (i omega I - A)^-1 B at n frequencies costs a few products of n x n_x x n_b arrays
instead of n LU factorizations. Each column x of each frequency's X is checked by its
backward error ||(i omega I - A) x - b|| / (||i omega I - A||_F ||x|| + ||b||), and frequencies
where one exceeds ``BACKWARD_TOL`` (an ill-conditioned V, a cancelling correction) or that lie
next to an eigenvalue of A_0 (``NEAR_POLE``, where LU reports a singular matrix) are
solved directly; a defective or ill-conditioned A_0 (cond V > ``COND_MAX``) or a
full-rank A_1 uses the direct solve throughout. d is the rubber's 1/f_ref in 1/Hz (s) and the
matrices carry the system's SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "AffineFamily",
    "AffineModal",
    "affine_family",
    "affine_modal",
    "family_gains",
    "solve_shifted",
    "stacked_gains",
]

COND_MAX = 1e8  # largest condition number of the eigenvector matrix V used
BACKWARD_TOL = 1e-13  # largest backward error of a modal solution kept (LU's is ~1e-16)
NEAR_POLE = 1e13  # largest ||i omega I - A|| / |i omega - lambda| kept (a pole beyond: LU)


@dataclass(frozen=True, eq=False)
class AffineModal:
    """The modal form of A(d) = A_0 + d U W, B(d) = B_0 + d B_1 (see the module's equations).

    Attributes
    ----------
    lam : ndarray (n_x,)
        Eigenvalues Lambda of A_0 (1/s).
    v : ndarray (n_x, n_x)
        Eigenvectors V (columns).
    r0, r1 : ndarray (n_x, n_b)
        V^-1 B_0 and V^-1 B_1.
    u, w : ndarray (n_x, r), (r, n_x)
        V^-1 U and W V.
    a0, a1, b0, b1 : ndarray
        The real matrices, for the backward error and the direct solve.
    norms : tuple of float
        Frobenius norms of a0 and a1.
    """

    lam: np.ndarray
    v: np.ndarray
    r0: np.ndarray
    r1: np.ndarray
    u: np.ndarray
    w: np.ndarray
    a0: np.ndarray
    a1: np.ndarray
    b0: np.ndarray
    b1: np.ndarray
    norms: tuple


def affine_modal(a0, a1, b0, b1) -> AffineModal | None:
    """The modal form of an affine family, or None where the direct solve is the better one.

    Parameters
    ----------
    a0, a1 : ndarray (n_x, n_x)
        A(d) = a0 + d a1 (1/s per unit d).
    b0, b1 : ndarray (n_x, n_b)
        B(d) = b0 + d b1 (state units per input unit).

    Returns
    -------
    AffineModal or None
        None for no states, a full-rank a1, or an eigenvector matrix with condition number
        above ``COND_MAX`` (a defective or nearly defective a0).
    """
    a0, a1, b0, b1 = (np.asarray(m, dtype=float) for m in (a0, a1, b0, b1))
    nx = a0.shape[0]
    if nx == 0 or not np.all(np.isfinite(a0)) or not np.all(np.isfinite(a1)):
        return None
    us, sv, vh = np.linalg.svd(a1)
    rank = int(np.count_nonzero(sv > 1e-14 * sv[0])) if sv[0] > 0 else 0
    if rank >= nx:
        return None
    lam, v = np.linalg.eig(a0)
    if not np.isfinite(cond := np.linalg.cond(v)) or cond > COND_MAX:
        return None
    vinv = np.linalg.inv(v)
    u = vinv @ (us[:, :rank] * sv[:rank])
    norms = (float(np.linalg.norm(a0)), float(np.linalg.norm(a1)))
    return AffineModal(lam, v, vinv @ b0, vinv @ b1, u, vh[:rank] @ v, a0, a1, b0, b1, norms)


def solve_shifted(form: AffineModal | None, a0, a1, b0, b1, omega, d):
    """X = (i omega I - A(d))^-1 B(d) at each frequency, state-major: shape (n_x, n, n_b).

    Parameters
    ----------
    form : AffineModal or None
        From :func:`affine_modal` (None: the direct solve at every frequency).
    a0, a1, b0, b1 : ndarray
        The family's matrices (as :func:`affine_modal`).
    omega : ndarray (n,)
        Angular frequencies, rad/s.
    d : ndarray (n,)
        The parameter d at each frequency.

    Returns
    -------
    ndarray, complex

    Raises
    ------
    ValueError
        If i omega I - A(d) is singular at a frequency (a pole on the imaginary axis).
    """
    nx, n = np.shape(a0)[-1], omega.size
    if nx == 0:
        return np.zeros((0, n, np.shape(b0)[-1]), complex)
    if form is None:
        return np.moveaxis(_direct(a0, a1, b0, b1, omega, d), 0, 1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # checked below
        x, kmax = _modal_solve(form, omega, d)
    # backward error of each frequency's X; the direct solve where it is not small
    dn = d[None, :, None]
    b = form.b1[:, None, :] * dn + form.b0[:, None, :]
    res = x * (1j * omega[None, :, None]) - _lmul(form.a0, x)
    res -= dn * _lmul(form.a1, x)
    res -= b
    norm_m = omega * math.sqrt(nx) + form.norms[0] + np.abs(d) * form.norms[1]
    bound = BACKWARD_TOL * (norm_m[:, None] * np.sqrt(_sq(x)) + np.sqrt(_sq(b)))
    redo = ~np.all(_sq(res) <= bound**2, axis=1)  # each column on its own scale
    redo |= ~(kmax * norm_m < NEAR_POLE)  # i omega next to an eigenvalue of A_0: as LU does
    if np.any(redo):
        fix = _direct(form.a0, form.a1, form.b0, form.b1, omega[redo], d[redo])
        x[:, redo] = np.moveaxis(fix, 0, 1)
    return x


def _modal_solve(form, omega, d):
    """The module's equations: X state-major (n_x, n, n_b), and max |i omega - lambda|^-1."""
    dn = d[None, :, None]
    k = (1.0 / (1j * omega[None, :] - form.lam[:, None]))[:, :, None]  # 1/(i omega - lambda)
    z = k * (form.r1[:, None, :] * dn + form.r0[:, None, :])  # M_0^-1 B, modal coordinates
    rank = form.u.shape[1]
    if rank:
        ku = k * form.u[:, None, :]  # M_0^-1 U, (n_x, n, r)
        wku, wz = _lmul(form.w, ku), _lmul(form.w, z)  # (r, n, r), (r, n, n_b)
        if rank == 1:
            wz /= 1.0 - dn * wku
        else:
            loop = np.eye(rank)[None] - d[:, None, None] * np.moveaxis(wku, 0, 1)
            wz = np.moveaxis(np.linalg.solve(loop, np.moveaxis(wz, 0, 1)), 1, 0)
        for j in range(rank):
            z += (dn * ku[:, :, j : j + 1]) * wz[j][None]
    return _lmul(form.v, z), np.abs(k[:, :, 0]).max(axis=0)


def _lmul(m, x):
    """m @ x for a matrix m (o, k) and a state-major stack x (k, n, b): (o, n, b)."""
    return (m @ x.reshape(x.shape[0], x.shape[1] * x.shape[2])).reshape(m.shape[0], *x.shape[1:])


def _sq(m):
    """Squared 2-norm of each column of each frequency's matrix of a state-major stack
    (i, n, j): shape (n, j)."""
    m = np.ascontiguousarray(m)
    if not np.iscomplexobj(m):
        return np.einsum("inj,inj->nj", m, m)
    v = m.view(float)  # (i, n, 2 j): real and imaginary parts side by side
    return np.einsum("inj,inj->nj", v, v).reshape(m.shape[1], m.shape[2], 2).sum(axis=2)


def _direct(a0, a1, b0, b1, omega, d):
    """The LU solve at each frequency (a0, a1, b0, b1 fixed or stacked per frequency)."""
    dd = d[:, None, None]
    a = a0 + dd * a1
    nx = a.shape[-1]
    m = 1j * omega[:, None, None] * np.eye(nx)[None] - a
    try:
        return np.linalg.solve(m, np.broadcast_to(b0 + dd * b1, (omega.size, *b0.shape[-2:])))
    except np.linalg.LinAlgError:
        raise ValueError(
            "the linear part is singular at one of the harmonic frequencies "
            f"{omega / (2 * math.pi)} Hz (a pole on the imaginary axis?)"
        ) from None


@dataclass(frozen=True, eq=False)
class AffineFamily:
    """A state-space family with every matrix affine in d: M(d) = M_0 + d M_1, M = A, B, C, D.

    Attributes
    ----------
    a, b, c, d : tuple of ndarray
        (M_0, M_1) of each matrix (the system's units: A in 1/s, B state units per input,
        C output units per state, D output units per input; M_1 per unit d).
    modal : AffineModal or None
        The modal form of (A, B) (:func:`affine_modal`), None for the direct solve.
    c_varies, d_varies : bool
        C and D depend on d.
    """

    a: tuple
    b: tuple
    c: tuple
    d: tuple
    modal: AffineModal | None
    c_varies: bool = True
    d_varies: bool = True


def affine_family(m0, slope, rows, cols) -> AffineFamily:
    """The family of the rows ``rows`` and columns ``cols`` of a system affine in d.

    Parameters
    ----------
    m0 : sequence of ndarray
        A, B, C, D at d = 0.
    slope : sequence of ndarray or None
        Their derivatives in d (None: a fixed system).
    rows, cols : list of int
        Outputs and inputs kept.

    Returns
    -------
    AffineFamily
    """
    slope = slope if slope is not None else [np.zeros_like(m) for m in m0]
    cut = [np.ix_(range(m0[0].shape[0]), range(m0[0].shape[0])), (slice(None), cols)]
    cut += [(rows,), np.ix_(rows, cols)]
    a, b, c, d = (
        (np.asarray(m[i], dtype=float), np.asarray(sl[i], dtype=float))
        for m, sl, i in zip(m0, slope, cut, strict=True)
    )
    varies = bool(np.any(c[1])), bool(np.any(d[1]))
    return AffineFamily(a, b, c, d, affine_modal(*a, *b), *varies)


def family_gains(family: AffineFamily, omega, d):
    """C(d) (i omega I - A(d))^-1 B(d) + D(d) at each frequency, shape (n, n_out, n_in).

    Parameters
    ----------
    family : AffineFamily
    omega : ndarray (n,)
        Angular frequencies, rad/s.
    d : ndarray (n,)
        The family's parameter at each frequency.

    Returns
    -------
    ndarray, complex
    """
    x = solve_shifted(family.modal, *family.a, *family.b, omega, d)
    dn = d[None, :, None]
    (c0, c1), (d0, d1) = family.c, family.d
    cx = _lmul(c0, x)
    if family.c_varies:
        cx += dn * _lmul(c1, x)
    cx = np.moveaxis(cx, 0, 1)
    cx += d0
    if family.d_varies:
        cx += d[:, None, None] * d1
    return cx


def stacked_gains(a, b, c, d, omega):
    """C (i omega I - A)^-1 B + D for matrices stacked per frequency, shape (n, n_out, n_in).

    Parameters
    ----------
    a, b, c, d : ndarray
        (n, n_x, n_x), (n, n_x, n_in), (n, n_out, n_x), (n, n_out, n_in).
    omega : ndarray (n,)
        Angular frequencies, rad/s.

    Returns
    -------
    ndarray, complex
    """
    zero = np.zeros(omega.size)
    return c @ _direct(a, np.zeros_like(a), b, np.zeros_like(b), omega, zero) + d
