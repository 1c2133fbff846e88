"""Parameter sets of the mounts: frozen, validated dataclasses in SI units.

The field names follow Table 3 of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic
Analysis of Hydraulic Engine Mount System*. The paper gives mm, mm^2 and N/mm; every field here is
in m, m^2, N/m, kg, Pa and s; each field's unit, valid values and plausible range are its
field spec (:mod:`mountctl._fields`). The engine's set, :class:`Engine`, lives in
:mod:`mountctl.engine.params`. Published sets live in :mod:`mountctl.presets`; variants
come from :func:`dataclasses.replace`, which validates again.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .._fields import checked, field_spec, parameter_set, spec
from .._validate import check_derived
from .decoupler import Decoupler
from .friction import check_friction, friction_factor, reynolds_number
from .rubber import rubber_at_temperature

__all__ = [
    "CAVITATION_MODELS",
    "GLYCOL_EXPANSION",
    "GLYCOL_VISCOSITY",
    "TRACK_FLOW_MODELS",
    "Decoupler",
    "HydraulicMount",
    "RubberMount",
    "fluid_at_temperature",
    "mount_at_temperature",
]

CAVITATION_MODELS = ("flag", "model")
TRACK_FLOW_MODELS = ("quasi_steady", "unsteady")


def _stiffness(doc: str):
    return field_spec("N/m", doc, plausible=(1e3, 1e8), paper_unit="N/mm")


def _loss(doc: str):
    return field_spec("1", doc, "loss_factor")


def _area(doc: str):
    return field_spec("m^2", doc, plausible=(1e-7, 0.1), paper_unit="mm^2")


def _length(doc: str):
    return field_spec("m", doc, plausible=(1e-3, 1.0), paper_unit="mm")


def _decoupler(name: str, value):
    if not isinstance(value, Decoupler):
        raise ValueError(f"{name} must be a Decoupler or None, got {value!r}")
    return value


_DERIVED = {
    "equivalent_fluid_mass": "density, track_length, chamber_area and track_area",
    "fluid_resonance_hz": "k_bulge and the equivalent fluid mass",
}


@parameter_set
@dataclass(frozen=True)
class RubberMount:
    """A plain rubber mount: the main rubber of the hydraulic mount without the fluid."""

    k_rubber: float = _stiffness("Vertical (axial) stiffness K_m (Table 2: 393 N/mm).")
    eta_rubber: float = _loss("Vertical loss factor eta_m (Table 2: 0.077).")
    k_horizontal: float = _stiffness("Horizontal (transverse) stiffness K_h (116 N/mm).")
    eta_horizontal: float = _loss("Horizontal loss factor eta_h (Table 2: 0.050).")

    def __post_init__(self):
        with checked(self):
            pass

    @property
    def static_stiffness(self) -> float:
        """Axial stiffness at 0 Hz, N/m (K_m)."""
        return self.k_rubber

    @property
    def high_frequency_stiffness(self) -> float:
        """Axial storage stiffness at high frequency, N/m (K_m: the rubber alone)."""
        return self.k_rubber


@parameter_set
@dataclass(frozen=True)
class HydraulicMount:
    """A hydraulic engine mount (paper Fig. 4, eqs. 4-9, Table 3), SI units.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()  # Table 3, in SI units
    >>> m.k_rubber, round(m.equivalent_fluid_mass, 2), round(m.fluid_resonance_hz, 2)
    (393000.0, 22.57, 11.11)
    """

    k_rubber: float = _stiffness("Main-rubber vertical stiffness K_m (Table 3: 393 N/mm).")
    eta_rubber: float = _loss("Main-rubber vertical loss factor (Table 2: 0.077).")
    k_bulge: float = _stiffness("Bulge stiffness K_b (Table 3: 110 N/mm).")
    eta_bulge: float = _loss("Bulge loss factor (Table 2: 0.077).")
    k_horizontal: float = _stiffness("Main-rubber horizontal stiffness K_h (116 N/mm).")
    eta_horizontal: float = _loss("Horizontal loss factor (Table 2: 0.050).")
    chamber_area: float = _area("Equivalent piston area of the upper chamber A_c (1250 mm^2).")
    track_area: float = _area("Inertia-track cross section A_t (Table 3: 9 mm^2).")
    track_length: float = _length("Inertia-track length L_t (Table 3: 125 mm).")
    track_diameter: float = _length("Hydraulic diameter of the track D_h (Table 3: 3 mm).")
    minor_loss: float = field_spec(
        "1", "Minor-loss coefficient K of the track entry and exit (1.5).", "nonnegative"
    )
    density: float = field_spec(
        "kg/m^3", "Fluid density rho (Table 3: 1040 kg/m^3).", plausible=(100.0, 2e4)
    )
    viscosity: float = field_spec(
        "m^2/s",
        "Kinematic viscosity nu (Table 3: 1.8e-6 m^2/s).",
        plausible=(1e-7, 1e-3),
        paper_unit="cSt",
    )
    friction: str | float = field_spec(
        "1",
        "Darcy friction-factor model of the track: a model name or a constant factor. See "
        ":mod:`mountctl.mount.friction`.",
        check_friction,
        domain="a model of mountctl.mount.friction or a constant >= 0",
        default="churchill",
    )
    decoupler: Decoupler | None = field(
        default=None,
        metadata=spec(
            "-",
            "Decoupler plate in parallel with the track; None: the paper's mount.",
            _decoupler,
            domain="a Decoupler",
            optional=True,
        ),
    )
    vapour_pressure: float = field_spec(
        "Pa",
        "Absolute vapour pressure of the fluid (water-glycol: 2.3 kPa at 20 C).",
        "nonnegative",
        default=2.3e3,
    )
    static_pressure: float = field_spec(
        "Pa",
        "Absolute static pressure in the chambers (atmospheric).",
        plausible=(1e4, 1e7),
        paper_unit=("kPa", "bar"),
        default=101.325e3,
    )
    cavitation: str = field_spec(
        "-",
        'Upper chamber below the vapour pressure: flagged or modelled. ``"flag"`` (the '
        "paper's model): the chamber stays linear and results that go there are flagged "
        '(``CavitationWarning``). ``"model"``: its pressure-volume law has a floor at '
        "``vapour_pressure`` (a vapour volume grows at nearly constant pressure), see "
        ":mod:`mountctl.mount.cavitation`.",
        CAVITATION_MODELS,
        default="flag",
    )
    cavitation_smoothing: float = field_spec(
        "Pa",
        "Width w of the one-sided C1 smoothing of the vapour-pressure floor (1 kPa). The law "
        "is exactly linear above ``vapour_pressure + w``.",
        default=1e3,
    )
    track_flow: str = field_spec(
        "-",
        "Flow in the track: a quasi-steady plug or the unsteady laminar impedance. "
        '``"quasi_steady"`` (the paper\'s model): a plug of fluid mass '
        'with the steady loss law. ``"unsteady"``: the exact oscillating laminar '
        "(Womersley) impedance of the track, see :mod:`mountctl.mount.track_flow`.",
        TRACK_FLOW_MODELS,
        default="quasi_steady",
    )

    track_radius: float | None = field_spec(
        "m",
        "Radius a of the round duct whose oscillating laminar (Womersley) flow models the "
        'track under ``track_flow="unsteady"``: its Stokes layer, its steady resistance '
        "8 rho nu L_t / (A_t a^2) and its Womersley number a sqrt(omega / nu), with the flow "
        "area A_t. None: D_h / 2, a duct of the track's hydraulic diameter and area A_t (a real "
        "round duct only when A_t = pi D_h^2 / 4; the paper's 3 mm, 9 mm^2 track is not). A "
        "round track of area A_t has sqrt(A_t / pi). See :mod:`mountctl.mount.track_flow`.",
        plausible=(1e-4, 0.05),
        default=None,
        optional=True,
    )

    def __post_init__(self):
        with checked(self):
            self._check_together()

    def _check_together(self):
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
    def womersley_radius(self) -> float:
        """Radius of the unsteady track's round duct, m: ``track_radius``, else D_h / 2."""
        return 0.5 * self.track_diameter if self.track_radius is None else self.track_radius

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
        :func:`mountctl.mount.laws.loss_force`.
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


GLYCOL_VISCOSITY = (-3.5156, 780.52, 131.35)
"""ln A (A in mPa s), B (K) and C (K) of the Vogel-Fulcher-Tammann law mu = A exp(B / (T - C))
through the viscosity of a 50 % (by volume) water-ethylene glycol coolant, taken as 32, 3.7
and 0.75 mPa s at -30, 20 and 100 deg C: assumed round values of the kind tabulated for such
coolants (e.g. ASHRAE Handbook, Fundamentals, the glycol-solution tables), not data of the
paper's fill. Only the curve's shape is used: the mount's own viscosity is its value at the
reference temperature."""
GLYCOL_EXPANSION = 5.5e-4
"""Volumetric thermal expansion of the coolant, 1/K (assumed, a water-glycol mixture)."""


def fluid_at_temperature(viscosity: float, density: float, temperature_c, reference_c=20.0):
    """Kinematic viscosity and density of a water-glycol fill at another temperature.

    .. math::

        \\nu(T) = \\nu_{ref} \\frac{\\rho_{ref}}{\\rho(T)}
            \\exp\\left(\\frac{B}{T - C} - \\frac{B}{T_{ref} - C}\\right),\\qquad
        \\rho(T) = \\frac{\\rho_{ref}}{1 + \\beta (T - T_{ref})}

    (:data:`GLYCOL_VISCOSITY`, :data:`GLYCOL_EXPANSION`; T in K).

    Parameters
    ----------
    viscosity : float
        Kinematic viscosity at the reference temperature, m^2/s.
    density : float
        kg/m^3 at the reference temperature.
    temperature_c : float or array_like
        deg C (above C - 273.15 = -141.8 deg C; the fill freezes far above that).
    reference_c : float
        deg C, where ``viscosity`` and ``density`` hold.

    Returns
    -------
    viscosity, density : ndarray
        m^2/s and kg/m^3 at ``temperature_c``.

    Examples
    --------
    >>> nu, rho = fluid_at_temperature(1.8e-6, 1040.0, [-30.0, 20.0, 100.0])
    >>> [round(float(x) / 1.8e-6, 2) for x in nu]
    [8.41, 1.0, 0.21]
    """
    _, b, c = GLYCOL_VISCOSITY
    t = np.asarray(temperature_c, dtype=float) + 273.15
    t0 = float(reference_c) + 273.15
    if np.any(~np.isfinite(t)) or np.any(t <= c + 1.0):
        raise ValueError(f"temperature must be finite and above {c - 272.15:g} deg C, got {t!r}")
    rho = density / (1.0 + GLYCOL_EXPANSION * (t - t0))
    mu_ratio = np.exp(b / (t - c) - b / (t0 - c))
    return viscosity * mu_ratio * density / rho, rho


def mount_at_temperature(mount, temperature_c: float, *, frequency: float = 10.0,
                         reference_c: float = 20.0):  # fmt: skip
    """The mount with its fluid and rubbers at another temperature.

    The fill's viscosity and density by :func:`fluid_at_temperature`; the main rubber's and
    the bulge's stiffness and loss factor by the WLF-shifted master curve of
    :func:`~mountctl.mount.rubber.rubber_at_temperature`, evaluated at ``frequency`` (the
    hysteretic K (1 + i eta) of the result then holds around that frequency). The mount's
    parameters are taken as its values at ``reference_c``. The data are assumed (see the
    constants), as the paper gives none.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount at the reference temperature.
    temperature_c : float
        deg C.
    frequency : float
        Hz, where the rubbers' K and eta are taken.
    reference_c : float
        deg C, where the mount's parameters hold.

    Returns
    -------
    RubberMount or HydraulicMount
        A copy with the changed parameters.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> cold = mount_at_temperature(yim2002_mount(), -30.0)
    >>> round(cold.k_rubber / 1e3), round(cold.viscosity / 1.8e-6, 2)
    (1365, 8.41)
    """
    kw = {}
    k, eta = rubber_at_temperature(
        mount.k_rubber,
        mount.eta_rubber,
        temperature_c,
        frequency=frequency,
        reference_c=reference_c,
    )
    kw.update(k_rubber=float(k), eta_rubber=float(eta))
    if isinstance(mount, HydraulicMount):
        kb, eb = rubber_at_temperature(
            mount.k_bulge, mount.eta_bulge, temperature_c, frequency=frequency,
            reference_c=reference_c,
        )  # fmt: skip
        nu, rho = fluid_at_temperature(mount.viscosity, mount.density, temperature_c, reference_c)
        kw.update(k_bulge=float(kb), eta_bulge=float(eb), viscosity=float(nu), density=float(rho))
    elif not isinstance(mount, RubberMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    return dataclasses.replace(mount, **kw)
