"""mountctl: dynamic analysis of rubber and hydraulic engine mounts.

The package follows the data flow of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic
Analysis of Hydraulic Engine Mount System*:

1. parameter sets, frozen and in SI units (:mod:`mountctl.mount.params`), and the paper's
   tables (:mod:`mountctl.presets`);
2. the mount's laws and its python-control blocks (:mod:`mountctl.mount`);
3. the exact linear response, then the amplitude-dependent one by harmonic balance on the
   generic Lur'e machinery (:mod:`mountctl.nonlinear`);
4. the engine and the engine on the mount (eq. 9, :mod:`mountctl.engine`), the powertrain
   (:mod:`mountctl.powertrain`) and the vehicle over a road (:mod:`mountctl.vehicle`,
   :mod:`mountctl.road`, ride comfort in :mod:`mountctl.vehicle.comfort`);
5. the main rubber by finite elements (:mod:`mountctl.fe`);
6. fitting a mount to test-rig data (:mod:`mountctl.identify`), tuning a design to targets
   (:mod:`mountctl.design`) and sweeps over many designs (:mod:`mountctl.sweeps`);
7. on top, the paper's studies (:mod:`mountctl.studies`, run by ``mountctl reproduce``) and
   the command line (:mod:`mountctl.cli`), which no library module imports.

``import mountctl`` imports the subpackages and the names below with them (python-control,
CasADi, scikit-fem and matplotlib included); ``mountctl --version`` answers without loading them.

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

import contextlib
import os
import sys

import mountctl_cli

# ``python -m mountctl`` imports the package before its command line runs: a Ctrl-C during these
# imports is held until they end (a KeyboardInterrupt inside a native library's loading can
# abort the interpreter), then ends the command as at any later moment: one line, status 130
# (os._exit: nothing half-loaded runs on). A second Ctrl-C raises at once. A program that
# imports the package keeps its own KeyboardInterrupt.
_COMMAND = sys.argv[:1] == ["-m"]
try:
    with mountctl_cli.deferred_interrupt() if _COMMAND else contextlib.nullcontext([]) as _held:
        from . import (
            active,
            design,
            engine,
            fe,
            identify,
            mount,
            nonlinear,
            powertrain,
            presets,
            road,
            sweeps,
            vehicle,
        )
        from ._version import __version__
        from .engine import (
            Engine,
            engine_response,
            engine_response_plot,
        )
        from .errors import ConvergenceError
        from .io import load_toml, save_toml
        from .mount import (
            Decoupler,
            DynamicStiffnessResult,
            HydraulicMount,
            RubberMount,
            TransmissibilityResult,
            dynamic_stiffness,
            dynamic_stiffness_plot,
            equivalent_damping,
            hydraulic_mount,
            linear_dynamic_stiffness,
            mount_block,
            rubber_mount,
            stiffness_tf,
            track_damping,
            track_velocity_for_damping,
            transmissibility,
            transmissibility_plot,
            transmissibility_tf,
        )
        from .sweeps import sweep
        from .warnings import CavitationWarning
except KeyboardInterrupt:
    if not _COMMAND:
        raise
    _held = [True]
if _COMMAND and _held:
    print("mountctl: interrupted", file=sys.stderr, flush=True)
    os._exit(130)

__all__ = [
    "CavitationWarning",
    "ConvergenceError",
    "Decoupler",
    "DynamicStiffnessResult",
    "Engine",
    "HydraulicMount",
    "RubberMount",
    "TransmissibilityResult",
    "__version__",
    "active",
    "design",
    "dynamic_stiffness",
    "dynamic_stiffness_plot",
    "engine",
    "engine_response",
    "engine_response_plot",
    "equivalent_damping",
    "fe",
    "hydraulic_mount",
    "identify",
    "linear_dynamic_stiffness",
    "load_toml",
    "mount",
    "mount_block",
    "nonlinear",
    "powertrain",
    "presets",
    "road",
    "rubber_mount",
    "save_toml",
    "stiffness_tf",
    "sweep",
    "sweeps",
    "track_damping",
    "track_velocity_for_damping",
    "transmissibility",
    "transmissibility_plot",
    "transmissibility_tf",
    "vehicle",
]
