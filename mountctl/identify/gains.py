"""The mount's linear part in closed form, with its exact derivatives (CasADi).

With the base fixed, the top driven at the phasor X, the open channels' forces U_t (track,
chamber coordinates) and U_c (decoupler cage) and the hysteretic rubber
K_m^* = K_m (1 + i eta_m), K_b^* = K_b (1 + i eta_b) (elastic at the mean, omega = 0), the
chamber motion X_c and the plate motion X_d solve (the block of
:func:`~mountctl.mount.blocks.hydraulic_mount`, eqs. 4-6 in chamber coordinates)

.. math::

    (K_b^* - \\omega^2 M_e) X_c + \\lambda K_b^* X_d = K_b^* X - U_t, \\qquad
    \\lambda K_b^* X_c + (\\lambda^2 K_b^* + Z_d) X_d = \\lambda K_b^* X - U_c

with M_e = rho L_t A_c^2 / A_t, lambda = A_d / A_c and Z_d = k_d - omega^2 m_d + i omega c_d
(no decoupler: the first equation with X_d = 0). The channel outputs are v_c = i omega X_c and
x_d = X_d; the bulge force F_b = K_b^* (X - X_c - lambda X_d) gives f_base = K_m^* X + F_b and
p = -F_b / A_c. Closing the channels with their small-signal gains (the laminar track damping
c_t = 32 rho nu L_t A_c^2 / (D_h^2 A_t) for the laminar and Churchill laws, 0 otherwise; the
cage's small-signal stiffness) gives the linear K* of
:func:`~mountctl.mount.linear.linear_two_port_omega`.

These expressions are written once in CasADi (complex numbers as real pairs) as functions of
omega and the mount's numbers :data:`PARAMS`; CasADi differentiates them exactly (first
derivatives in omega and in the numbers, and the mixed second derivative).
"""

from __future__ import annotations

import threading
from functools import lru_cache

import casadi as ca
import numpy as np

from ..mount.laws import cage_small_signal_stiffness, track_damping
from ..mount.params import HydraulicMount

__all__ = ["PARAMS", "MountGains", "mount_gains", "param_vector"]

PARAMS = (
    "k_rubber",
    "eta_rubber",
    "k_bulge",
    "eta_bulge",
    "chamber_area",
    "track_area",
    "track_length",
    "track_diameter",
    "minor_loss",
    "density",
    "viscosity",
    "friction",
)
"""The mount's numbers the closed form and the track law depend on, in vector order."""

_LOCK = threading.Lock()
_LAMINAR = ("laminar", "churchill")


def param_vector(mount: HydraulicMount) -> np.ndarray:
    """The numbers :data:`PARAMS` of ``mount`` (SI units; a friction model name gives 0).

    Parameters
    ----------
    mount : HydraulicMount
        The mount.

    Returns
    -------
    ndarray (12,)
    """
    out = []
    for name in PARAMS:
        v = getattr(mount, name)
        out.append(0.0 if isinstance(v, str) else float(v))
    return np.array(out)


def _cmul(a, b):
    return (a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0])


def _cdiv(a, b):
    den = b[0] * b[0] + b[1] * b[1]
    return ((a[0] * b[0] + a[1] * b[1]) / den, (a[1] * b[0] - a[0] * b[1]) / den)


def _cadd(*terms):
    return (sum(t[0] for t in terms), sum(t[1] for t in terms))


def _cscale(s, a):
    return (s * a[0], s * a[1])


def _closed_form(w, hyst, p, dec, laminar):
    """Complex pairs of (g_yw, g_yu, g_zw, g_zu, K_lin) in the order of :meth:`MountGains`."""
    km, etam, kb, etab, ac, at, lt, dh, _, rho, nu, _ = (p[i] for i in range(len(PARAMS)))
    kms = (km, km * etam * hyst)
    kbs = (kb, kb * etab * hyst)
    me = rho * lt * ac * ac / at
    iw = (0 * w, w)
    a11 = _cadd(kbs, (-w * w * me, 0 * w))
    ct = laminar * 32.0 * rho * nu * lt * ac * ac / (dh * dh * at)
    if dec is None:
        inv = _cdiv((1.0 + 0 * w, 0 * w), a11)
        xc_x = _cmul(inv, kbs)  # X_c per X
        xc_u = [_cscale(-1.0, inv)]  # X_c per U_t
        xd_x, xd_u = None, None
        gains_c = [ct]
    else:
        ad, md, kd, cd, kcs = (dec[i] for i in range(5))
        lam = ad / ac
        zd = (kd - w * w * md, w * cd)
        a12 = _cscale(lam, kbs)
        a22 = _cadd(_cscale(lam * lam, kbs), zd)
        det = _cadd(_cmul(a11, a22), _cscale(-1.0, _cmul(a12, a12)))
        i11, i12, i22 = _cdiv(a22, det), _cscale(-1.0, _cdiv(a12, det)), _cdiv(a11, det)
        bx = (kbs, _cscale(lam, kbs))
        xc_x = _cadd(_cmul(i11, bx[0]), _cmul(i12, bx[1]))
        xd_x = _cadd(_cmul(i12, bx[0]), _cmul(i22, bx[1]))
        xc_u = [_cscale(-1.0, i11), _cscale(-1.0, i12)]
        xd_u = [_cscale(-1.0, i12), _cscale(-1.0, i22)]
        gains_c = [ct, kcs]
    nc = len(gains_c)
    # channel outputs y = (v_c, x_d)
    g_yw = [_cmul(iw, xc_x)] + ([xd_x] if nc == 2 else [])
    g_yu = [[_cmul(iw, xc_u[c]) for c in range(nc)]]
    if nc == 2:
        g_yu.append([xd_u[c] for c in range(nc)])
    # bulge force per X and per U
    lam = 0.0 if dec is None else dec[0] / ac
    fb_x = _cmul(kbs, _cadd((1.0 + 0 * w, 0 * w), _cscale(-1.0, xc_x)))
    if nc == 2:
        fb_x = _cadd(fb_x, _cscale(-lam, _cmul(kbs, xd_x)))
    fb_u = []
    for c in range(nc):
        t = _cscale(-1.0, xc_u[c])
        if nc == 2:
            t = _cadd(t, _cscale(-lam, xd_u[c]))
        fb_u.append(_cmul(kbs, t))
    g_zw = [_cadd(kms, fb_x), _cscale(-1.0 / ac, fb_x)]
    g_zu = [fb_u, [_cscale(-1.0 / ac, t) for t in fb_u]]
    # linear closure u = C y: Y = (I - G_yu C)^-1 G_yw X
    if nc == 1:
        den = _cadd((1.0 + 0 * w, 0 * w), _cscale(-gains_c[0], g_yu[0][0]))
        ylin = [_cdiv(g_yw[0], den)]
    else:
        m11 = _cadd((1.0 + 0 * w, 0 * w), _cscale(-gains_c[0], g_yu[0][0]))
        m12 = _cscale(-gains_c[1], g_yu[0][1])
        m21 = _cscale(-gains_c[0], g_yu[1][0])
        m22 = _cadd((1.0 + 0 * w, 0 * w), _cscale(-gains_c[1], g_yu[1][1]))
        det = _cadd(_cmul(m11, m22), _cscale(-1.0, _cmul(m12, m21)))
        ylin = [
            _cdiv(_cadd(_cmul(m22, g_yw[0]), _cscale(-1.0, _cmul(m12, g_yw[1]))), det),
            _cdiv(_cadd(_cmul(m11, g_yw[1]), _cscale(-1.0, _cmul(m21, g_yw[0]))), det),
        ]
    klin = _cadd(g_zw[0], *[_cscale(gains_c[c], _cmul(g_zu[0][c], ylin[c])) for c in range(nc)])
    flat = [*g_yw, *[g for row in g_yu for g in row], *g_zw, *[g for row in g_zu for g in row]]
    return [*flat, klin]


class MountGains:
    """The closed-form gains of one mount structure (with or without a decoupler, laminar
    small-signal track damping or none) and their exact derivatives.

    Call :meth:`evaluate`; built by :func:`mount_gains` and cached.

    Parameters
    ----------
    decoupler : bool
        Whether the mount has a decoupler (two channels).
    laminar : bool
        Whether the track law has a laminar small-signal damping (laminar, Churchill).
    """

    def __init__(self, decoupler: bool, laminar: bool):
        self.nc = 2 if decoupler else 1
        w, hyst = ca.SX.sym("w"), ca.SX.sym("h")
        p = ca.SX.sym("p", len(PARAMS))
        dec = ca.SX.sym("d", 5) if decoupler else None
        pairs = _closed_form(w, hyst, p, dec, 1.0 if laminar else 0.0)
        out = ca.vertcat(*[ca.vertcat(re, im) for re, im in pairs])
        jw = ca.jacobian(out, w)
        jp = ca.jacobian(out, p)
        jwp = ca.jacobian(jw, p)
        ins = [w, hyst, p] + ([dec] if decoupler else [])
        self._fn = ca.Function("mount_gains", ins, [out, jw, jp, jwp])
        self.n_out = int(out.numel())
        self._maps = {}

    def evaluate(self, omega, hyst, p, dec=None):
        """Gains and derivatives at angular frequencies ``omega`` (rad/s).

        Parameters
        ----------
        omega : ndarray (n,)
            Angular frequencies, rad/s.
        hyst : ndarray (n,)
            1 where the rubber is hysteretic (omega > 0), 0 at the mean.
        p : ndarray (12,)
            :func:`param_vector`.
        dec : ndarray (5,), optional
            Decoupler (A_d m^2, m_d kg, k_d N/m, c_d N s/m, cage small-signal stiffness N/m).

        Returns
        -------
        dict
            Complex arrays: ``g_yw`` (n, nc), ``g_yu`` (n, nc, nc), ``g_zw`` (n, 2), ``g_zu``
            (n, 2, nc), ``k_lin`` (n,); each with a ``d_w`` twin (d/d omega, same shape), a
            ``d_p`` twin (d/dp, trailing axis 12) and a ``d_wp`` twin.
        """
        omega = np.asarray(omega, float).ravel()
        n = omega.size
        with _LOCK:
            if n not in self._maps:
                self._maps[n] = self._fn.map(n, "serial")
            f = self._maps[n]
        args = [omega[None, :], np.asarray(hyst, float).ravel()[None, :]]
        args.append(np.repeat(np.asarray(p, float)[:, None], n, axis=1))
        if self.nc == 2:
            args.append(np.repeat(np.asarray(dec, float)[:, None], n, axis=1))
        out, jw, jp, jwp = (np.asarray(v) for v in f(*args))
        npar = len(PARAMS)
        val = _complex(out.T)  # (n, n_out / 2)
        d_w = _complex(jw.T)
        d_p = _complex(jp.reshape(self.n_out, n, npar).transpose(1, 0, 2))
        d_wp = _complex(jwp.reshape(self.n_out, n, npar).transpose(1, 0, 2))
        return self._split(val, d_w, d_p, d_wp)

    def _split(self, val, d_w, d_p, d_wp):
        nc = self.nc
        sizes = {"g_yw": (nc,), "g_yu": (nc, nc), "g_zw": (2,), "g_zu": (2, nc), "k_lin": ()}
        res, start = {}, 0
        for name, shape in sizes.items():
            size = int(np.prod(shape)) if shape else 1
            for suffix, arr in (("", val), ("_d_w", d_w), ("_d_p", d_p), ("_d_wp", d_wp)):
                part = arr[:, start : start + size]
                tail = part.shape[2:]
                res[name + suffix] = part.reshape(part.shape[0], *shape, *tail)
            start += size
        return res


def _complex(a):
    """Interleaved (re, im) pairs along axis 1 -> complex."""
    return a[:, 0::2] + 1j * a[:, 1::2]


@lru_cache(maxsize=8)
def _gains(decoupler: bool, laminar: bool) -> MountGains:
    return MountGains(decoupler, laminar)


def mount_gains(mount: HydraulicMount):
    """The cached :class:`MountGains` of ``mount``'s structure and its decoupler vector.

    Checks that the closed form is the model the solvers use: the quasi-steady track, the
    flagged cavitation, and the small-signal track damping of
    :func:`~mountctl.mount.laws.track_damping`.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.

    Returns
    -------
    gains : MountGains
    dec : ndarray (5,) or None
        The decoupler numbers of :meth:`MountGains.evaluate`.
    """
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"exact sensitivities need a HydraulicMount, got {mount!r}")
    for field, plain in (("track_flow", "quasi_steady"), ("cavitation", "flag")):
        if getattr(mount, field, plain) != plain:
            raise ValueError(
                f"exact sensitivities cover {field}={plain!r}, the mount has "
                f"{field}={getattr(mount, field)!r}: use jacobian='fd'"
            )
    laminar = mount.friction in _LAMINAR
    p = param_vector(mount)
    ct = 32.0 * p[9] * p[10] * p[6] * p[4] ** 2 / (p[7] ** 2 * p[5]) if laminar else 0.0
    if not np.isclose(ct, track_damping(mount), rtol=1e-12, atol=0.0):
        raise ValueError(
            f"the small-signal track damping {track_damping(mount)!r} N s/m is not the closed "
            f"form's {ct!r}: use jacobian='fd'"
        )
    dec = None
    d = mount.decoupler
    if d is not None:
        dec = np.array([d.area, d.mass, d.stiffness, d.damping, cage_small_signal_stiffness(d)])
    with _LOCK:
        gains = _gains(d is not None, bool(laminar))
    return gains, dec
