"""Coefficient layouts and DFT matrices of the alternating frequency-time transform.

Harmonics are cosine/sine pairs (phasor a - i b, convention e^{+i omega t}): ``_layout`` orders
them, ``_dft_matrices`` maps coefficients to time samples and back (over a period, or over
half a period for odd harmonics only), ``_q_map`` assembles the AFT Jacobian of a law from the
Fourier sums of its slope (Toeplitz-plus-Hankel). :func:`sampled_minimum` is the minimum of a
waveform over the samples of a period.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["sampled_minimum"]


def _layout(ks):
    """Coefficient layout of a harmonic list: [(k, "a0" | "a" | "b"), ...]."""
    out = []
    for k in ks:
        out += [(0, "a0")] if k == 0 else [(k, "a"), (k, "b")]
    return out


def _dft_matrices(ks, n: int, span: float = 2 * math.pi):
    """Coefficients -> samples (E) and samples -> coefficients (D) over ``n`` samples of
    ``span`` (2 pi, or pi for half-wave symmetric signals of odd harmonics only)."""
    theta = span * np.arange(n) / n
    cols = []
    for k, kind in _layout(ks):
        cols.append(
            np.ones(n) if kind == "a0" else np.cos(k * theta) if kind == "a" else np.sin(k * theta)
        )
    e = np.column_stack(cols)
    d = e.T * (2.0 / n)
    if ks[0] == 0:
        d[0] *= 0.5
    return e, d


def _q_map(ks) -> np.ndarray:
    """Constant map from the Fourier sums [Lc_0..Lc_2K, Ls_0..Ls_2K] of l' to vec(Q).

    Q = D diag(l') E is the AFT Jacobian of one channel in the coefficient layout of ``ks``;
    its entries are sums and differences of the Fourier sums of l' (products of cosines and
    sines), so Q is Toeplitz-plus-Hankel. vec is column-major.
    """
    lay = _layout(ks)
    m = len(lay)
    nl = 2 * max(ks) + 1
    out = np.zeros((m * m, 2 * nl))

    def put(r, q, kind, idx, coef):
        out[q * m + r, (0 if kind == "c" else nl) + idx] += coef

    for r, (rk, rkind) in enumerate(lay):
        rs = rkind == "b"
        for q, (qk, qkind) in enumerate(lay):
            qs = qkind == "b"
            if rkind == "a0":
                put(r, q, "s" if qs else "c", qk, 1.0)
            elif qkind == "a0":
                put(r, q, "s" if rs else "c", rk, 2.0)
            else:
                dk, sk = abs(rk - qk), rk + qk
                if not rs and not qs:
                    put(r, q, "c", dk, 1.0)
                    put(r, q, "c", sk, 1.0)
                elif not rs and qs:
                    put(r, q, "s", sk, 1.0)
                    put(r, q, "s", dk, float(np.sign(qk - rk)))
                elif rs and not qs:
                    put(r, q, "s", sk, 1.0)
                    put(r, q, "s", dk, float(np.sign(rk - qk)))
                else:
                    put(r, q, "c", dk, 1.0)
                    put(r, q, "c", sk, -1.0)
    return out


def _to_coef(ph, ks):
    """Phasors (..., len(ks)) of the harmonics ``ks`` -> coefficients in their layout."""
    cols = []
    for i, k in enumerate(ks):
        cols += [ph[..., i].real] if k == 0 else [ph[..., i].real, -ph[..., i].imag]
    return np.stack(cols, axis=-1)


def _to_phasor(co, ks):
    """Coefficients in the layout of ``ks`` -> phasors (..., len(ks))."""
    out, j = [], 0
    for k in ks:
        if k == 0:
            out.append(co[..., j] + 0j)
            j += 1
        else:
            out.append(co[..., j] - 1j * co[..., j + 1])
            j += 2
    return np.stack(out, axis=-1)


def sampled_minimum(phasors, samples: int = 512, law=None) -> np.ndarray:
    """Minimum over theta_n = 2 pi n / N of y + law(y), y = Re sum_k P_k e^{i k theta_n}.

    Parameters
    ----------
    phasors : array_like, complex, (..., H + 1)
        Phasors of the harmonics k = 0..H (the mean's real part at k = 0).
    samples : int
        N, the samples of the period.
    law : callable, optional
        Applied to the samples before the minimum (``None``: y itself).

    Returns
    -------
    ndarray (...)
        The minimum, in the phasors' unit.
    """
    ph = np.asarray(phasors)
    if ph.shape[-1] == 2 and law is None:  # mean + first harmonic: beside pi - arg P_1
        return ph[..., 0].real + _first_harmonic_minimum(ph[..., 1], samples)
    k = np.arange(ph.shape[-1])
    theta = 2 * math.pi * np.arange(samples) / samples
    cos, sin = np.cos(np.outer(k, theta)), np.sin(np.outer(k, theta))
    flat = ph.reshape(-1, k.size)
    out = np.empty(flat.shape[0])
    for s in range(0, flat.shape[0], 2048):  # bounded memory on large grids
        part = flat[s : s + 2048]
        y = part.real @ cos - part.imag @ sin
        out[s : s + 2048] = (y if law is None else y + law(y)).min(axis=-1)
    return out.reshape(ph.shape[:-1])


def _first_harmonic_minimum(p1, samples):
    """min_n Re(P_1 e^{i theta_n}) from the two samples beside the continuous minimum
    theta = pi - arg P_1 (the same samples the full grid has)."""
    step = 2 * math.pi / samples
    n0 = np.floor((math.pi - np.angle(p1)) / step)
    out = np.full(np.shape(p1), np.inf)
    for n in (n0, n0 + 1):
        theta = step * np.mod(n, samples)
        out = np.minimum(out, p1.real * np.cos(theta) - p1.imag * np.sin(theta))
    return out
