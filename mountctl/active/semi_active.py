r"""Semi-active mounts: a switchable track, and a track loss as a control input.

A switchable hydraulic mount has two fluid paths: at idle a valve opens a short, wide bypass
whose fluid resonance sits near the idle firing order (a soft mount there); above a switching
speed the valve closes and the long inertia track damps the engine bounce (eqs. 4-7 for
either state). :func:`switchable_response` runs the engine's harmonic balance (eq. 9) in both
states and picks the state by speed, or by a schedule the user gives.

A variable orifice makes the track's minor-loss coefficient K of eq. (5),

.. math::

    f_{track} = A_c \left(f \frac{L_t}{D_h} + K\right) \frac{\rho}{2} |u| u,

a control input. :func:`orifice_schedule` finds, at each engine speed, the coefficient (of a
given set) that minimises the transmitted force: the steady-state optimum of a quasi-static
orifice controller.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .._fields import checked, field_spec, parameter_set
from .._validate import speed_grid
from ..engine.on_mount import engine_response
from ..engine.params import Engine
from ..mount.params import HydraulicMount

__all__ = [
    "OrificeSchedule",
    "SwitchableMount",
    "SwitchableResponse",
    "orifice_schedule",
    "switchable_response",
]


def _mount(name, value):
    if not isinstance(value, HydraulicMount):
        raise ValueError(f"{name} must be a HydraulicMount, got {value!r}")
    return value


@parameter_set
@dataclass(frozen=True)
class SwitchableMount:
    """A hydraulic mount with two switchable fluid paths (a bypass open at idle).

    Examples
    --------
    >>> from mountctl.active.presets import assumed_switchable_mount
    >>> sw = assumed_switchable_mount()
    >>> round(sw.idle.fluid_resonance_hz, 1), round(sw.drive.fluid_resonance_hz, 2)  # Hz
    (35.1, 11.11)
    """

    idle: HydraulicMount = field_spec(  # noqa: RUF009 (a Field, as dataclasses.field)
        "-",
        "The mount with the valve open (the bypass), below the switching speed.",
        _mount,
        domain="a HydraulicMount",
    )
    drive: HydraulicMount = field_spec(  # noqa: RUF009 (a Field, as dataclasses.field)
        "-",
        "The mount with the valve closed (the inertia track), above it.",
        _mount,
        domain="a HydraulicMount",
    )
    switch_rpm: float = field_spec(
        "rev/min", "Crank speed at which the valve closes.", plausible=(100.0, 1e4)
    )

    def __post_init__(self):
        with checked(self):
            pass

    def state(self, rpm) -> np.ndarray:
        """True where the valve is open (idle state): rpm < switch_rpm."""
        return np.asarray(rpm, dtype=float) < self.switch_rpm


@dataclass(frozen=True, eq=False)
class SwitchableResponse:
    """The engine on a switchable mount against speed.

    Attributes
    ----------
    rpm : ndarray
        rev/min.
    idle_state : ndarray of bool
        Where the valve is open.
    transmitted_force, displacement : ndarray
        First-harmonic amplitudes of the switched mount, N and m.
    idle_force, drive_force : ndarray
        The transmitted force with the valve always open and always closed, N.
    mount : SwitchableMount
    harmonics : int
    """

    rpm: np.ndarray
    idle_state: np.ndarray
    transmitted_force: np.ndarray
    displacement: np.ndarray
    idle_force: np.ndarray
    drive_force: np.ndarray
    mount: SwitchableMount
    harmonics: int


def switchable_response(
    mount: SwitchableMount,
    engine: Engine,
    rpm,
    harmonics: int = 1,
    *,
    schedule: Callable | None = None,
) -> SwitchableResponse:
    """The engine's response (eq. 9) on a switchable mount, the state chosen by speed.

    Parameters
    ----------
    mount : SwitchableMount
    engine : Engine
    rpm : array_like
        Crank speeds, rev/min.
    harmonics : int
        Harmonics of the balance (1: the paper's method).
    schedule : callable, optional
        ``schedule(rpm) -> bool array``, True where the valve is open; default
        :meth:`SwitchableMount.state`.

    Returns
    -------
    SwitchableResponse

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.active.presets import assumed_switchable_mount
    >>> res = switchable_response(assumed_switchable_mount(), yim2002_engine(), [900.0, 3000.0])
    >>> res.idle_state.tolist()
    [True, False]
    """
    if not isinstance(mount, SwitchableMount):
        raise ValueError(f"mount must be a SwitchableMount, got {mount!r}")
    r = speed_grid(rpm)
    state = np.asarray((schedule or mount.state)(r), dtype=bool)
    if state.shape != r.shape:
        raise ValueError(f"schedule must return one bool per speed, got shape {state.shape}")
    idle = engine_response(mount.idle, engine, r, harmonics)
    drive = engine_response(mount.drive, engine, r, harmonics)
    return SwitchableResponse(
        r,
        state,
        np.where(state, idle.transmitted_force, drive.transmitted_force),
        np.where(state, idle.displacement, drive.displacement),
        idle.transmitted_force,
        drive.transmitted_force,
        mount,
        harmonics,
    )


@dataclass(frozen=True, eq=False)
class OrificeSchedule:
    """The best track loss coefficient at each speed (a quasi-static variable orifice).

    Attributes
    ----------
    rpm : ndarray (n,)
        rev/min.
    minor_loss : ndarray (n_k,)
        The coefficients tried.
    force : ndarray (n_k, n)
        Transmitted force amplitude for each coefficient, N.
    best_loss : ndarray (n,)
        The coefficient of least force at each speed.
    best_force : ndarray (n,)
        That force, N.
    """

    rpm: np.ndarray
    minor_loss: np.ndarray
    force: np.ndarray
    best_loss: np.ndarray
    best_force: np.ndarray


def orifice_schedule(
    mount: HydraulicMount, engine: Engine, rpm, minor_loss, harmonics: int = 1
) -> OrificeSchedule:
    """The minor-loss coefficient K of eq. (5), among ``minor_loss``, that minimises the force.

    Parameters
    ----------
    mount : HydraulicMount
    engine : Engine
    rpm : array_like
        rev/min.
    minor_loss : array_like
        Coefficients the orifice can take (>= 0).
    harmonics : int
        Harmonics of the balance.

    Returns
    -------
    OrificeSchedule

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.mount.presets import yim2002_mount
    >>> s = orifice_schedule(yim2002_mount(), yim2002_engine(), [300.0, 600.0], [0.0, 100.0])
    >>> s.best_loss.tolist()  # little loss below the bounce resonance, much near it
    [0.0, 100.0]
    """
    r = speed_grid(rpm)
    ks = np.atleast_1d(np.asarray(minor_loss, dtype=float))
    force = np.array(
        [
            engine_response(
                dataclasses.replace(mount, minor_loss=float(k)), engine, r, harmonics
            ).transmitted_force
            for k in ks
        ]
    )
    best = np.argmin(force, axis=0)
    return OrificeSchedule(r, ks, force, ks[best], force[best, np.arange(r.size)])
