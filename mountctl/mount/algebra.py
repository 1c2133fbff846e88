"""The arithmetic the mount's one linear model runs on: linear forms and complex pairs.

:class:`Form` is a linear combination of named signals (states, inputs, phasor unknowns) with
coefficients of any number type; :class:`CasadiComplex` is a complex number as a pair of CasADi
expressions (CasADi has no complex type). With them
:func:`~mountctl.mount.two_port.mount_equations` is written once and evaluated on NumPy arrays, on
CasADi symbols and over the states of a python-control block.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

__all__ = ["CasadiComplex", "Form", "complex_pair"]


class CasadiComplex:
    """A complex number as a (real, imaginary) pair of CasADi expressions or floats.

    Supports ``+``, ``-``, ``*``, ``/`` with other pairs and with real numbers, so that
    :func:`two_port`'s lines run on it as on NumPy complex arrays.

    Parameters
    ----------
    re, im : CasADi expression or float
        Real and imaginary part (the units of the quantity).

    Examples
    --------
    >>> z = CasadiComplex(1.0, 2.0) / CasadiComplex(0.0, 1.0)
    >>> (z.re, z.im)
    (2.0, -1.0)
    """

    __slots__ = ("im", "re")

    def __init__(self, re, im=0.0):
        self.re, self.im = re, im

    @staticmethod
    def _of(x) -> CasadiComplex:
        return x if isinstance(x, CasadiComplex) else CasadiComplex(x, 0.0)

    def __add__(self, o):
        o = self._of(o)
        return CasadiComplex(self.re + o.re, self.im + o.im)

    __radd__ = __add__

    def __neg__(self):
        return CasadiComplex(-self.re, -self.im)

    def __sub__(self, o):
        return self + (-self._of(o))

    def __rsub__(self, o):
        return self._of(o) - self

    def __mul__(self, o):
        if isinstance(o, dict):  # a form scaled by this number
            return NotImplemented
        o = self._of(o)
        return CasadiComplex(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = self._of(o)
        den = o.re * o.re + o.im * o.im
        return CasadiComplex(
            (self.re * o.re + self.im * o.im) / den, (self.im * o.re - self.re * o.im) / den
        )

    def __rtruediv__(self, o):
        return self._of(o) / self


def complex_pair(re, im):
    """re + i im on NumPy (complex arrays) or on CasADi symbols (:class:`CasadiComplex`).

    Parameters
    ----------
    re, im : float, ndarray or CasADi expression
        Real and imaginary part (the quantity's units).

    Returns
    -------
    complex ndarray or CasadiComplex
    """
    if isinstance(re, ca.SX | ca.MX) or isinstance(im, ca.SX | ca.MX):
        return CasadiComplex(re, im)
    return np.asarray(re) + 1j * np.asarray(im)


class Form(dict):
    """A linear combination sum_k c_k s_k of named signals or unknowns, ``{name: c_k}``.

    The coefficients are floats, NumPy arrays or :class:`CasadiComplex` pairs; forms add,
    subtract and scale, so :func:`~mountctl.mount.two_port.mount_equations` runs on any of them.

    Examples
    --------
    >>> f = Form(x=2.0) - 0.5 * Form(x=1.0, u=4.0)
    >>> dict(f)
    {'x': 1.5, 'u': -2.0}
    """

    __array_ufunc__ = None  # an array times a form is the form's scaling, not an array

    def __add__(self, other):
        out = Form(self)
        for key, c in other.items():
            out[key] = out[key] + c if key in out else c
        return out

    def __neg__(self):
        return Form({key: -c for key, c in self.items()})

    def __sub__(self, other):
        return self + (-other)

    def __mul__(self, alpha):
        return Form({key: c * alpha for key, c in self.items()})

    __rmul__ = __mul__

    def __truediv__(self, alpha):
        return self * (1.0 / alpha)
