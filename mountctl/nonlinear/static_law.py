"""Static laws with a structure and numeric parameters: the key of every compiled solver.

A :class:`StaticLaw` is ``law(u) = fn(kind, u, params)``: ``fn`` is a module-level function
that works on NumPy arrays and on CasADi symbols, ``kind`` selects its structure (a friction
model, ``"cage"``) and ``params`` are the numbers of one design (areas, lengths, a fluid). The
solvers key their compiled kernels by :attr:`StaticLaw.structure` and feed ``params`` as an
input, so a sweep over designs of one structure builds nothing after the first.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass

__all__ = ["StaticLaw"]


@dataclass(frozen=True)
class StaticLaw:
    """A static law ``u -> fn(kind, u, params)`` of a given structure.

    Attributes
    ----------
    fn : callable
        ``fn(kind, u, params)``, a module-level function; ``u`` is a NumPy array or a CasADi
        symbol, ``params`` a sequence of numbers or of CasADi scalars.
    kind : hashable
        The structure selector passed to ``fn`` (e.g. the friction model's name).
    params : tuple of float
        The design's numbers, in ``fn``'s order and units.

    Examples
    --------
    >>> def scaled(kind, u, p):
    ...     return p[0] * u
    >>> law = StaticLaw(scaled, "linear", (3.0,))
    >>> law(2.0), law.structure == StaticLaw(scaled, "linear", (5.0,)).structure
    (6.0, True)
    """

    fn: Callable
    kind: Hashable
    params: tuple

    def __post_init__(self):
        object.__setattr__(self, "params", tuple(float(v) for v in self.params))

    def __call__(self, u):
        """The law at ``u`` (NumPy array, float or CasADi symbol)."""
        return self.fn(self.kind, u, self.params)

    @property
    def structure(self) -> tuple:
        """``(fn, kind, number of parameters)``: what a compiled kernel depends on."""
        return (self.fn, self.kind, len(self.params))
