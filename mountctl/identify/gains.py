"""Exact derivatives of the mount's linear gains (CasADi), for the fit and the tuning.

The gains are those of the mount's one linear model, :func:`mountctl.mount.two_port.two_port`
(eqs. 4-7, with decoupler), evaluated on CasADi symbols with the hysteretic rubber
K (1 + i eta) at omega > 0 and the elastic rubber at the mean: the open gains of the channel
outputs y = (v_c, x_d) and of f_base and p per unit top displacement X and per unit channel
force U = (U_t, U_c), and the linear K* with the channels closed by their small-signal gains
(:func:`~mountctl.mount.two_port.laminar_track_damping` for the laminar and Churchill laws, 0
otherwise; the cage's small-signal stiffness). CasADi differentiates them exactly: first
derivatives in omega and in the numbers :data:`~mountctl.mount.two_port.NUMBER_FIELDS`, and the
mixed second derivative.
"""

from __future__ import annotations

import threading
from functools import lru_cache

import casadi as ca
import numpy as np

from ..mount.laws import cage_small_signal_stiffness
from ..mount.params import HydraulicMount
from ..mount.two_port import (
    NUMBER_FIELDS,
    MountNumbers,
    hysteretic,
    laminar_track_damping,
    two_port,
)

__all__ = ["MountGains", "mount_gains"]

_LOCK = threading.Lock()
_LAMINAR = ("laminar", "churchill")


def _closed_form(w, hyst, p: MountNumbers, laminar):
    """Complex pairs of (g_yw, g_yu, g_zw, g_zu, K_lin) in the order of :meth:`MountGains`,
    evaluated from :func:`~mountctl.mount.two_port.two_port` on CasADi symbols."""
    rubber = hysteretic(hyst)
    plate = p.decoupler_area is not None
    channels = ("f_track", "f_cage") if plate else ("f_track",)
    g = two_port(p, w, rubber=rubber, inputs=("x_top", *channels))
    ct = laminar * laminar_track_damping(p)
    closed = two_port(p, w, rubber=rubber, track_damping=ct, cage=True)
    ys = (g.v_chamber, g.x_plate) if plate else (g.v_chamber,)
    zs = (g.f_base, g.p_chamber)
    flat = [y["x_top"] for y in ys] + [y[u] for y in ys for u in channels]
    flat += [z["x_top"] for z in zs] + [z[u] for z in zs for u in channels]
    return [(c.re, c.im) for c in [*flat, closed.f_base["x_top"]]]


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
        numbers, p, dec = MountNumbers.symbols(decoupler)
        pairs = _closed_form(w, hyst, numbers, 1.0 if laminar else 0.0)
        out = ca.vertcat(*[ca.vertcat(re, im) for re, im in pairs])
        jw = ca.jacobian(out, w)
        jp = ca.jacobian(out, p)
        jwp = ca.jacobian(jw, p)
        ins = [w, hyst, p] + ([dec] if decoupler else [])
        self._fn = ca.Function("mount_gains", ins, [out, jw, jp, jwp])
        self.n_out = int(out.numel())
        self._maps = {}

    def evaluate(self, omega, hyst, numbers: MountNumbers):
        """Gains and derivatives at angular frequencies ``omega`` (rad/s).

        Parameters
        ----------
        omega : ndarray (n,)
            Angular frequencies, rad/s.
        hyst : ndarray (n,)
            1 where the rubber is hysteretic (omega > 0), 0 at the mean.
        numbers : MountNumbers
            The mount's numbers (with the cage's small-signal stiffness, N/m, if any).

        Returns
        -------
        dict
            Complex arrays: ``g_yw`` (n, nc), ``g_yu`` (n, nc, nc), ``g_zw`` (n, 2), ``g_zu``
            (n, 2, nc), ``k_lin`` (n,); each with a ``d_w`` twin (d/d omega, same shape), a
            ``d_p`` twin (d/dp, trailing axis the fields of
            :data:`~mountctl.mount.two_port.NUMBER_FIELDS`) and a ``d_wp`` twin.
        """
        omega = np.asarray(omega, float).ravel()
        n = omega.size
        with _LOCK:
            if n not in self._maps:
                self._maps[n] = self._fn.map(n, "serial")
            f = self._maps[n]
        args = [omega[None, :], np.asarray(hyst, float).ravel()[None, :]]
        args.append(np.repeat(numbers.vector()[:, None], n, axis=1))
        if self.nc == 2:
            args.append(np.repeat(numbers.decoupler_vector()[:, None], n, axis=1))
        out, jw, jp, jwp = (np.asarray(v) for v in f(*args))
        npar = len(NUMBER_FIELDS)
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
    """The cached :class:`MountGains` of ``mount``'s structure and the mount's numbers.

    Checks that the derivatives cover the model the solvers use: the quasi-steady track and
    the flagged cavitation.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.

    Returns
    -------
    gains : MountGains
    numbers : MountNumbers
        The mount's numbers, the argument of :meth:`MountGains.evaluate`.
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
    d = mount.decoupler
    numbers = MountNumbers.of(mount, None if d is None else cage_small_signal_stiffness(d))
    with _LOCK:
        gains = _gains(d is not None, bool(laminar))
    return gains, numbers
