"""The rubber as a linear viscoelastic solid: complex shear modulus G (1 + i eta).

Yim et al., Table 1, gives the main rubber's shear modulus, Poisson's ratio, density and loss
factor; :func:`mountctl.presets.yim2002_rubber_material` builds that set. All fields are SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._fields import checked, field_spec, parameter_set
from .._validate import nonnegative

__all__ = ["RubberMaterial", "yim2002_rubber_material"]


def _poisson(name: str, value) -> float:
    v = nonnegative(name, value)
    if v > 0.5:
        raise ValueError(f"{name} must lie in [0, 0.5] (0.5: incompressible), got {value!r}")
    return v


@parameter_set
@dataclass(frozen=True)
class RubberMaterial:
    """A homogeneous, isotropic, linear viscoelastic rubber (hysteretic damping).

    The complex moduli are ``G* = G (1 + i eta)`` and ``kappa* = kappa (1 + i eta)``: Poisson's
    ratio is real, so the loss factor is the same in shear and in bulk (at ``nu = 0.5`` the bulk
    modulus is infinite and only the shear loss remains).

    Warns
    -----
    UserWarning
        For a shear modulus outside 1e4-1e8 Pa (most likely given in MPa, i.e. N/mm^2, or
        kPa) or a density outside 500-3000 kg/m^3 (most likely in g/cm^3), naming the field,
        the value and the likely unit.

    Examples
    --------
    >>> m = RubberMaterial(shear_modulus=1e6, poisson_ratio=0.45, density=1000.0,
    ...                    loss_factor=0.1)
    >>> round(m.bulk_modulus / 1e6, 3), m.complex_shear_modulus
    (9.667, (1000000+100000j))
    """

    shear_modulus: float = field_spec(
        "Pa",
        "Storage shear modulus G (Table 1: 9.8e5 N/m^2).",
        plausible=(1e4, 1e8),
        paper_unit=("MPa", "kPa"),
    )
    poisson_ratio: float = field_spec(
        "1", "Poisson's ratio nu; 0.5 is incompressible (Table 1).", _poisson, domain="[0, 0.5]"
    )
    density: float = field_spec(
        "kg/m^3",
        "Mass density rho (Table 1: 920 kg/m^3); used only when a frequency is given.",
        "nonnegative",
        plausible=(500.0, 3000.0),
        paper_unit="g/cm^3",
    )
    loss_factor: float = field_spec("1", "Loss factor eta (Table 1: 0.08).", "loss_factor")

    def __post_init__(self):
        with checked(self):
            pass

    @property
    def incompressible(self) -> bool:
        """True when ``poisson_ratio == 0.5``."""
        return self.poisson_ratio == 0.5

    @property
    def bulk_modulus(self) -> float:
        """Storage bulk modulus kappa = 2 G (1 + nu) / (3 (1 - 2 nu)), Pa (``inf`` at 0.5)."""
        if self.incompressible:
            return math.inf
        nu = self.poisson_ratio
        return 2.0 * self.shear_modulus * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu))

    @property
    def youngs_modulus(self) -> float:
        """Storage Young's modulus E = 2 G (1 + nu), Pa."""
        return 2.0 * self.shear_modulus * (1.0 + self.poisson_ratio)

    @property
    def complex_shear_modulus(self) -> complex:
        """G* = G (1 + i eta), Pa."""
        return complex(self.shear_modulus, self.shear_modulus * self.loss_factor)

    @property
    def complex_bulk_modulus(self) -> complex:
        """kappa* = kappa (1 + i eta), Pa (``inf`` when incompressible)."""
        k = self.bulk_modulus
        return complex(math.inf) if math.isinf(k) else complex(k, k * self.loss_factor)


def yim2002_rubber_material() -> RubberMaterial:
    """The main rubber's material of Yim et al., Table 1.

    Shear modulus 9.8e5 N/m^2, Poisson's ratio 0.5, density 920 kg/m^3, loss factor 0.08.

    Returns
    -------
    RubberMaterial

    Examples
    --------
    >>> yim2002_rubber_material().shear_modulus
    980000.0
    """
    return RubberMaterial(shear_modulus=9.8e5, poisson_ratio=0.5, density=920.0, loss_factor=0.08)
