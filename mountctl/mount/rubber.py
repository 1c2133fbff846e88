"""Rubber damping: the hysteretic complex stiffness and its causal time-domain models.

The main rubber's complex stiffness K* = K (1 + i eta) (paper eqs. 1-3) is the *hysteretic*
model: exact in the frequency domain, but not causal. By Kramers-Kronig a causal material whose
loss factor is the same at every frequency is the constant-loss model

.. math::

    K^*(\\omega) = \\frac{K}{\\cos(\\pi a / 2)}
        \\left(\\frac{i\\omega}{\\omega_{ref}}\\right)^a,\\qquad a = \\frac{2}{\\pi}\\arctan\\eta,

equal to K (1 + i eta) at the reference frequency f_ref (10 Hz unless given) and whose
|K*| rises by 10^a - 1 per decade (12.4 % at eta = 0.077): at eta = 0.077 it is 11 % below
K (1 + i eta) at 1 Hz and 16 % above it at 200 Hz. No finite state-space model is exactly
either, so every comparison says which model it uses (``rubber=``):

``"hysteretic"``
    K (1 + i eta), frequency domain only (non-causal): the default of
    :func:`~mountctl.mount.stiffness.dynamic_stiffness`,
    :func:`~mountctl.mount.linear.transmissibility` and the linear two-port.
``"prony"`` (the causal default, :data:`DEFAULT_RUBBER`)
    a generalized Maxwell ladder k_0 + sum_i k_i i omega tau_i / (1 + i omega tau_i) with four
    branches (four states per rubber element), fitted to the constant-loss model: equal to
    K (1 + i eta) at f_ref, its loss angle within 0.3 deg of atan(eta) and its |K*| within 1 %
    of the constant-loss model over 0.1-20 f_ref (1-200 Hz at f_ref = 10 Hz; 0.12 deg and
    0.4 % at eta = 0.077; the bound holds for eta up to about 0.15). Its static stiffness k_0
    is *below* K: 0.82 K at eta = 0.077 (323 N/mm for the paper's 393 N/mm main rubber).
``"viscous"``
    K + i omega c with c = K eta / omega_ref: a one-frequency match, exact at f_ref only; its
    loss factor grows in proportion to frequency (0.77 at 100 Hz for eta = 0.077) and its
    static stiffness is K.
``"elastic"``
    K only, no rubber loss (the paper's eqs. 10-11).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import least_squares

from .._validate import loss_factor, positive

__all__ = [
    "DEFAULT_RUBBER",
    "FREQUENCY_RUBBER_MODELS",
    "RUBBER_MODELS",
    "CausalRubber",
    "causal_rubber",
    "check_rubber",
    "constant_loss_stiffness",
    "hysteretic_stiffness",
    "rubber_at_temperature",
    "rubber_stiffness",
    "storage_rise_per_decade",
    "wlf_shift",
]

RUBBER_MODELS = ("prony", "viscous", "elastic")
"""Causal rubber models (time domain: blocks and transfer functions)."""
DEFAULT_RUBBER = "prony"
"""The one causal default of the blocks, :func:`~mountctl.mount.transfer.stiffness_tf` and
:func:`~mountctl.mount.transfer.transmissibility_tf`."""
FREQUENCY_RUBBER_MODELS = ("hysteretic", *RUBBER_MODELS)
"""Rubber models of the frequency-domain functions (``"hysteretic"`` is their default)."""

PRONY_BAND = (0.1, 20.0)
"""Band of the ladder's fit, in multiples of the reference frequency (1-200 Hz at 10 Hz)."""
PRONY_BRANCHES = 4
_FIT_MARGIN = 1.3  # the fit extends this factor beyond the band on each side
_FIT_POINTS = 80


def check_rubber(model, *, hysteretic: bool = False) -> str:
    """Validate a rubber model name.

    Parameters
    ----------
    model : str
        The name.
    hysteretic : bool
        Whether the non-causal ``"hysteretic"`` model is allowed (frequency domain only).

    Returns
    -------
    str
        The name.
    """
    allowed = FREQUENCY_RUBBER_MODELS if hysteretic else RUBBER_MODELS
    if model not in allowed:
        hint = (
            "; 'hysteretic' K (1 + i eta) is not causal: it exists in the frequency domain only"
            if model == "hysteretic"
            else ""
        )
        raise ValueError(f"rubber model must be one of {allowed}, got {model!r}{hint}")
    return model


def hysteretic_stiffness(k: float, eta: float, omega):
    """Exact hysteretic complex stiffness K (1 + i eta sign(omega)), N/m (eqs. 1-3).

    At omega = 0 the limit from positive frequencies, K (1 + i eta), is returned.

    Parameters
    ----------
    k : float
        Storage stiffness K, N/m.
    eta : float
        Loss factor eta, dimensionless.
    omega : array_like
        Angular frequencies, rad/s.

    Returns
    -------
    ndarray, complex
        N/m.

    Examples
    --------
    >>> complex(hysteretic_stiffness(1000.0, 0.1, 5.0))
    (1000+100j)
    """
    omega = np.asarray(omega, dtype=float)
    return k * (1.0 + 1j * eta * np.where(omega < 0, -1.0, 1.0))


def constant_loss_stiffness(k: float, eta: float, omega, reference_frequency: float = 10.0):
    """The causal constant-loss model K (i omega / omega_ref)^a / cos(pi a / 2), N/m.

    .. math::

        K^* = \\frac{K}{\\cos(\\pi a/2)} (i\\omega/\\omega_{ref})^a,\\quad
        a = \\frac{2}{\\pi}\\arctan\\eta

    Parameters
    ----------
    k : float
        Storage stiffness at the reference frequency, N/m.
    eta : float
        Loss factor (the same at every frequency), dimensionless.
    omega : array_like
        Angular frequencies, rad/s (>= 0).
    reference_frequency : float
        Hz, where the model equals K (1 + i eta).

    Returns
    -------
    ndarray, complex
        N/m.

    Examples
    --------
    >>> import math
    >>> k = complex(constant_loss_stiffness(1000.0, 0.1, 2 * math.pi * 10.0))
    >>> round(k.real, 9), round(k.imag, 9)
    (1000.0, 100.0)
    """
    a = 2.0 / math.pi * math.atan(eta)
    w_ref = 2 * math.pi * positive("reference_frequency", reference_frequency)
    w = np.asarray(omega, dtype=float)
    return k / math.cos(math.pi * a / 2) * (1j * w / w_ref) ** a


def storage_rise_per_decade(eta: float) -> float:
    """Rise of storage stiffness per decade forced by a constant loss factor (Kramers-Kronig).

    ``10**a - 1`` with ``a = (2/pi) atan(eta)``; 0.124 at eta = 0.08.

    Parameters
    ----------
    eta : float
        Loss factor, dimensionless.

    Returns
    -------
    float
        Relative rise per decade of frequency, dimensionless.
    """
    return 10.0 ** (2.0 / math.pi * math.atan(eta)) - 1.0


@dataclass(frozen=True)
class CausalRubber:
    """A causal rubber element: force k0 x + c v + sum_i k_i (x - y_i), tau_i dy_i/dt = x - y_i.

    Attributes
    ----------
    k0 : float
        Equilibrium (spring) stiffness, N/m.
    c : float
        Viscous coefficient, N s/m.
    k_branch, tau_branch : tuple of float
        Maxwell branch stiffnesses (N/m) and relaxation times (s).
    """

    k0: float
    c: float
    k_branch: tuple[float, ...] = ()
    tau_branch: tuple[float, ...] = ()

    @property
    def static_stiffness(self) -> float:
        """Stiffness at 0 Hz, N/m (k0: the Maxwell branches relax)."""
        return self.k0

    @property
    def n_states(self) -> int:
        """Number of internal states (one per Maxwell branch)."""
        return len(self.k_branch)

    def complex_stiffness(self, omega):
        """Complex stiffness at angular frequency ``omega`` (rad/s), N/m."""
        s = 1j * np.asarray(omega, dtype=float)
        out = self.k0 + s * self.c
        for k, tau in zip(self.k_branch, self.tau_branch, strict=True):
            out = out + k * s * tau / (1.0 + s * tau)
        return out


def _ladder(w, tau):
    return np.column_stack(
        [np.ones_like(w, dtype=complex)] + [1j * w * t / (1 + 1j * w * t) for t in tau]
    )


@lru_cache(maxsize=64)
def _prony_shape(
    eta: float, static: float | None = None, low: float = PRONY_BAND[0]
) -> tuple[float, tuple[float, ...], tuple[float, ...]]:
    """Four-branch ladder for K = 1 at omega_ref = 1 (normalized; scaled by the caller).

    The relaxation times are optimized (Levenberg-Marquardt on log tau); for each set the
    stiffnesses solve a weighted least-squares fit to the constant-loss model with the exact
    match K (1 + i eta) at omega_ref as an equality constraint (and, when ``static`` is given,
    k_0 = static as a third). The residual is the complex log of the ratio, scaled by the
    targets (1 % in |K*|, 0.3 deg in the loss angle). ``low`` is the band's lower end in
    multiples of omega_ref.
    """
    a = 2.0 / math.pi * math.atan(eta)
    lo, hi = low, PRONY_BAND[1]
    w = np.logspace(math.log10(lo / _FIT_MARGIN), math.log10(hi * _FIT_MARGIN), _FIT_POINTS)
    target = (1j * w) ** a / math.cos(math.pi * a / 2)

    def coefficients(log_tau):
        tau = np.exp(log_tau)
        basis = _ladder(w, tau)
        wt = 1 / np.abs(target)
        lhs = np.vstack([(basis.real.T * wt).T, (basis.imag.T * wt * 3 / eta).T])
        rhs = np.concatenate([target.real * wt, target.imag * wt * 3 / eta])
        at_ref = _ladder(np.ones(1), tau)[0]
        con = [at_ref.real, at_ref.imag]
        val = [1.0, eta]
        if static is not None:
            con.append(np.eye(at_ref.size)[0])
            val.append(static)
        con = np.vstack(con)
        n, nk = lhs.shape[1], con.shape[0]
        kkt = np.block([[lhs.T @ lhs, con.T], [con, np.zeros((nk, nk))]])
        sol = np.linalg.solve(kkt, np.concatenate([lhs.T @ rhs, val]))
        return sol[:n], tau, basis

    def residual(log_tau):
        coef, _, basis = coefficients(log_tau)
        r = np.log(basis @ coef / target)
        return np.concatenate([r.real / 0.01, r.imag / math.radians(0.3)])

    x0 = -np.log(np.logspace(math.log10(lo) - 0.2, math.log10(hi) + 0.2, PRONY_BRANCHES))

    fit = least_squares(residual, x0, method="lm")
    coef, tau, _ = coefficients(fit.x)
    if np.any(coef <= 0):
        given = "" if static is None else f" and static stiffness {static:g} K"
        raise ValueError(f"the constant-loss ladder has no passive fit at eta = {eta:g}{given}")
    order = np.argsort(tau)[::-1]
    return (
        float(coef[0]),
        tuple(float(x) for x in coef[1:][order]),
        tuple(float(x) for x in tau[order]),
    )


def causal_rubber(
    k: float,
    eta: float,
    model: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    *,
    static_stiffness: float | None = None,
) -> CausalRubber:
    """Causal time-domain model of the rubber K (1 + i eta).

    Parameters
    ----------
    k : float
        Storage stiffness K at the reference frequency, N/m.
    eta : float
        Loss factor, in [0, 1).
    model : {"prony", "viscous", "elastic"}
        See the module docstring; ``"prony"`` (the default) is the four-branch constant-loss
        ladder, whose static stiffness is below K (0.82 K at eta = 0.077); ``"viscous"`` is a
        one-frequency match.
    reference_frequency : float
        Hz, where the model equals K (1 + i eta) (``"prony"`` and ``"viscous"``).
    static_stiffness : float, optional
        N/m, the ``"prony"`` ladder's stiffness at 0 Hz k_0 (e.g. from a static sag test),
        below K: the ladder still equals K (1 + i eta) at f_ref and is fitted to the
        constant-loss model with that k_0, over 0.1-20 f_ref or, where no passive ladder has
        that k_0, from 0.2, 0.5 or 1 f_ref up (a k_0 above the constant-loss model's own,
        0.82 K at eta = 0.077, means less loss at low frequency: Kramers-Kronig ties the
        storage rise to the loss). Default: the constant-loss fit's own k_0.

    Returns
    -------
    CausalRubber

    Examples
    --------
    >>> import math
    >>> el = causal_rubber(393e3, 0.077)  # the paper's main rubber, N/m
    >>> el.n_states, round(el.static_stiffness / 1e3)  # 4 branches; N/mm at 0 Hz
    (4, 323)
    >>> k10 = complex(el.complex_stiffness(2 * math.pi * 10.0))  # K (1 + i eta) at 10 Hz
    >>> round(k10.real / 1e3, 6), round(k10.imag / k10.real, 6)
    (393.0, 0.077)
    >>> sag = causal_rubber(393e3, 0.077, static_stiffness=360e3)  # N/m, from a sag test
    >>> k10 = complex(sag.complex_stiffness(2 * math.pi * 10.0))
    >>> round(sag.static_stiffness / 1e3), round(k10.real / 1e3, 6), round(k10.imag / k10.real, 6)
    (360, 393.0, 0.077)
    """
    k = positive("k", k)
    eta = loss_factor("eta", eta)
    f_ref = positive("reference_frequency", reference_frequency)
    check_rubber(model)
    w_ref = 2 * math.pi * f_ref
    if static_stiffness is not None:
        static_stiffness = positive("static_stiffness", static_stiffness)
        if model != "prony":
            raise ValueError(
                f"static_stiffness is a parameter of the 'prony' ladder; rubber={model!r} has "
                "the static stiffness K"
            )
    if model == "elastic" or eta == 0.0:
        return CausalRubber(k0=k, c=0.0)
    if model == "viscous":
        return CausalRubber(k0=k, c=k * eta / w_ref)
    if static_stiffness is None:
        k0, kb, tau = _prony_shape(round(eta, 12))
    else:  # the band starts higher until the given k_0 has a passive ladder
        ratio = round(static_stiffness / k, 12)
        if ratio >= 1:
            raise ValueError(
                f"static_stiffness = {static_stiffness:g} N/m must be below K = {k:g} N/m: a "
                "passive ladder's storage stiffness rises with frequency"
            )
        for low in (PRONY_BAND[0], 0.2, 0.5, 1.0):
            try:
                k0, kb, tau = _prony_shape(round(eta, 12), ratio, low)
                break
            except ValueError:
                continue
        else:
            raise ValueError(
                f"no passive four-branch ladder has static stiffness {static_stiffness:g} N/m "
                f"and K (1 + i eta) = {k:g} (1 + {eta:g} i) at {f_ref:g} Hz"
            )
    return CausalRubber(
        k0=k * k0,
        c=0.0,
        k_branch=tuple(k * x for x in kb),
        tau_branch=tuple(t / w_ref for t in tau),
    )


def rubber_stiffness(
    k: float,
    eta: float,
    omega,
    model: str,
    reference_frequency: float = 10.0,
    *,
    static_stiffness: float | None = None,
):
    """Complex stiffness of a rubber element under any model, N/m.

    Parameters
    ----------
    k : float
        Storage stiffness K (at the reference frequency for the causal models), N/m.
    eta : float
        Loss factor, dimensionless.
    omega : array_like
        Angular frequencies, rad/s.
    model : {"hysteretic", "prony", "viscous", "elastic"}
        The rubber model (module docstring).
    reference_frequency : float
        Hz, for the causal models.
    static_stiffness : float, optional
        N/m, the ``"prony"`` ladder's stiffness at 0 Hz (see :func:`causal_rubber`).

    Returns
    -------
    ndarray, complex
        N/m, shaped as ``omega``.
    """
    check_rubber(model, hysteretic=True)
    if model == "hysteretic":
        if static_stiffness is not None:
            raise ValueError("static_stiffness is a parameter of the 'prony' ladder")
        return hysteretic_stiffness(k, eta, omega)
    el = causal_rubber(k, eta, model, reference_frequency, static_stiffness=static_stiffness)
    return el.complex_stiffness(omega)


WLF_CONSTANTS = (8.86, 101.6, -20.0)
"""C_1, C_2 (K) and the reference temperature T_s (deg C) of the WLF shift: the "universal"
constants of Williams, Landel and Ferry (J. Am. Chem. Soc. 77, 3701, 1955) for T_s = T_g + 50 K,
with T_g = -70 deg C assumed for a natural-rubber compound (the paper gives no temperature
data)."""
ZENER_ORDER = 0.4
"""Order alpha of the fractional Zener master curve of :func:`rubber_at_temperature` (assumed)."""
ZENER_RATIO = 300.0
"""Glassy over rubbery stiffness K_inf / K_0 of that master curve (assumed, a filled rubber)."""


def wlf_shift(temperature_c, reference_c: float = 20.0, constants=WLF_CONSTANTS):
    """Time-temperature shift factor a_T of the rubber (Williams-Landel-Ferry).

    .. math::

        \\log_{10} a_T = -\\frac{C_1 (T - T_s)}{C_2 + T - T_s}, \\qquad
        a_{T,\\mathrm{ref}} = a_T / a_{T_\\mathrm{ref}}

    so that the rubber at temperature T and frequency f behaves as at the reference
    temperature and frequency a f. WLF holds from T_g to about T_g + 100 K; above (100 deg C
    for T_g = -70 deg C) it is an extrapolation.

    Parameters
    ----------
    temperature_c : float or array_like
        deg C (above T_s - C_2).
    reference_c : float
        deg C, where a = 1.
    constants : tuple of float
        C_1, C_2 (K) and T_s (deg C), ``WLF_CONSTANTS`` by default.

    Returns
    -------
    ndarray
        a (dimensionless, > 1 colder than the reference).

    Examples
    --------
    >>> round(float(wlf_shift(-20.0, 20.0) * wlf_shift(20.0, -20.0)), 12)
    1.0
    """
    c1, c2, ts = (float(c) for c in constants)
    t = np.asarray(temperature_c, dtype=float)
    if np.any(~np.isfinite(t)) or np.any(t - ts <= -c2) or not reference_c - ts > -c2:
        raise ValueError(f"temperature must be finite and above {ts - c2:g} deg C, got {t!r}")

    def log_a(x):
        return -c1 * (x - ts) / (c2 + x - ts)

    return 10.0 ** (log_a(t) - log_a(float(reference_c)))


def rubber_at_temperature(
    k: float,
    eta: float,
    temperature_c,
    *,
    frequency: float = 10.0,
    reference_c: float = 20.0,
    order: float = ZENER_ORDER,
    ratio: float = ZENER_RATIO,
    constants=WLF_CONSTANTS,
):
    """Storage stiffness and loss factor of a rubber element at another temperature.

    The rubber follows a fractional Zener master curve at the reference temperature,

    .. math::

        K^*(\\omega) = K_0 \\frac{1 + r\\, (i\\omega\\tau)^\\alpha}{1 + (i\\omega\\tau)^\\alpha},

    calibrated so that K*(2 pi f) = K (1 + i eta) at ``frequency`` f and ``reference_c``
    (on the rubbery side of its loss peak), and the temperature enters through the WLF shift
    of the frequency, K*(omega, T) = K*(omega a_T) (:func:`wlf_shift`). The order alpha and
    the glassy-to-rubbery ratio r are assumed (``ZENER_ORDER``, ``ZENER_RATIO``);
    measured master curves of the compound should replace them.

    Parameters
    ----------
    k : float
        Storage stiffness K at the reference, N/m.
    eta : float
        Loss factor at the reference.
    temperature_c : float or array_like
        deg C.
    frequency : float
        Hz, where K and eta are given and where the answer is evaluated.
    reference_c : float
        deg C, where K and eta are given.
    order, ratio : float
        alpha in (0, 1) and r > 1 of the master curve.
    constants : tuple of float
        The WLF constants (``WLF_CONSTANTS``).

    Returns
    -------
    k_t, eta_t : ndarray
        Storage stiffness (N/m) and loss factor at ``temperature_c`` and ``frequency``.

    Examples
    --------
    >>> k_t, eta_t = rubber_at_temperature(393e3, 0.077, [-30.0, 20.0, 100.0])
    >>> [round(float(x) / 1e3) for x in k_t], [round(float(x), 3) for x in eta_t]
    ([1365, 393, 356], [0.532, 0.077, 0.01])
    """
    k = positive("k", k)
    eta = loss_factor("eta", eta)
    if not (0 < order < 1 and ratio > 1):
        raise ValueError(f"order must be in (0, 1) and ratio > 1, got {order!r}, {ratio!r}")
    c, s = math.cos(math.pi * order / 2), math.sin(math.pi * order / 2)
    # the rubbery-side root of eta = Im/Re of the master curve in z = (i omega tau)^alpha
    # (|z| = x): eta = (r - 1) x s / (1 + (r + 1) x c + r x^2)
    qa, qb, qc = eta * ratio, eta * (ratio + 1) * c - (ratio - 1) * s, eta
    disc = qb * qb - 4 * qa * qc
    if disc < 0 or eta <= 0:
        raise ValueError(
            f"no master curve of order {order:g} and ratio {ratio:g} has eta = {eta:g}"
        )
    x0 = (-qb - math.sqrt(disc)) / (2 * qa)
    z0 = x0 * complex(c, s)
    k0 = k / ((1 + ratio * z0) / (1 + z0)).real
    z = z0 * np.asarray(wlf_shift(temperature_c, reference_c, constants)) ** order
    kt = k0 * (1 + ratio * z) / (1 + z)
    return kt.real, kt.imag / kt.real
