"""The powertrain on its mounts: a 6-DOF rigid body on three-directional mounts.

The data flow, one module per step: the geometry of the rigid body (:mod:`.geometry`), the
parameters (:class:`Mount` in :mod:`.mounts`, :class:`Powertrain` in :mod:`.model`, holding
the crank train as the package's one engine class :class:`mountctl.engine.params.Engine`; the
paper's Table 4 in :func:`yim2002_powertrain`), the mounts' dynamic stiffness
(:func:`mount_stiffness`, :func:`stiffness_matrix`, :func:`static_deflection`), the modes
with their energy distribution, torque roll axis and elastic centre (:func:`modes`), the
engine's loads at the CG (:func:`engine_excitation`, built on the engine wing's crank-slider
series and torques about the crank axis, :mod:`mountctl.engine`), the LTI blocks
(:func:`rigid_body_block`, :func:`mount_block_3d`, :func:`powertrain_block`,
:func:`powertrain_channels`), the steady-state response to each engine order
(:func:`order_response`: a batched linear solve, or with the hydraulic mounts' nonlinear
tracks the harmonic balance of the open block), results and plots. The parameters are data:
every analysis is a function that takes them.

>>> from mountctl.powertrain import engine_excitation, modes, order_response
>>> from mountctl.powertrain import yim2002_powertrain
>>> pt = yim2002_powertrain("rubber")
>>> res = modes(pt)
>>> res.dominant[3], float(round(res.frequencies[3], 2))  # heave: 75 kg on 393 N/mm
('z', 11.52)
>>> round(pt.crank_train.reciprocating_mass, 2)  # Table 3's M_p from Table 4
1.67
>>> resp = order_response(pt, [1500.0, 3000.0], engine_excitation(pt, orders=(2,)))
>>> [round(float(f), 1) for f in resp.total_transmitted_force[0, :, 2]]  # N, vertical
[120.8, 115.9]
"""

from .blocks import (
    CG_INPUTS,
    CG_OUTPUTS,
    mount_block_3d,
    powertrain_block,
    powertrain_channels,
    rigid_body_block,
)
from .excitation import EngineExcitation, engine_excitation
from .model import COORDINATES, Powertrain, crank_train
from .modes import elastic_centre, modes, torque_roll_axis
from .mounts import Mount
from .plots import energy_plot, order_response_plot
from .presets import (
    DEFAULT_LAYOUT,
    default_mounts,
    table4_inertia,
    yim2002_inertia,
    yim2002_powertrain,
)
from .response import order_response
from .results import ModesResult, OrderResponseResult
from .stiffness import mount_stiffness, static_deflection, stiffness_matrix

__all__ = [
    "CG_INPUTS",
    "CG_OUTPUTS",
    "COORDINATES",
    "DEFAULT_LAYOUT",
    "EngineExcitation",
    "ModesResult",
    "Mount",
    "OrderResponseResult",
    "Powertrain",
    "crank_train",
    "default_mounts",
    "elastic_centre",
    "energy_plot",
    "engine_excitation",
    "modes",
    "mount_block_3d",
    "mount_stiffness",
    "order_response",
    "order_response_plot",
    "powertrain_block",
    "powertrain_channels",
    "rigid_body_block",
    "static_deflection",
    "stiffness_matrix",
    "table4_inertia",
    "torque_roll_axis",
    "yim2002_inertia",
    "yim2002_powertrain",
]
