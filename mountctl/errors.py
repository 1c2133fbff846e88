"""Errors of the package's own.

>>> from mountctl.errors import ConvergenceError
>>> issubclass(ConvergenceError, RuntimeError), issubclass(ConvergenceError, ValueError)
(True, True)
"""

from __future__ import annotations

__all__ = ["ConvergenceError"]


class ConvergenceError(RuntimeError, ValueError):
    """A nonlinear solve that did not converge at a point it names (frequency, amplitude).

    A :class:`RuntimeError` (the solver failed, not the input) and, for code written against
    earlier versions, a :class:`ValueError`. Near a non-smooth law (a decoupler's cage) the
    steady response may not be periodic at all (the plate rattles from period to period), so
    that no harmonic balance converges there; a time simulation of the mount
    (:func:`mountctl.vehicle.simulate_nonlinear`) shows which.
    """
