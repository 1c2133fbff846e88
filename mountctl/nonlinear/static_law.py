"""Static laws with a structure and named numeric parameters: the key of every compiled solver.

A :class:`StaticLaw` is ``law(u) = fn(kind, u, params)``: ``fn`` is a module-level function
that works on NumPy arrays and on CasADi symbols, ``kind`` selects its structure (a friction
model, ``"cage"``) and ``params`` are the numbers of one design (areas, lengths, a fluid), a
frozen dataclass read by field name (or a plain tuple). The solvers key their compiled kernels
by :attr:`StaticLaw.structure` and feed :attr:`StaticLaw.values` as an input vector, rebuilt
into the same record of CasADi symbols by :meth:`StaticLaw.evaluate`, so a sweep over designs
of one structure builds nothing after the first.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field

__all__ = ["Similarity", "StaticLaw"]


@dataclass(frozen=True)
class Similarity:
    """A law written as ``gain * unit(scale * u) + quadratic |u| u + linear u``.

    ``unit`` is design-independent (a law of the structure alone), so the describing tables
    of :mod:`mountctl.nonlinear.describing` are built once per structure, not per design.

    Attributes
    ----------
    unit : StaticLaw or None
        The unit law (None: only the quadratic and linear terms).
    scale : float
        Unit input per law input (e.g. s per m/s).
    gain : float
        Law output per unit output.
    quadratic, linear : float
        Coefficients of |u| u and u (law output per input^2 and per input).
    """

    unit: StaticLaw | None
    scale: float = 1.0
    gain: float = 0.0
    quadratic: float = 0.0
    linear: float = 0.0


@dataclass(frozen=True)
class StaticLaw:
    """A static law ``u -> fn(kind, u, params)`` of a given structure.

    Attributes
    ----------
    fn : callable
        ``fn(kind, u, params)``, a module-level function; ``u`` is a NumPy array or a CasADi
        symbol, ``params`` the record (fields floats or CasADi scalars).
    kind : hashable
        The structure selector passed to ``fn`` (e.g. the friction model's name).
    params : frozen dataclass or tuple of float
        The design's numbers, in SI units: a record read by name, or a tuple.
    similarity : Similarity, optional
        The same law through a design-independent unit law (not part of the law's identity:
        it follows from ``params``).

    Examples
    --------
    >>> from dataclasses import dataclass, field
    >>> @dataclass(frozen=True)
    ... class Gain:
    ...     slope: float
    >>> def scaled(kind, u, p):
    ...     return p.slope * u
    >>> law = StaticLaw(scaled, "linear", Gain(3.0))
    >>> law(2.0), law.values, law.structure == StaticLaw(scaled, "linear", Gain(5.0)).structure
    (6.0, (3.0,), True)
    """

    fn: Callable
    kind: Hashable
    params: object
    similarity: Similarity | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if not dataclasses.is_dataclass(self.params):
            object.__setattr__(self, "params", tuple(float(v) for v in self.params))

    def __call__(self, u):
        """The law at ``u`` (NumPy array, float or CasADi symbol)."""
        return self.fn(self.kind, u, self.params)

    @property
    def values(self) -> tuple:
        """The numbers of ``params`` as floats, in field order (a kernel's input)."""
        if dataclasses.is_dataclass(self.params):
            return tuple(float(getattr(self.params, f.name)) for f in self._fields())
        return self.params

    def evaluate(self, u, values):
        """The law of this structure at ``u`` with the numbers ``values`` (floats or CasADi
        scalars, in the order of :attr:`values`), rebuilt into the law's record."""
        if dataclasses.is_dataclass(self.params):
            names = [f.name for f in self._fields()]
            return self.fn(
                self.kind, u, type(self.params)(**dict(zip(names, values, strict=True)))
            )
        return self.fn(self.kind, u, list(values))

    def _fields(self):
        return dataclasses.fields(self.params)

    @property
    def structure(self) -> tuple:
        """``(fn, kind, parameter layout)``: what a compiled kernel depends on."""
        layout = type(self.params) if dataclasses.is_dataclass(self.params) else len(self.params)
        return (self.fn, self.kind, layout)
