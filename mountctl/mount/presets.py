"""Published parameter sets.

Each preset cites its table of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic
Analysis of Hydraulic Engine Mount System* (referred to as Yim et al.). The paper's mm, mm^2 and
N/mm are converted to SI here, at the edge.
"""

from __future__ import annotations

from .params import Decoupler, HydraulicMount, RubberMount

__all__ = [
    "assumed_decoupler",
    "yim2002_mount",
    "yim2002_rubber_mount",
]

_MM = 1e-3
_MM2 = 1e-6
_N_PER_MM = 1e3


def yim2002_mount(friction="churchill") -> HydraulicMount:
    """The hydraulic mount of Yim et al., Tables 2 and 3.

    Table 3: A_c = 1250 mm^2, A_t = 9 mm^2, L_t = 125 mm, D_h = 3 mm, K = 1.5,
    rho = 1040 kg/m^3, nu = 1.8e-6 m^2/s, K_r = 393 N/mm, K_b = 110 N/mm, eta = 0.077.
    Table 2: horizontal stiffness 116 N/mm with loss factor 0.050; vertical and bulge loss
    factor 0.077.

    The paper names no friction-factor model for the track. The default ``"churchill"`` is
    smooth and Reynolds-dependent, so that the amplitude-to-zero limit is the laminar one. A
    9 mm^2 track with a 3 mm hydraulic diameter is a square duct (3 mm x 3 mm), whose laminar
    ``f Re`` is about 56.9 rather than the round pipe's 64; the preset keeps the round-pipe
    value, as the paper's use of D_h implies.

    Parameters
    ----------
    friction : str or float
        Friction-factor model, see :mod:`mountctl.mount.friction`.

    Returns
    -------
    HydraulicMount

    Examples
    --------
    >>> m = yim2002_mount()
    >>> m.k_rubber, m.k_bulge, m.chamber_area  # N/m, N/m, m^2
    (393000.0, 110000.0, 0.00125)
    >>> yim2002_mount(friction=0.03).friction  # a constant Darcy friction factor
    0.03
    """
    return HydraulicMount(
        k_rubber=393 * _N_PER_MM,
        eta_rubber=0.077,
        k_bulge=110 * _N_PER_MM,
        eta_bulge=0.077,
        k_horizontal=116 * _N_PER_MM,
        eta_horizontal=0.050,
        chamber_area=1250 * _MM2,
        track_area=9 * _MM2,
        track_length=125 * _MM,
        track_diameter=3 * _MM,
        minor_loss=1.5,
        density=1040.0,
        viscosity=1.8e-6,
        friction=friction,
    )


def yim2002_rubber_mount() -> RubberMount:
    """The comparison rubber mount of Yim et al.: Table 2's main rubber without fluid.

    Vertical 393 N/mm with loss factor 0.077, horizontal 116 N/mm with loss factor 0.050.
    """
    m = yim2002_mount()
    return RubberMount(
        k_rubber=m.k_rubber,
        eta_rubber=m.eta_rubber,
        k_horizontal=m.k_horizontal,
        eta_horizontal=m.eta_horizontal,
    )


def assumed_decoupler() -> Decoupler:
    """A typical free-floating decoupler plate. **Assumed values**: the paper gives none.

    Orders of magnitude from the hydraulic-mount literature (Singh, Kim and Ravindra, J. Sound
    Vib. 158 (1992); Geisberger, Khajepour and Golnaraghi, 2002): a plate of about 30 mm
    diameter (700 mm^2), free travel +-0.5 mm, a few grams with its entrained fluid, a soft
    membrane (3 N/mm, an order below the bulge stiffness seen by the plate,
    K_b (A_d/A_c)^2 = 34 N/mm), a stiff cage (500 N/mm) switched over 0.02 mm (which adds
    0.4 N/mm at the centre).
    """
    return Decoupler(
        area=700 * _MM2,
        gap=0.5 * _MM,
        mass=0.01,
        stiffness=3e3,
        damping=2.0,
        cage_stiffness=5e5,
        smoothing=0.02 * _MM,
    )
