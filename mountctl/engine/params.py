"""The engine's parameter set: its mass on the mount and its crank train (SI units).

Table 3 of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic Analysis of Hydraulic
Engine Mount System*, gives the lumped engine; Table 4 adds the connecting rod. Published sets
live in :mod:`mountctl.mount.presets`; variants come from :func:`dataclasses.replace`, which
validates again.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import KW_ONLY, dataclass

import numpy as np

from .._fields import checked, field_spec, parameter_set
from .._validate import speed_grid

__all__ = ["Engine"]


def _cylinders(name: str, value) -> int:
    """The in-line four only: the integer 4 (not a bool, not a float)."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool) or value != 4:
        raise ValueError(f"{name} = {value!r}: only the in-line four (the integer 4) is modelled")
    return int(value)


@parameter_set
@dataclass(frozen=True)
class Engine:
    """An in-line four: its mass on the mount and its crank train (eq. 9, Tables 3 and 4).

    Table 3's engine is lumped, ``Engine(mass, reciprocating_mass, crank_radius, rod_length)``:
    all of M_p moves with the piston pin. Table 4 adds the rod (keywords ``rod_mass``,
    ``rod_inertia``, ``rod_cg_big_end``), which the torque on the block needs; M_p then is
    the piston plus the rod's small-end share, and :attr:`piston_mass` the difference. In a
    :class:`~mountctl.powertrain.Powertrain` the ``mass`` is not used (``None`` there).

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

    mass: float | None = field_spec(
        "kg",
        "Engine mass on the mount M_en (Table 3: 75 kg); None for a crank train only.",
        plausible=(1.0, 2000.0),
        paper_unit="g",
        optional=True,
        default=None,
    )
    reciprocating_mass: float = field_spec(
        "kg",
        "Equivalent piston mass M_p per cylinder: the piston plus the rod's small-end share "
        "``rod_mass rod_cg_big_end / rod_length`` (Table 3: 1.67 kg).",
        default=None,
    )
    crank_radius: float = field_spec(
        "m", "Crank radius R (0.0445 m).", plausible=(1e-3, 1.0), paper_unit="mm", default=None
    )
    rod_length: float = field_spec(
        "m",
        "Connecting-rod length L, centre to centre (0.155 m).",
        plausible=(1e-3, 1.0),
        paper_unit="mm",
        default=None,
    )
    cylinders: int = field_spec(
        "1",
        "Number of cylinders: the in-line four of the paper's force formula "
        "``F = 4 M_p omega^2 R^2/L cos 2 omega t``.",
        _cylinders,
        domain="the integer 4",
        default=4,
    )
    _: KW_ONLY
    rod_mass: float = field_spec(
        "kg",
        "Connecting-rod mass (Table 4: 1.13 kg); 0: the lumped engine.",
        "nonnegative",
        default=0.0,
    )
    rod_inertia: float = field_spec(
        "kg m^2",
        "The rod's moment of inertia about its CG, axis parallel to the crankshaft (Table 4: "
        "0.00349 kg m^2).",
        "nonnegative",
        default=0.0,
    )
    rod_cg_big_end: float = field_spec(
        "m",
        "Distance of the rod's CG from the crank-pin (big-end) centre, at most L (Table 4: "
        "0.045 m).",
        "nonnegative",
        plausible=(0.0, 1.0),
        paper_unit="mm",
        default=0.0,
    )

    def __post_init__(self):
        with checked(self):
            r, length = self.crank_radius, self.rod_length
            if r >= length:
                raise ValueError(
                    f"crank_radius ({r!r} m) must be smaller than rod_length ({length!r} m)"
                )
            if self.rod_cg_big_end > length:
                raise ValueError(f"rod_cg_big_end ({self.rod_cg_big_end!r} m) exceeds rod_length")
            if self.piston_mass <= 0:
                raise ValueError(
                    f"reciprocating_mass ({self.reciprocating_mass!r} kg) must exceed the "
                    "rod's small-end share rod_mass rod_cg_big_end / rod_length (the piston's "
                    "mass)"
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
