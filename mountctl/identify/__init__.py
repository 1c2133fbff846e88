"""Design studies: fit a mount to test-rig data (:func:`fit_mount`), tune its design to
targets (:func:`tune_mount`) and sweep a function over many designs on any executor
(:func:`sweep`).

The steps in order: :mod:`~mountctl.identify.model` (the predicted |K*| and loss angle at a
table's points, parameters in logarithms), :mod:`~mountctl.identify.fit` (least squares and its
statistics), :mod:`~mountctl.design.targets` and :mod:`~mountctl.design.tune` (design
targets and the constrained tuning), :mod:`~mountctl.sweeps.designs` (grids, Latin
hypercubes, tolerance Monte Carlo), :mod:`~mountctl.sweeps.run` (chunked sweeps,
resumable from a journal that records which study wrote it, into a pandas DataFrame),
:mod:`~mountctl.identify.plots` (measured against fitted, before against after).
"""

from ..design.spec import target_from_dict
from ..design.targets import (
    LossPeakAt,
    MinPeakLossAngle,
    StiffnessBelow,
    TargetCheck,
    TransmittedForceBelow,
)
from ..design.tune import TuneResult, tune_mount
from ..sweeps.designs import grid, latin_hypercube, loss_peak, monte_carlo
from ..sweeps.run import study_fingerprint, sweep
from .fit import BoundWarning, FitResult, fit_mount
from .plots import fit_plot, tune_plot

__all__ = [
    "BoundWarning",
    "FitResult",
    "LossPeakAt",
    "MinPeakLossAngle",
    "StiffnessBelow",
    "TargetCheck",
    "TransmittedForceBelow",
    "TuneResult",
    "fit_mount",
    "fit_plot",
    "grid",
    "latin_hypercube",
    "loss_peak",
    "monte_carlo",
    "study_fingerprint",
    "sweep",
    "target_from_dict",
    "tune_mount",
    "tune_plot",
]
