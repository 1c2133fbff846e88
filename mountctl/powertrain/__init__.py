"""The powertrain on its mounts: a 6-DOF rigid body on three-directional mounts.

The data flow: parameters (:class:`Mount`, :class:`CrankTrain`, :class:`Powertrain`; the
paper's Table 4 in :func:`yim2002_powertrain`), analyses (:func:`modes` with the energy
distribution, torque roll axis and elastic centre; :func:`engine_excitation` and
:func:`forced_response`), LTI blocks for the vehicle model (:func:`rigid_body_block`,
:func:`mount_block_3d`, :func:`powertrain_block`) and plots.

>>> from mountctl.powertrain import yim2002_powertrain
>>> pt = yim2002_powertrain("rubber")
>>> res = pt.modes()
>>> res.dominant[3], float(round(res.frequencies[3], 2))  # heave: 75 kg on 393 N/mm
('z', 11.52)
>>> round(pt.crank_train.reciprocating_mass, 2)  # Table 3's M_p from Table 4
1.67
"""

from .blocks import (
    CG_INPUTS,
    CG_OUTPUTS,
    mount_block_3d,
    powertrain_block,
    powertrain_channels,
    rigid_body_block,
)
from .excitation import CrankSeries, EngineExcitation, crank_train_series, engine_excitation
from .model import COORDINATES, CrankTrain, Mount, Powertrain
from .modes import ModesResult, elastic_centre, modes, torque_roll_axis
from .plots import energy_plot, forced_response_plot
from .presets import (
    DEFAULT_LAYOUT,
    default_mounts,
    table4_inertia,
    yim2002_crank_train,
    yim2002_inertia,
    yim2002_powertrain,
)
from .response import ForcedResponseResult, forced_response

__all__ = [
    "CG_INPUTS",
    "CG_OUTPUTS",
    "COORDINATES",
    "DEFAULT_LAYOUT",
    "CrankSeries",
    "CrankTrain",
    "EngineExcitation",
    "ForcedResponseResult",
    "ModesResult",
    "Mount",
    "Powertrain",
    "crank_train_series",
    "default_mounts",
    "elastic_centre",
    "energy_plot",
    "engine_excitation",
    "forced_response",
    "forced_response_plot",
    "modes",
    "mount_block_3d",
    "powertrain_block",
    "powertrain_channels",
    "rigid_body_block",
    "table4_inertia",
    "torque_roll_axis",
    "yim2002_crank_train",
    "yim2002_inertia",
    "yim2002_powertrain",
]
