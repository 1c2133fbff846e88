"""Default vehicle parameters: frozen, validated dataclasses in SI units.

The paper (Yim et al., Section V) gives only the engine and its mount; its 32-body DADS vehicle
is not published. The defaults here are a **representative mid-size front-engine sedan**,
chosen to the ride targets of the textbooks rather than measured on a car:

* body bounce about 1.2 Hz front and 1.35 Hz rear (rear above front: Olley's flat-ride rule),
  wheel hop 11-12 Hz, suspension damping ratio 0.25-0.3, unsprung/sprung mass ratio about
  0.1: T. D. Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992, ch. 5 (Ride) and
  J. Y. Wong, *Theory of Ground Vehicles*, 3rd ed., Wiley 2001, ch. 7;
* body mass 1100 kg without the powertrain, pitch and roll radii of gyration 1.26 m and
  0.64 m, wheelbase 2.70 m, track 1.50 m: typical of a 1990s D-segment saloon;
* the powertrain is the paper's: 225 kg (Table 4), carried by three mounts of 75 kg static
  share each, which is Table 3's engine mass M_en on one mount.

Variants come from :func:`dataclasses.replace`, which validates again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .._validate import check_fields, nonnegative, positive
from ..powertrain.presets import DEFAULT_LAYOUT

__all__ = [
    "Corner",
    "FullVehicleParams",
    "HalfCarParams",
    "PitchPlaneEngine",
    "QuarterCarParams",
    "default_full_vehicle",
    "default_half_car",
    "default_half_car_engine",
    "default_quarter_car",
]


def _finite(name, value):
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


@dataclass(frozen=True)
class QuarterCarParams:
    """A quarter car: sprung mass on a spring-damper, on a wheel, on a tyre spring.

    Parameters
    ----------
    sprung_mass : float
        Body mass on this corner, kg (without the engine when an engine is added).
    unsprung_mass : float
        Wheel, hub, brake and the unsprung share of the suspension, kg.
    k_suspension : float
        Suspension (wheel-rate) stiffness, N/m.
    c_suspension : float
        Suspension damping at the wheel, N s/m.
    k_tyre : float
        Tyre radial stiffness, N/m.
    """

    sprung_mass: float
    unsprung_mass: float
    k_suspension: float
    c_suspension: float
    k_tyre: float

    def __post_init__(self):
        check_fields(
            self,
            {
                "sprung_mass": positive,
                "unsprung_mass": positive,
                "k_suspension": positive,
                "c_suspension": nonnegative,
                "k_tyre": positive,
            },
        )


@dataclass(frozen=True)
class Corner:
    """Suspension, wheel and tyre of one wheel station (or of an axle, lumped).

    Parameters
    ----------
    k_suspension : float
        Wheel-rate stiffness, N/m.
    c_suspension : float
        Damping at the wheel, N s/m.
    unsprung_mass : float
        kg.
    k_tyre : float
        Tyre radial stiffness, N/m.
    """

    k_suspension: float
    c_suspension: float
    unsprung_mass: float
    k_tyre: float

    def __post_init__(self):
        check_fields(
            self,
            {
                "k_suspension": positive,
                "c_suspension": nonnegative,
                "unsprung_mass": positive,
                "k_tyre": positive,
            },
        )

    def lumped(self, n: int = 2) -> Corner:
        """``n`` such corners in parallel (an axle of the pitch-plane model)."""
        return Corner(
            n * self.k_suspension, n * self.c_suspension, n * self.unsprung_mass, n * self.k_tyre
        )


@dataclass(frozen=True)
class HalfCarParams:
    """A pitch-plane (bicycle) half car: body heave and pitch on a front and a rear axle.

    Parameters
    ----------
    body_mass : float
        Sprung mass without the engine, kg.
    pitch_inertia : float
        About the body's CG, kg m^2 (without the engine).
    cg_to_front, cg_to_rear : float
        Distances from the body CG to the front and rear axles, m.
    front, rear : Corner
        Axle values (both wheels lumped).
    """

    body_mass: float
    pitch_inertia: float
    cg_to_front: float
    cg_to_rear: float
    front: Corner
    rear: Corner

    def __post_init__(self):
        check_fields(
            self,
            {
                "body_mass": positive,
                "pitch_inertia": positive,
                "cg_to_front": positive,
                "cg_to_rear": positive,
            },
        )
        for name in ("front", "rear"):
            if not isinstance(getattr(self, name), Corner):
                raise ValueError(f"{name} must be a Corner, got {getattr(self, name)!r}")

    @property
    def wheelbase(self) -> float:
        """m."""
        return self.cg_to_front + self.cg_to_rear


@dataclass(frozen=True)
class PitchPlaneEngine:
    """The engine in the pitch plane: heave and pitch, on vertical mounts.

    Parameters
    ----------
    mass : float
        kg.
    pitch_inertia : float
        About its CG, kg m^2.
    position : float
        Longitudinal position of its CG ahead of the body CG, m.
    mount_positions : tuple of float
        Longitudinal positions of the mounts relative to the engine CG, m (+ forward); the
        mounts attach to the body at the same x.
    """

    mass: float
    pitch_inertia: float
    position: float
    mount_positions: tuple = field(default=(-0.25, 0.0, 0.25))

    def __post_init__(self):
        check_fields(self, {"mass": positive, "pitch_inertia": positive, "position": _finite})
        pos = tuple(
            _finite(f"mount_positions[{i}]", x) for i, x in enumerate(self.mount_positions)
        )
        if len(pos) < 2:
            raise ValueError(
                f"mount_positions needs at least two mounts (heave and pitch), got {pos!r}"
            )
        object.__setattr__(self, "mount_positions", pos)


@dataclass(frozen=True)
class FullVehicleParams:
    """Body heave, roll and pitch on four wheel stations (ISO 8855 axes, x forward, y left).

    Parameters
    ----------
    body_mass : float
        Sprung mass without the powertrain, kg.
    roll_inertia, pitch_inertia : float
        About the body CG, kg m^2.
    cg_to_front, cg_to_rear : float
        m.
    track_front, track_rear : float
        Lateral distance between the wheel centres, m.
    front, rear : Corner
        Per wheel.
    powertrain_position : tuple of float
        Powertrain CG relative to the body CG, (x, y, z), m.
    """

    body_mass: float
    roll_inertia: float
    pitch_inertia: float
    cg_to_front: float
    cg_to_rear: float
    track_front: float
    track_rear: float
    front: Corner
    rear: Corner
    powertrain_position: tuple = (1.0, 0.0, 0.0)

    def __post_init__(self):
        check_fields(
            self,
            {
                "body_mass": positive,
                "roll_inertia": positive,
                "pitch_inertia": positive,
                "cg_to_front": positive,
                "cg_to_rear": positive,
                "track_front": positive,
                "track_rear": positive,
            },
        )
        for name in ("front", "rear"):
            if not isinstance(getattr(self, name), Corner):
                raise ValueError(f"{name} must be a Corner, got {getattr(self, name)!r}")
        pos = tuple(self.powertrain_position)
        if len(pos) != 3:
            raise ValueError(f"powertrain_position must be (x, y, z) in m, got {pos!r}")
        object.__setattr__(
            self,
            "powertrain_position",
            tuple(_finite(f"powertrain_position[{i}]", v) for i, v in enumerate(pos)),
        )

    @property
    def wheelbase(self) -> float:
        """m."""
        return self.cg_to_front + self.cg_to_rear


def default_full_vehicle() -> FullVehicleParams:
    """The default sedan (see the module docstring for the sources of the values).

    Front corner: wheel rate 24 kN/m, 1800 N s/m, 40 kg unsprung, tyre 200 kN/m; rear corner:
    20 kN/m, 1500 N s/m, 35 kg, 200 kN/m. Body 1100 kg, I_xx 450 kg m^2, I_yy 1750 kg m^2,
    CG 1.20 m behind the front axle, wheelbase 2.70 m, track 1.50 m; powertrain CG 1.0 m ahead
    of the body CG.
    """
    return FullVehicleParams(
        body_mass=1100.0,
        roll_inertia=450.0,
        pitch_inertia=1750.0,
        cg_to_front=1.20,
        cg_to_rear=1.50,
        track_front=1.50,
        track_rear=1.50,
        front=Corner(24e3, 1800.0, 40.0, 200e3),
        rear=Corner(20e3, 1500.0, 35.0, 200e3),
        powertrain_position=(1.0, 0.0, 0.0),
    )


def default_quarter_car() -> QuarterCarParams:
    """A front corner of :func:`default_full_vehicle`: the body's static share on it.

    Sprung mass 1100 kg x 1.50/2.70 / 2 = 305.6 kg (without the engine: add the paper's
    75 kg engine on its mount, Table 3), front corner suspension and tyre.
    """
    v = default_full_vehicle()
    share = v.body_mass * v.cg_to_rear / v.wheelbase / 2
    c = v.front
    return QuarterCarParams(share, c.unsprung_mass, c.k_suspension, c.c_suspension, c.k_tyre)


def default_half_car() -> HalfCarParams:
    """The pitch-plane model of :func:`default_full_vehicle`: both sides lumped per axle."""
    v = default_full_vehicle()
    return HalfCarParams(
        body_mass=v.body_mass,
        pitch_inertia=v.pitch_inertia,
        cg_to_front=v.cg_to_front,
        cg_to_rear=v.cg_to_rear,
        front=v.front.lumped(2),
        rear=v.rear.lumped(2),
    )


def default_half_car_engine() -> PitchPlaneEngine:
    """The paper's 225 kg powertrain (Table 4) in the pitch plane, on three vertical mounts.

    Pitch inertia 8.51 kg m^2 (Table 4's moment about the crank axis, not a principal
    value; the crankshaft of a transverse engine lies along the vehicle's y axis). The mounts
    are the full vehicle's (:data:`mountctl.powertrain.DEFAULT_LAYOUT`, **assumed**): their
    fore-aft positions, engine-side and gearbox-side mounts 0.10 m ahead of the engine CG
    and the rear mount 0.20 m behind it, so that each carries 75 kg statically (Table 3's
    M_en); the engine CG sits 1.0 m ahead of the body CG. These mounts act vertically only:
    ``half_car(params, yim2002_powertrain(...))`` keeps their horizontal stiffness and
    heights too (the full vehicle's mounts in its pitch plane).
    """
    v = default_full_vehicle()
    return PitchPlaneEngine(
        mass=225.0,
        pitch_inertia=8.51,
        position=v.powertrain_position[0],
        mount_positions=tuple(float(r[0]) for r in DEFAULT_LAYOUT.values()),
    )
