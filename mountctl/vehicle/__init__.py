"""Vehicle models around the mounts (paper Section V): quarter car, half car, full vehicle.

The data flow: default parameters (:mod:`~mountctl.vehicle.params`), building blocks
(:mod:`mountctl.bodies`, :func:`mountctl.mount.blocks.mount_block`) wired by signal name into
the models (:func:`quarter_car`, :func:`engine_on_mount`, :func:`half_car`,
:func:`full_vehicle`), then frequency responses (:mod:`~mountctl.vehicle.frequency`) and time
simulation (:mod:`~mountctl.vehicle.simulate`): the excitation (:class:`EngineDrive`, sampled
road inputs), :func:`simulate_linear` with python-control, :func:`simulate_nonlinear` with a
compiled Dormand–Prince scheme (CVODES for stiff models) on the Lur'e partition of
:mod:`mountctl.nonlinear.lure`, both returning a :class:`VehicleResponseData` (a
``control.TimeResponseData``); run-ups (:func:`run_up`) and plots (:mod:`~mountctl.vehicle.plots`).
Road inputs are in :mod:`mountctl.road`, ride comfort in :mod:`mountctl.vehicle.comfort`.

A model built with ``track="open"`` leaves each hydraulic mount's nonlinear channels open, named
after the mount block (``f_track_mount``/``v_chamber_mount`` for the quarter car);
:func:`simulate_nonlinear` closes them with the mounts' laws:

>>> from dataclasses import asdict
>>> import numpy as np
>>> import mountctl
>>> from mountctl import road, vehicle
>>> engine, mount = mountctl.presets.yim2002_engine(), mountctl.presets.yim2002_mount()
>>> qc = vehicle.quarter_car(**asdict(vehicle.default_quarter_car()), engine=engine,
...                          mount=mount, track="open")
>>> qc.input_labels
['z_road', 'gravity', 'f_engine', 'f_track_mount']
>>> t = np.arange(0.0, 2.0, 1e-3)
>>> z = road.road_inputs(road.Bump(0.02, 0.5), t, road.PAPER_SPEED)
>>> res = vehicle.simulate_nonlinear(qc, t, mounts={"mount": mount}, road=z)
>>> bool(res.peak("a_engine") > res.peak("a_body") > 0)
True
"""

from . import plots
from .blocks import point_mass, rigid_body, spring_damper, tyre_spring
from .frequency import (
    FrequencyResponseResult,
    frequency_response,
    road_psd_response,
    road_transfer,
    vehicle_transfers,
)
from .full import CORNERS, full_vehicle
from .half import half_car, mount_names
from .params import (
    Corner,
    FullVehicleParams,
    HalfCarParams,
    PitchPlaneEngine,
    QuarterCarParams,
    default_full_vehicle,
    default_half_car,
    default_half_car_engine,
    default_quarter_car,
)
from .quarter import engine_on_mount, quarter_car
from .runup import RunUpResult, linear_steady_state, run_up
from .simulate import (
    EngineDrive,
    EngineTorque,
    SimulationOptions,
    VehicleResponseData,
    nonlinear_iosys,
    run_up_drive,
    simulate_linear,
    simulate_nonlinear,
)

__all__ = [
    "CORNERS",
    "Corner",
    "EngineDrive",
    "EngineTorque",
    "FrequencyResponseResult",
    "FullVehicleParams",
    "HalfCarParams",
    "PitchPlaneEngine",
    "QuarterCarParams",
    "RunUpResult",
    "SimulationOptions",
    "VehicleResponseData",
    "default_full_vehicle",
    "default_half_car",
    "default_half_car_engine",
    "default_quarter_car",
    "engine_on_mount",
    "frequency_response",
    "full_vehicle",
    "half_car",
    "linear_steady_state",
    "mount_names",
    "nonlinear_iosys",
    "plots",
    "point_mass",
    "quarter_car",
    "rigid_body",
    "road_psd_response",
    "road_transfer",
    "run_up",
    "run_up_drive",
    "simulate_linear",
    "simulate_nonlinear",
    "spring_damper",
    "tyre_spring",
    "vehicle_transfers",
]
