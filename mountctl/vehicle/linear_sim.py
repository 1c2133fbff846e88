"""Linear time simulation of the vehicle models with python-control.

``control.forced_response`` (exact for piecewise-linear inputs) on a grid refined so that every
engine-force period has at least ``samples_per_period`` points and every sample interval at
least ``input_refine`` points of the sampled inputs' cubic spline.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import control as ct
import numpy as np

from .._validate import finite_output, positive, time_grid
from ..engine.drive import EngineDrive
from ..mount.params import HydraulicMount, RubberMount
from ._assembly import open_channel_inputs
from .results import VehicleResponseData, _recorded_mounts, _time_response
from .sampled_inputs import _input_splines, _sampled_inputs

__all__ = ["simulate_linear"]


def simulate_linear(
    system,
    time,
    *,
    road: Mapping | None = None,
    engine: EngineDrive | None = None,
    inputs: Mapping | None = None,
    mounts: Mapping | None = None,
    samples_per_period: int = 100,
    input_refine: int = 4,
) -> VehicleResponseData:
    """Linear time response with python-control (``control.forced_response``).

    Parameters
    ----------
    system : control.StateSpace
        A closed vehicle model (no open nonlinear channels), e.g.
        :func:`mountctl.vehicle.quarter_car`.
    time : array_like
        Uniformly spaced output times, s.
    road : mapping of str to array, optional
        Road heights (m) at the ``time`` points by input name, e.g. from
        :func:`mountctl.road.road_inputs`.
    engine : EngineDrive, optional
        The engine's shaking force, generated on the refined grid.
    inputs : mapping of str to array, optional
        Any other sampled inputs.
    mounts : mapping of str to mount parameters, optional
        The mounts by block name (``{"mount": params}`` for the quarter car), for the
        validity numbers of the hydraulic ones
        (:meth:`~mountctl.vehicle.results.VehicleResponseData.track_flow`).
        ``None`` (default): the mounts the builder recorded (``system.params["mounts"]``:
        every builder of :mod:`mountctl.vehicle` records its mounts), none if it recorded
        none; the track flow of a system with chamber states of a mount not recorded raises
        rather than judge less than the system holds.
    samples_per_period : int
        Minimum samples per engine-force period of the internal grid (the linear
        interpolation of ``forced_response`` then changes the response by about
        (2 pi / n)^2 / 12, 3e-4 for 100).
    input_refine : int
        Minimum internal points per sample interval of the sampled inputs' spline.

    Returns
    -------
    VehicleResponseData
        A ``control.TimeResponseData`` with named signals; ``options`` records the solver and
        the grid refinement, ``mounts`` the mounts whose track flow
        :meth:`~mountctl.vehicle.results.VehicleResponseData.validity` judges against the
        model's limits (the linear simulation warns of no limit itself: ``validity()``
        reports every kind, cavitation among them).

    Examples
    --------
    The classic quarter car on a 2 cm bump at 8 m/s:

    >>> import numpy as np
    >>> from mountctl import road, vehicle
    >>> qc = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3)
    >>> t = np.arange(0.0, 2.0, 2e-3)
    >>> z = road.road_inputs(road.Bump(0.02, 0.5), t, 8.0)
    >>> res = simulate_linear(qc, t, road=z)
    >>> bool(res.peak("z_body") > 0.0), res.method
    (True, 'linear')
    """
    t = time_grid(time)
    given = _sampled_inputs(system, t, road, inputs, engine)
    open_ch = open_channel_inputs(system)
    if open_ch:
        raise ValueError(
            f"system {system.name!r} has open nonlinear channels {open_ch}: build it with a "
            "closed track for a linear simulation, or use simulate_nonlinear"
        )
    labels = system.input_labels
    dt = t[1] - t[0]
    refine = int(positive("input_refine", input_refine)) if given else 1
    if engine is not None:
        f_max = engine.max_frequency(t[-1] - t[0])
        n_pp = positive("samples_per_period", samples_per_period)
        refine = max(refine, math.ceil(dt * f_max * n_pp))
    tf = dt / refine * np.arange((t.size - 1) * refine + 1)
    u = np.zeros((len(labels), tf.size))
    for name, spline in _input_splines(t, given).items():
        u[labels.index(name)] = spline(tf)
    if engine is not None:
        u[labels.index(engine.input)] = engine.force(tf)
    resp = ct.forced_response(system, tf, u, return_x=True)
    x = np.atleast_2d(resp.states)[:, ::refine]
    finite_output(
        x, "the linear simulation", [("state", system.state_labels, ""), ("time", t, "s")]
    )
    return _time_response(
        system,
        t,
        x,
        u[:, ::refine],
        "linear",
        {"solver": "control.forced_response", "refine": refine},
        _recorded_mounts(system) if mounts is None else _given_mounts(mounts),
    )


def _given_mounts(mounts) -> dict:
    """``mounts`` as a dict, refused unless it maps names to mount parameter sets."""
    if not isinstance(mounts, Mapping) or not all(
        isinstance(m, HydraulicMount | RubberMount) for m in mounts.values()
    ):
        raise ValueError(f"mounts must map mount block names to mount parameters, got {mounts!r}")
    return dict(mounts)
