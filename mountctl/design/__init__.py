"""Design: the smallest change of a mount's design that meets a set of targets.

:func:`tune_mount` changes the named fields of a mount, within bounds, until the targets
(:class:`LossPeakAt`, :class:`MinPeakLossAngle`, :class:`StiffnessBelow`,
:class:`TransmittedForceBelow`) are met, and returns a :class:`TuneResult` (the tuned mount, each
target's :class:`TargetCheck`, and when a target is out of reach the best design found, its
active bounds and the best value per target); :func:`tune_plot` draws before against after.

The steps in order: the targets a design must meet (:mod:`~mountctl.design.targets`: a loss
peak at a frequency, a smallest peak loss angle, a stiffness bound, a transmitted-force bound),
their constraint
values with exact gradients (:mod:`~mountctl.design.target_gradients`, with the engine's
transmitted force in :mod:`~mountctl.design.engine_gradients`), the constrained tuning
(:mod:`~mountctl.design.tune`, IPOPT), the TOML specification that ``mountctl tune`` and
``mountctl sweep`` read (:mod:`~mountctl.design.spec`) and the before-after figure
(:mod:`~mountctl.design.plots`). The model and its derivatives are those of the fit
(:mod:`mountctl.identify`); a loss-angle peak is located on its grid by
:mod:`mountctl.mount.peaks`.
"""

from .plots import tune_plot
from .spec import DesignSpec, load_spec, target_from_dict
from .targets import (
    LossPeakAt,
    MinPeakLossAngle,
    StiffnessBelow,
    TargetCheck,
    TransmittedForceBelow,
)
from .tune import TuneResult, tune_mount

__all__ = [
    "DesignSpec",
    "LossPeakAt",
    "MinPeakLossAngle",
    "StiffnessBelow",
    "TargetCheck",
    "TransmittedForceBelow",
    "TuneResult",
    "load_spec",
    "target_from_dict",
    "tune_mount",
    "tune_plot",
]
