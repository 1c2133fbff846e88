"""The engine running on a crank-speed schedule: its shaking force and its torque in time.

* the engine's second-order shaking force :class:`EngineDrive`, generated exactly from the
  crank speed (constant, or a linear run-up :func:`run_up_drive`), never sampled coarsely:
  F = 4 M_p omega^2 R^2/L cos(2 theta), theta' = omega (paper eq. 9);
* the engine's torque on the powertrain about its crank axis :class:`EngineTorque` (the crank
  train's second-order inertia torque and the firing torque's reaction), sampled on the
  time grid in the phase of an :class:`EngineDrive` and given to the simulators as the
  sampled input ``t_engine`` of :func:`mountctl.vehicle.full_vehicle` and
  :func:`mountctl.vehicle.half_car`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .._validate import MAX_RPM, finite, nonnegative, positive, time_grid
from .params import Engine
from .torque import FiringTorque, inertia_torque_coefficient

__all__ = ["MAX_RPM_RATE", "EngineDrive", "EngineTorque", "run_up_drive"]

MAX_RPM_RATE = 300_000.0
"""Largest ramp of the crank speed, rev/min per s (the speed limit crossed in 0.1 s)."""


@dataclass(frozen=True)
class EngineDrive:
    """The engine running at a crank speed that is constant or ramps linearly.

    .. math::

        n(t) = n_0 + \\dot n\\, t,\\qquad
        F(t) = \\frac{4 M_p \\omega^2 R^2}{L}\\cos(2\\theta + \\varphi_0),\\quad
        \\dot\\theta = \\omega = \\frac{2\\pi n}{60}

    Parameters
    ----------
    engine : Engine
        Its :meth:`~mountctl.engine.params.Engine.shaking_force_amplitude` sets the force.
    rpm : float
        Crank speed at t = 0, rev/min (0 to :data:`~mountctl._validate.MAX_RPM`, 30 000).
    rpm_rate : float
        Ramp rate, rev/min per s (0: constant speed; at most :data:`MAX_RPM_RATE` in
        magnitude); a speed the ramp reaches outside 0-30 000 rev/min raises where it is
        evaluated.
    phase : float
        Force phase at t = 0, rad.
    input : str
        The system input that receives the force, N.

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> drive = EngineDrive(yim2002_engine(), 1500.0)
    >>> drive.max_frequency(1.0)  # the second engine order, Hz
    50.0
    """

    engine: Engine
    rpm: float
    rpm_rate: float = 0.0
    phase: float = 0.0
    input: str = "f_engine"

    def __post_init__(self):
        if not isinstance(self.engine, Engine):
            raise ValueError(f"engine must be an Engine, got {self.engine!r}")
        object.__setattr__(self, "rpm", _speed("rpm", self.rpm))
        for name in ("rpm_rate", "phase"):
            v = finite(name, getattr(self, name))
            object.__setattr__(self, name, v)
        if abs(self.rpm_rate) > MAX_RPM_RATE:
            raise ValueError(
                f"rpm_rate = {self.rpm_rate!r} rev/min per s exceeds the limit of "
                f"{MAX_RPM_RATE:.0f} rev/min per s (0 to {MAX_RPM:.0f} rev/min in 0.1 s)"
            )

    @property
    def force_coefficient(self) -> float:
        """F / omega^2, N s^2 (4 M_p R^2 / L)."""
        return float(self.engine.shaking_force_amplitude(60.0 / (2 * math.pi)))

    @property
    def omega0(self) -> float:
        """Crank speed at t = 0, rad/s."""
        return 2 * math.pi * self.rpm / 60.0

    @property
    def alpha(self) -> float:
        """Crank angular acceleration, rad/s^2."""
        return 2 * math.pi * self.rpm_rate / 60.0

    def rpm_at(self, t) -> np.ndarray:
        """Crank speed at times ``t`` (s), rev/min; raises if it becomes negative."""
        n = self.rpm + self.rpm_rate * np.asarray(t, dtype=float)
        if np.any(n < 0):
            raise ValueError(
                f"the run-up reaches a negative speed ({n.min():.4g} rpm) within the time span"
            )
        if np.any(n > MAX_RPM):
            raise ValueError(
                f"the run-up reaches {n.max():.6g} rev/min within the time span, over the limit "
                f"of {MAX_RPM:.0f} rev/min (rpm = {self.rpm:g}, rpm_rate = {self.rpm_rate:g})"
            )
        return n

    def force(self, t) -> np.ndarray:
        """Shaking force at times ``t`` (s), N."""
        t = np.asarray(t, dtype=float)
        w = 2 * math.pi * self.rpm_at(t) / 60.0
        theta = self.omega0 * t + 0.5 * self.alpha * t**2
        return self.force_coefficient * w**2 * np.cos(2 * theta + self.phase)

    def max_frequency(self, t_end: float) -> float:
        """Highest force frequency (twice the crank's) on [0, t_end], Hz."""
        return 2 * float(np.max(self.rpm_at([0.0, t_end]))) / 60.0


def run_up_drive(
    engine: Engine, rpm_start: float, rpm_end: float, duration: float, **kw
) -> EngineDrive:
    """An :class:`EngineDrive` sweeping linearly from ``rpm_start`` to ``rpm_end``.

    Parameters
    ----------
    engine : Engine
        Sets the shaking force (:meth:`~mountctl.engine.params.Engine.shaking_force_amplitude`).
    rpm_start, rpm_end : float
        Crank speed at t = 0 and at t = ``duration``, rev/min (0 to 30 000; a value outside
        raises a ValueError naming it).
    duration : float
        Length of the sweep, s (> 0).
    **kw
        ``phase`` (rad) and ``input`` of :class:`EngineDrive`.

    Returns
    -------
    EngineDrive
        With ``rpm_rate = (rpm_end - rpm_start) / duration``, rev/min per s.

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> run_up_drive(yim2002_engine(), 300.0, 500.0, 20.0).rpm_rate
    10.0
    """
    duration = positive("duration", duration)
    start, end = _speed("rpm_start", rpm_start), _speed("rpm_end", rpm_end)
    return EngineDrive(engine, start, (end - start) / duration, **kw)


def _speed(name: str, value) -> float:
    """A crank speed, rev/min: finite, >= 0 and at most :data:`MAX_RPM`; errors name it."""
    v = nonnegative(name, value)
    if v > MAX_RPM:
        raise ValueError(f"{name} = {value!r} rev/min exceeds the limit of {MAX_RPM:.0f} rev/min")
    return v


@dataclass(frozen=True)
class EngineTorque:
    """The engine's second-order torque on the powertrain about its crank axis.

    .. math::

        T(t) = \\mathrm{Re}\\left[\\left(c\\, \\omega^2 - A e^{i\\varphi}\\right)
        e^{i (2\\theta + \\varphi_0)}\\right]

    with the inertia torque c omega^2 of the crank train
    (:func:`mountctl.engine.torque.inertia_torque_coefficient`, c omega^2 sin 2 theta on
    the block) and the reaction of the firing torque's second order A e^{i phi}
    (:class:`~mountctl.engine.FiringTorque`), in the crank angle theta and the phase
    phi_0 of an :class:`EngineDrive` (whose force is F cos(2 theta + phi_0)). The mean firing
    torque is a static load (a static roll of the powertrain) and is left out: the
    simulations run about static equilibrium.

    Parameters
    ----------
    crank_train : Engine
        The crank train of the inertia torque (Table 4's with the rod:
        :func:`mountctl.presets.yim2002_crank_train`).
    firing : FiringTorque, optional
        The gas torque; ``None``: the inertia torque only.
    inertia : bool
        Include the inertia torque.
    input : str
        The system input that receives the torque, N m.

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_crank_train, yim2002_engine
    >>> tq = EngineTorque(yim2002_crank_train())
    >>> t = np.linspace(0.0, 0.01, 5)
    >>> bool(abs(tq.torque(EngineDrive(yim2002_engine(), 1500.0), t)).max() > 100.0)  # N m
    True
    """

    crank_train: Engine
    firing: FiringTorque | None = None
    inertia: bool = True
    input: str = "t_engine"

    def __post_init__(self):
        if not isinstance(self.crank_train, Engine):
            raise ValueError(f"crank_train must be an Engine, got {self.crank_train!r}")
        if self.firing is not None and not isinstance(self.firing, FiringTorque):
            raise ValueError(f"firing must be a FiringTorque or None, got {self.firing!r}")
        if not isinstance(self.input, str) or not self.input:
            raise ValueError(f"input must be a signal name, got {self.input!r}")

    @property
    def per_omega2(self) -> complex:
        """The inertia part c, N m s^2 (0 without it)."""
        return inertia_torque_coefficient(self.crank_train) if self.inertia else 0j

    @property
    def constant(self) -> complex:
        """The firing part on the block, -A e^{i phi}, N m (0 without it)."""
        return -self.firing.phasor if self.firing is not None else 0j

    def amplitude(self, rpm) -> np.ndarray:
        """Second-order torque amplitude |c omega^2 - A e^{i phi}| at crank speeds, N m.

        Parameters
        ----------
        rpm : float or array_like
            Crank speeds, rev/min (>= 0).
        """
        w = 2 * math.pi * np.asarray(rpm, dtype=float) / 60.0
        if np.any(~np.isfinite(w)) or np.any(w < 0):
            raise ValueError(f"rpm must be finite and non-negative, got {rpm!r}")
        if np.any(w > 2 * math.pi * MAX_RPM / 60.0):
            raise ValueError(f"rpm exceeds the limit of {MAX_RPM:.0f} rev/min, got {rpm!r}")
        return np.abs(self.per_omega2 * w**2 + self.constant)

    def torque(self, drive: EngineDrive, t) -> np.ndarray:
        """The torque on the powertrain at times ``t`` (s from the drive's start), N m.

        Parameters
        ----------
        drive : EngineDrive
            Crank speed, its ramp and the phase phi_0.
        t : array_like
            Times, s.
        """
        if not isinstance(drive, EngineDrive):
            raise ValueError(f"drive must be an EngineDrive, got {drive!r}")
        t = np.asarray(t, dtype=float)
        w = 2 * math.pi * drive.rpm_at(t) / 60.0
        theta = drive.omega0 * t + 0.5 * drive.alpha * t**2
        phasor = self.per_omega2 * w**2 + self.constant
        return np.real(phasor * np.exp(1j * (2 * theta + drive.phase)))

    def inputs(self, drive: EngineDrive, time) -> dict:
        """The torque sampled on the simulation's time grid, for its ``inputs=`` argument.

        The simulators interpolate it by the cubic spline through the samples: keep at least
        20 samples per period of the second order (about 1e-4 relative).

        Parameters
        ----------
        drive : EngineDrive
            The engine drive of the same run.
        time : array_like
            The output times of the run, s (its start is the drive's t = 0).

        Returns
        -------
        dict
            ``{input: samples}`` in N m.
        """
        t = time_grid(time)
        per_period = 1.0 / ((t[1] - t[0]) * max(drive.max_frequency(t[-1] - t[0]), 1e-300))
        if per_period < 20 * (1 - 1e-9):
            warnings.warn(
                f"EngineTorque.inputs: {per_period:.3g} samples per period of the second order "
                f"(at most {drive.max_frequency(t[-1] - t[0]):g} Hz); the spline through them "
                "misses the torque's amplitude: sample the run at least 20 times per period",
                UserWarning,
                stacklevel=2,
            )
        return {self.input: self.torque(drive, t - t[0])}
