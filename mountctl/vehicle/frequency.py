"""Transfer functions of the vehicle models and responses to random roads.

A road profile z(x) passed at constant speed v reaches every wheel as the same signal, the
rear axle's delayed by tau = wheelbase / v. The response of an output to the road is therefore
one transfer function per track,

.. math::

    H(f) = H_{front}(f) + H_{rear}(f)\\, e^{-i 2\\pi f \\tau},

and for a stationary random road of spatial PSD G_d(n) (m^3) the output PSD is

.. math::

    S_y(f) = \\sum_{tracks} |H_{track}(f)|^2 \\frac{G_d(f/v)}{v}

(with identical tracks, the left and right transfer functions add before squaring;
independent tracks add in power).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np

from .._validate import frequency_grid, positive
from ..mount.results import _Result, frd, span
from ..road import iso8608_psd
from .plots import transfer_plot
from .results import signal_unit

__all__ = [
    "FrequencyResponseResult",
    "frequency_response",
    "road_psd_response",
    "road_transfer",
    "vehicle_transfers",
]


@dataclass(frozen=True, eq=False, repr=False)
class FrequencyResponseResult(_Result):
    """A frequency response of a vehicle model.

    Attributes
    ----------
    system : str
        Name of the system.
    input, output : str
        Signal names (the input may be a combined road input, e.g. ``"road"``).
    freq : ndarray
        Hz.
    complex : ndarray, complex
        H, the output phasor per unit input phasor (SI units of output per input);
        python-control's name.
    """

    system: str
    input: str
    output: str
    freq: np.ndarray
    complex: np.ndarray

    _plotter = staticmethod(transfer_plot)

    def _summary(self):
        return [
            f"system={self.system!r}, {self.input!r} -> {self.output!r}",
            f"freq: {span(self.freq, 'Hz')}; |H|: {span(self.magnitude, self._unit)}",
        ]

    @property
    def _unit(self) -> str:
        return f"{signal_unit(self.output)}_per_{signal_unit(self.input)}"

    def _columns(self):
        return {
            "freq_hz": self.freq,
            f"magnitude_{self._unit}": self.magnitude,
            "phase_deg": self.phase,
        }

    def to_frd(self) -> ct.FrequencyResponseData:
        """H as ``ct.FrequencyResponseData`` in rad/s, named by the system and its signals."""
        return frd(self.complex, self.omega, [self.input], [self.output], self.system)

    @property
    def magnitude(self) -> np.ndarray:
        """|H|."""
        return np.abs(self.complex)

    @property
    def phase(self) -> np.ndarray:
        """arg H, degrees (unwrapped)."""
        return np.degrees(np.unwrap(np.angle(self.complex)))

    @property
    def omega(self) -> np.ndarray:
        """rad/s."""
        return 2 * math.pi * self.freq


def _check_signal(system, name, kind):
    labels = system.input_labels if kind == "input" else system.output_labels
    if name not in labels:
        raise ValueError(f"system {system.name!r} has no {kind} {name!r}; {kind}s: {labels}")
    return labels.index(name)


def _response(system, freq):
    f = frequency_grid(freq)
    resp = ct.frequency_response(system, 2 * math.pi * f).complex
    return f, np.asarray(resp).reshape(system.noutputs, system.ninputs, f.size)


def frequency_response(system, input: str, output: str, freq) -> FrequencyResponseResult:
    """Frequency response from one input to one output, at ``freq`` (Hz).

    Parameters
    ----------
    system : control.StateSpace
        A linear vehicle model (closed channels).
    input : str
        Input name, e.g. ``"z_road"`` (m) or ``"f_engine"`` (N).
    output : str
        Output name, e.g. ``"a_body"`` (m/s^2) or ``"f_mount"`` (N).
    freq : array_like
        Frequencies, Hz (>= 0).

    Returns
    -------
    FrequencyResponseResult
        Output per unit input (SI units of output per input).

    Examples
    --------
    >>> from mountctl.vehicle import quarter_car
    >>> qc = quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3)
    >>> tr = frequency_response(qc, "z_road", "z_body", [0.0])
    >>> round(float(tr.magnitude[0]), 6)  # the body follows a slow road
    1.0
    """
    i = _check_signal(system, input, "input")
    o = _check_signal(system, output, "output")
    f, h = _response(system, freq)
    return FrequencyResponseResult(system.name, input, output, f, h[o, i])


def _road_groups(system):
    """Road inputs grouped by track: [(front, rear)...] or [(single,)]."""
    labels = system.input_labels
    if "z_road" in labels:
        return [("z_road", None)]
    if "z_road_front" in labels:
        return [("z_road_front", "z_road_rear")]
    if "z_road_fl" in labels:
        return [("z_road_fl", "z_road_rl"), ("z_road_fr", "z_road_rr")]
    raise ValueError(f"system {system.name!r} has no road inputs (z_road...)")


def _track_responses(system, output, freq, speed, wheelbase):
    o = _check_signal(system, output, "output")
    groups = _road_groups(system)
    f, h = _response(system, freq)
    labels = system.input_labels
    out = []
    for front, rear in groups:
        resp = h[o, labels.index(front)].copy()
        if rear is not None:
            if wheelbase is None:  # the system's own, as full_vehicle records it
                wheelbase = (getattr(system, "params", None) or {}).get("wheelbase")
            if wheelbase is None:
                raise ValueError(
                    f"system {system.name!r} has two axles and no wheelbase: give wheelbase (m)"
                )
            tau = positive("wheelbase", wheelbase) / positive("speed", speed)
            resp = resp + h[o, labels.index(rear)] * np.exp(-2j * math.pi * f * tau)
        out.append(resp)
    return f, out


def road_transfer(
    system, output: str, freq, speed: float, *, wheelbase: float | None = None
) -> FrequencyResponseResult:
    """Response of ``output`` to the road height, all wheels on the same profile, per m.

    The rear wheels see the front's input delayed by ``wheelbase / speed``; for a full
    vehicle both tracks carry the same profile (no roll input).

    Parameters
    ----------
    system : control.StateSpace
        A vehicle with inputs ``z_road`` or ``z_road_front/rear`` or ``z_road_fl...rr``.
    output : str
        Output name (SI units: m, m/s^2, N, ...).
    freq : array_like
        Frequencies, Hz (>= 0).
    speed : float
        Vehicle speed, m/s.
    wheelbase : float, optional
        m, for two axles; default the system's own (``system.params["wheelbase"]``, set by
        :func:`mountctl.vehicle.full_vehicle`).

    Returns
    -------
    FrequencyResponseResult
        Input ``"road"``: output per metre of road height.

    Examples
    --------
    >>> from mountctl.vehicle import default_half_car, half_car
    >>> p = default_half_car()
    >>> h = road_transfer(half_car(p), "z_body", [0.0], 10.0, wheelbase=p.wheelbase)
    >>> round(float(h.magnitude[0]), 6)  # both axles follow a slow road
    1.0
    """
    positive("speed", speed)
    f, tracks = _track_responses(system, output, freq, speed, wheelbase)
    return FrequencyResponseResult(system.name, "road", output, f, sum(tracks))


def road_psd_response(
    system,
    output: str,
    freq,
    speed: float,
    road_class: str = "C",
    *,
    wheelbase: float | None = None,
    tracks: str = "identical",
    band=None,
    waviness: float = 2.0,
):
    """One-sided PSD of ``output`` over an ISO 8608 road at constant speed.

    Parameters
    ----------
    system, output, freq, speed, wheelbase
        As :func:`road_transfer`.
    road_class : str
        ISO 8608 class (``"A"`` ... ``"H"``).
    tracks : {"identical", "independent"}
        For a four-wheel vehicle: the two tracks equal, or independent realizations of the
        same class.
    band : (float, float), optional
        Spatial-frequency band of the road (cycle/m): the PSD is zero outside (as the
        profiles of :func:`mountctl.road.iso8608_road`).
    waviness : float
        ISO 8608 waviness exponent w of G_d(n) = G_d(n_0) (n / n_0)^-w (dimensionless).

    Returns
    -------
    (freq, psd) : ndarrays
        Hz and (output unit)^2 / Hz.
    """
    v = positive("speed", speed)
    f, resp = _track_responses(system, output, freq, v, wheelbase)
    if tracks not in ("identical", "independent"):
        raise ValueError(f"tracks must be 'identical' or 'independent', got {tracks!r}")
    n = np.where(f > 0, f / v, np.inf)
    with np.errstate(divide="ignore"):
        gd = np.where(f > 0, iso8608_psd(np.where(f > 0, n, 1.0), road_class, waviness), 0.0)
    if band is not None:
        gd = np.where((n >= band[0]) & (n <= band[1]), gd, 0.0)
    s_road = gd / v
    if tracks == "identical" or len(resp) == 1:
        gain = np.abs(sum(resp)) ** 2
    else:
        gain = sum(np.abs(r) ** 2 for r in resp)
    return f, gain * s_road


def vehicle_transfers(system, freq, speed: float, *, wheelbase=None) -> dict:
    """The standard transfer functions of a vehicle with an engine on mounts.

    Parameters
    ----------
    system : control.StateSpace
        A linear vehicle with an engine (inputs ``f_engine`` and the road, outputs
        ``a_body``, ``a_engine``, ``f_mount``).
    freq : array_like
        Frequencies, Hz (>= 0).
    speed : float
        Vehicle speed, m/s.
    wheelbase : float, optional
        m, for two axles; default the system's own (see :func:`road_transfer`).

    Returns
    -------
    dict of str to FrequencyResponseResult
        ``"road_to_body_acceleration"`` (1/s^2), ``"road_to_engine_acceleration"``
        (1/s^2), ``"engine_force_to_body_force"`` (the mounts' total force on the body per
        engine force, dimensionless: the force transmissibility) and
        ``"engine_force_to_body_acceleration"`` (m/s^2 per N); with the engine's torque
        input ``t_engine`` (:func:`mountctl.vehicle.full_vehicle`, the half car on a
        powertrain) also ``"engine_torque_to_engine_roll"`` (rad per N m, relative to the
        body) and ``"engine_torque_to_body_force"`` (N per N m).
    """
    out = {
        "road_to_body_acceleration": road_transfer(
            system, "a_body", freq, speed, wheelbase=wheelbase
        ),
        "road_to_engine_acceleration": road_transfer(
            system, "a_engine", freq, speed, wheelbase=wheelbase
        ),
        "engine_force_to_body_force": frequency_response(system, "f_engine", "f_mount", freq),
        "engine_force_to_body_acceleration": frequency_response(
            system, "f_engine", "a_body", freq
        ),
    }
    if "t_engine" in system.input_labels:
        out["engine_torque_to_engine_roll"] = frequency_response(
            system, "t_engine", "relative_crank_roll_engine", freq
        )
        out["engine_torque_to_body_force"] = frequency_response(
            system, "t_engine", "f_mount", freq
        )
    return out
