"""Rubber damping: the exact hysteretic complex stiffness and its causal time-domain equivalents.

The main rubber's complex stiffness K* = K (1 + i eta) (paper eqs. 1-3) is exact in the frequency
domain but not causal in time: no finite state-space model has a loss factor that is constant at
every frequency. The LTI blocks therefore use one of these causal equivalents:

``"elastic"``
    K only, no rubber loss (the paper's eqs. 10-11).
``"viscous"``
    K + i omega c with c = K eta / omega_ref: exact at the reference frequency, the loss factor
    grows in proportion to frequency elsewhere.
``"prony"``
    a generalized Maxwell (Prony) ladder k_0 + sum_i k_i i omega tau_i / (1 + i omega tau_i),
    fitted to the Kramers-Kronig consistent constant-loss model
    K* = K / cos(pi a/2) (i omega/omega_ref)^a with a = (2/pi) atan(eta). Its loss factor stays
    within 10 % of eta over 1-200 Hz and its storage stiffness equals K at the reference
    frequency. A constant loss factor forces the storage stiffness to rise with frequency by
    10^a - 1 per decade (12.4 % at eta = 0.08): the ladder's static stiffness k_0 + ... is
    therefore *lower* than K, by about that rise per decade below the reference frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import nnls

from .._validate import loss_factor, positive

__all__ = [
    "RUBBER_MODELS",
    "CausalRubber",
    "causal_rubber",
    "hysteretic_stiffness",
    "storage_rise_per_decade",
]

RUBBER_MODELS = ("elastic", "viscous", "prony")

# Band over which the Prony ladder holds its loss factor (Hz), and its relaxation frequencies.
PRONY_BAND_HZ = (1.0, 200.0)
_PRONY_FIT_HZ = (0.3, 700.0)
_PRONY_RELAX_HZ = np.logspace(math.log10(0.1), math.log10(2500.0), 11)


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


@lru_cache(maxsize=64)
def _prony_shape(eta: float) -> tuple[float, tuple[float, ...], tuple[float, ...]]:
    """Prony ladder for unit storage stiffness at omega_ref = 1 rad/s (scaled later)."""
    a = 2.0 / math.pi * math.atan(eta)
    # Fit in normalized frequency w = omega/omega_ref over a band of decades around 1.
    f_lo, f_hi = _PRONY_FIT_HZ
    w = np.logspace(math.log10(f_lo / 10.0), math.log10(f_hi / 10.0), 200)
    target = (1j * w) ** a / math.cos(math.pi * a / 2)
    tau = 1.0 / (_PRONY_RELAX_HZ / 10.0)
    basis = np.column_stack(
        [np.ones_like(w, dtype=complex)] + [1j * w * t / (1 + 1j * w * t) for t in tau]
    )
    weight = 1.0 / np.abs(target)
    # Weight the imaginary part by 1/eta so that the loss factor, not only |K|, is fitted.
    a_mat = np.vstack([(basis.real.T * weight).T, (basis.imag.T * weight / eta).T])
    b_vec = np.concatenate([target.real * weight, target.imag * weight / eta])
    coef, _ = nnls(a_mat, b_vec)
    k0, kb = coef[0], coef[1:]
    keep = kb > 1e-9 * coef.sum()
    kb, tau = kb[keep], tau[keep]
    storage = k0 + np.sum(kb * tau**2 / (1 + tau**2))  # at w = 1
    return k0 / storage, tuple(kb / storage), tuple(tau)


def causal_rubber(
    k: float, eta: float, model: str = "viscous", reference_frequency: float = 10.0
) -> CausalRubber:
    """Causal time-domain equivalent of the rubber K (1 + i eta).

    Parameters
    ----------
    k : float
        Storage stiffness K at the reference frequency, N/m.
    eta : float
        Loss factor, in [0, 1).
    model : {"elastic", "viscous", "prony"}
        See the module docstring.
    reference_frequency : float
        Frequency (Hz) at which the causal model equals K (1 + i eta) (viscous) or has storage
        stiffness K (prony).

    Returns
    -------
    CausalRubber
    """
    k = positive("k", k)
    eta = loss_factor("eta", eta)
    f_ref = positive("reference_frequency", reference_frequency)
    w_ref = 2 * math.pi * f_ref
    if model not in RUBBER_MODELS:
        raise ValueError(f"rubber model must be one of {RUBBER_MODELS}, got {model!r}")
    if model == "elastic" or eta == 0.0:
        return CausalRubber(k0=k, c=0.0)
    if model == "viscous":
        return CausalRubber(k0=k, c=k * eta / w_ref)
    if model == "prony":
        k0, kb, tau = _prony_shape(round(eta, 12))
        return CausalRubber(
            k0=k * k0,
            c=0.0,
            k_branch=tuple(k * x for x in kb),
            tau_branch=tuple(t / w_ref for t in tau),
        )
    raise ValueError(f"rubber model must be one of {RUBBER_MODELS}, got {model!r}")
