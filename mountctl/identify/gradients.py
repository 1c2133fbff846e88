"""Exact derivatives of a mount's dynamic stiffness with respect to its numbers and the frequency.

K* = F_1 / X_1 of the multi-harmonic balance (the base fixed, the top driven X sin(omega t))
and the first harmonic of the chamber pressure P_1, differentiated by the implicit function
theorem on the balance (:class:`~mountctl.nonlinear.sensitivity.Balance`): with
z_1 = g_zw W_1 + g_zu U_1 the performance outputs at the fundamental,

.. math::

    \\dot z_1 = \\dot g_{zw} W_1 + \\dot g_{zu} U_1 + g_{zu} \\dot U_1,\\qquad
    \\dot K^* = \\dot z_{1, f_{base}} / W_1,

the gains' derivatives exact from their closed form (:mod:`~mountctl.identify.gains`), the
laws' exact from CasADi. Derivatives are taken in ln p (the relative sensitivity) and in the
frequency f (Hz); the mixed second derivative d^2 K* / (df d ln p) follows from the second
differentiation of the balance. Points of zero amplitude take the closed-form linear response
(its small-signal track damping), differentiated directly.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from .._validate import harmonics_count
from ..mount.channels import mount_plant, nonlinear_channels
from ..mount.laws import TrackNumbers
from ..mount.stiffness import min_pressure
from ..mount.two_port import NUMBER_FIELDS, MountNumbers
from ..nonlinear.harmonic_balance import HBOptions, hb_options, solve_periodic
from ..nonlinear.sensitivity import Balance
from ..warnings import warn_cavitation
from .gains import mount_gains

__all__ = ["StiffnessSensitivity", "stiffness_sensitivity"]

_NP = len(NUMBER_FIELDS)  # the mount's numbers differentiated
_TWO_PI = 2 * math.pi
_RESID = 1e-8  # largest relative residual of the polished balance


@dataclass(frozen=True, eq=False)
class StiffnessSensitivity:
    """K* and P_1 at a set of points with their exact derivatives.

    Parameters
    ----------
    names : tuple of str
        The parameters differentiated (in ln p).
    stiffness : ndarray, complex (n,)
        K* = F_1 / X_1, N/m.
    d_stiffness : ndarray, complex (n, p)
        dK* / d ln p, N/m.
    pressure : ndarray, complex (n,)
        First harmonic of the chamber gauge pressure, Pa (0 at the zero-amplitude points).
    d_pressure : ndarray, complex (n, p)
        dP_1 / d ln p, Pa.
    df_stiffness : ndarray, complex (n,) or None
        dK* / df, N/m/Hz (with ``frequency=True``).
    dfp_stiffness : ndarray, complex (n, p) or None
        d^2 K* / (df d ln p), N/m/Hz.
    """

    names: tuple
    stiffness: np.ndarray
    d_stiffness: np.ndarray
    pressure: np.ndarray
    d_pressure: np.ndarray
    df_stiffness: np.ndarray | None = None
    dfp_stiffness: np.ndarray | None = None


def _theta(mount, names_idx):
    """d(the track law's numbers, :class:`~mountctl.mount.laws.TrackNumbers`)/d ln p."""
    return _track_jacobian()(MountNumbers.of(mount).vector()).full() @ _scales(
        MountNumbers.of(mount).vector(), names_idx
    )


@lru_cache(maxsize=1)
def _track_jacobian() -> ca.Function:
    """d TrackNumbers / d MountNumbers (in :data:`NUMBER_FIELDS` order), exact (CasADi)."""
    numbers, p, _ = MountNumbers.symbols(False)
    law = TrackNumbers.of(numbers)
    t = ca.vertcat(*(getattr(law, f.name) for f in dataclasses.fields(law)))
    return ca.Function("track_numbers_jacobian", [p], [ca.jacobian(t, p)])


def _scales(p, names_idx):
    """dP / d ln p: column j is e_i p_i for the i-th named number."""
    s = np.zeros((_NP, len(names_idx)))
    for j, i in enumerate(names_idx):
        s[i, j] = p[i]
    return s


def _check_names(names):
    names = tuple(names)
    for n in names:
        if n not in NUMBER_FIELDS:
            raise ValueError(
                f"exact sensitivities cover {NUMBER_FIELDS}, not {n!r}: use jacobian='fd'"
            )
    return names


def exact_coverage(mount, names) -> str | None:
    """Why the exact sensitivities do not cover ``mount`` and ``names``, or None if they do.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (its model: friction, track flow, cavitation, decoupler).
    names : sequence of str
        The parameters to differentiate.

    Returns
    -------
    str or None
        The reason (the error an exact evaluation would raise), or None.
    """
    try:
        names = _check_names(names)
        mount_gains(mount)
        _theta(mount, [NUMBER_FIELDS.index(n) for n in names])
    except ValueError as exc:
        return str(exc)
    return None


def stiffness_sensitivity(
    mount,
    freq,
    amplitude,
    names,
    harmonics: int = 7,
    options: HBOptions | None = None,
    *,
    frequency: bool = False,
) -> StiffnessSensitivity:
    """K*, P_1 and their exact derivatives at the points (freq, amplitude).

    Parameters
    ----------
    mount : HydraulicMount
        The mount (quasi-steady track, flagged cavitation).
    freq : array_like (n,)
        Frequencies, Hz (> 0).
    amplitude : array_like (n,)
        Zero-to-peak amplitudes, m (0: the linear small-amplitude response).
    names : sequence of str
        Parameters to differentiate in ln p, from :data:`~mountctl.mount.two_port.NUMBER_FIELDS`.
    harmonics : int
        Harmonics balanced.
    options : HBOptions, optional
        Harmonic-balance options (samples, symmetry, tolerance).
    frequency : bool
        Also dK*/df and d^2 K*/(df d ln p).

    Returns
    -------
    StiffnessSensitivity

    Examples
    --------
    >>> import numpy as np
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()
    >>> s = stiffness_sensitivity(m, [10.0, 10.0], [0.0, 1e-3], ["k_rubber"], harmonics=3)
    >>> km = m.k_rubber * (1 + 1j * m.eta_rubber)  # K* = K_m (1 + i eta_m) + F_b / X
    >>> bool(np.allclose(s.d_stiffness[:, 0], km))  # dK*/d ln K_m, linear and at 1 mm
    True
    """
    names = _check_names(names)
    gains, numbers = mount_gains(mount)
    h = harmonics_count(harmonics)
    opts = hb_options(options)
    f = np.atleast_1d(np.asarray(freq, float)).ravel()
    a = np.atleast_1d(np.asarray(amplitude, float)).ravel()
    if f.shape != a.shape:
        raise ValueError(f"freq has {f.size} entries, amplitude {a.size}")
    if np.any(~(f > 0)):
        raise ValueError(f"freq must be positive, got {f[~(f > 0)][0]!r} Hz")
    idx = [NUMBER_FIELDS.index(n) for n in names]
    pv = numbers.vector()
    sc = _scales(pv, idx)
    n, npar = f.size, len(names)
    k = np.zeros(n, complex)
    dk = np.zeros((n, npar), complex)
    pr = np.zeros(n, complex)
    dpr = np.zeros((n, npar), complex)
    dfk = np.zeros(n, complex) if frequency else None
    dfpk = np.zeros((n, npar), complex) if frequency else None
    lin = a == 0
    if lin.any():
        g = gains.evaluate(_TWO_PI * f[lin], np.ones(lin.sum()), numbers)
        k[lin] = g["k_lin"]
        dk[lin] = g["k_lin_d_p"] @ sc
        if frequency:
            dfk[lin] = _TWO_PI * g["k_lin_d_w"]
            dfpk[lin] = _TWO_PI * g["k_lin_d_wp"] @ sc
    nl = ~lin
    if nl.any():
        out = _nonlinear(mount, gains, numbers, f[nl], a[nl], idx, sc, h, opts, frequency)
        k[nl], dk[nl], pr[nl], dpr[nl] = out[:4]
        if frequency:
            dfk[nl], dfpk[nl] = out[4:]
    return StiffnessSensitivity(names, k, dk, pr, dpr, dfk, dfpk)


def _nonlinear(mount, gains, numbers, f, a, idx, sc, h, opts, frequency):
    """The balance at the points (f, a), its polish and sensitivities (see the module)."""
    plant = mount_plant(mount)
    channels = nonlinear_channels(mount)
    fu, fi = np.unique(f, return_inverse=True)
    au, ai = np.unique(a, return_inverse=True)
    forcing = np.zeros((au.size, fu.size, 2), complex)
    forcing[..., 1] = -1j * au[:, None]
    sol = solve_periodic(plant, fu, forcing, h, opts, labels=au)
    pmin = min_pressure(mount, sol.z[..., 1])[ai, fi]
    hot = np.flatnonzero(pmin < mount.vapour_pressure)
    warn_cavitation([f"X = {1e3 * a[j]:g} mm, {f[j]:g} Hz" for j in hot], "stiffness_sensitivity")
    symmetric = opts.symmetry and all(c.odd for c in channels)
    ks = tuple(range(1, h + 1, 2)) if symmetric else tuple(range(h + 1))
    n_s = opts.n_samples(h)
    n_s = n_s // 2 if symmetric else n_s
    kk = np.array(ks, float)
    w = _TWO_PI * fu[:, None] * kk[None, :]  # (n_fu, nk)
    g = gains.evaluate(w.ravel(), (w.ravel() > 0).astype(float), numbers)
    nfu, nk, nc = fu.size, len(ks), gains.nc

    def per_point(name, shape_tail):
        arr = g[name].reshape(nfu, nk, *shape_tail)
        return arr[fi]

    w1 = -1j * a  # the drive's phasor
    k1 = ks.index(1)
    g_yu = per_point("g_yu", (nc, nc))
    r = np.zeros((f.size, nk, nc), complex)
    r[:, k1] = per_point("g_yw", (nc,))[:, k1] * w1[:, None]
    y0 = sol.y[ai, fi][:, list(ks), :]
    bal = Balance([c.law for c in channels], ks, n_s, g_yu, r, y0)
    bad = np.flatnonzero(~(bal.residual <= _RESID))
    if bad.size:
        j = bad[0]
        raise ValueError(
            f"the polished balance at {f[j]:g} Hz, amplitude {a[j]:g} m has a relative "
            f"residual {bal.residual[j]:.3g}"
        )
    th_track = _theta(mount, idx)
    dtheta = [th_track] + [np.zeros((3, len(idx)))] * (nc - 1)
    dg = per_point("g_yu_d_p", (nc, nc, _NP)) @ sc
    dr = np.zeros((f.size, nk, nc, len(idx)), complex)
    dr[:, k1] = (per_point("g_yw_d_p", (nc, _NP))[:, k1] @ sc) * w1[:, None, None]
    dy, du = bal.first(dg, dr, dtheta)
    u1 = bal.phasor(bal.u)  # (P, nc)
    du1 = bal.phasor(du)  # (P, nc, p)
    gzw = per_point("g_zw", (2,))[:, k1]
    gzu = per_point("g_zu", (2, nc))[:, k1]
    gzw_p = per_point("g_zw_d_p", (2, _NP))[:, k1] @ sc
    gzu_p = per_point("g_zu_d_p", (2, nc, _NP))[:, k1] @ sc
    z1 = gzw * w1[:, None] + np.einsum("pzc,pc->pz", gzu, u1)
    dz = (
        gzw_p * w1[:, None, None]
        + np.einsum("pzcd,pc->pzd", gzu_p, u1)
        + np.einsum("pzc,pcd->pzd", gzu, du1)
    )
    out = [z1[:, 0] / w1, dz[:, 0] / w1[:, None], z1[:, 1], dz[:, 1]]
    if not frequency:
        return out
    dgf = _TWO_PI * kk[None, :, None, None, None] * per_point("g_yu_d_w", (nc, nc))[..., None]
    drf = np.zeros((f.size, nk, nc, 1), complex)
    drf[:, k1, :, 0] = _TWO_PI * per_point("g_yw_d_w", (nc,))[:, k1] * w1[:, None]
    zero_th = [np.zeros((len(c.law.values), 1)) for c in channels]
    dyf, duf = bal.first(dgf, drf, zero_th)
    ddg = _TWO_PI * kk[None, :, None, None, None] * (per_point("g_yu_d_wp", (nc, nc, _NP)) @ sc)
    ddr = np.zeros((f.size, nk, nc, len(idx)), complex)
    ddr[:, k1] = _TWO_PI * (per_point("g_yw_d_wp", (nc, _NP))[:, k1] @ sc) * w1[:, None, None]
    _, ddu = bal.mixed((dyf, duf, dgf), (dy, du, dg), ddg, ddr, dtheta)
    duf1 = bal.phasor(duf)[..., 0]  # (P, nc)
    ddu1 = bal.phasor(ddu)  # (P, nc, p)
    gzw_w = _TWO_PI * per_point("g_zw_d_w", (2,))[:, k1]
    gzu_w = _TWO_PI * per_point("g_zu_d_w", (2, nc))[:, k1]
    gzw_wp = _TWO_PI * per_point("g_zw_d_wp", (2, _NP))[:, k1] @ sc
    gzu_wp = _TWO_PI * per_point("g_zu_d_wp", (2, nc, _NP))[:, k1] @ sc
    dzf = (
        gzw_w * w1[:, None]
        + np.einsum("pzc,pc->pz", gzu_w, u1)
        + np.einsum("pzc,pc->pz", gzu, duf1)
    )
    ddz = (
        gzw_wp * w1[:, None, None]
        + np.einsum("pzcd,pc->pzd", gzu_wp, u1)
        + np.einsum("pzc,pcd->pzd", gzu_w, du1)
        + np.einsum("pzcd,pc->pzd", gzu_p, duf1)
        + np.einsum("pzc,pcd->pzd", gzu, ddu1)
    )
    return [*out, dzf[:, 0] / w1, ddz[:, 0] / w1[:, None]]
