"""Linear mount analysis: Table 3 derived quantities and the small-amplitude dynamic stiffness."""

from __future__ import annotations

import numpy as np

from ..mount.laws import track_damping, track_velocity_for_damping
from ..mount.linear import linear_dynamic_stiffness, transmissibility
from ..mount.plots import dynamic_stiffness_plot, transmissibility_plot
from ..presets import yim2002_engine, yim2002_mount, yim2002_rubber_mount
from ..registry import register

__all__ = ["compute", "plot", "run"]


def compute(n_freq: int = 400):
    """Linear dynamic stiffness and transmissibility of the paper's mounts (1-50 Hz)."""
    freq = np.linspace(0.5, 50.0, n_freq)
    hyd, rub, eng = yim2002_mount(), yim2002_rubber_mount(), yim2002_engine()
    return {
        "mount": hyd,
        "stiffness_hydraulic": linear_dynamic_stiffness(hyd, freq),
        "stiffness_paper_c": linear_dynamic_stiffness(hyd, freq, track="paper"),
        "stiffness_rubber": linear_dynamic_stiffness(rub, freq),
        "trans_hydraulic": transmissibility(hyd, eng.mass, freq),
        "trans_rubber": transmissibility(rub, eng.mass, freq),
    }


def plot(data):
    """Two figures: dynamic stiffness and transmissibility; returns (fig1, fig2)."""
    import matplotlib.pyplot as plt

    fig1, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0), layout="constrained")
    dynamic_stiffness_plot(data["stiffness_rubber"], axs, label="rubber", color="k")
    dynamic_stiffness_plot(data["stiffness_hydraulic"], axs, label="hydraulic, laminar track")
    dynamic_stiffness_plot(
        data["stiffness_paper_c"], axs, label="hydraulic, paper c = 0.24 N s/m", ls="--"
    )
    axs[0].set_title("Linear dynamic stiffness (exact hysteretic rubber)")
    fig2, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    transmissibility_plot(data["trans_rubber"], ax, label="rubber mount", color="k")
    transmissibility_plot(data["trans_hydraulic"], ax, label="hydraulic mount (laminar track)")
    ax.set_title("Transmissibility of the 75 kg engine mass (Table 3)")
    return fig1, fig2


@register("linear_mount", "Linear mount: Table 3 derived quantities", order=10)
def run(ctx):
    """Registered analysis: derived quantities, linear stiffness and transmissibility."""
    data = compute(100 if ctx.quick else 400)
    m = data["mount"]
    ctx.record("mount.equivalent_fluid_mass_kg", m.equivalent_fluid_mass)
    ctx.record("mount.fluid_resonance_hz", m.fluid_resonance_hz)
    ctx.record("mount.static_stiffness_n_per_m", m.static_stiffness)
    ctx.record("mount.high_frequency_stiffness_n_per_m", m.high_frequency_stiffness)
    fig1, fig2 = plot(data)
    c_lam = track_damping(m)
    c_pap = track_damping(m, "paper")
    me = m.equivalent_fluid_mass
    zeta = lambda c: c / (2 * np.sqrt(m.k_bulge * me))  # noqa: E731
    ctx.report(
        "| quantity | value |\n|---|---|\n"
        f"| equivalent fluid mass M_e = rho L_t A_c^2/A_t (eq. 7) | {me:.2f} kg |\n"
        f"| fluid mass in the track | {m.track_fluid_mass * 1e3:.3f} g |\n"
        f"| undamped fluid resonance sqrt(K_b/M_e)/2pi | {m.fluid_resonance_hz:.2f} Hz |\n"
        f"| static stiffness K_m | {m.static_stiffness / 1e3:.0f} N/mm |\n"
        f"| high-frequency stiffness K_m + K_b | {m.high_frequency_stiffness / 1e3:.0f} N/mm |\n"
        f"| laminar track damping (chamber coords) | {c_lam:.1f} N s/m (zeta {zeta(c_lam):.3f}) |"
        "\n"
        f"| paper's c = 0.24 N s/m in chamber coords | {c_pap:.0f} N s/m (zeta "
        f"{zeta(c_pap):.2f}, overdamped) |\n"
        f"| track velocity where eq. (7) C_e = paper's c | {track_velocity_for_damping(m):.1f} "
        "m/s |\n"
    )
    ctx.report(ctx.savefig(fig1, "linear_dynamic_stiffness.png", "Linear dynamic stiffness"))
    ctx.report(ctx.savefig(fig2, "linear_transmissibility.png", "Transmissibility, 75 kg"))
