"""Linear mount analysis: Table 3 derived quantities and the small-amplitude dynamic stiffness.

>>> res = compute(n_freq=20)
>>> round(res.mount.fluid_resonance_hz, 2), round(res.equivalent_fluid_mass, 2)
(11.11, 22.57)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine.params import Engine
from ..mount.laws import track_damping, track_velocity_for_damping
from ..mount.linear import linear_dynamic_stiffness, transmissibility
from ..mount.params import HydraulicMount, RubberMount
from ..mount.plots import dynamic_stiffness_plot, transmissibility_plot
from ..mount.results import DynamicStiffnessResult, TransmissibilityResult
from ..presets import yim2002_engine, yim2002_mount, yim2002_rubber_mount
from .context import quiet
from .figures import subplots
from .limits import limits_sentence, limits_summary
from .markdown import figures, table

__all__ = [
    "FIGURES",
    "LinearMountResult",
    "compute",
    "plot",
    "report",
    "settings",
    "summary",
]

FIGURES = {
    "linear_dynamic_stiffness.png": "Linear dynamic stiffness",
    "linear_transmissibility.png": "Transmissibility, 75 kg",
}
"""File name and caption of each figure of :func:`plot`."""


@dataclass(frozen=True, eq=False)
class LinearMountResult:
    """The paper's mounts in the linear limit, 0.5-50 Hz.

    Attributes
    ----------
    mount : HydraulicMount
        The hydraulic mount (Tables 2-3).
    rubber : RubberMount
        The rubber mount with the same main rubber.
    engine : Engine
        The engine on the mount (Table 3).
    freq : ndarray
        Frequencies, Hz.
    stiffness_hydraulic : DynamicStiffnessResult
        Hydraulic mount, laminar (small-amplitude) track damping.
    stiffness_paper_c : DynamicStiffnessResult
        Hydraulic mount with the paper's track damping c = 0.24 N s/m.
    stiffness_rubber : DynamicStiffnessResult
        Rubber mount.
    trans_hydraulic : TransmissibilityResult
        Transmissibility of the engine mass on the hydraulic mount.
    trans_rubber : TransmissibilityResult
        Transmissibility of the engine mass on the rubber mount.
    laminar_damping : float
        Laminar track damping in chamber coordinates, N s/m.
    paper_damping : float
        The paper's c in chamber coordinates, N s/m.
    damping_velocity : float
        Track velocity at which eq. (7)'s C_e equals the paper's c, m/s.
    """

    mount: HydraulicMount
    rubber: RubberMount
    engine: Engine
    freq: np.ndarray
    stiffness_hydraulic: DynamicStiffnessResult
    stiffness_paper_c: DynamicStiffnessResult
    stiffness_rubber: DynamicStiffnessResult
    trans_hydraulic: TransmissibilityResult
    trans_rubber: TransmissibilityResult
    laminar_damping: float
    paper_damping: float
    damping_velocity: float

    @property
    def equivalent_fluid_mass(self) -> float:
        """M_e = rho L_t A_c^2 / A_t (eq. 7), kg."""
        return self.mount.equivalent_fluid_mass

    def damping_ratio(self, c: float) -> float:
        """Damping ratio of the fluid column on the bulge stiffness for a track damping.

        Parameters
        ----------
        c : float
            Track damping in chamber coordinates, N s/m.

        Returns
        -------
        float
            c / (2 sqrt(K_b M_e)).
        """
        return c / (2 * np.sqrt(self.mount.k_bulge * self.equivalent_fluid_mass))


def settings(quick: bool) -> dict:
    """Keyword arguments of :func:`compute` for ``mountctl reproduce``.

    Parameters
    ----------
    quick : bool
        Coarse grids.

    Returns
    -------
    dict
    """
    return {"n_freq": 100 if quick else 400}


def compute(n_freq: int = 400, *, log=quiet) -> LinearMountResult:
    """Linear dynamic stiffness and transmissibility of the paper's mounts (0.5-50 Hz).

    Parameters
    ----------
    n_freq : int
        Number of frequencies between 0.5 and 50 Hz.
    log : callable
        Progress lines, ``log(str)`` (none: the linear limit takes a moment).

    Returns
    -------
    LinearMountResult
    """
    freq = np.linspace(0.5, 50.0, n_freq)
    hyd, rub, eng = yim2002_mount(), yim2002_rubber_mount(), yim2002_engine()
    return LinearMountResult(
        mount=hyd,
        rubber=rub,
        engine=eng,
        freq=freq,
        stiffness_hydraulic=linear_dynamic_stiffness(hyd, freq),
        stiffness_paper_c=linear_dynamic_stiffness(hyd, freq, track="paper"),
        stiffness_rubber=linear_dynamic_stiffness(rub, freq),
        trans_hydraulic=transmissibility(hyd, eng.mass, freq),
        trans_rubber=transmissibility(rub, eng.mass, freq),
        laminar_damping=track_damping(hyd),
        paper_damping=track_damping(hyd, "paper"),
        damping_velocity=track_velocity_for_damping(hyd),
    )


def plot(result: LinearMountResult) -> dict:
    """The dynamic stiffness and transmissibility figures.

    Parameters
    ----------
    result : LinearMountResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    fig1, axs = subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    dynamic_stiffness_plot(result.stiffness_rubber, axs, label="rubber", color="k")
    dynamic_stiffness_plot(result.stiffness_hydraulic, axs, label="hydraulic, laminar track",
                           validity=True)  # fmt: skip
    dynamic_stiffness_plot(
        result.stiffness_paper_c, axs, label="hydraulic, paper c = 0.24 N s/m", ls="--",
        validity=True,
    )  # fmt: skip
    axs[0].set_title("Linear dynamic stiffness (exact hysteretic rubber)")
    fig2, ax = subplots(figsize=(6.4, 4.0))
    transmissibility_plot(result.trans_rubber, ax, label="rubber mount", color="k")
    transmissibility_plot(result.trans_hydraulic, ax, label="hydraulic mount (laminar track)")
    ax.set_title("Transmissibility of the 75 kg engine mass (Table 3)")
    return dict(zip(FIGURES, (fig1, fig2), strict=True))


def summary(result: LinearMountResult) -> dict:
    """Headline numbers for ``summary.json``.

    Parameters
    ----------
    result : LinearMountResult
        From :func:`compute`.

    Returns
    -------
    dict of str to float
        Dotted keys (units in the names).
    """
    m = result.mount
    return {
        "mount.equivalent_fluid_mass_kg": m.equivalent_fluid_mass,
        "mount.fluid_resonance_hz": m.fluid_resonance_hz,
        "mount.static_stiffness_n_per_m": m.static_stiffness,
        "mount.high_frequency_stiffness_n_per_m": m.high_frequency_stiffness,
        **limits_summary(result.stiffness_hydraulic, "mount.laminar_track"),
        **limits_summary(result.stiffness_paper_c, "mount.paper_track"),
    }


def report(result: LinearMountResult) -> list[str]:
    """The report: Table 3's derived quantities and the two figures.

    Parameters
    ----------
    result : LinearMountResult
        From :func:`compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    m, me = result.mount, result.equivalent_fluid_mass
    c_lam, c_pap, zeta = result.laminar_damping, result.paper_damping, result.damping_ratio
    rows = [
        f"equivalent fluid mass M_e = rho L_t A_c^2/A_t (eq. 7) | {me:.2f} kg",
        f"fluid mass in the track | {m.track_fluid_mass * 1e3:.3f} g",
        f"undamped fluid resonance sqrt(K_b/M_e)/2pi | {m.fluid_resonance_hz:.2f} Hz",
        f"static stiffness K_m | {m.static_stiffness / 1e3:.0f} N/mm",
        f"high-frequency stiffness K_m + K_b | {m.high_frequency_stiffness / 1e3:.0f} N/mm",
        f"laminar track damping (chamber coords) | {c_lam:.1f} N s/m (zeta {zeta(c_lam):.3f})",
        f"paper's c = 0.24 N s/m in chamber coords | {c_pap:.0f} N s/m (zeta "
        f"{zeta(c_pap):.2f}, overdamped)",
        f"track velocity where eq. (7) C_e = paper's c | {result.damping_velocity:.1f} m/s",
    ]
    limits = (
        limits_sentence(result.stiffness_hydraulic, "The hydraulic mount with the laminar track")
        + " "
        + limits_sentence(result.stiffness_paper_c, "The mount with the paper's c")
        + " The figure marks those points.\n"
    )
    return [table("quantity | value", rows), *figures(FIGURES), limits]
