"""Coefficient layouts and DFT matrices of the alternating frequency-time transform.

Harmonics are cosine/sine pairs (phasor a - i b, convention e^{+i omega t}): ``_layout`` orders
them, ``_dft_matrices`` maps coefficients to time samples and back (over a period, or over
half a period for odd harmonics only), ``_q_map`` assembles the AFT Jacobian of a law from the
Fourier sums of its slope (Toeplitz-plus-Hankel).
"""

from __future__ import annotations

import math

import numpy as np

__all__: list[str] = []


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
