"""mountctl: dynamic analysis of rubber and hydraulic engine mounts.

The package follows the data flow of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic
Analysis of Hydraulic Engine Mount System*:

1. parameter sets, frozen and in SI units (:mod:`mountctl.mount.params`), and the paper's
   tables (:mod:`mountctl.presets`);
2. the mount's laws and its python-control blocks (:mod:`mountctl.mount`);
3. the exact linear response, then the amplitude-dependent one by harmonic balance on the
   generic Lur'e machinery (:mod:`mountctl.nonlinear`);
4. the engine on the mount (eq. 9), the powertrain (:mod:`mountctl.powertrain`) and the
   vehicle over a road (:mod:`mountctl.vehicle`, :mod:`mountctl.road`,
   :mod:`mountctl.comfort`);
5. the main rubber by finite elements (:mod:`mountctl.fe`), and the paper's studies
   (:mod:`mountctl.studies`, run by ``mountctl reproduce``).

>>> import mountctl
>>> mount = mountctl.presets.yim2002_mount()          # Tables 2-3, SI units
>>> round(mount.fluid_resonance_hz, 2)                # Hz
11.11
>>> res = mountctl.dynamic_stiffness(mount, [0.0, 1e4])
>>> [round(k / 1e3) for k in res.stiffness[0].real]  # N/mm: K_m at 0 Hz, K_m + K_b at high f
[393, 503]
>>> block = mountctl.hydraulic_mount(mount)           # python-control two-port
>>> block.input_labels
['x_top', 'v_top', 'x_base', 'v_base']
>>> hb = mountctl.dynamic_stiffness(mount, [10.0], amplitude=1e-3, harmonics=5)
>>> hb.method, hb.harmonics
('harmonic balance', 5)
>>> engine = mountctl.presets.yim2002_engine()        # Table 3
>>> run = mountctl.engine_response(mount, engine, [1500.0])
>>> bool(run.transmitted_force[0] > 0)                # N
True
"""

import sys as _sys

from . import _compat as _compat
from . import (
    comfort,
    fe,
    mount,
    nonlinear,
    powertrain,
    presets,
    road,
    vehicle,
)
from ._version import __version__
from .io import load_toml
from .mount import (
    Decoupler,
    DynamicStiffnessResult,
    Engine,
    HydraulicMount,
    RubberMount,
    TransmissibilityResult,
    dynamic_stiffness,
    dynamic_stiffness_plot,
    engine_response,
    engine_response_plot,
    equivalent_damping,
    friction,
    hydraulic_mount,
    linear_dynamic_stiffness,
    linear_two_port,
    mount_block,
    rubber,
    rubber_mount,
    track_damping,
    track_velocity_for_damping,
    transmissibility,
    transmissibility_plot,
)
from .mount import blocks as _blocks
from .mount import channels as _channels
from .mount import engine as _engine
from .mount import laws as _laws
from .mount import linear as _linear
from .mount import params as _params
from .mount import plots as _plots
from .mount import results as _results
from .mount import stiffness as _stiffness
from .nonlinear import describing as _describing
from .nonlinear import harmonic_balance as _harmonic_balance
from .nonlinear import lure as _lure

_OLD = _compat.install(
    __name__,
    {
        # public modules of the flat layout: their names stay, without a warning
        "channels": (
            (_channels, _laws, _describing),
            ["Channel", "cage_force", "cage_small_signal_stiffness", "first_harmonic_gain",
             "nonlinear_channels"],
            False,
        ),
        "harmonic_balance": (
            (_harmonic_balance, _describing, _channels, _stiffness),
            ["HBOptions", "PeriodicSolution", "describing_function", "mount_plant",
             "nonlinear_dynamic_stiffness", "solve_periodic"],
            False,
        ),
        "track": (
            (_laws,),
            ["PAPER_TRACK_DAMPING", "TRACK_DAMPING_METHODS", "equivalent_damping", "loss_force",
             "track_damping", "track_velocity_for_damping"],
            False,
        ),
        # internal modules of the flat layout: a DeprecationWarning names the new place
        "blocks": ((_blocks,), _blocks.__all__, True),
        "engine": ((_engine, _results), _engine.__all__, True),
        "frequency": (
            (_linear, _results),
            ["DynamicStiffnessResult", "TransmissibilityResult", "linear_dynamic_stiffness",
             "linear_two_port", "transmissibility"],
            True,
        ),
        "lure": ((_lure,), ["LurePlant"], True),
        "params": ((_params,), _params.__all__, True),
        "plots": ((_plots,), _plots.__all__, True),
        "stiffness": ((_stiffness,), ["dynamic_stiffness"], True),
    },
)  # fmt: skip
_sys.modules[f"{__name__}.friction"] = friction
_sys.modules[f"{__name__}.rubber"] = rubber
channels = _OLD["channels"]
harmonic_balance = _OLD["harmonic_balance"]
track = _OLD["track"]

__all__ = [
    "Decoupler",
    "DynamicStiffnessResult",
    "Engine",
    "HydraulicMount",
    "RubberMount",
    "TransmissibilityResult",
    "__version__",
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
    "mount",
    "mount_block",
    "nonlinear",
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
