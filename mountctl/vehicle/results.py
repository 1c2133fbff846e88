"""Options and results of the vehicle time simulations.

:class:`SimulationOptions` holds the settings of the nonlinear (CasADi/SUNDIALS) integrator;
:class:`TimeResponse` the time histories of either solver, with the excitation applied and
the solver's details, and the statistics of ride comfort (RMS, ISO 2631 weighted RMS, PSD).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.signal import welch

from .._validate import nonnegative, positive
from ..comfort import rms, weighted_rms

__all__ = ["SimulationOptions", "TimeResponse"]


@dataclass(frozen=True)
class SimulationOptions:
    """Options of the nonlinear (CasADi) integrator.

    Attributes
    ----------
    integrator : {"cvodes", "idas"}
        SUNDIALS solver (both BDF with the exact Jacobian).
    reltol, abstol : float
        Tolerances (abstol in the state units: m, m/s, N for the road states...).
    max_num_steps : int
        Step limit between two output points.
    max_step : float or None
        Largest step, s; ``None`` takes the output interval, so that no sampled input
        (a short bump) is stepped over.

    Examples
    --------
    >>> SimulationOptions(reltol=1e-8).integrator
    'cvodes'
    """

    integrator: str = "cvodes"
    reltol: float = 1e-6
    abstol: float = 1e-9
    max_num_steps: int = 20000
    max_step: float | None = None

    def __post_init__(self):
        if self.integrator not in ("cvodes", "idas"):
            raise ValueError(f"integrator must be 'cvodes' or 'idas', got {self.integrator!r}")
        positive("reltol", self.reltol)
        positive("abstol", self.abstol)
        positive("max_num_steps", self.max_num_steps)
        if self.max_step is not None:
            positive("max_step", self.max_step)


@dataclass(frozen=True, eq=False)
class TimeResponse:
    """Time histories of a vehicle simulation.

    Attributes
    ----------
    time : ndarray
        Output times, s.
    outputs : dict of str to ndarray
        Every output of the system, SI units (see the builder's docstring).
    inputs : dict of str to ndarray
        The excitation actually applied: sampled inputs and the engine force.
    states : ndarray (n_states, n_time)
        The state trajectory (units of each state: m, m/s, N, ...).
    state_labels : list of str
        Names of the states, in the system's order.
    method : str
        ``"linear"`` (python-control) or ``"nonlinear"`` (CasADi) or ``"nlsys"``.
    system : str
        Name of the simulated system.
    options : dict
        Solver and excitation details.
    """

    time: np.ndarray
    outputs: dict
    inputs: dict
    states: np.ndarray
    state_labels: list
    method: str
    system: str
    options: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.outputs:
            raise KeyError(f"no output {name!r}; outputs are {sorted(self.outputs)}")
        return self.outputs[name]

    def _mask(self, transient: float):
        keep = self.time >= self.time[0] + nonnegative("transient", transient)
        if keep.sum() < 2:
            raise ValueError(f"transient = {transient!r} s leaves fewer than two samples")
        return keep

    def rms(self, name: str, *, transient: float = 0.0) -> float:
        """RMS of an output over ``t >= t0 + transient``."""
        return rms(self.time, self[name], transient=transient)

    def peak(self, name: str, *, transient: float = 0.0) -> float:
        """max |output| over ``t >= t0 + transient``."""
        return float(np.max(np.abs(self[name][self._mask(transient)])))

    def weighted_rms(self, name: str, weighting: str = "Wk", *, transient: float = 0.0):
        """ISO 2631 frequency-weighted RMS of an acceleration output, m/s^2."""
        return weighted_rms(self.time, self[name], weighting, transient=transient)

    def psd(self, name: str, *, transient: float = 0.0, segment: float = 4.0):
        """One-sided PSD (Welch, Hann windows of ``segment`` s, 50 % overlap): (freq, psd)."""
        keep = self._mask(transient)
        dt = float(self.time[1] - self.time[0])
        x = self[name][keep]
        nper = min(x.size, max(8, round(positive("segment", segment) / dt)))
        return welch(x, fs=1.0 / dt, nperseg=nper)


def _time_response(system, t, x, u_full, given, engine_force, method, options):
    """The :class:`TimeResponse` of states ``x`` under the full input matrix ``u_full``."""
    y = system.C @ x + system.D @ u_full
    outputs = {name: y[i] for i, name in enumerate(system.output_labels)}
    inputs = dict(given)
    if engine_force is not None:
        inputs[engine_force[0]] = engine_force[1]
    return TimeResponse(
        time=t,
        outputs=outputs,
        inputs=inputs,
        states=x,
        state_labels=list(system.state_labels),
        method=method,
        system=system.name,
        options=options,
    )
