"""Options and results of the vehicle time simulations.

:class:`SimulationOptions` holds the settings of the nonlinear (compiled) integrators;
:class:`VehicleResponseData` is python-control's ``TimeResponseData`` of either solver (the
outputs, states and inputs named by the system's signals, ``response.outputs["a_body"]``),
with the solver's details, the statistics of ride comfort (RMS, ISO 2631 weighted RMS, PSD)
and the track flow of each hydraulic mount against the mount model's limits
(:class:`TrackFlowValidity`, :meth:`VehicleResponseData.validity`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType

import control as ct
import numpy as np
from scipy.signal import periodogram, welch

from .._validate import nonnegative, positive
from ..mount.params import HydraulicMount
from ..mount.results import (
    QUASI_STEADY_TOLERANCE,
    STROKE_LIMIT,
    TRANSITION_REYNOLDS,
    VALIDITY_KINDS,
    model_limits,
    span,
    write_csv,
)
from ..mount.stiffness import dynamic_stiffness
from ..mount.track_flow import (
    STOKES_REYNOLDS_LIMIT,
    laminar_breakdown,
    stokes_reynolds_number,
    stroke_ratio,
    womersley_number,
)
from ..warnings import limits_expected, warn_validity
from .comfort import rms, weighted_rms

__all__ = [
    "FREQUENCY_PADDING",
    "INTEGRATORS",
    "SimulationOptions",
    "TrackFlowValidity",
    "VehicleResponseData",
    "flow_frequency",
    "signal_unit",
]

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


FREQUENCY_PADDING = 8
"""Zero padding of the track velocity's periodogram (``TrackFlowValidity.frequency``): the
record of T seconds is padded to this many times its length, so the peak is located to
1 / (8 T) (its Hann window's main lobe is 4 / T wide)."""


def flow_frequency(time, velocity) -> float:
    """The frequency that carries a track flow: the largest peak of its velocity's spectrum.

    The one-sided periodogram (Hann window, mean removed, zero-padded to
    :data:`FREQUENCY_PADDING` times the record) of the velocity: its largest value above 0 Hz,
    placed between the bins by a parabola through the log power there and at its neighbours.
    The dominant frequency rather than a power-weighted mean: a harmonic response and the
    free track resonance left by a transient each show as their own peak, where a mean of
    the two would describe neither.

    Parameters
    ----------
    time : ndarray (n_time,)
        Uniformly spaced times, s.
    velocity : ndarray (n_time,)
        The track (or chamber) velocity, m/s.

    Returns
    -------
    float
        Hz; 0 for a flow at rest (no oscillation).

    Examples
    --------
    >>> t = np.arange(0.0, 1.0, 1e-3)
    >>> round(flow_frequency(t, np.cos(2 * np.pi * 25.3 * t)), 1)
    25.3
    """
    v = np.asarray(velocity, dtype=float)
    if v.size < 2 or not np.ptp(v) > 0:
        return 0.0
    fs = 1.0 / float(time[1] - time[0])
    f, power = periodogram(v, fs=fs, window="hann", nfft=FREQUENCY_PADDING * v.size)
    k = 1 + int(np.argmax(power[1:]))
    if k + 1 >= power.size or not np.all(power[k - 1 : k + 2] > 0):
        return float(f[k])
    a, b, c = np.log(power[k - 1 : k + 2])  # a parabola through the log power at the peak
    return float(f[k] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0]))


@dataclass(frozen=True)
class TrackFlowValidity:
    """The track flow of one hydraulic mount over a time simulation, against the model's limits.

    The same numbers and limits as the dynamic stiffness's
    (:class:`~mountctl.mount.results.DynamicStiffnessResult`), from the time histories: the
    chamber displacement x_c and velocity v_c (chamber coordinates, the mount block's states)
    give the track velocity u = (A_c / A_t) v_c and displacement (A_c / A_t) x_c.

    Attributes
    ----------
    name : str
        The mount's block name (``"mount"``, ``"mount1"``, a powertrain mount's name).
    mount : HydraulicMount
        Its parameters.
    start, end : float
        The first and the last time of the record judged, s (``start`` after the transient).
    reynolds : float
        Peak track Reynolds number |u| D_h / nu over the record
        (:meth:`~mountctl.mount.params.HydraulicMount.reynolds_number`).
    stroke_ratio : float
        Peak-to-peak fluid stroke in the track over its length, (A_c / A_t) (max x_c -
        min x_c) / L_t (:func:`~mountctl.mount.track_flow.stroke_ratio` of half the range).
    frequency : float
        The frequency that carries the track flow, Hz (:func:`flow_frequency`: the dominant
        peak of the velocity's spectrum over the whole record judged, ``start`` to ``end``);
        0 for a fluid at rest.
    womersley : float
        Womersley number a sqrt(omega / nu) at ``frequency``
        (:func:`~mountctl.mount.track_flow.womersley_number`).
    quasi_steady_error : float
        For ``track_flow="quasi_steady"``: the mount's small-amplitude (linear)
        :attr:`~mountctl.mount.results.DynamicStiffnessResult.quasi_steady_error` at
        ``frequency`` (the ratio (X_c / X)^2 / K* of a linear mount does not depend on the
        amplitude; a larger flow adds loss and lowers it); zero otherwise.
    stokes_reynolds : float
        Peak Stokes-layer Reynolds number U delta / nu of the instantaneous track velocity
        at ``frequency`` (:func:`~mountctl.mount.track_flow.stokes_reynolds_number`).
    min_pressure : float or None
        Minimum absolute chamber pressure p_s + p over the record, Pa (None when the system
        has no chamber-pressure output for the mount).
    cavitation : bool
        The chamber goes below the vapour pressure (``cavitation="flag"``; under
        ``"model"`` its floor holds the chamber, as the simulation's own cavitation warning).
    first_times : mapping of str to float
        By kind of :data:`~mountctl.mount.results.VALIDITY_KINDS`: the first time (s) past
        that limit (the peaks above and the running stroke), NaN where the limit holds or
        does not apply to the model in use (:attr:`validity`). The quasi-steady error belongs
        to the spectrum of the whole record, not to a time in it: its entry is ``start``.
    """

    name: str
    mount: HydraulicMount
    start: float
    end: float
    reynolds: float
    stroke_ratio: float
    frequency: float
    womersley: float
    quasi_steady_error: float
    stokes_reynolds: float
    min_pressure: float | None
    cavitation: bool
    first_times: Mapping

    @property
    def laminar_breakdown(self) -> bool:
        """An unsteady track (``track_flow="unsteady"``) past the Stokes-layer limit
        (:func:`~mountctl.mount.track_flow.laminar_breakdown`); False for a quasi-steady one."""
        return self.mount.track_flow == "unsteady" and bool(laminar_breakdown(self))

    @property
    def validity(self) -> dict:
        """Whether the flow passes each limit of the model in use, by kind
        (:func:`~mountctl.mount.results.model_limits`, the mount results' one rule).

        Returns
        -------
        dict of str to bool
            Keyed by :data:`~mountctl.mount.results.VALIDITY_KINDS`.
        """
        return {k: bool(v) for k, v in model_limits(self).items()}

    def describe(self, kind: str) -> str:
        """One line on a limit passed: ``"mount 'front' from t = 1.2 s: peak Reynolds 3100 >
        2300"``.

        The quasi-steady error is a number of the flow's dominant frequency, found in the
        spectrum of the whole record: its line names that frequency and the record
        (``"mount 'front' at the flow's dominant frequency 10.7 Hz over t = 0-2 s:
        quasi-steady error 0.12 > 0.05"``); the Stokes-layer line gives the first time the
        instantaneous track velocity passes its limit and the frequency of the layer.

        Parameters
        ----------
        kind : str
            A key of :data:`~mountctl.mount.results.VALIDITY_KINDS`.

        Returns
        -------
        str
        """
        spectrum = (
            f"the flow's dominant frequency {self.frequency:.3g} Hz over "
            f"t = {self.start:.4g}-{self.end:.4g} s"
        )
        p_v = self.mount.vapour_pressure
        what = {
            "womersley": f"quasi-steady error {self.quasi_steady_error:.3g} > "
            f"{QUASI_STEADY_TOLERANCE:g}",
            "transition": f"peak Reynolds {self.reynolds:.4g} > {TRANSITION_REYNOLDS:g}",
            "stokes_layer": f"Stokes-layer Reynolds {self.stokes_reynolds:.4g} > "
            f"{STOKES_REYNOLDS_LIMIT:g} (the Stokes layer of {spectrum})",
            "stroke": f"fluid stroke {self.stroke_ratio:.3g} > {STROKE_LIMIT:g} track lengths",
            "cavitation": f"minimum pressure {1e-3 * (self.min_pressure or 0.0):.4g} kPa < "
            f"{1e-3 * p_v:.4g} kPa",
        }
        if kind not in what:
            raise ValueError(f"kind must be one of {VALIDITY_KINDS}, got {kind!r}")
        when = f"from t = {self.first_times[kind]:.4g} s"
        when = f"at {spectrum}" if kind == "womersley" else when
        return f"mount {self.name!r} {when}: {what[kind]}"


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
    mounts : mapping of str to mount parameters, optional
        The mounts of the system by block name (the validity numbers of the hydraulic ones,
        :meth:`track_flow`).

    Attributes
    ----------
    method : str
        As the parameter.
    options : dict
        As the parameter.
    mounts : mapping of str to mount parameters
        As the parameter (read-only; empty when not given).
    cavitation_warned : tuple of str
        The hydraulic mounts whose cavitation the simulation itself warned of
        (:func:`~mountctl.vehicle.simulate_nonlinear` does, over the whole record, with the
        line of :meth:`validity`), which :meth:`validity` does not warn of again; empty
        for a linear simulation.
    """

    def __init__(
        self, system, time, outputs, states, inputs, *, method: str, options: dict, mounts=None
    ):  # fmt: skip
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
        self.mounts = MappingProxyType(dict(mounts or {}))
        self.cavitation_warned: tuple[str, ...] = ()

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

    def track_flow(self, *, transient: float = 0.0) -> dict:
        """The track flow of each hydraulic mount against the model's limits.

        Over ``t >= t0 + transient`` (s), from the mount blocks' chamber states: the peak
        track Reynolds number, the fluid stroke, the frequency that carries the flow (the
        dominant peak of the track velocity's spectrum, :func:`flow_frequency`) with the
        Womersley number, the quasi-steady error and the Stokes-layer Reynolds number there,
        and the minimum chamber pressure (:class:`TrackFlowValidity`).

        Parameters
        ----------
        transient : float
            Start-up time left out, s (>= 0).

        Returns
        -------
        dict of str to TrackFlowValidity
            By mount block name, the hydraulic mounts of ``mounts`` in their order.

        Raises
        ------
        ValueError
            A hydraulic mount of ``mounts`` has no chamber states in the system, or the system
            has the chamber states of a mount block that ``mounts`` does not hold (a system
            not built by the vehicle builders: give the simulation ``mounts=``).
        """
        records = _records(self, self._mask(transient))
        unknown = [n for n in _chamber_blocks(self.state_labels) if n not in records]
        if unknown:
            raise ValueError(
                f"{self.sysname!r} has the chamber states of the hydraulic mount block(s) "
                f"{unknown}, whose parameters the {self.method} simulation was not given: pass "
                f"mounts={{{unknown[0]!r}: params, ...}} to it (mounts known: {list(self.mounts)})"
            )
        return records

    def validity(self, *, transient: float = 0.0) -> dict:
        """The hydraulic mounts whose track flow passes each limit of the model in use.

        The kinds of the dynamic stiffness's ``validity``
        (:data:`~mountctl.mount.results.VALIDITY_KINDS`, one rule:
        :func:`~mountctl.mount.results.model_limits` on each :meth:`track_flow` record):
        ``"transition"`` (laminar friction past
        :data:`~mountctl.mount.results.TRANSITION_REYNOLDS` at the peak track velocity),
        ``"stroke"`` (a peak-to-peak stroke longer than the track), ``"womersley"`` and
        ``"stokes_layer"`` (at the flow's dominant frequency), ``"cavitation"``. Each kind
        passed warns once per call, naming the mounts and when
        (``"mount 'engine' from t = 0.61 s: peak Reynolds 3100 > 2300"``), with its class of
        :data:`mountctl.warnings.VALIDITY_WARNINGS`; :func:`mountctl.warnings.limits_expected`
        silences them. The cavitation of a mount that the simulation already warned of
        (``cavitation_warned``: :func:`~mountctl.vehicle.simulate_nonlinear` warns of it
        itself, with the same line, even under ``limits_expected``) is not warned again: a run
        warns once of its cavitation. It stays in the returned ``"cavitation"`` list.

        Parameters
        ----------
        transient : float
            Start-up time left out, s (>= 0).

        Returns
        -------
        dict of str to list of str
            Kind to the names of the mounts past that limit (empty lists where none).

        Examples
        --------
        >>> from dataclasses import asdict
        >>> from mountctl import presets, road, vehicle
        >>> mount = presets.yim2002_mount()
        >>> qc = vehicle.quarter_car(**asdict(vehicle.default_quarter_car()),
        ...                          engine=presets.yim2002_engine(), mount=mount, track="open")
        >>> t = np.arange(0.0, 1.0, 1e-3)
        >>> z = road.road_inputs(road.Bump(0.002, 0.5), t, road.PAPER_SPEED)
        >>> res = vehicle.simulate_nonlinear(qc, t, road=z)
        >>> with limits_expected():
        ...     res.validity()["stroke"]
        []
        """
        records = self.track_flow(transient=transient)
        passed = {kind: [] for kind in VALIDITY_KINDS}
        for name, rec in records.items():
            for kind, hit in rec.validity.items():
                if hit:
                    passed[kind].append(name)
        for kind, names in passed.items():
            told = self.cavitation_warned if kind == "cavitation" else ()
            lines = [records[n].describe(kind) for n in names if n not in told]
            warn_validity(kind, lines, _where(self), unit="mount(s)")
        return passed


def _time_response(system, t, x, u_full, method, options, mounts) -> VehicleResponseData:
    """The :class:`VehicleResponseData` of states ``x`` under the full input matrix ``u_full``."""
    y = system.C @ x + system.D @ u_full
    return VehicleResponseData(
        system, t, y, x, u_full, method=method, options=options, mounts=mounts
    )


def _recorded_mounts(system) -> dict:
    """The mounts a vehicle builder recorded in ``system.params["mounts"]``, by block name
    (:func:`~mountctl.vehicle._assembly.mount_record`); empty when it recorded none."""
    return dict((getattr(system, "params", None) or {}).get("mounts", {}))


_CHAMBER_STATE = re.compile(r"mount_(?P<pt>.+)_mount_(?P=pt)_w_x_chamber|(?P<one>.+)_x_chamber")
"""A chamber displacement state: of the axial part (``_w``) of the 3-D mount ``mount_{name}``
of a powertrain, or of the one-axis mount block ``{name}``."""


def _chamber_blocks(state_labels) -> dict:
    """The mount blocks with chamber states, by name: the index of each one's chamber
    displacement (its velocity's label is the same with ``v_chamber``)."""
    found = {}
    for i, label in enumerate(state_labels):
        hit = _CHAMBER_STATE.fullmatch(label)
        if hit:
            found[hit["pt"] or hit["one"]] = i
    return found


def _chamber_states(res: VehicleResponseData, name: str):
    """Chamber displacement and velocity (m, m/s; chamber coordinates) of mount block ``name``.

    The states ``{name}_x_chamber, {name}_v_chamber`` of a one-axis mount block, or those of
    the axial part (``_w``) of the 3-D mount ``mount_{name}`` of a powertrain.
    """
    labels = list(res.state_labels)
    i = _chamber_blocks(labels).get(name)
    if i is None:
        raise ValueError(
            f"mount {name!r} has no chamber states in {res.sysname!r} (a hydraulic mount block "
            f"named {name!r} or a powertrain mount {name!r}); mounts: {list(res.mounts)}"
        )
    x = np.asarray(res.states)
    return x[i], x[labels.index(labels[i].removesuffix("x_chamber") + "v_chamber")]


def _where(res: VehicleResponseData) -> str:
    """The computation named in the model-limit warnings of a response."""
    return f"the {res.method} simulation of {res.sysname!r}"


def _records(res: VehicleResponseData, keep) -> dict:
    """The :class:`TrackFlowValidity` of each hydraulic mount of ``res.mounts`` over ``keep``."""
    return {
        name: _track_flow(res, name, m, keep)
        for name, m in res.mounts.items()
        if isinstance(m, HydraulicMount)
    }


def _warn_cavitation(res: VehicleResponseData) -> tuple[str, ...]:
    """The simulation's own cavitation warning: the hydraulic mounts of ``res.mounts`` whose
    chamber goes below the vapour pressure over the whole record, warned of with the lines
    of :meth:`VehicleResponseData.validity` (stack level: the simulation's caller). Returns
    their names (``VehicleResponseData.cavitation_warned``)."""
    records = _records(res, np.ones(res.time.shape, dtype=bool))
    names = tuple(n for n, rec in records.items() if rec.validity["cavitation"])
    lines = [records[n].describe("cavitation") for n in names]
    warn_validity("cavitation", lines, _where(res), stacklevel=4, unit="mount(s)")
    return names


def _chamber_pressure(res: VehicleResponseData, name: str) -> str | None:
    """The output of mount ``name``'s chamber pressure (``p_chamber_<name>``, or the quarter
    car's and the engine on its mount's ``p_chamber`` of the block ``mount``), if any."""
    for label in (f"p_chamber_{name}", *(["p_chamber"] if name == "mount" else [])):
        if label in res.output_labels:
            return label
    return None


def _cavitating(mount: HydraulicMount, pressure) -> np.ndarray:
    """Samples where the chamber's gauge ``pressure`` (Pa) falls below the vapour pressure
    (absolute) under ``cavitation="flag"``; none under ``"model"``, whose floor holds it."""
    p = np.asarray(pressure, dtype=float)
    if mount.cavitation != "flag":
        return np.zeros(p.shape, dtype=bool)
    return mount.static_pressure + p < mount.vapour_pressure


def _first_time(t: np.ndarray, passed: np.ndarray) -> float:
    """The first time where ``passed`` holds, NaN if never."""
    return float(t[np.argmax(passed)]) if np.any(passed) else math.nan


def _track_flow(res: VehicleResponseData, name: str, mount: HydraulicMount, keep):
    """The :class:`TrackFlowValidity` of mount ``name`` over the samples ``keep``."""
    t = res.time[keep]
    x_c, v_c = (s[keep] for s in _chamber_states(res, name))
    re = mount.reynolds_number(mount.area_ratio * v_c)
    stroke = stroke_ratio(mount, (np.maximum.accumulate(x_c) - np.minimum.accumulate(x_c)) / 2)
    f = flow_frequency(t, v_c)
    stokes, wo, qs = np.zeros(t.shape), 0.0, 0.0
    if f > 0:
        stokes = stokes_reynolds_number(mount, v_c, f)
        wo = float(womersley_number(mount, f))
        with limits_expected():  # the caller reports the limits passed
            qs = float(dynamic_stiffness(mount, [f]).quasi_steady_error[0, 0])
    label = _chamber_pressure(res, name)
    p_min, cav = None, np.zeros(t.shape, dtype=bool)
    if label is not None:
        p = np.asarray(res.outputs[label])[keep]
        p_min, cav = float(mount.static_pressure + p.min()), _cavitating(mount, p)
    first = {
        "womersley": float(t[0]) if qs > QUASI_STEADY_TOLERANCE else math.nan,
        "transition": _first_time(t, re > TRANSITION_REYNOLDS),
        "stokes_layer": _first_time(t, stokes > STOKES_REYNOLDS_LIMIT),
        "stroke": _first_time(t, stroke > STROKE_LIMIT),
        "cavitation": _first_time(t, cav),
    }
    rec = TrackFlowValidity(
        name=name,
        mount=mount,
        start=float(t[0]),
        end=float(t[-1]),
        reynolds=float(re.max()),
        stroke_ratio=float(stroke[-1]),
        frequency=f,
        womersley=wo,
        quasi_steady_error=qs,
        stokes_reynolds=float(stokes.max()),
        min_pressure=p_min,
        cavitation=bool(cav.any()),
        first_times=MappingProxyType(first),
    )
    passed = rec.validity  # a limit that does not apply to the model in use is not passed
    times = {k: t_k if passed[k] else math.nan for k, t_k in first.items()}
    return replace(rec, first_times=MappingProxyType(times))
