"""The sampled inputs of the time simulations, and the engine drive they are checked against.

Sampled inputs (road heights under the wheels from :func:`mountctl.road.road_inputs`, any
other named input) on a uniform time grid are interpolated between the time points by the
not-a-knot cubic spline through the samples (C2, so that the integrators need not restart at
every sample; CasADi's ``bspline`` interpolant and ``scipy.interpolate.CubicSpline`` are the
same spline). The engine runs as an :class:`~mountctl.engine.drive.EngineDrive`, generated
exactly from the crank speed (:mod:`mountctl.engine.drive`).

Inputs not given are zero, so the motion is about static equilibrium (the ``gravity`` input
is 0).
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from ..engine.drive import EngineDrive

__all__: list[str] = []


# ----------------------------------------------------------------------------------------
# Sampled inputs (private to the simulation modules)
# ----------------------------------------------------------------------------------------


def _sampled_inputs(system, t, road, inputs, engine) -> dict:
    """The sampled inputs by name, validated against the time grid and the system's inputs.

    Also checks the engine drive (its input exists, is not sampled too, and its speed stays
    non-negative over the grid).
    """
    given = {}
    for src in (road or {}), (inputs or {}):
        for name, val in src.items():
            if name in given:
                raise ValueError(f"input {name!r} is given twice")
            arr = np.asarray(val, dtype=float)
            if arr.shape != t.shape:
                raise ValueError(
                    f"input {name!r} must have the shape of time {t.shape}, got {arr.shape}"
                )
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"input {name!r} is not finite")
            given[name] = arr
    labels = system.input_labels
    for name in given:
        if name not in labels:
            raise ValueError(f"system {system.name!r} has no input {name!r}; inputs: {labels}")
    if engine is not None:
        if not isinstance(engine, EngineDrive):
            raise ValueError(f"engine must be an EngineDrive, got {engine!r}")
        if engine.input not in labels:
            raise ValueError(f"system {system.name!r} has no input {engine.input!r}")
        if engine.input in given:
            raise ValueError(f"input {engine.input!r} is given both sampled and as the engine")
        engine.rpm_at(t - t[0])  # validates the speed range
    return given


def _input_splines(t, given) -> dict:
    """The not-a-knot cubic spline through each sampled input, in time from ``t[0]``."""
    return {name: CubicSpline(t - t[0], arr) for name, arr in given.items()}
