"""The single mount, in pipeline order.

:mod:`~mountctl.mount.params` (frozen parameter sets) and :mod:`~mountctl.mount.presets`
(the paper's Tables 2-3), the laws (:mod:`~mountctl.mount.rubber`,
:mod:`~mountctl.mount.friction`, :mod:`~mountctl.mount.laws`; beyond the paper, the chamber's
vapour-pressure floor :mod:`~mountctl.mount.cavitation` and the track's Womersley impedance
:mod:`~mountctl.mount.track_flow`), the python-control blocks
(:mod:`~mountctl.mount.blocks`) and their nonlinear channels (:mod:`~mountctl.mount.channels`),
the exact linear response (:mod:`~mountctl.mount.linear`) and the transfer functions K*(s) and
T(s) (:mod:`~mountctl.mount.transfer`), the dynamic stiffness, linear or by
harmonic balance (:mod:`~mountctl.mount.stiffness`), the results and their plots. The engine
on the mount is the engine wing's (:mod:`mountctl.engine`).

>>> from mountctl import mount
>>> m = mount.presets.yim2002_mount()
>>> res = mount.dynamic_stiffness(m, [5.0, 20.0], amplitude=1e-3, harmonics=3)
>>> res.options.symmetry, res.friction
(True, 'churchill')
"""

from . import cavitation, friction, laws, presets, rubber, track_flow
from .blocks import hydraulic_mount, mount_block, port_block, rubber_mount
from .channels import block_channels, mount_plant, nonlinear_channels
from .laws import (
    cage_force,
    equivalent_damping,
    loss_force,
    track_damping,
    track_velocity_for_damping,
)
from .linear import linear_dynamic_stiffness, linear_two_port_omega, transmissibility
from .params import Decoupler, HydraulicMount, RubberMount
from .plots import dynamic_stiffness_plot, stiffness_bode_plot, transmissibility_plot
from .results import DynamicStiffnessResult, TransmissibilityResult
from .rubber import DEFAULT_RUBBER
from .stiffness import dynamic_stiffness, nonlinear_dynamic_stiffness
from .transfer import stiffness_tf, transmissibility_tf

__all__ = [
    "DEFAULT_RUBBER",
    "Decoupler",
    "DynamicStiffnessResult",
    "HydraulicMount",
    "RubberMount",
    "TransmissibilityResult",
    "block_channels",
    "cage_force",
    "cavitation",
    "dynamic_stiffness",
    "dynamic_stiffness_plot",
    "equivalent_damping",
    "friction",
    "hydraulic_mount",
    "laws",
    "linear_dynamic_stiffness",
    "linear_two_port_omega",
    "loss_force",
    "mount_block",
    "mount_plant",
    "nonlinear_channels",
    "nonlinear_dynamic_stiffness",
    "port_block",
    "presets",
    "rubber",
    "rubber_mount",
    "stiffness_bode_plot",
    "stiffness_tf",
    "track_damping",
    "track_flow",
    "track_velocity_for_damping",
    "transmissibility",
    "transmissibility_plot",
    "transmissibility_tf",
]
