"""Options and results of the vehicle time simulations.

:class:`SimulationOptions` holds the settings of the nonlinear (compiled) integrators;
:class:`VehicleResponseData` is python-control's ``TimeResponseData`` of either solver (the
outputs, states and inputs named by the system's signals, ``response.outputs["a_body"]``),
with the solver's details and the statistics of ride comfort (RMS, ISO 2631 weighted RMS, PSD).
"""

from __future__ import annotations

from dataclasses import dataclass

import control as ct
import numpy as np
from scipy.signal import welch

from .._validate import nonnegative, positive
from ..mount.params import HydraulicMount
from ..mount.results import span, write_csv
from .comfort import rms, weighted_rms

__all__ = ["INTEGRATORS", "SimulationOptions", "VehicleResponseData", "signal_unit"]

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


class VehicleResponseData(ct.TimeResponseData):
    """Time histories of a vehicle simulation: a ``control.TimeResponseData``.

    The signals are named by the system's labels: ``outputs["a_body"]`` (SI units, see the
    builder's docstring), ``inputs["f_engine"]`` (the excitation actually applied, every input
    of the system, zero where none was given) and ``states`` with ``state_labels`` (m, m/s,
    N, ...); ``time`` in s, ``sysname`` the system's name. Beyond python-control's container,
    the solver's details and the statistics of ride comfort of one output.

    Parameters
    ----------
    system : control.StateSpace
        The simulated system (its names and signal labels).
    time : ndarray (n_time,)
        Output times, s.
    outputs : ndarray (n_outputs, n_time)
        Every output of the system, SI units.
    states : ndarray (n_states, n_time)
        The state trajectory.
    inputs : ndarray (n_inputs, n_time)
        Every input of the system as applied.
    method : str
        ``"linear"`` (python-control) or ``"nonlinear"`` (CasADi).
    options : dict
        Solver and excitation details (solver, tolerances, steps, grid refinement).

    Attributes
    ----------
    method : str
        As the parameter.
    options : dict
        As the parameter.
    """

    def __init__(self, system, time, outputs, states, inputs, *, method: str, options: dict):
        super().__init__(
            time,
            outputs,
            states,
            inputs,
            issiso=False,
            squeeze=False,
            output_labels=list(system.output_labels),
            state_labels=list(system.state_labels),
            input_labels=list(system.input_labels),
            sysname=system.name,
            title=f"{method} simulation of {system.name}",
        )
        self.method = method
        self.options = dict(options)

    def __getitem__(self, index):
        """python-control's ``t, y = response`` unpacking; a signal name is refused with its
        spelling (``outputs[name]``), since the response itself is not indexed by name."""
        if isinstance(index, str):
            where = next(
                (k for k, lab in (("outputs", self.output_labels), ("inputs", self.input_labels),
                                  ("states", self.state_labels)) if index in lab),
                None,
            )  # fmt: skip
            if where is None:
                names = list(self.output_labels)
                raise KeyError(f"{self.sysname!r} has no signal {index!r}; outputs: {names}")
            raise KeyError(
                f"a time response is indexed by position; use response.{where}[{index!r}]"
            )
        return super().__getitem__(index)

    def __repr__(self) -> str:
        names = list(self.output_labels)
        shown = ", ".join(names[:8]) + (f", ... ({len(names)} in all)" if len(names) > 8 else "")
        lines = [
            f"system={self.sysname!r}, method={self.method!r}",
            f"time: {span(self.time, 's')}; states: {self.nstates}",
            f"outputs: {shown}",
        ]
        return f"{type(self).__name__}(" + ",\n    ".join(lines) + ")"

    def to_csv(self, path):
        """Write a tidy CSV: ``time_s``, every output, then every input, units in the names.

        Parameters
        ----------
        path : str or Path
            The file (written beside it, then moved into place).

        Returns
        -------
        Path
        """
        cols = {"time_s": self.time}
        signals = [*zip(self.output_labels, np.asarray(self.outputs), strict=True)]
        signals += zip(self.input_labels, np.asarray(self.inputs), strict=True)
        for name, v in signals:
            cols.setdefault(f"{name}_{signal_unit(name)}", v)
        return write_csv(path, cols)

    def _signal(self, name: str) -> np.ndarray:
        if name not in self.output_labels:
            raise KeyError(f"no output {name!r}; outputs are {sorted(self.output_labels)}")
        return np.asarray(self.outputs[name])

    def _mask(self, transient: float):
        keep = self.time >= self.time[0] + nonnegative("transient", transient)
        if keep.sum() < 2:
            raise ValueError(f"transient = {transient!r} s leaves fewer than two samples")
        return keep

    def rms(self, name: str, *, transient: float = 0.0) -> float:
        """RMS of output ``name`` over ``t >= t0 + transient`` (s), in its SI unit."""
        return rms(self.time, self._signal(name), transient=transient)

    def peak(self, name: str, *, transient: float = 0.0) -> float:
        """max |output| over ``t >= t0 + transient`` (s), in its SI unit."""
        return float(np.max(np.abs(self._signal(name)[self._mask(transient)])))

    def weighted_rms(self, name: str, weighting: str = "Wk", *, transient: float = 0.0):
        """ISO 2631 frequency-weighted RMS of an acceleration output, m/s^2."""
        return weighted_rms(self.time, self._signal(name), weighting, transient=transient)

    def psd(self, name: str, *, transient: float = 0.0, segment: float = 4.0):
        """One-sided PSD (Welch, Hann windows of ``segment`` s, 50 % overlap): (Hz, unit^2/Hz)."""
        keep = self._mask(transient)
        dt = float(self.time[1] - self.time[0])
        x = self._signal(name)[keep]
        nper = min(x.size, max(8, round(positive("segment", segment) / dt)))
        return welch(x, fs=1.0 / dt, nperseg=nper)


def _time_response(system, t, x, u_full, method, options) -> VehicleResponseData:
    """The :class:`VehicleResponseData` of states ``x`` under the full input matrix ``u_full``."""
    y = system.C @ x + system.D @ u_full
    return VehicleResponseData(system, t, y, x, u_full, method=method, options=options)


def cavitating_outputs(res: VehicleResponseData, mounts: dict) -> list[str]:
    """The chamber-pressure outputs of a time response that fall below the vapour pressure.

    Parameters
    ----------
    res : VehicleResponseData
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
    for name, p in zip(res.output_labels, np.asarray(res.outputs), strict=True):
        m = mounts.get(name.removeprefix("p_chamber").lstrip("_") or "mount", first)
        if not name.startswith("p_chamber") or not isinstance(m, HydraulicMount):
            continue
        if m.cavitation == "flag":
            t = res.time[m.static_pressure + np.asarray(p) < m.vapour_pressure]
            out += [f"{name} for {t.size} samples from t = {t[0]:g} s"] if t.size else []
    return out
