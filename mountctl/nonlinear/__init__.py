"""Generic Lur'e machinery: a linear part with static nonlinear channels, and its solvers.

Nothing here knows about mounts: :class:`~mountctl.nonlinear.lure.LurePlant` wraps any
state-space system with named signals (python-control's ``StateSpace``) and named channels
(:class:`~mountctl.nonlinear.lure.Channel`); the periodic solvers read any plant with its
``gains``, ``channels`` and ``outputs`` (the mount's own is its one linear model);
:mod:`~mountctl.nonlinear.describing` holds the one-term describing function (the paper's
eq. 7 method, its tables splined by ``scipy.interpolate.CubicSpline``),
:mod:`~mountctl.nonlinear.aft` the CasADi alternating frequency-time solver,
:func:`~mountctl.nonlinear.harmonic_balance.solve_periodic` the one periodic solver on top, and
:mod:`~mountctl.nonlinear.floquet` the stability of its orbits (Floquet multipliers from the
monodromy matrix of the linearised periodic system).

Design of the solve: CasADi is the engine of the nonlinear part. Each channel law is a
:class:`~mountctl.nonlinear.static_law.StaticLaw` (a structure, e.g. the friction model, and
a design's numbers); :mod:`~mountctl.nonlinear.kernels` turns a structure into a compiled
CasADi kernel law(u, p) -> (l, dl/du), cached on disk, and
:mod:`~mountctl.nonlinear.batched` runs one Newton over every point of a map with NumPy doing
the batched linear algebra (DFT products, Jacobian assembly, the stacked solves) around it.
"""

from .describing import describing_function, first_harmonic_gain
from .harmonic_balance import HBOptions, PeriodicSolution, solve_periodic
from .lure import Channel, LurePartition, LurePlant, lure_partition
from .static_law import StaticLaw

__all__ = [
    "Channel",
    "HBOptions",
    "LurePartition",
    "LurePlant",
    "PeriodicSolution",
    "StaticLaw",
    "describing_function",
    "first_harmonic_gain",
    "lure_partition",
    "solve_periodic",
]
