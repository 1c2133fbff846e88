"""Load cases of the rubber bodies: what each drives, what it holds and what it measures.

Each case is solved for a unit input (paper Fig. 3 for the main rubber):

=================  ===========  =============================================================
geometry           case         input and output
=================  ===========  =============================================================
MainRubber         vertical     core moved 1 m up (z), can fixed, chamber pressure zero;
                                force on the core, and the equivalent piston area
                                A_c = ``|dV/dx_core|`` (chamber volume per core displacement)
MainRubber         bulge        chamber pressure 1 Pa, core and can held; chamber compliance
                                C = dV/dp and the bulge stiffness K_b = A_c^2 / C
MainRubber         horizontal   core moved 1 m along x (rotation held), can fixed; force F_x
AnnularBush        axial        inner cylinder moved along z, outer fixed
AnnularBush        radial       inner cylinder moved along x, outer fixed
AnnularBush        torsional    inner cylinder turned 1 rad about z; torque (N m/rad)
ThickTube          pressure     inner pressure 1 Pa, plane strain; volume stiffness 1/C
=================  ===========  =============================================================

A translation along x is the Fourier n = 1 harmonic ``u_r = cos(theta)``,
``u_theta = -sin(theta)``: amplitudes (1, -1) in the plane theta = 0. A rotation about z by
1 rad is ``u_theta = r``.
"""

from __future__ import annotations

from .geometry import AnnularBush, MainRubber, ThickTube

__all__ = ["CASES"]

#: Load cases of each geometry and the Fourier harmonic each needs.
CASES = {
    MainRubber: {"vertical": "axisymmetric", "bulge": "axisymmetric", "horizontal": "fourier1"},
    AnnularBush: {"axial": "axisymmetric", "radial": "fourier1", "torsional": "torsion"},
    ThickTube: {"pressure": "axisymmetric"},
}

#: Units of each case's stiffness.
_UNITS = {
    "vertical": "N/m",
    "bulge": "N/m",
    "horizontal": "N/m",
    "axial": "N/m",
    "radial": "N/m",
    "torsional": "N m/rad",
    "pressure": "Pa/m^3",
}

_AXIAL = {"u_r": 0.0, "u_z": 1.0}
_LATERAL = {"u_r": 1.0, "u_theta": -1.0, "u_z": 0.0}

#: Boundaries held in the solve of each geometry (the driven one among them; the tube's
#: ends slide, see :class:`~mountctl.fe.ThickTube`).
_HELD = {MainRubber: ("core", "can"), AnnularBush: ("inner", "outer")}

#: Displacement-driven cases: the driven boundary and its unit rigid motion (component ->
#: value, or a function of r in m).
_DRIVEN = {
    "vertical": ("core", _AXIAL),
    "horizontal": ("core", _LATERAL),
    "axial": ("inner", _AXIAL),
    "radial": ("inner", _LATERAL),
    "torsional": ("inner", {"u_theta": lambda r: r}),
}


def _case_harmonic(geometry, case) -> str:
    """The Fourier harmonic of ``case`` on ``geometry``; raise on an unknown pair."""
    cases = CASES.get(type(geometry))
    if cases is None:
        raise ValueError(
            f"geometry must be a MainRubber, AnnularBush or ThickTube, got {geometry!r}"
        )
    if case not in cases:
        raise ValueError(
            f"case {case!r} is not defined for {type(geometry).__name__}; valid: {tuple(cases)}"
        )
    return cases[case]
