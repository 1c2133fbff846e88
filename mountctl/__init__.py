"""mountctl: dynamic analysis of rubber and hydraulic engine mounts.

The data flow follows Yim, Choi, Lee, *A Computer Simulation Method for Dynamic Analysis of
Hydraulic Engine Mount System*: parameter sets (:mod:`mountctl.params`,
:mod:`mountctl.presets`), then models (:mod:`mountctl.blocks`: python-control two-ports), then
solvers (:mod:`mountctl.frequency`, :mod:`mountctl.harmonic_balance`), then results and plots.

>>> import mountctl
>>> mount = mountctl.presets.yim2002_mount()
>>> round(mount.fluid_resonance_hz, 2)
11.11
>>> res = mountctl.dynamic_stiffness(mount, [0.0, 1e4])
>>> [round(k / 1e3) for k in res.stiffness[0].real]  # N/mm: K_m at 0 Hz, K_m + K_b at high f
[393, 503]
>>> block = mountctl.hydraulic_mount(mount)
>>> block.input_labels
['x_top', 'v_top', 'x_base', 'v_base']
"""

from . import (
    channels,
    comfort,
    fe,
    friction,
    harmonic_balance,
    powertrain,
    presets,
    road,
    rubber,
    track,
    vehicle,
)
from .blocks import hydraulic_mount, mount_block, rubber_mount
from .engine import engine_response
from .frequency import (
    DynamicStiffnessResult,
    TransmissibilityResult,
    linear_dynamic_stiffness,
    linear_two_port,
    transmissibility,
)
from .io import load_toml
from .params import Decoupler, Engine, HydraulicMount, RubberMount
from .plots import dynamic_stiffness_plot, engine_response_plot, transmissibility_plot
from .stiffness import dynamic_stiffness
from .track import equivalent_damping, track_damping, track_velocity_for_damping

__version__ = "0.1.0"

__all__ = [
    "Decoupler",
    "DynamicStiffnessResult",
    "Engine",
    "HydraulicMount",
    "RubberMount",
    "TransmissibilityResult",
    "channels",
    "comfort",
    "dynamic_stiffness",
    "dynamic_stiffness_plot",
    "engine_response",
    "engine_response_plot",
    "equivalent_damping",
    "fe",
    "friction",
    "harmonic_balance",
    "hydraulic_mount",
    "linear_dynamic_stiffness",
    "linear_two_port",
    "load_toml",
    "mount_block",
    "powertrain",
    "presets",
    "road",
    "rubber",
    "rubber_mount",
    "track",
    "track_damping",
    "track_velocity_for_damping",
    "transmissibility",
    "transmissibility_plot",
    "vehicle",
]
