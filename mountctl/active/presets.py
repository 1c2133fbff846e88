"""Assumed actuator parameter sets of realistic size (no published set is reproduced).

The sizes follow the electromagnetic actuators of active engine mounts in the literature
(a piston of several hundred mm^2 in the upper chamber, a moving mass of about 0.1 kg, a force
constant of tens of N/A, a 12 V supply): they are assumptions, named as such, and every value
is stated in the active-mount study's report.
"""

from __future__ import annotations

import dataclasses

from ..mount.presets import yim2002_mount
from .params import InertialActuator, VoiceCoil
from .semi_active import SwitchableMount

__all__ = [
    "assumed_current_driven_voice_coil",
    "assumed_inertial_actuator",
    "assumed_switchable_mount",
    "assumed_voice_coil",
]


def assumed_voice_coil() -> VoiceCoil:
    """An assumed voice-coil actuator for the Table 3 mount's upper chamber (A_c = 1250 mm^2).

    A_a = 700 mm^2, m_a = 0.1 kg, k_a = 50 N/mm, c_a = 20 N s/m, K_f = 20 N/A, R = 4 ohm,
    L = 2 mH (corner R / 2 pi L = 318 Hz), limits 5 A, 12 V, +-1 mm.

    Returns
    -------
    VoiceCoil

    Examples
    --------
    >>> assumed_voice_coil().blocked_force  # N at the rated current
    100.0
    """
    return VoiceCoil(
        area=700e-6, mass=0.1, stiffness=50e3, damping=20.0, force_constant=20.0,
        resistance=4.0, inductance=2e-3, max_current=5.0, max_voltage=12.0, max_stroke=1e-3,
    )  # fmt: skip


def assumed_current_driven_voice_coil() -> VoiceCoil:
    """:func:`assumed_voice_coil` behind an ideal current amplifier (no inductance).

    Returns
    -------
    VoiceCoil

    Examples
    --------
    >>> assumed_current_driven_voice_coil().current_driven
    True
    """
    return dataclasses.replace(assumed_voice_coil(), inductance=None)


def assumed_inertial_actuator() -> InertialActuator:
    """An assumed inertial actuator: 1 kg on 10 N/mm (15.9 Hz), K_f = 15 N/A, 2 ohm, 1 mH.

    Limits 6 A, 12 V, +-3 mm.

    Returns
    -------
    InertialActuator

    Examples
    --------
    >>> assumed_inertial_actuator().mass  # kg
    1.0
    """
    return InertialActuator(
        mass=1.0, stiffness=10e3, damping=10.0, force_constant=15.0, resistance=2.0,
        inductance=1e-3, max_current=6.0, max_voltage=12.0, max_stroke=3e-3,
    )  # fmt: skip


def assumed_switchable_mount() -> SwitchableMount:
    """An assumed switchable mount: the Table 3 mount with an idle bypass.

    With the valve open the fluid flows through a bypass of 45 mm^2 (hydraulic diameter
    6.7 mm) and 62.5 mm length, M_e = 2.26 kg, a fluid resonance of 35 Hz near the idle
    firing order; the valve closes at 1000 rpm and the Table 3 track (11.1 Hz) takes over.

    Returns
    -------
    SwitchableMount

    Examples
    --------
    >>> assumed_switchable_mount().switch_rpm  # rev/min
    1000.0
    """
    drive = yim2002_mount()
    idle = dataclasses.replace(
        drive, track_area=45e-6, track_length=62.5e-3, track_diameter=6.7e-3
    )
    return SwitchableMount(idle=idle, drive=drive, switch_rpm=1000.0)
