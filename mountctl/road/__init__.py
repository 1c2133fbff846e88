"""Road inputs: profiles as pure functions of distance, and the wheel inputs along the road.

The modules follow the data flow: :mod:`~mountctl.road.iso8608` (the displacement PSD and the
road classes), :mod:`~mountctl.road.profiles` (the profiles) and
:mod:`~mountctl.road.inputs` (the heights under the wheels).

A road is an object with ``elevation(x)``: the height (m, +z up) of the road surface at the
distance ``x`` (m) along it. The generators are seeded and repeatable:

:func:`iso8608_road`
    ISO 8608 random road of class A to H: a sum of cosines with deterministic amplitudes and
    random phases (the method of ISO 8608:2016, Annex F, after Shinozuka), displacement PSD
    G_d(n) = G_d(n_0) (n/n_0)^{-w} with n_0 = 0.1 cycle/m, waviness w = 2 and the geometric
    mean class value G_d(n_0) = 16e-6 4^k m^3 (k = 0 for A, ..., 7 for H).
:func:`paper_rough_road`
    the "typical rough road profile of 5 cm" of Yim et al., Section V (see there for what the
    5 cm measures).
:class:`Bump`
    a single raised-cosine (haversine) bump.

Random profiles are zero for x < 0 and fade in over ``fade_in`` metres (a raised-cosine ramp),
so that a vehicle starting at rest at static equilibrium on the flat approach meets the
roughness without a step.

:func:`road_inputs` turns a road into the time histories at the wheels of a vehicle driving at
constant speed: the rear axle sees the front axle's input delayed by wheelbase/speed
(:func:`axle_delay`); the left and right tracks are either identical (fully coherent: no roll
excitation) or two independent realizations (incoherent at every wavelength; real roads lie
in between, with a coherence that falls with wavenumber, which ISO 8608 does not specify).

The paper's road at the paper's speed, under the two axles of a half car:

>>> import numpy as np
>>> from mountctl import road
>>> profile = road.paper_rough_road()
>>> z = profile.elevation(np.linspace(0.0, 200.0, 20001))
>>> round(float(z.max() - z.min()), 6)  # m
0.05
>>> t = np.linspace(0.0, 10.0, 1001)  # s
>>> wheels = road.road_inputs(profile, t, road.PAPER_SPEED, wheelbase=2.7)
>>> sorted(wheels), round(road.axle_delay(2.7, road.PAPER_SPEED), 3)  # s
(['z_road_front', 'z_road_rear'], 0.336)
>>> round(float(road.iso8608_psd(0.2, "D")) * 1e6, 6)  # m^3: a quarter of class D at 2 n_0
256.0
"""

from .inputs import MPH, PAPER_SPEED, axle_delay, road_inputs
from .iso8608 import ISO8608_CLASSES, ISO8608_N0, iso8608_class_value, iso8608_psd
from .profiles import (
    PAPER_ROUGH_ROAD_RANGE,
    Bump,
    HarmonicRoad,
    iso8608_road,
    paper_rough_road,
)

__all__ = [
    "ISO8608_CLASSES",
    "ISO8608_N0",
    "MPH",
    "PAPER_ROUGH_ROAD_RANGE",
    "PAPER_SPEED",
    "Bump",
    "HarmonicRoad",
    "axle_delay",
    "iso8608_class_value",
    "iso8608_psd",
    "iso8608_road",
    "paper_rough_road",
    "road_inputs",
]
