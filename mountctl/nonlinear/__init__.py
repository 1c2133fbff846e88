"""Generic Lur'e machinery: a linear part with static nonlinear channels, and its solvers.

Nothing here knows about mounts: :class:`~mountctl.nonlinear.lure.LurePlant` wraps any
python-control system with named channels (:class:`~mountctl.nonlinear.lure.Channel`),
:mod:`~mountctl.nonlinear.describing` holds the one-term describing function (the paper's
eq. 7 method), :mod:`~mountctl.nonlinear.aft` the CasADi alternating frequency-time solver, and
:func:`~mountctl.nonlinear.harmonic_balance.solve_periodic` the one periodic solver on top.
"""

from .describing import describing_function, first_harmonic_gain
from .harmonic_balance import HBOptions, PeriodicSolution, solve_periodic
from .lure import Channel, LurePartition, LurePlant, lure_partition

__all__ = [
    "Channel",
    "HBOptions",
    "LurePartition",
    "LurePlant",
    "PeriodicSolution",
    "describing_function",
    "first_harmonic_gain",
    "lure_partition",
    "solve_periodic",
]
