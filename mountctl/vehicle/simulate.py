"""Time simulation of the vehicle models: linear (python-control) and nonlinear (CasADi).

The stages, one module each:

:mod:`~mountctl.vehicle.sampled_inputs`
    the excitation both solvers share: sampled inputs (road heights from
    :func:`mountctl.road.road_inputs`, any other named input) through their cubic spline,
    and the engine's shaking force :class:`EngineDrive` generated exactly from the crank
    speed (constant, or a linear run-up, :func:`run_up_drive`), and the engine's torque
    about its crank axis :class:`EngineTorque`, a sampled input in the drive's phase;
:mod:`~mountctl.vehicle.results`
    :class:`SimulationOptions` of the nonlinear integrator and the :class:`VehicleResponseData`
    both solvers return;
:mod:`~mountctl.vehicle.linear_sim`
    :func:`simulate_linear`, ``control.forced_response`` on a refined grid;
:mod:`~mountctl.vehicle.nonlinear_sim`
    :func:`simulate_nonlinear`, the Lur'e partition of a system built with ``track="open"``
    (:func:`mountctl.nonlinear.lure.lure_partition`) with the mounts' laws closed in a
    compiled integrator (:mod:`~mountctl.vehicle.explicit`, :mod:`~mountctl.vehicle.implicit`),
    and :func:`nonlinear_iosys`, the same model as a
    ``control.nlsys`` (the reference of the tests).

This module gathers their public names.

Examples
--------
>>> import numpy as np
>>> from mountctl import presets, vehicle
>>> engine, mount = presets.yim2002_engine(), presets.yim2002_mount()
>>> sys = vehicle.engine_on_mount(engine, mount)
>>> t = np.arange(0.0, 0.5, 1e-3)
>>> res = simulate_linear(sys, t, engine=EngineDrive(engine, 1500.0))
>>> res.input_labels, float(np.max(np.abs(res.inputs["gravity"])))  # gravity not applied
(['f_engine', 'gravity'], 0.0)
"""

from ..engine.drive import EngineDrive, EngineTorque, run_up_drive
from .linear_sim import simulate_linear
from .nonlinear_sim import nonlinear_iosys, simulate_nonlinear
from .results import SimulationOptions, VehicleResponseData

__all__ = [
    "EngineDrive",
    "EngineTorque",
    "SimulationOptions",
    "VehicleResponseData",
    "nonlinear_iosys",
    "run_up_drive",
    "simulate_linear",
    "simulate_nonlinear",
]
