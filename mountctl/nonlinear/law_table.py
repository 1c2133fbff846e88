"""A static law tabulated once per design as piecewise polynomials on octaves of |u|.

The batched harmonic balance evaluates a channel law and its slope at every AFT sample of
every point, millions of times per map; the compiled CasADi kernel
(:mod:`~mountctl.nonlinear.kernels`) costs some 100-300 ns per sample (Churchill's friction
factor takes two logarithms, an exponential, a square root and many divisions). A
:class:`LawTable` replaces it by a table built from that kernel: |u| is split into octaves
[2^(e-1), 2^e) (an exponent read by ``np.frexp``, no logarithm), each octave into ``K``
uniform pieces and each piece carries the degree-5 polynomial interpolating the law at its
Chebyshev points. Evaluation is a gather of the coefficients and a Horner pass for the value
and the slope, in NumPy.

Accuracy is checked, not assumed: every octave is built with K = 16 pieces, compared with the
kernel at points between the interpolation nodes, and refined (K doubled, up to 1024) until
the largest difference is at most ``REL_TOL`` times the largest |law| on the octave; an
octave that cannot reach it makes the table refuse (``None``), and the solver keeps the
kernel. Samples outside the tabulated octaves (|u| below 2^-28 of the largest sample, zero,
non-finite) are evaluated by the kernel. The polynomials of a side u > 0 and u < 0 are
separate, so a law with a kink at u = 0 (|u| u, the minor loss) is exact on each side; an odd
law stores one side.
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numpy.polynomial import chebyshev as _cheb

__all__: list[str] = []

REL_TOL = 1e-13  # largest law error, relative to the octave's largest |law|
DEGREE = 5
_K0, _KMAX = 16, 1024  # pieces per octave: first try, refinement limit
_SPAN = 28  # octaves below the largest sample that are tabulated
_BLOCK = 16384  # samples per NumPy pass (cache-sized)

_POOL: dict = {}
_POOL_LOCK = threading.Lock()


def _pool(threads: int) -> ThreadPoolExecutor:
    """A shared pool of ``threads`` workers (NumPy releases the GIL in its loops)."""
    with _POOL_LOCK:
        if threads not in _POOL:
            _POOL[threads] = ThreadPoolExecutor(threads, thread_name_prefix="mountctl-law")
        return _POOL[threads]


def _forget_pools() -> None:
    """In a forked child: the parent's pools have no threads there, and their lock may be
    held by a thread that does not exist; start again (a process pool's workers, forked from a
    parent that has already balanced, would otherwise wait for ever)."""
    global _POOL_LOCK
    _POOL.clear()
    _POOL_LOCK = threading.Lock()


os.register_at_fork(after_in_child=_forget_pools)


_NODES = np.cos(np.pi * (np.arange(DEGREE + 1) + 0.5) / (DEGREE + 1))  # Chebyshev, [-1, 1]
_TEST = np.concatenate([[-1.0, 1.0], 0.5 * (_NODES[1:] + _NODES[:-1])])  # between the nodes
# monomial coefficients in t of the interpolant, from the values at the nodes: C = M v
_VANDER = _cheb.chebvander(_NODES, DEGREE)
_TO_MONO = np.array([_cheb.cheb2poly(c) for c in np.linalg.inv(_VANDER).T]).T  # (d+1, d+1)


def _octaves(kernel, params, exps, sign: float) -> dict:
    """Monomial coefficients (K, d+1) of the octaves [2^(e-1), 2^e), e in ``exps``, of one
    side (``sign``); an octave that does not reach ``REL_TOL`` is missing."""
    out, todo, k = {}, list(exps), _K0
    while todo and k <= _KMAX:
        e = np.array(todo, float)[:, None, None]
        w = 2.0 ** (e - 1) / k
        left = 2.0 ** (e - 1) + w * np.arange(k)[None, :, None]  # piece j: [left, left + w)
        pts = left + 0.5 * w * (np.concatenate([_NODES, _TEST])[None, None] + 1.0)
        vals = sign * kernel(sign * pts, params, slope=False)  # (n_oct, K, n_nodes + n_test)
        v_nodes, v_test = vals[..., : DEGREE + 1], vals[..., DEGREE + 1 :]
        coef = v_nodes @ _TO_MONO.T  # (n_oct, K, d+1), in t in [-1, 1]
        approx = np.zeros_like(v_test)
        for c in range(DEGREE, -1, -1):
            approx = approx * _TEST + coef[..., c : c + 1]
        err = np.abs(approx - v_test).max(axis=(1, 2))
        scale = np.abs(vals).max(axis=(1, 2))
        good = np.isfinite(scale) & (err <= REL_TOL * scale)
        for i in np.flatnonzero(good):
            out[todo[i]] = coef[i]
        todo = [todo[i] for i in np.flatnonzero(~good)]
        k *= 2
    return out


class LawTable:
    """The tabulated law of one channel of one design (see the module docstring).

    Parameters
    ----------
    kernel : LawKernel
        The exact law and its slope (``mountctl.nonlinear.kernels.law_kernel``).
    params : ndarray
        The design's numbers, the kernel's parameter input.
    odd : bool
        The law is odd (one side stored).
    """

    def __init__(self, kernel, params, odd: bool):
        self.kernel, self.params, self.odd = kernel, np.asarray(params, float), bool(odd)
        self._octaves = {}  # (side, e) -> coefficients (K, d+1)
        self._state = None  # (coef, base, kf, fac, e_lo, e_hi), replaced whole
        self._lock = threading.Lock()
        self.ok = True

    def _ensure(self, e_max: int):
        """The table's state with the octaves up to exponent ``e_max`` (and _SPAN below it)
        tabulated, or None if an octave misses ``REL_TOL``."""
        e_lo = e_max - _SPAN
        with self._lock:
            st = self._state
            if not self.ok or (st is not None and st[4] <= e_lo and e_max < st[5]):
                return st if self.ok else None
            lo = e_lo if st is None else min(e_lo, st[4])
            hi = e_max + 1 if st is None else max(e_max + 1, st[5])
            sides = (1.0,) if self.odd else (1.0, -1.0)
            for s in sides:
                todo = [e for e in range(lo, hi) if (s, e) not in self._octaves]
                built = _octaves(self.kernel, self.params, todo, s) if todo else {}
                if len(built) < len(todo):
                    self.ok = False
                    return None
                self._octaves.update({(s, e): c for e, c in built.items()})
            self._state = self._assemble(sides, lo, hi)
            return self._state

    def _assemble(self, sides, lo, hi):
        rows, base, kf, fac = [], [], [], []
        n = 0
        for s in sides:
            for e in range(lo, hi):
                c = self._octaves[(s, e)]
                rows.append(c)
                base.append(n)
                kf.append(2.0 * c.shape[0])
                fac.append(4.0 * c.shape[0] * 2.0**-e)
                n += c.shape[0]
        coef = np.ascontiguousarray(np.vstack(rows).T)  # (d+1, rows)
        return coef, np.array(base, np.intp), np.array(kf), np.array(fac), lo, hi

    def __call__(self, u, slope: bool = True, threads: int = 1):
        """Law values (and slopes) at the samples ``u`` (any shape), or None if refused."""
        u = np.asarray(u, dtype=float)
        flat = u.reshape(-1)
        if flat.size == 0:
            return (flat.reshape(u.shape),) * 2 if slope else flat.reshape(u.shape)
        amax = np.abs(flat).max()
        finite = bool(np.isfinite(amax))
        if not finite:  # non-finite samples go to the kernel, the rest sets the range
            fin = np.abs(flat[np.isfinite(flat)])
            amax = fin.max() if fin.size else 0.0
        if amax == 0.0:
            return self.kernel(u, self.params, slope=slope, threads=threads)
        state = self._ensure(int(np.frexp(amax)[1]))
        if state is None:
            return None
        val = np.empty_like(flat)
        der = np.empty_like(flat) if slope else None
        pieces = [slice(s, min(flat.size, s + _BLOCK)) for s in range(0, flat.size, _BLOCK)]

        def run(sl):
            self._block(state, flat[sl], val[sl], der[sl] if slope else None, finite)

        if threads > 1 and len(pieces) > 1:
            list(_pool(threads).map(run, pieces))
        else:
            for sl in pieces:
                run(sl)
        if slope:
            return val.reshape(u.shape), der.reshape(u.shape)
        return val.reshape(u.shape)

    def _block(self, state, u, val, der, finite=True):
        coef, base, kf, fac, e_lo, e_hi = state
        n_oct = e_hi - e_lo
        a = np.abs(u)
        m, e = np.frexp(a)
        e -= e_lo
        out = e.view(np.uint32) >= n_oct  # below, above the table (negative: huge)
        out |= m < 0.5  # zero (frexp gives exponent 0)
        if not finite:
            out |= ~np.isfinite(a)
        fix = np.flatnonzero(out)
        if fix.size:
            e[fix], m[fix] = 0, 0.5
        if not self.odd:
            e += (u < 0) * np.int32(n_oct)
        m -= 0.5
        m *= kf[e]
        j = m.astype(np.intp)
        t = m
        t -= j
        t *= 2.0
        t -= 1.0
        row = base[e]
        row += j
        c = coef
        p = c[DEGREE].take(row)
        tmp = np.empty_like(p)
        dp = np.zeros_like(t) if der is not None else None
        for k in range(DEGREE - 1, -1, -1):
            if dp is not None:
                dp *= t
                dp += p
            p *= t
            c[k].take(row, out=tmp)
            p += tmp
        if self.odd:
            np.multiply(p, np.sign(u), out=val)
        else:
            np.copyto(val, p)
            np.negative(p, out=val, where=u < 0)
        if der is not None:
            np.multiply(dp, fac.take(e), out=der)
        if fix.size:
            ex = self.kernel(u[fix], self.params, slope=der is not None)
            if der is not None:
                val[fix], der[fix] = ex
            else:
                val[fix] = ex


_TABLES: dict = {}
_TABLES_LOCK = threading.Lock()
_TABLES_MAX = 32


def cached_table(kernel, params, odd: bool) -> LawTable:
    """The :class:`LawTable` of a kernel, a design's numbers and oddness, kept across solves
    (the last :data:`_TABLES_MAX`).

    Parameters
    ----------
    kernel : LawKernel
        The exact law.
    params : array_like
        The design's numbers.
    odd : bool
        The law is odd.

    Returns
    -------
    LawTable
    """
    key = (id(kernel), tuple(np.asarray(params, float).tolist()), bool(odd))
    with _TABLES_LOCK:
        tab = _TABLES.pop(key, None)
        if tab is None or tab.kernel is not kernel:
            tab = LawTable(kernel, params, odd)
        _TABLES[key] = tab  # most recent last
        while len(_TABLES) > _TABLES_MAX:
            _TABLES.pop(next(iter(_TABLES)))
        return tab


def clear_tables() -> None:
    """Forget the tables kept by :func:`cached_table`."""
    with _TABLES_LOCK:
        _TABLES.clear()
