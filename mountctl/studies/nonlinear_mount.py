"""Nonlinear hydraulic mount: paper Figs. 5-8 by harmonic balance, decoupler, cavitation."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..mount.engine import engine_response
from ..mount.plots import dynamic_stiffness_plot, engine_response_plot
from ..mount.stiffness import dynamic_stiffness
from ..presets import assumed_decoupler, yim2002_engine, yim2002_mount, yim2002_rubber_mount
from ..registry import register

__all__ = ["compare_engine", "crossings", "run"]

AMPLITUDES = (0.1e-3, 0.5e-3, 1e-3, 2e-3)
"""Input amplitudes of Figs. 7-8, m: the paper shows "several input amplitudes" without values."""


def crossings(x, a, b):
    """x where a - b changes sign (linear interpolation)."""
    d = np.asarray(a) - np.asarray(b)
    idx = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
    return [float(x[i] - d[i] * (x[i + 1] - x[i]) / (d[i + 1] - d[i])) for i in idx]


def compare_engine(rpm, harmonics=1):
    """Engine response on the hydraulic and on the rubber mount (Figs. 5-6)."""
    eng = yim2002_engine()
    hyd = engine_response(yim2002_mount(), eng, rpm, harmonics)
    rub = engine_response(yim2002_rubber_mount(), eng, rpm, harmonics)
    return hyd, rub


def _engine_part(ctx):
    import matplotlib.pyplot as plt

    rpm = np.union1d(np.linspace(50.0, 3000.0, 150 if ctx.quick else 600), [300.0])
    ctx.log("  engine response (Figs. 5-6)")
    hyd, rub = compare_engine(rpm)
    rpm7 = np.union1d(np.linspace(50.0, 3000.0, 60), [300.0]) if ctx.quick else rpm
    hyd7 = engine_response(yim2002_mount(), yim2002_engine(), rpm7, 7)
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.4), layout="constrained")
    engine_response_plot(rub, axs, label="rubber mount", color="k")
    engine_response_plot(hyd, axs, label="hydraulic mount (paper method, H = 1)", color="C0")
    engine_response_plot(hyd7, axs, label="hydraulic mount (H = 7)", color="C1", ls=":")
    for a in axs:
        a.set_yscale("log")
    axs[0].set_title("Figs. 5-6: engine on the mount, F = 4 M_p w^2 R^2/L cos 2wt")
    i300 = int(np.flatnonzero(rpm == 300.0)[0])
    cross = [c for c in crossings(rpm, hyd.transmitted_force, rub.transmitted_force) if c > 300]
    lower = [c for c in crossings(rpm, hyd.transmitted_force, rub.transmitted_force) if c < 300]
    ctx.record("engine_response.rubber_peak_rpm", float(rpm[np.argmax(rub.displacement)]))
    ctx.record("engine_response.hydraulic_peak_rpm", float(rpm[np.argmax(hyd.displacement)]))
    ctx.record("engine_response.crossover_rpm", cross[0] if cross else None)
    for name, res in (("hydraulic", hyd), ("rubber", rub)):
        ctx.record(f"engine_response.at_300rpm.{name}.displacement_m", res.displacement[i300])
        ctx.record(f"engine_response.at_300rpm.{name}.force_n", res.transmitted_force[i300])
    hyd_at7 = engine_response(yim2002_mount(), yim2002_engine(), rpm7, 1)
    err = np.abs(hyd_at7.transmitted_force / hyd7.transmitted_force - 1)
    ctx.report(
        ctx.savefig(
            fig,
            "fig5_6_engine_response.png",
            "Figs. 5-6: engine displacement and transmitted force, hydraulic against rubber mount",
        )
        + "\n| at 300 rpm | hydraulic | rubber |\n|---|---|---|\n"
        f"| engine displacement | {hyd.displacement[i300] * 1e3:.3f} mm | "
        f"{rub.displacement[i300] * 1e3:.3f} mm |\n"
        f"| transmitted force | {hyd.transmitted_force[i300]:.1f} N | "
        f"{rub.transmitted_force[i300]:.1f} N |\n\n"
        f"The paper: *for the hydraulic engine mount, the displacement of the engine and the "
        f"transmitted force are decreased near the 300 rpm*. Reproduced: the rubber mount "
        f"resonates at {rpm[np.argmax(rub.displacement)]:.0f} rpm (sqrt(K_m/M_en) as an order-2 "
        f"excitation), the hydraulic mount at {rpm[np.argmax(hyd.displacement)]:.0f} rpm. The "
        f"hydraulic mount transmits less force between "
        f"{lower[-1] if lower else rpm[0]:.0f} and {cross[0] if cross else rpm[-1]:.0f} rpm and "
        f"more above that crossover, where its dynamic stiffness is higher (up to K_m + K_b once "
        f"the track fluid is blocked); it also transmits slightly more at the lowest speeds, "
        f"where the forces are small. The one-term method's force error against "
        f"H = 7 is at most {err.max() * 100:.2f} % (at {rpm7[np.argmax(err)]:.0f} rpm).\n"
    )


def _stiffness_part(ctx):
    import matplotlib.pyplot as plt

    freq = np.linspace(1.0, 50.0, 60 if ctx.quick else 246)
    mount = yim2002_mount()
    ctx.report(
        f"Track friction: `{mount.friction}` (Churchill 1977, smooth pipe; the paper names no "
        "friction-factor model). Input amplitudes 0.1, 0.5, 1 and 2 mm are this package's "
        "choice: the paper shows several amplitudes without giving them.\n"
    )
    ctx.log("  dynamic stiffness (Figs. 7-8)")
    one = dynamic_stiffness(mount, freq, AMPLITUDES, harmonics=1)
    h_many = 5 if ctx.quick else 11
    many = dynamic_stiffness(mount, freq, AMPLITUDES, harmonics=h_many)
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.4), layout="constrained")
    dynamic_stiffness_plot(one, axs[0], quantity="magnitude")
    dynamic_stiffness_plot(one, axs[1], quantity="loss_factor", legend=False)
    for i in range(len(AMPLITUDES)):
        axs[0].plot(freq, many.magnitude[i] / 1e3, "k:", lw=0.8)
        axs[1].plot(freq, many.loss_factor[i], "k:", lw=0.8)
    axs[0].set_xlabel("")
    axs[0].set_title(f"Figs. 7-8: one-term (lines) and H = {h_many} (dotted)")
    peak = one.loss_angle.argmax(axis=1)
    ctx.record("dynamic_stiffness.amplitudes_m", list(AMPLITUDES))
    ctx.record("dynamic_stiffness.peak_loss_angle_deg", one.loss_angle.max(axis=1))
    ctx.record("dynamic_stiffness.peak_loss_frequency_hz", freq[peak])
    rows = "".join(
        f"| {a * 1e3:g} mm | {one.loss_angle[i].max():.1f} deg at {freq[peak[i]]:.1f} Hz | "
        f"{one.magnitude[i].min() / 1e3:.0f}-{one.magnitude[i].max() / 1e3:.0f} N/mm |\n"
        for i, a in enumerate(AMPLITUDES)
    )
    ctx.report(
        ctx.savefig(
            fig,
            "fig7_8_dynamic_stiffness.png",
            "Figs. 7-8: dynamic stiffness and loss factor for input amplitudes 0.1, 0.5, 1, 2 mm",
        )
        + "\n| amplitude | peak loss angle | |K*| range |\n|---|---|---|\n"
        + rows
        + "\nThe paper: *the damping significantly affects the dynamic stiffness and the "
        "dynamic loss factor between 5 and 15 Hz*. Reproduced: the loss peak falls from "
        f"{freq[peak[0]]:.1f} Hz to {freq[peak[-1]]:.1f} Hz and flattens as the amplitude grows "
        "(C_e grows with X_c omega, eq. 7).\n"
    )
    # one-term error figure
    err = np.abs(one.stiffness / many.stiffness - 1)
    fig2, ax = plt.subplots(figsize=(6.4, 3.8), layout="constrained")
    for i, a in enumerate(AMPLITUDES):
        ax.semilogy(freq, np.maximum(err[i], 1e-12), label=f"X = {a * 1e3:g} mm")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"complex relative error |K*(H=1) / K*(H={h_many}) - 1|")
    ax.set_title("Error of the paper's one-term method")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    ctx.record("dynamic_stiffness.one_term_max_error", err.max(axis=1))
    ctx.report(
        ctx.savefig(fig2, "one_term_error.png", "One-term (eq. 7) error against multi-harmonic")
        + f"\nThe one-term method's complex relative error is at most {err.max() * 100:.2f} % "
        f"(largest at {AMPLITUDES[int(err.max(axis=1).argmax())] * 1e3:g} mm, "
        f"{freq[int(err[err.max(axis=1).argmax()].argmax())]:.1f} Hz).\n"
    )
    return one


def _cavitation_part(ctx):
    import matplotlib.pyplot as plt

    mount = yim2002_mount()
    freq = np.linspace(1.0, 50.0, 25 if ctx.quick else 120)
    amps = np.linspace(0.1e-3, 3e-3, 8 if ctx.quick else 30)
    ctx.log("  cavitation map")
    res = dynamic_stiffness(mount, freq, amps, harmonics=3 if ctx.quick else 7)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    shown = np.clip(res.min_pressure, 0.0, None) / 1e3
    cs = ax.contourf(freq, amps * 1e3, shown, levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="min. absolute chamber pressure (kPa, clipped at 0)")
    ax.contour(freq, amps * 1e3, res.min_pressure, levels=[mount.vapour_pressure], colors="r")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("input amplitude (mm)")
    ax.set_title("Cavitation map (red: vapour pressure, static 101.3 kPa)")
    cav = res.cavitation
    first = below = None
    if cav.any():
        i = int(np.flatnonzero(cav.any(axis=1))[0])
        first = amps[i]
        below = amps[i - 1] if i > 0 else 0.0
    ctx.record("cavitation.amplitude_threshold_m", first)
    p1 = dynamic_stiffness(mount, freq, [1e-3, 2e-3], harmonics=1).chamber_pressure.max(axis=1)
    ctx.report(
        ctx.savefig(fig, "cavitation_map.png", "Minimum chamber pressure over the cycle")
        + f"\nFirst-harmonic chamber pressure at 1 and 2 mm peaks at {p1[0] / 1e3:.0f} and "
        f"{p1[1] / 1e3:.0f} kPa near the track resonance, so the absolute pressure would fall "
        "below the vapour pressure: "
        + (
            f"cavitation starts between {below * 1e3:.2f} and {first * 1e3:.2f} mm (grid "
            "spacing), **inside the paper's own Figs. 7-8** (the model, like the paper's, keeps "
            "the fluid incompressible and continuous there, so its answers at those points are "
            "optimistic; the map clips the unphysical negative absolute pressures at 0).\n"
            if first is not None
            else "no operating point of the map cavitates.\n"
        )
    )


def _decoupler_part(ctx):
    import matplotlib.pyplot as plt

    mount = dataclasses.replace(yim2002_mount(), decoupler=assumed_decoupler())
    freq = np.union1d(np.linspace(1.0, 50.0, 20 if ctx.quick else 99), [10.0])
    amps = (0.05e-3, 0.1e-3, 0.5e-3, 2e-3)
    ctx.log("  decoupler")
    res = dynamic_stiffness(mount, freq, amps, harmonics=3 if ctx.quick else 7)
    ref = dynamic_stiffness(yim2002_mount(), freq, [2e-3], harmonics=1)
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0), layout="constrained")
    dynamic_stiffness_plot(res, axs)
    dynamic_stiffness_plot(ref, axs, label="no decoupler", color="k", ls=":")
    axs[0].set_title("Decoupler (assumed plate, gap +-0.5 mm): amplitude switching")
    i10 = int(np.flatnonzero(freq == 10.0)[0])
    ctx.record("decoupler.stiffness_10hz_n_per_m", res.magnitude[:, i10])
    ctx.report(
        ctx.savefig(fig, "decoupler.png", "Dynamic stiffness with a decoupler")
        + "\nAt 10 Hz |K*| is "
        + ", ".join(
            f"{res.magnitude[i, i10] / 1e3:.0f} N/mm at {a * 1e3:g} mm" for i, a in enumerate(amps)
        )
        + ": at small amplitude the plate short-circuits the track (stiffness near K_m, no "
        "track resonance), at large amplitude it bottoms out and the track takes over. The "
        "plate's parameters are assumed (see `mountctl.presets.assumed_decoupler`); the paper "
        "describes the decoupler but does not model it.\n"
    )


@register("nonlinear_mount", "Nonlinear hydraulic mount: Figs. 5-8, decoupler, cavitation", 20)
def run(ctx):
    """Registered analysis of the harmonic-balance issue."""
    _engine_part(ctx)
    _stiffness_part(ctx)
    _cavitation_part(ctx)
    _decoupler_part(ctx)
