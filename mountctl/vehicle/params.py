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

from dataclasses import dataclass, field

from .._fields import checked, field_spec, parameter_set, spec
from .._validate import finite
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


def _mass(doc: str):
    return field_spec("kg", doc)


def _inertia(doc: str):
    return field_spec("kg m^2", doc)


def _stiffness(doc: str):
    return field_spec("N/m", doc, plausible=(1e3, 1e8), paper_unit="N/mm")


def _damping(doc: str):
    return field_spec("N s/m", doc, "nonnegative")


def _distance(doc: str):
    """A dimension of the car, m: above 20 m it is almost surely in mm."""
    return field_spec("m", doc, plausible=(0.01, 20.0), paper_unit="mm")


def _corner(name: str, value):
    if not isinstance(value, Corner):
        raise ValueError(f"{name} must be a Corner, got {value!r}")
    return value


def _axle(doc: str) -> dict:
    return spec("-", doc, _corner, domain="a Corner")


def _positions(name: str, value) -> tuple:
    try:
        items = tuple(value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of positions in m, got {value!r}") from None
    return tuple(finite(f"{name}[{i}]", x) for i, x in enumerate(items))


@parameter_set
@dataclass(frozen=True)
class QuarterCarParams:
    """A quarter car: sprung mass on a spring-damper, on a wheel, on a tyre spring."""

    sprung_mass: float = _mass(
        "Body mass on this corner (without the engine when an engine is added)."
    )
    unsprung_mass: float = _mass("Wheel, hub, brake and the unsprung share of the suspension.")
    k_suspension: float = _stiffness("Suspension (wheel-rate) stiffness.")
    c_suspension: float = _damping("Suspension damping at the wheel.")
    k_tyre: float = _stiffness("Tyre radial stiffness.")

    def __post_init__(self):
        with checked(self):
            pass


@parameter_set
@dataclass(frozen=True)
class Corner:
    """Suspension, wheel and tyre of one wheel station (or of an axle, lumped)."""

    k_suspension: float = _stiffness("Wheel-rate stiffness.")
    c_suspension: float = _damping("Damping at the wheel.")
    unsprung_mass: float = _mass("Unsprung mass.")
    k_tyre: float = _stiffness("Tyre radial stiffness.")

    def __post_init__(self):
        with checked(self):
            pass

    def lumped(self, n: int = 2) -> Corner:
        """``n`` such corners in parallel (an axle of the pitch-plane model)."""
        return Corner(
            n * self.k_suspension, n * self.c_suspension, n * self.unsprung_mass, n * self.k_tyre
        )


class _TwoAxles:
    """A body on a front and a rear axle (fields ``cg_to_front``, ``cg_to_rear``, m)."""

    __slots__ = ()

    @property
    def wheelbase(self) -> float:
        """Distance between the axles, cg_to_front + cg_to_rear, m."""
        return self.cg_to_front + self.cg_to_rear


@parameter_set
@dataclass(frozen=True)
class HalfCarParams(_TwoAxles):
    """A pitch-plane (bicycle) half car: body heave and pitch on a front and a rear axle."""

    body_mass: float = _mass("Sprung mass without the engine.")
    pitch_inertia: float = _inertia("Pitch inertia about the body's CG, without the engine.")
    cg_to_front: float = _distance("Distance from the body CG to the front axle.")
    cg_to_rear: float = _distance("Distance from the body CG to the rear axle.")
    front: Corner = field(metadata=_axle("Front axle (both wheels lumped)."))
    rear: Corner = field(metadata=_axle("Rear axle (both wheels lumped)."))

    def __post_init__(self):
        with checked(self):
            pass


@parameter_set
@dataclass(frozen=True)
class PitchPlaneEngine:
    """The engine in the pitch plane: heave and pitch, on vertical mounts."""

    mass: float = _mass("Engine mass.")
    pitch_inertia: float = _inertia("Pitch inertia about the engine's CG.")
    position: float = field_spec(
        "m",
        "Longitudinal position of the engine CG ahead of the body CG.",
        "finite",
        plausible=(0.0, 20.0),
        paper_unit="mm",
    )
    mount_positions: tuple = field_spec(
        "m",
        "Longitudinal positions of the mounts from the engine CG (+ forward); the mounts "
        "attach to the body at the same x.",
        _positions,
        domain="finite, at least two",
        default=(-0.25, 0.0, 0.25),
    )

    def __post_init__(self):
        with checked(self):
            pos = self.mount_positions
            if len(pos) < 2:
                raise ValueError(
                    f"mount_positions needs at least two mounts (heave and pitch), got {pos!r}"
                )


@parameter_set
@dataclass(frozen=True)
class FullVehicleParams(_TwoAxles):
    """Body heave, roll and pitch on four wheel stations (ISO 8855 axes, x forward, y left)."""

    body_mass: float = _mass("Sprung mass without the powertrain.")
    roll_inertia: float = _inertia("Roll inertia about the body CG.")
    pitch_inertia: float = _inertia("Pitch inertia about the body CG.")
    cg_to_front: float = _distance("Distance from the body CG to the front axle.")
    cg_to_rear: float = _distance("Distance from the body CG to the rear axle.")
    track_front: float = _distance("Lateral distance between the front wheel centres.")
    track_rear: float = _distance("Lateral distance between the rear wheel centres.")
    front: Corner = field(metadata=_axle("Front wheel station (per wheel)."))
    rear: Corner = field(metadata=_axle("Rear wheel station (per wheel)."))
    powertrain_position: tuple = field_spec(
        "m",
        "Powertrain CG relative to the body CG, (x, y, z).",
        _positions,
        domain="finite (x, y, z)",
        plausible=(0.0, 20.0),
        paper_unit="mm",
        components="xyz",
        default=(1.0, 0.0, 0.0),
    )

    def __post_init__(self):
        with checked(self):
            pos = self.powertrain_position
            if len(pos) != 3:
                raise ValueError(f"powertrain_position must be (x, y, z) in m, got {pos!r}")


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
    are the full vehicle's (``mountctl.powertrain.DEFAULT_LAYOUT``, **assumed**): their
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
