"""Parameter sets of the mounts and the engine: frozen, validated dataclasses in SI units.

The field names follow Table 3 of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic
Analysis of Hydraulic Engine Mount System*. The paper gives mm, mm^2 and N/mm; every field here is
in m, m^2, N/m, kg, Pa and s. Published sets live in :mod:`mountctl.presets`; variants come from
:func:`dataclasses.replace`, which validates again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import check_fields, loss_factor, nonnegative, positive
from .friction import check_friction, friction_factor, friction_loss, reynolds_number

__all__ = ["Decoupler", "Engine", "HydraulicMount", "RubberMount"]


@dataclass(frozen=True)
class Decoupler:
    """A floating decoupler plate in parallel with the inertia track.

    The plate or membrane (area ``area``, mass ``mass``) moves within ``+-gap`` in its cage,
    held only by a soft centering stiffness ``stiffness`` (the paper calls the decoupler "a
    flexible membrane"; without it the plate position would be indeterminate, a pole at zero);
    the volume it sweeps passes between the chambers without going through the track. Beyond
    the gap the cage stops it with stiffness ``cage_stiffness`` (smoothly switched, see
    :func:`mountctl.channels.cage_force`). Its own flow path loses ``damping`` (N s/m).

    Parameters
    ----------
    area : float
        Plate area A_d, m^2.
    gap : float
        Free travel to either side, m.
    mass : float
        Plate mass plus entrained fluid, kg.
    stiffness : float
        Centering (membrane) stiffness inside the gap, N/m.
    damping : float
        Linear loss of the plate's flow path, N s/m (on the plate).
    cage_stiffness : float
        Contact stiffness of the cage once the gap is closed, N/m.
    smoothing : float
        Width of the smooth switch at the gap, m (a fraction of ``gap``).
    """

    area: float
    gap: float
    mass: float
    stiffness: float
    damping: float
    cage_stiffness: float
    smoothing: float

    def __post_init__(self):
        check_fields(
            self,
            {
                "area": positive,
                "gap": positive,
                "mass": positive,
                "stiffness": positive,
                "damping": nonnegative,
                "cage_stiffness": positive,
                "smoothing": positive,
            },
        )
        if self.smoothing >= self.gap:
            raise ValueError(
                f"smoothing ({self.smoothing!r} m) must be a fraction of gap ({self.gap!r} m)"
            )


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
        check_fields(
            self,
            {
                "k_rubber": positive,
                "eta_rubber": loss_factor,
                "k_horizontal": positive,
                "eta_horizontal": loss_factor,
            },
        )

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

    def __post_init__(self):
        check_fields(
            self,
            {
                "k_rubber": positive,
                "eta_rubber": loss_factor,
                "k_bulge": positive,
                "eta_bulge": loss_factor,
                "k_horizontal": positive,
                "eta_horizontal": loss_factor,
                "chamber_area": positive,
                "track_area": positive,
                "track_length": positive,
                "track_diameter": positive,
                "minor_loss": nonnegative,
                "density": positive,
                "viscosity": positive,
                "friction": check_friction,
                "vapour_pressure": nonnegative,
                "static_pressure": positive,
            },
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
        if self.track_area >= self.chamber_area:
            raise ValueError(
                f"track_area ({self.track_area!r} m^2) must be smaller than chamber_area "
                f"({self.chamber_area!r} m^2)"
            )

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
    """The engine as a rigid mass on the mount, excited by its reciprocating inertia (eq. 9).

    Parameters
    ----------
    mass : float
        Engine mass on the mount M_en, kg (Table 3: 75 kg).
    reciprocating_mass : float
        Equivalent piston mass M_p per cylinder (piston plus the connecting rod's small-end
        share), kg (Table 3: 1.67 kg).
    crank_radius : float
        Crank radius R, m (0.0445 m).
    rod_length : float
        Connecting-rod length L (centre to centre), m (0.155 m).
    cylinders : int
        Number of cylinders of the in-line engine. The paper's force formula
        ``F = 4 M_p omega^2 R^2/L cos 2 omega t`` holds for an in-line four only, the default.
    """

    mass: float
    reciprocating_mass: float
    crank_radius: float
    rod_length: float
    cylinders: int = 4

    def __post_init__(self):
        check_fields(
            self,
            {
                "mass": positive,
                "reciprocating_mass": positive,
                "crank_radius": positive,
                "rod_length": positive,
            },
        )
        if self.crank_radius >= self.rod_length:
            raise ValueError(
                f"crank_radius ({self.crank_radius!r} m) must be smaller than rod_length "
                f"({self.rod_length!r} m)"
            )
        if self.cylinders != 4:
            raise ValueError(
                f"cylinders = {self.cylinders!r}: only the in-line four of the paper is modelled"
            )

    def shaking_force_amplitude(self, rpm):
        """Amplitude of the second-order vertical shaking force, N: 4 M_p omega^2 R^2 / L (eq. 9).

        ``rpm`` is the crankshaft speed (rev/min, scalar or array); the force oscillates at
        twice the crank frequency.
        """
        r = np.asarray(rpm, dtype=float)
        bad = ~np.isfinite(r) | (r < 0)
        if bad.any():
            raise ValueError(f"rpm must be finite and non-negative, got {r[bad].flat[0]!r}")
        omega = 2 * math.pi * r / 60.0
        return 4.0 * self.reciprocating_mass * omega**2 * self.crank_radius**2 / self.rod_length
