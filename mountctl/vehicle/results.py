"""Options and results of the vehicle time simulations.

:class:`SimulationOptions` holds the settings of the nonlinear (compiled) integrators;
:class:`TimeResponse` the time histories of either solver, with the excitation applied and
the solver's details, and the statistics of ride comfort (RMS, ISO 2631 weighted RMS, PSD).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.signal import welch

from .._validate import nonnegative, positive
from ..comfort import rms, weighted_rms
from ..mount.params import HydraulicMount
from ..mount.results import _Result, span
from .plots import time_response_plot

__all__ = ["INTEGRATORS", "SimulationOptions", "TimeResponse", "signal_unit"]

INTEGRATORS = ("auto", "dopri5", "cvodes", "idas")
"""The integrators of :func:`mountctl.vehicle.simulate_nonlinear`."""

_UNITS = (
    ("roll_acc", "rad_s2"),
    ("pitch_acc", "rad_s2"),
    ("a", "m_s2"),
    ("ax", "m_s2"),
    ("ay", "m_s2"),
    ("gravity", "m_s2"),
    ("v", "m_s"),
    ("f", "n"),
    ("p", "pa"),
    ("roll", "rad"),
    ("pitch", "rad"),
    ("yaw", "rad"),
    ("road", "m"),
    ("z", "m"),
    ("x", "m"),
    ("suspension", "m"),
    ("tyre", "m"),
    ("mount", "m"),
)


def signal_unit(name: str) -> str:
    """SI unit of a vehicle signal from its name, spelled for a CSV column (``m_s2``, ``n``).

    Parameters
    ----------
    name : str
        Signal name, e.g. ``"a_body"`` (m/s^2), ``"f_mount_1"`` (N), ``"z_road_fl"`` (m).

    Returns
    -------
    str
        ``"m"``, ``"m_s"``, ``"m_s2"``, ``"n"``, ``"pa"``, ``"rad"``, ``"rad_s2"``, or ``"si"``
        when the name says nothing.

    Examples
    --------
    >>> signal_unit("a_body"), signal_unit("f_mount_left"), signal_unit("roll_body")
    ('m_s2', 'n', 'rad')
    """
    for prefix, unit in _UNITS:
        if name == prefix or name.startswith(prefix + "_"):
            return unit
    return "si"


@dataclass(frozen=True)
class SimulationOptions:
    """Options of the nonlinear (compiled) integrators.

    Attributes
    ----------
    integrator : {"auto", "dopri5", "cvodes", "idas"}
        ``"dopri5"``: the compiled explicit Dormand–Prince 5(4) pair on substeps of the output
        interval, every substep passing the local error test
        (:mod:`mountctl.vehicle.explicit`); ``"cvodes"``, ``"idas"``: SUNDIALS BDF with the
        exact Jacobian, for stiff models. ``"auto"`` (default) runs ``"dopri5"`` and changes
        to ``"cvodes"`` where an output interval needs more than 64 substeps of less than
        1/64 ms each (a stiff model, e.g. a decoupler's cage; a coarse output grid stays
        explicit); the result's ``options["solver"]`` says which ran and
        ``options["explicit"]`` why. The tolerances bound each step's local error: the
        explicit pair's accumulated error is typically below ``reltol``, CVODES's (BDF,
        lower order) one to two orders above it, so tighten ``reltol`` where a run that may
        change to CVODES must keep its accuracy.
    reltol, abstol : float
        Tolerances (abstol in the state units: m, m/s, N for the road states...).
    max_num_steps : int
        Step limit between two output points (CVODES, IDAS); for ``"dopri5"`` the substep
        limit of an output interval, at most 2^12.
    max_step : float or None
        Largest step, s; ``None`` takes the output interval, so that no sampled input
        (a short bump) is stepped over.

    Examples
    --------
    >>> SimulationOptions(reltol=1e-8).integrator
    'auto'
    """

    integrator: str = "auto"
    reltol: float = 1e-6
    abstol: float = 1e-9
    max_num_steps: int = 20000
    max_step: float | None = None

    def __post_init__(self):
        if self.integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {self.integrator!r}")
        positive("reltol", self.reltol)
        positive("abstol", self.abstol)
        if positive("max_num_steps", self.max_num_steps) != int(self.max_num_steps):
            raise ValueError(f"max_num_steps must be a whole number, got {self.max_num_steps!r}")
        if self.max_step is not None:
            positive("max_step", self.max_step)


@dataclass(frozen=True, eq=False, repr=False)
class TimeResponse(_Result):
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

    _plotter = staticmethod(time_response_plot)

    def _summary(self):
        names = sorted(self.outputs)
        shown = ", ".join(names[:8]) + (f", ... ({len(names)} in all)" if len(names) > 8 else "")
        return [
            f"system={self.system!r}, method={self.method!r}",
            f"time: {span(self.time, 's')}; states: {len(self.state_labels)}",
            f"outputs: {shown}",
            f"inputs: {', '.join(sorted(self.inputs))}",
        ]

    def _columns(self):
        """``time_s`` and every output, then every applied input, named with its unit."""
        cols = {"time_s": self.time}
        for name, values in {**self.outputs, **self.inputs}.items():
            v = np.broadcast_to(np.asarray(values, dtype=float), self.time.shape)
            cols.setdefault(f"{name}_{signal_unit(name)}", v)
        return cols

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


def cavitating_outputs(res: TimeResponse, mounts: dict) -> list[str]:
    """The chamber-pressure outputs of a time response that fall below the vapour pressure.

    Parameters
    ----------
    res : TimeResponse
        With outputs ``p_chamber`` or ``p_chamber_<mount>`` (Pa, gauge).
    mounts : dict
        Mount block name to its parameters (``"mount"`` for an unprefixed ``p_chamber``).

    Returns
    -------
    list of str
        One line per output that goes below ``vapour_pressure`` (absolute) for a mount under
        ``cavitation="flag"``; a mount under ``"model"`` has its floor and is never listed.
    """
    out, first = [], next(iter(mounts.values()), None)
    for name, p in res.outputs.items():
        m = mounts.get(name.removeprefix("p_chamber").lstrip("_") or "mount", first)
        if not name.startswith("p_chamber") or not isinstance(m, HydraulicMount):
            continue
        if m.cavitation == "flag":
            t = res.time[m.static_pressure + np.asarray(p) < m.vapour_pressure]
            out += [f"{name} for {t.size} samples from t = {t[0]:g} s"] if t.size else []
    return out
