"""Parameter sets of the actuators of controlled mounts: frozen, validated, SI units.

A :class:`VoiceCoil` is an electrodynamic actuator whose piston drives the mount's upper
chamber (:func:`mountctl.active.actuators.active_hydraulic_mount`); an
:class:`InertialActuator` is a proof mass on its own suspension, driven by the same kind of
coil, that pushes on any body (:func:`mountctl.active.actuators.inertial_actuator`). Each
carries its limits (current, voltage, stroke) as data; assumed sets of realistic size are in
:mod:`mountctl.active.presets`. Variants come from :func:`dataclasses.replace`, which validates
again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._fields import checked, field_spec, parameter_set

__all__ = ["InertialActuator", "VoiceCoil"]


def _coil(cls_doc: str):
    """Field specs shared by the two coils: force constant, resistance, inductance, limits."""
    return {
        "force_constant": field_spec(
            "N/A",
            f"Force constant K_f of the coil ({cls_doc}); equal to its back-EMF "
            "constant, V s/m (0: a passive piston).",
            "nonnegative",
            plausible=(0.1, 1e3),
        ),
        "resistance": field_spec("ohm", "Coil resistance R.", plausible=(0.01, 1e3)),
        "inductance": field_spec(
            "H",
            "Coil inductance L; None: driven by an ideal current amplifier.",
            plausible=(1e-6, 1.0),
            optional=True,
        ),
        "max_current": field_spec("A", "Rated (peak) coil current.", plausible=(0.01, 1e3)),
        "max_voltage": field_spec("V", "Amplifier's peak output voltage.", plausible=(0.1, 1e3)),
        "max_stroke": field_spec(
            "m",
            "Stroke to either side before the end stops.",
            plausible=(1e-5, 0.05),
            paper_unit="mm",
        ),
    }


_C = _coil("N/A")


def _check_coil_set(self) -> None:
    """The ``__post_init__`` of both actuators: their field specs (no cross-field rules)."""
    with checked(self):
        pass


_current_driven = property(
    lambda self: self.inductance is None,
    doc="True when an ideal current amplifier drives the coil (no inductance given).",
)
_drive_input = property(
    lambda self: "i_act" if self.inductance is None else "u_act",
    doc="The coil's drive signal: ``i_act`` (A) when current-driven, else ``u_act`` (V).",
)
_drive_limit = property(
    lambda self: self.max_current if self.inductance is None else self.max_voltage,
    doc="The rail of the drive signal: ``max_current`` (A) or ``max_voltage`` (V).",
)


@parameter_set
@dataclass(frozen=True)
class VoiceCoil:
    """A voice-coil actuator whose piston drives the upper chamber of a hydraulic mount.

    The piston (area A_a, moving mass m_a) sits on a suspension (k_a, c_a) in the chamber
    wall; its stroke x_a, positive into the chamber, sweeps the volume A_a x_a. The coil's
    force K_f i pushes the piston; its back-EMF K_f v_a opposes the drive voltage:
    L di/dt = u - R i - K_f v_a. With ``inductance=None`` an ideal current amplifier drives
    the coil and the current is the input.

    Examples
    --------
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> a = assumed_voice_coil()
    >>> a.area, a.force_constant, round(a.electrical_pole_hz, 1)  # m^2, N/A, Hz
    (0.0007, 20.0, 318.3)
    """

    area: float = field_spec(
        "m^2", "Piston area A_a facing the upper chamber.", plausible=(1e-6, 0.05),
        paper_unit="mm^2",
    )  # fmt: skip
    mass: float = field_spec("kg", "Moving mass m_a: piston, coil former, entrained fluid.")
    stiffness: float = field_spec(
        "N/m", "Suspension stiffness k_a of the piston.", plausible=(10.0, 1e8), paper_unit="N/mm"
    )
    damping: float = field_spec("N s/m", "Suspension damping c_a.", "nonnegative")
    force_constant: float = _C["force_constant"]
    resistance: float = _C["resistance"]
    inductance: float | None = _C["inductance"]
    max_current: float = _C["max_current"]
    max_voltage: float = _C["max_voltage"]
    max_stroke: float = _C["max_stroke"]

    __post_init__ = _check_coil_set
    current_driven = _current_driven
    drive_input = _drive_input
    drive_limit = _drive_limit

    @property
    def electrical_pole_hz(self) -> float:
        """R / (2 pi L), Hz: the coil's corner frequency (infinite when current-driven)."""
        return (
            math.inf
            if self.inductance is None
            else self.resistance / (2 * math.pi * self.inductance)
        )

    @property
    def blocked_force(self) -> float:
        """K_f i_max, N: the force at the rated current."""
        return self.force_constant * self.max_current


@parameter_set
@dataclass(frozen=True)
class InertialActuator:
    """An inertial (proof-mass) actuator: a mass on a suspension, pushed by a coil.

    The reaction mass m_p rides on (k_p, c_p) relative to the body it is fixed to; the coil
    pushes the mass with K_f i and the body with -K_f i. Its stroke is the mass's displacement
    relative to the body.

    Examples
    --------
    >>> from mountctl.active.presets import assumed_inertial_actuator
    >>> a = assumed_inertial_actuator()
    >>> round(a.suspension_frequency_hz, 1)  # Hz
    15.9
    """

    mass: float = field_spec("kg", "Proof (reaction) mass m_p.")
    stiffness: float = field_spec(
        "N/m", "Suspension stiffness k_p.", plausible=(10.0, 1e8), paper_unit="N/mm"
    )
    damping: float = field_spec("N s/m", "Suspension damping c_p.", "nonnegative")
    force_constant: float = _C["force_constant"]
    resistance: float = _C["resistance"]
    inductance: float | None = _C["inductance"]
    max_current: float = _C["max_current"]
    max_voltage: float = _C["max_voltage"]
    max_stroke: float = _C["max_stroke"]

    __post_init__ = _check_coil_set
    current_driven = _current_driven
    drive_input = _drive_input
    drive_limit = _drive_limit

    @property
    def suspension_frequency_hz(self) -> float:
        """sqrt(k_p / m_p) / (2 pi), Hz: above it the actuator pushes with about K_f i."""
        return math.sqrt(self.stiffness / self.mass) / (2 * math.pi)
