"""The engine: its crank train, the loads it puts on the block, and the engine on its mount.

The data flow, one module per step: the engine's parameters (:class:`Engine`, the paper's
Table 3), the crank train's inertia loads per omega^2 by engine order, exact or the paper's
force (:mod:`~mountctl.engine.crank_train`, eq. 9), the torques about the crankshaft: the
crank train's inertia torque and the firing torque (:mod:`~mountctl.engine.torque`), the
engine running on a crank-speed schedule in time, its shaking force and torque
(:mod:`~mountctl.engine.drive`), and the engine as a rigid mass on one mount, against
engine speed, linear or by harmonic balance (:mod:`~mountctl.engine.on_mount`, Figs. 5-6),
with its result and figure (:mod:`~mountctl.engine.results`, :mod:`~mountctl.engine.plots`).
The paper's engine is :func:`yim2002_engine` (Table 3), its crank train
:func:`yim2002_crank_train` (Table 4).

>>> import math
>>> import mountctl
>>> from mountctl import engine
>>> e = mountctl.presets.yim2002_engine()             # Table 3
>>> f = engine.shaking_force_harmonics(e, [3000.0], 1)  # N, harmonics of 2 x crank speed
>>> w = 2 * math.pi * 3000 / 60                       # rad/s
>>> round(float(f[0, 1].real) / (4 * e.reciprocating_mass * w**2 * e.crank_radius**2
...                               / e.rod_length), 12)  # eq. (9)
1.0
>>> res = engine.engine_response(mountctl.presets.yim2002_mount(), e, [1500.0])
>>> bool(res.transmitted_force[0] > 0)                # N
True
"""

from . import crank_train, drive, on_mount, torque
from .crank_train import FORCE_MODELS, CrankSeries, crank_train_series, shaking_force_harmonics
from .drive import EngineDrive, EngineTorque, run_up_drive
from .on_mount import engine_mass, engine_on_mount, engine_plant, engine_response
from .params import Engine
from .plots import engine_response_plot
from .presets import yim2002_crank_train, yim2002_engine
from .results import EngineResponseResult
from .torque import FiringTorque, inertia_torque_coefficient, torque_polynomials

__all__ = [
    "FORCE_MODELS",
    "CrankSeries",
    "Engine",
    "EngineDrive",
    "EngineResponseResult",
    "EngineTorque",
    "FiringTorque",
    "crank_train",
    "crank_train_series",
    "drive",
    "engine_mass",
    "engine_on_mount",
    "engine_plant",
    "engine_response",
    "engine_response_plot",
    "inertia_torque_coefficient",
    "on_mount",
    "run_up_drive",
    "shaking_force_harmonics",
    "torque",
    "torque_polynomials",
    "yim2002_crank_train",
    "yim2002_engine",
]
