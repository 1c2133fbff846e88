"""The powertrain's mass and moments of inertia warn when they look like g or g mm^2."""

import dataclasses

import numpy as np
import pytest

from mountctl.powertrain.presets import yim2002_powertrain


@pytest.mark.parametrize("mass", [40.0, 225.0, 1500.0])  # kg: motorcycle to truck
@pytest.mark.parametrize("scale", [0.2, 1.0, 10.0])  # moments 1.7-242 kg m^2
def test_plausible_si_masses_and_moments_do_not_warn(mass, scale):
    pt = yim2002_powertrain()
    dataclasses.replace(pt, mass=mass, inertia=scale * np.asarray(pt.inertia))


def test_a_mass_in_grams_warns_naming_the_field_and_the_unit():
    with pytest.warns(UserWarning, match=r"^Powertrain: mass = 225000.0 kg .*looks like g "):
        dataclasses.replace(yim2002_powertrain(), mass=225e3)


def test_a_negative_mass_is_an_error_carrying_no_unit_hint():
    with pytest.raises(ValueError, match=r"^mass must be finite and positive, got -225000.0$"):
        dataclasses.replace(yim2002_powertrain(), mass=-225e3)
