"""Design studies: fit a mount to test-rig data (:func:`fit_mount`), tune its design to
targets (:func:`tune_mount`) and sweep a function over many designs on any executor
(:func:`sweep`).

The steps in order: :mod:`~mountctl.identify.model` (the predicted |K*| and loss angle at a
table's points, parameters in logarithms), :mod:`~mountctl.identify.fit` (least squares and its
statistics), :mod:`~mountctl.identify.targets` and :mod:`~mountctl.identify.tune` (design
targets and the constrained tuning), :mod:`~mountctl.identify.designs` (grids, Latin
hypercubes, tolerance Monte Carlo), :mod:`~mountctl.identify.sweep` (chunked sweeps,
resumable from a journal that records which study wrote it, into a pandas DataFrame),
:mod:`~mountctl.identify.plots` (measured against fitted, before against after).
"""

from .designs import grid, latin_hypercube, loss_peak, monte_carlo
from .fit import BoundWarning, FitResult, fit_mount
from .plots import fit_plot, tune_plot
from .spec import target_from_dict
from .sweep import study_fingerprint, sweep
from .targets import (
    LossPeakAt,
    MinPeakLossAngle,
    StiffnessBelow,
    TargetCheck,
    TransmittedForceBelow,
)
from .tune import TuneResult, tune_mount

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
