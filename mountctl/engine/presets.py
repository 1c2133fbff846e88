"""The engine of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic Analysis of Hydraulic
Engine Mount System* (Tables 3-4), in SI units (the paper's mm converted here)."""

from __future__ import annotations

from .params import Engine

__all__ = ["yim2002_crank_train", "yim2002_engine"]


def yim2002_engine() -> Engine:
    """The engine of Yim et al., Table 3: M_en = 75 kg, M_p = 1.67 kg, R = 0.0445 m, L = 0.155 m.

    An in-line four (the paper's force formula holds for that layout only).
    """
    return Engine(mass=75.0, reciprocating_mass=1.67, crank_radius=0.0445, rod_length=0.155)


def yim2002_crank_train() -> Engine:
    """One cylinder's crank train of Yim et al., Table 4, as an :class:`Engine` without mass.

    Piston 1.34 kg, rod 1.13 kg with 0.00349 kg m^2 about its CG, the CG 0.045 m from the
    crank pin (0.11 m from the piston pin), R = 0.0445 m, L = 0.155 m (Table 4 read as in
    :mod:`mountctl.powertrain.presets`); the equivalent reciprocating mass
    1.34 + 1.13 * 0.045/0.155 = 1.668 kg is Table 3's M_p = 1.67 kg. ``mass`` is ``None``:
    the crank train of the 225 kg powertrain, not an engine on one mount.

    Returns
    -------
    Engine

    Examples
    --------
    >>> ct = yim2002_crank_train()
    >>> round(ct.reciprocating_mass, 4), round(ct.piston_mass, 12), ct.rod_cg_small_end
    (1.6681, 1.34, 0.11)
    """
    piston, rod, big, length = 1.34, 1.13, 0.045, 0.155
    return Engine(
        mass=None,
        reciprocating_mass=piston + rod * big / length,
        crank_radius=0.0445,
        rod_length=length,
        rod_mass=rod,
        rod_inertia=0.00349,
        rod_cg_big_end=big,
    )
