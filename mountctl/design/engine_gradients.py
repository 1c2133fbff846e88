"""Exact derivatives of the force the engine transmits through its mount (eq. 9).

The engine (mass m) sits on the mount, the base fixed, and the shaking force F_e drives it at the
harmonics of the excitation frequency 2 omega_crank
(:func:`~mountctl.engine.on_mount.engine_response`). Its gains follow from the displacement-driven
two-port of the mount (:mod:`~mountctl.identify.gains`, the rubber hysteretic K (1 + i eta) at each
harmonic: the viscous rubber :func:`~mountctl.engine.on_mount.engine_plant` matches there): with
the channel outputs Y = G_yx X + G_yu U and the base force F_base = G_fx X + G_fu U, the engine's

.. math::

    -m \\omega^2 X = F_e - F_{base} \\;\\Rightarrow\\; X = (F_e - G_{fu} U) / D,\\qquad
    D = G_{fx} - m \\omega^2,

so an output A = A_x X + A_u U of the mount sees g_w = A_x / D and g_u = A_u - A_x G_fu / D
(the channel outputs; F_base, where g_u = -m omega^2 G_fu / D; the chamber pressure; and X
itself, A_x = 1, A_u = 0). Their derivatives in the mount's numbers follow by the chain rule
from the closed form's exact ones. The first harmonic F_1 of the transmitted force is then
differentiated by the implicit function theorem on the balance
(:class:`~mountctl.nonlinear.sensitivity.Balance`),

.. math::

    \\dot F_1 = \\dot g_{fw} W_1 + \\dot g_{fu} U_1 + g_{fu} \\dot U_1,

in ln p, as :func:`~mountctl.identify.gradients.stiffness_sensitivity` does for K*.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import harmonics_count, speed_grid
from ..engine.on_mount import engine_mass, engine_plant, shaking_force_harmonics
from ..engine.params import Engine
from ..identify.gains import mount_gains
from ..identify.gradients import _RESID, _TWO_PI, _check_names, _scales, _theta
from ..mount.channels import nonlinear_channels
from ..mount.stiffness import min_pressure
from ..mount.two_port import NUMBER_FIELDS, MountNumbers
from ..nonlinear.harmonic_balance import HBOptions, hb_options, solve_periodic
from ..nonlinear.sensitivity import Balance
from ..warnings import warn_cavitation

__all__ = ["ForceSensitivity", "engine_gains", "transmitted_force_sensitivity"]


@dataclass(frozen=True, eq=False)
class ForceSensitivity:
    """The transmitted force's first harmonic at a set of speeds with its exact derivatives.

    Parameters
    ----------
    names : tuple of str
        The parameters differentiated (in ln p).
    rpm : ndarray (n,)
        Crankshaft speeds, rev/min.
    force : ndarray, complex (n,)
        First harmonic (at 2 omega_crank) of the force transmitted to the base, N.
    d_force : ndarray, complex (n, p)
        dF_1 / d ln p, N.
    """

    names: tuple
    rpm: np.ndarray
    force: np.ndarray
    d_force: np.ndarray

    @property
    def amplitude(self) -> np.ndarray:
        """|F_1|, N (``engine_response(...).transmitted_force``)."""
        return np.abs(self.force)

    @property
    def d_log_amplitude(self) -> np.ndarray:
        """d ln|F_1| / d ln p = Re(dF_1 / F_1), shape (n, p)."""
        return (self.d_force / self.force[:, None]).real


def _close(ax, au, gfu, d, ax_p, au_p, gfu_p, d_p):
    """g_w = A_x / D, g_u = A_u - A_x G_fu / D and their d/dp (trailing axis)."""
    gw = ax / d[:, None]
    gw_p = ax_p / d[:, None, None] - (ax / d[:, None] ** 2)[..., None] * d_p[:, None, :]
    gu = au - gw[..., None] * gfu[:, None, :]
    gu_p = (
        au_p
        - gw_p[:, :, None, :] * gfu[:, None, :, None]
        - gw[:, :, None, None] * gfu_p[:, None, :, :]
    )
    return gw, gu, gw_p, gu_p


def engine_gains(mount, engine, omega):
    """Gains of the engine on the mount (:func:`~mountctl.engine.on_mount.engine_plant`) and
    their exact derivatives in the mount's numbers, from the closed-form two-port.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (quasi-steady track, flagged cavitation).
    engine : Engine or float
        The engine, or its mass on the mount, kg.
    omega : array_like (n,)
        Angular frequencies, rad/s (>= 0).

    Returns
    -------
    dict
        Complex arrays as :meth:`~mountctl.nonlinear.lure.LurePlant.gains`: ``g_yw`` (n, nc),
        ``g_yu`` (n, nc, nc), ``g_zw`` (n, 3), ``g_zu`` (n, 3, nc), the performance outputs
        z_engine (m), f_mount (N), p_chamber (Pa) per unit force, each with a ``_d_p`` twin
        (d/dp, trailing axis :data:`~mountctl.mount.two_port.NUMBER_FIELDS`).

    Examples
    --------
    >>> import numpy as np
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.mount.presets import yim2002_mount
    >>> g = engine_gains(yim2002_mount(), yim2002_engine(), [0.0])
    >>> bool(np.isclose(g["g_zw"][0, 1], 1.0))  # statically the base carries the force
    True
    """
    gains, numbers = mount_gains(mount)
    m = engine_mass(engine)
    w = np.atleast_1d(np.asarray(omega, float)).ravel()
    if np.any(~(w >= 0)):
        raise ValueError(f"omega must be >= 0, got {w[~(w >= 0)][0]!r} rad/s")
    g = gains.evaluate(w, (w > 0).astype(float), numbers)
    n, nc, npar = w.size, gains.nc, len(NUMBER_FIELDS)
    d = g["g_zw"][:, 0] - m * w**2
    d_p = g["g_zw_d_p"][:, 0]
    gfu, gfu_p = g["g_zu"][:, 0], g["g_zu_d_p"][:, 0]
    # the mount's outputs as rows A_x, A_u: channels, then X, F_base, p
    ax = np.concatenate([g["g_yw"], np.ones((n, 1)), g["g_zw"]], axis=1)
    au = np.concatenate([g["g_yu"], np.zeros((n, 1, nc)), g["g_zu"]], axis=1)
    ax_p = np.concatenate([g["g_yw_d_p"], np.zeros((n, 1, npar)), g["g_zw_d_p"]], axis=1)
    au_p = np.concatenate([g["g_yu_d_p"], np.zeros((n, 1, nc, npar)), g["g_zu_d_p"]], axis=1)
    gw, gu, gw_p, gu_p = _close(ax, au, gfu, d, ax_p, au_p, gfu_p, d_p)
    return {
        "g_yw": gw[:, :nc],
        "g_yu": gu[:, :nc],
        "g_zw": gw[:, nc:],
        "g_zu": gu[:, nc:],
        "g_yw_d_p": gw_p[:, :nc],
        "g_yu_d_p": gu_p[:, :nc],
        "g_zw_d_p": gw_p[:, nc:],
        "g_zu_d_p": gu_p[:, nc:],
    }


def transmitted_force_sensitivity(
    mount,
    engine: Engine,
    rpm,
    names,
    harmonics: int = 1,
    options: HBOptions | None = None,
    *,
    force: str = "paper",
) -> ForceSensitivity:
    """F_1 of :func:`~mountctl.engine.on_mount.engine_response` and its exact d / d ln p.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (quasi-steady track, flagged cavitation).
    engine : Engine
        The engine on it (rigid base).
    rpm : array_like (n,)
        Crankshaft speeds, rev/min (> 0).
    names : sequence of str
        Parameters to differentiate in ln p, from :data:`~mountctl.mount.two_port.NUMBER_FIELDS`.
    harmonics : int
        Harmonics of the excitation frequency 2 omega_crank balanced.
    options : HBOptions, optional
        Harmonic-balance options.
    force : {"paper", "exact"}
        The shaking-force model (:func:`~mountctl.engine.on_mount.shaking_force_harmonics`).

    Returns
    -------
    ForceSensitivity

    Examples
    --------
    >>> import numpy as np
    >>> from mountctl.engine.on_mount import engine_response
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m, e = yim2002_mount(), yim2002_engine()
    >>> s = transmitted_force_sensitivity(m, e, [1500.0], ["k_rubber"])
    >>> bool(np.allclose(s.amplitude, engine_response(m, e, [1500.0]).transmitted_force))
    True
    """
    if not isinstance(engine, Engine):
        raise ValueError(f"engine must be an Engine, got {engine!r}")
    names = _check_names(names)
    mount_gains(mount)  # the model checks, before any solve
    h = harmonics_count(harmonics)
    opts = hb_options(options)
    r = speed_grid(rpm)
    fx = 2 * r / 60  # excitation frequency, Hz
    wf = shaking_force_harmonics(engine, r, h, force)  # (n, H + 1)
    channels = nonlinear_channels(mount)
    where = lambda ia, jf: f"{r[jf]:g} rpm (excitation {fx[jf]:g} Hz)"  # noqa: E731
    sol = solve_periodic(engine_plant(mount, engine), fx, wf[None], h, opts, describe=where)
    hot = np.flatnonzero(min_pressure(mount, sol.z[0, :, :, 2]) < mount.vapour_pressure)
    warn_cavitation([f"{r[j]:g} rpm" for j in hot], "transmitted_force_sensitivity")
    symmetric = opts.symmetry and all(c.odd for c in channels) and not np.any(wf[:, 0::2])
    ks = tuple(range(1, h + 1, 2)) if symmetric else tuple(range(h + 1))
    n_s = opts.n_samples(h) // 2 if symmetric else opts.n_samples(h)
    kk = np.array(ks, float)
    w = (_TWO_PI * fx[:, None] * kk[None, :]).ravel()
    g = engine_gains(mount, engine, w)
    n, nk, nc = r.size, len(ks), len(channels)
    idx = [NUMBER_FIELDS.index(x) for x in names]
    sc = _scales(MountNumbers.of(mount).vector(), idx)

    def at(name, *tail):
        return g[name].reshape(n, nk, *tail)

    wk = wf[:, list(ks)]  # (n, nk) the force's phasors at the balanced harmonics
    r_y = at("g_yw", nc) * wk[..., None]
    bal = Balance([c.law for c in channels], ks, n_s, at("g_yu", nc, nc), r_y, sol.y[0][:, ks])
    bad = np.flatnonzero(~(bal.residual <= _RESID))
    if bad.size:
        j = bad[0]
        raise ValueError(
            f"the polished balance at {r[j]:g} rpm has a relative residual {bal.residual[j]:.3g}"
        )
    npar = len(NUMBER_FIELDS)
    dg = at("g_yu_d_p", nc, nc, npar) @ sc
    dr = (at("g_yw_d_p", nc, npar) @ sc) * wk[..., None, None]
    dtheta = [_theta(mount, idx)] + [np.zeros((len(c.law.values), len(idx))) for c in channels[1:]]
    _, du = bal.first(dg, dr, dtheta)
    k1 = ks.index(1)
    u1, du1 = bal.phasor(bal.u), bal.phasor(du)
    w1 = wk[:, k1]
    gfw, gfu = at("g_zw", 3)[:, k1, 1], at("g_zu", 3, nc)[:, k1, 1]
    gfw_p = at("g_zw_d_p", 3, npar)[:, k1, 1] @ sc
    gfu_p = at("g_zu_d_p", 3, nc, npar)[:, k1, 1] @ sc
    f1 = gfw * w1 + np.einsum("pc,pc->p", gfu, u1)
    df = (
        gfw_p * w1[:, None]
        + np.einsum("pcd,pc->pd", gfu_p, u1)
        + np.einsum("pc,pcd->pd", gfu, du1)
    )
    return ForceSensitivity(names, r, f1, df)
