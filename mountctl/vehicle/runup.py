"""Engine run-up: a slow linear sweep of the crank speed, and its steady-state references.

The shaking force of eq. (9) grows with omega^2 at twice the crank frequency; sweeping the
engine through 300-400 rpm crosses the engine-bounce resonance on the mount (11-12 Hz). A
sweep slow against the resonance's bandwidth is quasi-steady: the amplitude measured over a
few force cycles follows the steady-state curve, which is what the harmonic balance computes
(:func:`mountctl.engine_response`) and, for a linear model, the frequency response
|H(2 omega)| F(omega).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .._validate import iteration_limit, positive, speed_grid
from ..engine.drive import EngineDrive, run_up_drive
from ..engine.params import Engine
from ..mount.results import _Result, span
from .frequency import frequency_response
from .linear_sim import simulate_linear
from .nonlinear_sim import simulate_nonlinear
from .plots import run_up_plot
from .results import VehicleResponseData, signal_unit

__all__ = ["MAX_STEPS", "RunUpResult", "linear_steady_state", "run_up"]

MAX_STEPS = 10_000_000
"""Most output time steps of a run-up (80 MB per output)."""


@dataclass(frozen=True, eq=False, repr=False)
class RunUpResult(_Result):
    """Amplitudes along a run-up, window by window.

    Attributes
    ----------
    rpm : ndarray
        Mean crank speed of each window, rev/min.
    amplitude : dict of str to ndarray
        Half the peak-to-peak value of each output in each window (SI units).
    response : VehicleResponseData
        The time histories.
    drive : EngineDrive
        The engine sweep (rev/min at t = 0 and its rate, rev/min per s).
    cycles : int
        Force cycles per window.
    """

    rpm: np.ndarray
    amplitude: dict
    response: VehicleResponseData
    drive: EngineDrive
    cycles: int

    _plotter = staticmethod(run_up_plot)

    def _summary(self):
        return [
            f"system={self.response.sysname!r}, {self.cycles} force cycles per window",
            f"rpm: {span(self.rpm, 'rpm')}; outputs: {', '.join(self.amplitude)}",
        ]

    def _columns(self):
        cols = {"rpm": self.rpm}
        for name, a in self.amplitude.items():
            cols[f"amplitude_{name}_{signal_unit(name)}"] = a
        return cols

    def peak(self, output: str) -> tuple[float, float]:
        """(rpm, amplitude) of the largest windowed amplitude of ``output``."""
        a = self.amplitude[output]
        i = int(np.argmax(a))
        return float(self.rpm[i]), float(a[i])


def run_up(
    system,
    engine: Engine,
    rpm_start: float,
    rpm_end: float,
    duration: float,
    *,
    outputs=("z_engine", "f_mount"),
    dt: float = 1e-3,
    mounts=None,
    cycles: int = 2,
    options=None,
) -> RunUpResult:
    """Simulate a linear sweep of the engine speed and window the amplitudes.

    Parameters
    ----------
    system : control.StateSpace
        A model with the input ``f_engine``; with open channels (``track="open"``) it is
        simulated nonlinearly (give ``mounts``), otherwise linearly.
    engine : Engine
        Sets the shaking force of eq. (9).
    rpm_start, rpm_end : float
        rev/min.
    duration : float
        Length of the sweep, s.
    outputs : sequence of str
        Outputs whose amplitudes are measured.
    dt : float
        Output time step, s: at least 10 samples per period of the force at the highest
        speed (a coarser step raises a ValueError naming it), at most :data:`MAX_STEPS`
        steps.
    mounts : mapping of str to mount parameters, or one mount parameter set, optional
        For :func:`mountctl.vehicle.simulate_nonlinear`; given, the sweep is simulated
        nonlinearly, otherwise linearly.
    cycles : int
        Force cycles per window.
    options : SimulationOptions, optional
        Of the nonlinear integrator.

    Returns
    -------
    RunUpResult
    """
    drive = run_up_drive(engine, rpm_start, rpm_end, duration)
    duration, dt = positive("duration", duration), positive("dt", dt)
    cycles = iteration_limit(cycles, "cycles")
    f_max = drive.max_frequency(duration)
    if dt * f_max > 0.1:
        raise ValueError(
            f"dt = {dt!r} s samples the force at {f_max:.4g} Hz (twice the crank speed at "
            f"{max(drive.rpm_at([0.0, duration])):.6g} rev/min) {1 / (dt * f_max):.3g} times "
            "per period; give dt <= 1 / (10 f), at least 10 samples per period"
        )
    if duration / dt > MAX_STEPS:
        raise ValueError(
            f"duration / dt = {duration / dt:.3g} time steps is over the limit of {MAX_STEPS}"
        )
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    if mounts is not None:
        resp = simulate_nonlinear(system, t, mounts=mounts, engine=drive, options=options)
    else:
        resp = simulate_linear(system, t, engine=drive)
    # windows of `cycles` force periods: the force phase is 2 theta(t)
    theta = drive.omega0 * t + 0.5 * drive.alpha * t**2
    k = np.floor(2 * theta / (2 * math.pi * int(cycles))).astype(int)
    edges = np.flatnonzero(np.diff(k)) + 1
    bounds = list(itertools.pairwise(edges))
    if len(bounds) < 3:
        raise ValueError("the run-up is too short for three windows; lengthen duration")
    rpm = np.array([drive.rpm_at(t[a:b]).mean() for a, b in bounds])
    amp = {}
    for name in outputs:
        y = resp.outputs[name]
        amp[name] = np.array([0.5 * (y[a:b].max() - y[a:b].min()) for a, b in bounds])
    return RunUpResult(rpm=rpm, amplitude=amp, response=resp, drive=drive, cycles=int(cycles))


def linear_steady_state(system, engine: Engine, rpm, output: str) -> np.ndarray:
    """Steady-state amplitude of ``output`` under the engine force: |H(2 f_crank)| F(rpm).

    Parameters
    ----------
    system : control.StateSpace
        A linear model (closed channels) with the input ``f_engine``.
    engine : Engine
        Sets the force amplitude F = 4 M_p omega^2 R^2 / L (eq. 9).
    rpm : array_like
        Crank speeds, rev/min.
    output : str
        Output name (SI units).

    Returns
    -------
    ndarray
        Amplitude of ``output`` at each speed (its SI unit).

    Examples
    --------
    >>> from mountctl import presets, vehicle
    >>> engine = presets.yim2002_engine()
    >>> sys = vehicle.engine_on_mount(engine, presets.yim2002_rubber_mount())
    >>> z = linear_steady_state(sys, engine, [300.0, 350.0, 400.0], "z_engine")
    >>> z.shape, bool(z.max() > 0.0)
    ((3,), True)
    """
    rpm = speed_grid(rpm, "rpm", allow_zero=True)
    tr = frequency_response(system, "f_engine", output, 2 * rpm / 60.0)
    return tr.magnitude * engine.shaking_force_amplitude(rpm)
