"""Targets' constraint values with their exact gradients in ln p (for IPOPT).

Each function returns (values, jacobian (m, p), lower, upper) for one target at a mount, from
:func:`~mountctl.identify.gradients.stiffness_sensitivity` (the implicit function theorem on the
harmonic balance; the closed form at zero amplitude):

* :class:`~mountctl.design.targets.StiffnessBelow`: ln(|K*| / bound) <= 0, gradient
  Re(dK*/K*).
* :class:`~mountctl.design.targets.LossPeakAt`: the relative slope of the loss angle
  delta = arg K*, s = (d delta / df) / |delta| = 0, exact in f (d delta/df = Im(K*_f / K*)) and
  differentiated exactly in ln p through the mixed second derivative,
  ds/dp = Im(K*_fp / K* - K*_f K*_p / K*^2) / |delta| - s Im(K*_p / K*) / delta; and the
  curvature as the second difference (delta(f + h) - 2 delta(f) + delta(f - h)) / (h^2 delta)
  <= 0 (h = 0.05 Hz) with its exact gradient (an inequality that only keeps the iterate off a
  minimum; it needs no third derivative this way).
* :class:`~mountctl.design.targets.MinPeakLossAngle`: the parabola-refined grid peak
  (as :meth:`~mountctl.design.targets.MinPeakLossAngle.constraints`) minus the bound, >= 0,
  with the exact gradient of the three-point formula at the grid's maximum (of the end sample
  when the parabola's vertex lies beyond the three points).

* :class:`~mountctl.design.targets.TransmittedForceBelow`: ln(|F_1| / bound) <= 0 at each
  speed, gradient Re(dF_1 / F_1), from
  :func:`~mountctl.design.engine_gradients.transmitted_force_sensitivity` (the engine on the
  mount: the mount's closed-form two-port closed by the engine's mass, then the same implicit
  function theorem).

A target without exact gradients here makes :func:`exact_constraints` return ``None`` (the
tuner then takes central differences for it alone).
"""

from __future__ import annotations

import math

import numpy as np

from ..identify.gradients import stiffness_sensitivity
from ..mount.peaks import parabola
from .engine_gradients import transmitted_force_sensitivity
from .targets import (
    _FD_HZ,
    LossPeakAt,
    MinPeakLossAngle,
    StiffnessBelow,
    TransmittedForceBelow,
)

__all__ = ["exact_constraints"]


def _amp(amplitude, n):
    return np.full(n, 0.0 if not amplitude else float(amplitude))


def _stiffness_below(t, mount, names, harmonics, options):
    s = stiffness_sensitivity(mount, [t.freq], _amp(t.amplitude, 1), names, harmonics, options)
    k = s.stiffness[0]
    v = math.log(abs(k) / t.bound)
    jac = (s.d_stiffness[0] / k).real[None, :]
    return np.array([v]), jac, np.array([-np.inf]), np.array([0.0])


def _loss_peak_at(t, mount, names, harmonics, options):
    f = t.freq + _FD_HZ * np.array([-1.0, 0.0, 1.0])
    s = stiffness_sensitivity(
        mount, f, _amp(t.amplitude, 3), names, harmonics, options, frequency=True
    )
    k, kp = s.stiffness, s.d_stiffness
    d = np.angle(k)  # rad
    dp = (kp / k[:, None]).imag  # d delta / d ln p
    k1, kf, kfp = k[1], s.df_stiffness[1], s.dfp_stiffness[1]
    df = (kf / k1).imag
    dfp = (kfp / k1 - kf * kp[1] / k1**2).imag
    slope = df / abs(d[1])
    g_slope = dfp / abs(d[1]) - slope * dp[1] / d[1]
    num = d[2] - 2 * d[1] + d[0]
    curv = num / (_FD_HZ**2 * abs(d[1]))
    g_num = dp[2] - 2 * dp[1] + dp[0]
    g_curv = g_num / (_FD_HZ**2 * abs(d[1])) - curv * dp[1] / d[1]
    return (
        np.array([slope, curv]),
        np.vstack([g_slope, g_curv]),
        np.array([0.0, -np.inf]),
        np.array([0.0, 0.0]),
    )


def _min_peak(t, mount, names, harmonics, options):
    f = np.linspace(t.band[0], t.band[1], t.points)
    s = stiffness_sensitivity(mount, f, _amp(t.amplitude, f.size), names, harmonics, options)
    ang = np.degrees(np.angle(s.stiffness))
    dang = np.degrees((s.d_stiffness / s.stiffness[:, None]).imag)
    _, i, shift, top = parabola(ang)
    y0, y1, y2 = ang[i - 1 : i + 2]
    g0, g1, g2 = dang[i - 1 : i + 2]
    den = y0 - 2 * y1 + y2
    if abs(shift) == 1.0:  # the largest sample at an end of the three: its value
        grad = dang[i + int(shift)]
    elif den < 0:
        a = y0 - y2
        grad = g1 - 0.25 * a / den * (g0 - g2) + 0.125 * a * a / den**2 * (g0 - 2 * g1 + g2)
    else:
        grad = g1
    return np.array([top - t.degrees]), grad[None, :], np.array([0.0]), np.array([np.inf])


def _force_below(t, mount, names, harmonics, options):
    rpm = np.linspace(float(t.rpm_band[0]), float(t.rpm_band[1]), t.points)
    s = transmitted_force_sensitivity(mount, t.engine, rpm, names, harmonics, options)
    v = np.log(s.amplitude / t.bound)
    return v, s.d_log_amplitude, np.full(v.size, -np.inf), np.zeros(v.size)


_EXACT = {
    StiffnessBelow: _stiffness_below,
    LossPeakAt: _loss_peak_at,
    MinPeakLossAngle: _min_peak,
    TransmittedForceBelow: _force_below,
}


def exact_constraints(target, mount, names, harmonics=1, options=None):
    """A target's constraint values, exact gradient in ln p and bounds, or ``None``.

    Parameters
    ----------
    target : object
        A target of :mod:`~mountctl.design.targets`.
    mount : HydraulicMount
        The mount evaluated.
    names : sequence of str
        The design fields (the gradient's columns, in ln p).
    harmonics : int
        Harmonics balanced.
    options : HBOptions, optional
        Harmonic-balance options.

    Returns
    -------
    tuple or None
        ``(values, jacobian (m, p), lower, upper)``; ``None`` for a target without exact
        gradients (a type not listed in the module).
    """
    fn = _EXACT.get(type(target))
    if fn is None:
        return None
    return fn(target, mount, tuple(names), harmonics, options)
