"""Parameter sets of the mounts and the engine: frozen, validated dataclasses in SI units.

The field names follow Table 3 of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic
Analysis of Hydraulic Engine Mount System*. The paper gives mm, mm^2 and N/mm; every field here is
in m, m^2, N/m, kg, Pa and s. Published sets live in :mod:`mountctl.presets`; variants come from
:func:`dataclasses.replace`, which validates again.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import KW_ONLY, dataclass

import numpy as np

from .._validate import (
    check_derived,
    check_fields,
    field_rules,
    loss_factor,
    nonnegative,
    one_of,
    positive,
    speed_grid,
)
from .decoupler import Decoupler
from .friction import check_friction, friction_factor, friction_loss, reynolds_number

__all__ = [
    "CAVITATION_MODELS",
    "TRACK_FLOW_MODELS",
    "Decoupler",
    "Engine",
    "HydraulicMount",
    "RubberMount",
]

CAVITATION_MODELS = ("flag", "model")
TRACK_FLOW_MODELS = ("quasi_steady", "unsteady")


_DERIVED = {
    "equivalent_fluid_mass": "density, track_length, chamber_area and track_area",
    "fluid_resonance_hz": "k_bulge and the equivalent fluid mass",
}


@dataclass(frozen=True)
class RubberMount:
    """A plain rubber mount: the main rubber of the hydraulic mount without the fluid.

    Parameters
    ----------
    k_rubber : float
        Vertical (axial) stiffness K_m, N/m.
    eta_rubber : float
        Vertical loss factor eta_m, in [0, 1).
    k_horizontal : float
        Horizontal (transverse) stiffness K_h, N/m.
    eta_horizontal : float
        Horizontal loss factor eta_h, in [0, 1).
    """

    k_rubber: float
    eta_rubber: float
    k_horizontal: float
    eta_horizontal: float

    def __post_init__(self):
        rules = field_rules(positive, "k_rubber k_horizontal") | field_rules(
            loss_factor, "eta_rubber"
        )
        check_fields(self, rules | field_rules(loss_factor, "eta_horizontal"))

    @property
    def static_stiffness(self) -> float:
        """Axial stiffness at 0 Hz, N/m (K_m)."""
        return self.k_rubber

    @property
    def high_frequency_stiffness(self) -> float:
        """Axial storage stiffness at high frequency, N/m (K_m: the rubber alone)."""
        return self.k_rubber


@dataclass(frozen=True)
class HydraulicMount:
    """A hydraulic engine mount (paper Fig. 4, eqs. 4-9, Table 3), SI units.

    Parameters
    ----------
    k_rubber : float
        Main-rubber vertical stiffness K_m, N/m (Table 3: 393 N/mm).
    eta_rubber : float
        Main-rubber vertical loss factor, in [0, 1).
    k_bulge : float
        Bulge stiffness K_b, N/m (Table 3: 110 N/mm).
    eta_bulge : float
        Bulge loss factor, in [0, 1).
    k_horizontal : float
        Main-rubber horizontal stiffness K_h, N/m.
    eta_horizontal : float
        Horizontal loss factor, in [0, 1).
    chamber_area : float
        Equivalent piston area of the upper chamber A_c, m^2 (Table 3: 1250 mm^2).
    track_area : float
        Inertia-track cross section A_t, m^2 (9 mm^2).
    track_length : float
        Inertia-track length L_t, m (125 mm).
    track_diameter : float
        Hydraulic diameter of the track D_h, m (3 mm).
    minor_loss : float
        Minor-loss coefficient K of the track entry and exit (1.5).
    density : float
        Fluid density rho, kg/m^3 (1040).
    viscosity : float
        Kinematic viscosity nu, m^2/s (1.8e-6).
    friction : str or float
        Friction-factor model, see :mod:`mountctl.friction`.
    decoupler : Decoupler or None
        Optional decoupler plate; ``None`` (the paper's model) by default.
    vapour_pressure : float
        Absolute vapour pressure of the fluid, Pa (water-glycol: about 2.3 kPa at 20 C).
    static_pressure : float
        Absolute static pressure in the chambers, Pa (atmospheric by default).
    cavitation : {"flag", "model"}
        ``"flag"`` (the paper's model): the upper chamber stays linear below the vapour
        pressure and results that go there are flagged (``CavitationWarning``). ``"model"``:
        the chamber's pressure-volume law has a floor at ``vapour_pressure`` (a vapour volume
        grows at nearly constant pressure), see :mod:`mountctl.mount.cavitation`.
    cavitation_smoothing : float
        Width w of the one-sided C1 smoothing of the vapour-pressure floor, Pa (1 kPa): the
        law is exactly linear above ``vapour_pressure + w``.
    track_flow : {"quasi_steady", "unsteady"}
        ``"quasi_steady"`` (the paper's model): a plug of fluid mass with the steady loss law.
        ``"unsteady"``: the exact oscillating laminar (Womersley) impedance of the track, see
        :mod:`mountctl.mount.track_flow`.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()  # Table 3, in SI units
    >>> m.k_rubber, round(m.equivalent_fluid_mass, 2), round(m.fluid_resonance_hz, 2)
    (393000.0, 22.57, 11.11)
    """

    k_rubber: float
    eta_rubber: float
    k_bulge: float
    eta_bulge: float
    k_horizontal: float
    eta_horizontal: float
    chamber_area: float
    track_area: float
    track_length: float
    track_diameter: float
    minor_loss: float
    density: float
    viscosity: float
    friction: str | float = "churchill"
    decoupler: Decoupler | None = None
    vapour_pressure: float = 2.3e3
    static_pressure: float = 101.325e3
    cavitation: str = "flag"
    cavitation_smoothing: float = 1e3
    track_flow: str = "quasi_steady"

    def __post_init__(self):
        check_fields(
            self,
            field_rules(positive, "k_rubber k_bulge k_horizontal chamber_area track_area")
            | field_rules(
                positive, "track_length track_diameter density viscosity static_pressure"
            )
            | field_rules(loss_factor, "eta_rubber eta_bulge eta_horizontal")
            | field_rules(nonnegative, "minor_loss vapour_pressure")
            | field_rules(positive, "cavitation_smoothing")
            | {"friction": check_friction, "cavitation": one_of(CAVITATION_MODELS)}
            | {"track_flow": one_of(TRACK_FLOW_MODELS)},
        )
        if self.decoupler is not None and not isinstance(self.decoupler, Decoupler):
            raise ValueError(f"decoupler must be a Decoupler or None, got {self.decoupler!r}")
        if self.decoupler is not None and self.decoupler.area >= self.chamber_area:
            raise ValueError(
                f"decoupler.area ({self.decoupler.area!r} m^2) must be smaller than "
                f"chamber_area ({self.chamber_area!r} m^2)"
            )
        if self.vapour_pressure >= self.static_pressure:
            raise ValueError(
                f"vapour_pressure ({self.vapour_pressure!r} Pa) must be below static_pressure "
                f"({self.static_pressure!r} Pa, absolute)"
            )
        if self.cavitation_smoothing >= self.static_pressure - self.vapour_pressure:
            raise ValueError(  # the mount at rest must sit on the floor's linear part
                f"cavitation_smoothing ({self.cavitation_smoothing!r} Pa) must be below "
                "static_pressure - vapour_pressure "
                f"({self.static_pressure - self.vapour_pressure!r} Pa)"
            )
        if self.track_area >= self.chamber_area:
            raise ValueError(
                f"track_area ({self.track_area!r} m^2) must be smaller than chamber_area "
                f"({self.chamber_area!r} m^2)"
            )
        check_derived(self, _DERIVED)

    # --- derived quantities -------------------------------------------------------------
    @property
    def area_ratio(self) -> float:
        """A_c / A_t: track velocity per chamber velocity (eq. 4)."""
        return self.chamber_area / self.track_area

    @property
    def track_fluid_mass(self) -> float:
        """Mass of the fluid in the track, rho L_t A_t, kg (m in eq. 10)."""
        return self.density * self.track_length * self.track_area

    @property
    def equivalent_fluid_mass(self) -> float:
        """Equivalent fluid mass in chamber coordinates, M_e = rho L_t A_c^2 / A_t, kg (eq. 7)."""
        return self.density * self.track_length * self.chamber_area**2 / self.track_area

    @property
    def fluid_resonance_hz(self) -> float:
        """Undamped fluid resonance with the top and base held, sqrt(K_b/M_e)/(2 pi), Hz."""
        return math.sqrt(self.k_bulge / self.equivalent_fluid_mass) / (2 * math.pi)

    @property
    def static_stiffness(self) -> float:
        """Axial stiffness at 0 Hz, N/m: K_m (the fluid flows freely)."""
        return self.k_rubber

    @property
    def high_frequency_stiffness(self) -> float:
        """Axial storage stiffness as f -> infinity, N/m: K_m + K_b (the track is blocked)."""
        return self.k_rubber + self.k_bulge

    @property
    def quadratic_loss_coefficient(self) -> float:
        """c_q = (f L_t/D_h + K) (rho/2) A_t (A_c/A_t)^3, N s^2/m^2 (chamber coordinates).

        The loss force on the fluid in chamber coordinates is ``c_q |v_c| v_c``. Defined for a
        constant friction factor only; for Reynolds-dependent models see
        :func:`mountctl.track.loss_force`.
        """
        if isinstance(self.friction, str):
            raise ValueError(
                f"quadratic_loss_coefficient needs a constant friction factor, "
                f"the mount has friction={self.friction!r}"
            )
        return self._quadratic(self.friction)

    def _quadratic(self, f: float) -> float:
        return (
            (f * self.track_length / self.track_diameter + self.minor_loss)
            * 0.5
            * self.density
            * self.track_area
            * self.area_ratio**3
        )

    def reynolds_number(self, u):
        """Track Reynolds number |u| D_h / nu at track velocity ``u`` (m/s)."""
        return reynolds_number(u, self.track_diameter, self.viscosity)

    def friction_factor(self, u):
        """Darcy friction factor at track velocity ``u`` (m/s), per :attr:`friction`."""
        return friction_factor(self.friction, u, self.track_diameter, self.viscosity)

    def _friction_loss(self, u):
        return friction_loss(self.friction, u, self.track_diameter, self.viscosity)


@dataclass(frozen=True)
class Engine:
    """An in-line four: its mass on the mount and its crank train (eq. 9, Tables 3 and 4).

    Table 3's engine is lumped, ``Engine(mass, reciprocating_mass, crank_radius, rod_length)``:
    all of M_p moves with the piston pin. Table 4 adds the rod (keywords ``rod_mass``,
    ``rod_inertia``, ``rod_cg_big_end``), which the torque on the block needs; M_p then is
    the piston plus the rod's small-end share, and :attr:`piston_mass` the difference. In a
    :class:`~mountctl.powertrain.Powertrain` the ``mass`` is not used (``None`` there).

    Parameters
    ----------
    mass : float or None
        Engine mass on the mount M_en, kg (Table 3: 75 kg); ``None`` for a crank train only.
    reciprocating_mass : float
        Equivalent piston mass M_p per cylinder (the piston plus the rod's small-end share
        ``rod_mass rod_cg_big_end / rod_length``), kg (Table 3: 1.67 kg).
    crank_radius : float
        Crank radius R, m (0.0445 m).
    rod_length : float
        Connecting-rod length L (centre to centre), m (0.155 m).
    cylinders : int
        Number of cylinders: the in-line four (the integer 4) of the paper's force formula
        ``F = 4 M_p omega^2 R^2/L cos 2 omega t``.
    rod_mass : float
        Connecting-rod mass, kg (Table 4: 1.13 kg); 0 (default): the lumped engine.
    rod_inertia : float
        The rod's moment of inertia about its CG (axis parallel to the crankshaft), kg m^2
        (Table 4: 0.00349 kg m^2; default 0).
    rod_cg_big_end : float
        Distance of the rod's CG from the crank-pin (big-end) centre, m, at most L (Table 4:
        0.045 m; default 0).

    Examples
    --------
    >>> table3 = Engine(75.0, 1.67, 0.0445, 0.155)
    >>> round(float(table3.shaking_force_amplitude(3000.0)), 1)  # N, eq. (9)
    8423.0
    >>> table4 = Engine(None, 1.34 + 1.13 * 0.045 / 0.155, 0.0445, 0.155, rod_mass=1.13,
    ...                 rod_inertia=0.00349, rod_cg_big_end=0.045)
    >>> round(table4.reciprocating_mass, 3), round(table4.piston_mass, 12)
    (1.668, 1.34)
    """

    mass: float | None = None
    reciprocating_mass: float | None = None
    crank_radius: float | None = None
    rod_length: float | None = None
    cylinders: int = 4
    _: KW_ONLY
    rod_mass: float = 0.0
    rod_inertia: float = 0.0
    rod_cg_big_end: float = 0.0

    def __post_init__(self):
        for f in ("reciprocating_mass", "crank_radius", "rod_length"):
            if getattr(self, f) is None:
                raise ValueError(f"{f} is required (SI units)")
        rules = field_rules(positive, "reciprocating_mass crank_radius rod_length")
        rules |= field_rules(nonnegative, "rod_mass rod_inertia rod_cg_big_end")
        check_fields(self, rules | ({} if self.mass is None else {"mass": positive}))
        r, length, c = self.crank_radius, self.rod_length, self.cylinders
        if r >= length:
            raise ValueError(
                f"crank_radius ({r!r} m) must be smaller than rod_length ({length!r} m)"
            )
        if not isinstance(c, numbers.Integral) or isinstance(c, bool) or c != 4:
            raise ValueError(
                f"cylinders = {c!r}: only the in-line four (the integer 4) is modelled"
            )
        if self.rod_cg_big_end > length:
            raise ValueError(f"rod_cg_big_end ({self.rod_cg_big_end!r} m) exceeds rod_length")
        if self.piston_mass <= 0:
            raise ValueError(
                f"reciprocating_mass ({self.reciprocating_mass!r} kg) must exceed the rod's "
                "small-end share rod_mass rod_cg_big_end / rod_length (the piston's mass)"
            )

    @property
    def piston_mass(self) -> float:
        """The piston's own mass, M_p less the rod's small-end share, kg (Table 4: 1.34)."""
        return self.reciprocating_mass - self.rod_mass * self.rod_cg_big_end / self.rod_length

    @property
    def rod_cg_small_end(self) -> float:
        """Distance of the rod's CG from the piston-pin (small-end) centre, L - d_big, m."""
        return self.rod_length - self.rod_cg_big_end

    @property
    def two_mass_inertia(self) -> float:
        """Rod inertia of the two-point-mass model, m_rod d_big d_small, kg m^2.

        A rod with exactly this inertia about its CG is dynamically equivalent to two point
        masses at its pins; the real rod's difference from it adds an inertia-torque term.
        """
        return self.rod_mass * self.rod_cg_big_end * self.rod_cg_small_end

    @property
    def rod_ratio(self) -> float:
        """lambda = R / L."""
        return self.crank_radius / self.rod_length

    def shaking_force_amplitude(self, rpm):
        """Amplitude of the second-order vertical shaking force, N: 4 M_p omega^2 R^2 / L (eq. 9).

        Parameters
        ----------
        rpm : float or array_like
            Crankshaft speed, rev/min (finite, >= 0); the force oscillates at twice the
            crank frequency.

        Returns
        -------
        float or ndarray
            N, of the shape of ``rpm``.
        """
        shape = np.shape(rpm)
        r = speed_grid(np.ravel(rpm) if shape else rpm, allow_zero=True)
        omega = 2 * math.pi * r / 60.0
        amp = 4.0 * self.reciprocating_mass * omega**2 * self.crank_radius**2 / self.rod_length
        return amp.reshape(shape)[()]
