"""The engine on the mount: reciprocating excitation (eq. 9) and its periodic response.

Crank-slider kinematics of one cylinder, crank angle theta = omega t, crank radius R, rod
length L: the piston rises x(theta) = R cos(theta) + sqrt(L^2 - R^2 sin^2(theta)) above the crank
axis. The inertia force of the reciprocating mass M_p on the block, -M_p d^2x/dt^2, summed over
an in-line four (crank angles 0, 180, 180, 0 deg), has no first order; its series is

.. math::

    F(t) = 4 M_p R \\omega^2 \\left[A_2 \\cos 2\\omega t + A_4 \\cos 4\\omega t + \\dots\\right],
    \\quad A_2 = \\lambda + \\tfrac{\\lambda^3}{4} + \\tfrac{15\\lambda^5}{128} + \\dots,
    \\ \\lambda = R/L

whose leading term is the paper's F_en = 4 M_p omega^2 R^2/L cos 2 omega t (eq. 9). The exact
series is computed here numerically from the kinematics, not truncated.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ._validate import harmonics_count, speed_grid
from .channels import nonlinear_channels
from .harmonic_balance import HBOptions, _min_pressure, solve_periodic
from .lure import LurePlant
from .params import Engine, HydraulicMount, RubberMount

__all__ = [
    "EngineResponseResult",
    "engine_response",
    "shaking_force_harmonics",
]

FORCE_MODELS = ("paper", "exact")


def shaking_force_harmonics(engine: Engine, rpm, harmonics: int, model: str = "paper"):
    """Phasors of the vertical shaking force at harmonics k = 0..H of 2 x crank frequency, N.

    ``model="paper"``: only k = 1, 4 M_p omega^2 R^2 / L (eq. 9). ``"exact"``: the exact
    crank-slider series of the in-line four (orders 2, 4, 6, ... of the crank speed).
    Returns an array of shape (n_rpm, H + 1), phasor convention F = Re sum F_k e^{i k 2 omega t}.
    """
    rpm = speed_grid(rpm)
    harmonics = harmonics_count(harmonics)
    amp = engine.shaking_force_amplitude(rpm)
    out = np.zeros((rpm.size, harmonics + 1), complex)
    if model == "paper":
        out[:, 1] = amp
        return out
    if model != "exact":
        raise ValueError(f"force model must be one of {FORCE_MODELS}, got {model!r}")
    n = 4096
    theta = 2 * math.pi * np.arange(n) / n
    r, length = engine.crank_radius, engine.rod_length
    total = np.zeros(n)
    for phase in (0.0, math.pi, math.pi, 0.0):
        th = theta + phase
        s = r * np.sin(th)
        root = np.sqrt(length**2 - s**2)
        # d^2x/dtheta^2 of x = R cos + sqrt(L^2 - R^2 sin^2)
        acc = (
            -r * np.cos(th)
            - (r**2 * np.cos(2 * th)) / root
            - (r**4 * np.sin(2 * th) ** 2) / (4 * root**3)
        )
        total -= acc  # force on the block per unit M_p omega^2
    coef = np.fft.rfft(total) / n
    k2 = 2 * np.arange(harmonics + 1)  # orders 0, 2, 4, ... of the crank angle
    series = 2 * coef[k2]
    series[0] = coef[0]
    omega = 2 * math.pi * rpm / 60
    return engine.reciprocating_mass * omega[:, None] ** 2 * series[None, :]


@dataclass(frozen=True)
class EngineResponseResult:
    """Engine on the mount against engine speed (paper Figs. 5-6).

    Attributes
    ----------
    rpm : ndarray
        Crankshaft speed, rev/min; the excitation is at 2 x rpm / 60 Hz.
    displacement : ndarray
        First-harmonic amplitude of the engine displacement, m.
    transmitted_force : ndarray
        First-harmonic amplitude of the force on the base, N (the paper's
        (K_m + K_b) x_en - K_b x_c).
    displacement_harmonics, force_harmonics : ndarray, complex, (n_rpm, H + 1)
        Phasors of all balanced harmonics k = 0..H of the excitation frequency (m, N).
    excitation : ndarray, complex, (n_rpm, H + 1)
        Phasors of the shaking force applied to the engine, N.
    chamber_pressure : ndarray
        First-harmonic chamber pressure amplitude, Pa (zero for a rubber mount).
    min_pressure : ndarray or None
        Minimum absolute chamber pressure over the cycle, Pa.
    """

    mount: RubberMount | HydraulicMount
    engine: Engine
    rpm: np.ndarray
    harmonics: int
    force_model: str
    displacement: np.ndarray
    transmitted_force: np.ndarray
    displacement_harmonics: np.ndarray
    force_harmonics: np.ndarray
    excitation: np.ndarray
    chamber_pressure: np.ndarray
    min_pressure: np.ndarray | None

    @property
    def frequency(self) -> np.ndarray:
        """Excitation (second-order) frequency, Hz."""
        return 2 * self.rpm / 60.0

    @property
    def cavitation(self) -> np.ndarray:
        """True where the minimum absolute chamber pressure is below the vapour pressure."""
        if self.min_pressure is None:
            return np.zeros(self.rpm.shape, bool)
        return self.min_pressure < self.mount.vapour_pressure


def engine_plant(mount, engine: Engine) -> LurePlant:
    """Lur'e plant of the engine on the mount (:func:`mountctl.vehicle.engine_on_mount`, eq. 9),
    excited by ``f_engine``; its open channels are named ``<channel>_mount``."""
    from .vehicle.quarter import engine_on_mount

    hyd = isinstance(mount, HydraulicMount)
    channels = [
        dataclasses.replace(c, input=f"{c.input}_mount", output=f"{c.output}_mount")
        for c in (nonlinear_channels(mount) if hyd else [])
    ]
    return LurePlant(
        lambda f_ref: engine_on_mount(
            engine,
            mount,
            track="open" if hyd else "small_amplitude",
            rubber="viscous",
            reference_frequency=f_ref,
        ),
        excitation={"f_engine": 0},
        channels=channels,
        outputs=["z_engine", "f_mount", *(["p_chamber"] if hyd else [])],
    )


def engine_response(
    mount,
    engine: Engine,
    rpm,
    harmonics: int = 1,
    *,
    force: str = "paper",
    options: HBOptions | None = None,
) -> EngineResponseResult:
    """Engine displacement and transmitted force against engine speed (eq. 9, Figs. 5-6).

    Parameters
    ----------
    mount : HydraulicMount or RubberMount
    engine : Engine
    rpm : array_like
        Crankshaft speeds, rev/min (> 0).
    harmonics : int
        Harmonics of the excitation frequency 2 omega balanced (1: the paper's method, with
        C_e evaluated at 2 omega).
    force : {"paper", "exact"}
        The paper's second-order force, or the exact crank-slider series (all even orders).
    options : HBOptions, optional
    """
    if not isinstance(engine, Engine):
        raise ValueError(f"engine must be an Engine, got {engine!r}")
    if not isinstance(mount, HydraulicMount | RubberMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    r = speed_grid(rpm)
    h = harmonics_count(harmonics)
    forcing = shaking_force_harmonics(engine, r, h, force)[None]
    plant = engine_plant(mount, engine)
    sol = solve_periodic(
        plant,
        2 * r / 60.0,
        forcing,
        h,
        options,
        describe=lambda ia, jf: f"{r[jf]:g} rpm (excitation {2 * r[jf] / 60:g} Hz)",
    )
    z = sol.z[0]
    hyd = isinstance(mount, HydraulicMount)
    return EngineResponseResult(
        mount=mount,
        engine=engine,
        rpm=r,
        harmonics=h,
        force_model=force,
        displacement=np.abs(z[:, 1, 0]),
        transmitted_force=np.abs(z[:, 1, 1]),
        displacement_harmonics=z[:, :, 0],
        force_harmonics=z[:, :, 1],
        excitation=forcing[0],
        chamber_pressure=np.abs(z[:, 1, 2]) if hyd else np.zeros(r.size),
        min_pressure=_min_pressure(mount, z[:, :, 2]) if hyd else None,
    )
