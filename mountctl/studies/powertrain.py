"""Powertrain study: Table 4's engine on three mounts: modes, energy, TRA, engine response."""

from __future__ import annotations

import math

import numpy as np

from ..powertrain import (
    energy_plot,
    engine_excitation,
    forced_response,
    forced_response_plot,
    yim2002_powertrain,
)
from ..registry import register

__all__ = ["compute", "plot", "run"]


def _have_harmonic_balance() -> bool:
    try:
        import mountctl.harmonic_balance  # noqa: F401
    except ImportError:
        return False
    return True


def compute(n_rpm: int = 300, *, amplitude: float | None = 1e-3):
    """Modes and second/fourth-order response of the Table 4 powertrain, rubber and hydraulic.

    Parameters
    ----------
    n_rpm : int
        Engine speeds between 150 and 3000 rpm (plus n_rpm/2 between 250 and 650 rpm).
    amplitude : float, optional
        Modal amplitude (m) of the amplitude-dependent hydraulic modes; with it also the
        amplitude-dependent (harmonic-balance) forced response. Skipped (``None``) when
        :mod:`mountctl.harmonic_balance` is not available.
    """
    rubber, hydraulic = yim2002_powertrain("rubber"), yim2002_powertrain("hydraulic")
    # a denser band through the mount resonances (order 2 near 300-600 rpm) for the peaks
    rpm = np.union1d(np.linspace(150.0, 3000.0, n_rpm), np.linspace(250.0, 650.0, n_rpm // 2))
    out = {"rpm": rpm, "rubber": {}, "hydraulic": {}}
    for key, pt in (("rubber", rubber), ("hydraulic", hydraulic)):
        exc = engine_excitation(pt, orders=(2, 4))
        out[key] = {
            "powertrain": pt,
            "modes": pt.modes(),
            "response": forced_response(pt, rpm, exc),
        }
    out["static_load_kg"] = hydraulic.static_deflection(9.81)[1][:, 2] / 9.81
    out["amplitude"] = amplitude if _have_harmonic_balance() else None
    if out["amplitude"] is not None:
        out["hydraulic"]["modes_amplitude"] = hydraulic.modes(amplitude=amplitude)
        out["hydraulic"]["response_hb"] = forced_response(
            hydraulic, rpm, engine_excitation(hydraulic, orders=(2,)), amplitude_dependent=True
        )
    return out


def plot(data):
    """Figures: energy distributions, mount forces, CG response; returns three Figures."""
    import matplotlib.pyplot as plt

    fig1, axs = plt.subplots(2, 1, figsize=(6.4, 7.0), layout="constrained")
    energy_plot(data["rubber"]["modes"], axs[0], title="rubber mounts")
    energy_plot(data["hydraulic"]["modes"], axs[1], title="hydraulic mounts (linear)")
    hb = "response_hb" in data["hydraulic"]
    right = data["hydraulic"]["response_hb" if hb else "response"]
    fig2, axs = plt.subplots(1, 2, figsize=(10, 4.0), layout="constrained", sharey=True)
    forced_response_plot(data["rubber"]["response"], axs[0], label="rubber", order=2)
    forced_response_plot(right, axs[1], label="hydraulic" + (" (HB)" if hb else ""), order=2)
    if hb:
        forced_response_plot(
            data["hydraulic"]["response"], axs[1], label="hydraulic (linear)", order=2, ls="--"
        )
    fig3, axs = plt.subplots(1, 2, figsize=(10, 4.0), layout="constrained")
    curves = [("rubber", data["rubber"]["response"], "-"),
              ("hydraulic, linear", data["hydraulic"]["response"], "--")]  # fmt: skip
    if hb:
        curves.append(("hydraulic, HB", data["hydraulic"]["response_hb"], ":"))
    for key, res, style in curves:
        forced_response_plot(res, axs[0], quantity="displacement", coordinate="z",
                             label=key, ls=style)  # fmt: skip
        forced_response_plot(res, axs[1], quantity="displacement", coordinate="ry",
                             label=key, ls=style)  # fmt: skip
    return fig1, fig2, fig3


def _axis_table(modes) -> str:
    tra = modes.torque_roll_axis
    pt = modes.powertrain
    angle = math.degrees(math.acos(min(1.0, float(tra @ pt.crank))))
    ec = modes.elastic_centre
    return (
        f"| torque roll axis J^-1 e_crank | ({tra[0]:+.3f}, {tra[1]:+.3f}, {tra[2]:+.3f}), "
        f"{angle:.1f} deg from the crank axis |\n"
        f"| elastic centre (m from CG) | ({ec[0]:+.3f}, {ec[1]:+.3f}, {ec[2]:+.3f}) |\n"
        f"| TRA decoupling (best MAC with roll about the TRA) | {modes.tra_decoupling:.3f}, "
        f"mode {modes.roll_mode + 1} |\n"
        f"| decoupling index (mean largest energy fraction) | {modes.decoupling_index:.3f} |\n"
    )


@register(
    "powertrain",
    "Powertrain on three mounts: modes, energy decoupling, torque roll axis (Table 4)",
    order=40,
)
def run(ctx):
    """Registered analysis: mode tables, TRA, engine-order response, rubber vs hydraulic."""
    ctx.log("powertrain: modes and forced response ...")
    data = compute(60 if ctx.quick else 300)
    mr, mh = data["rubber"]["modes"], data["hydraulic"]["modes"]
    ctx.record("powertrain.frequencies_hz", mh.frequencies)
    ctx.record("powertrain.energy_fraction_max", mh.energy_fraction_max)
    ctx.record("powertrain.rubber_frequencies_hz", mr.frequencies)
    ctx.record("powertrain.rubber_energy_fraction_max", mr.energy_fraction_max)
    ctx.record("powertrain.torque_roll_axis", mh.torque_roll_axis)
    pt = data["hydraulic"]["powertrain"]
    ctx.record("powertrain.reciprocating_mass_kg", pt.crank_train.reciprocating_mass)
    ctx.record("powertrain.static_load_per_mount_kg", data["static_load_kg"])
    peaks, at = {}, {}
    cases = {"rubber": data["rubber"]["response"], "hydraulic": data["hydraulic"]["response"]}
    if "response_hb" in data["hydraulic"]:
        cases["hydraulic_hb"] = data["hydraulic"]["response_hb"]
    for key, res in cases.items():
        axial = np.abs(res.mount_force[0, :, :, 2]).max(axis=1)
        peaks[key], at[key] = float(axial.max()), float(res.rpm[int(axial.argmax())])
    ctx.record("powertrain.peak_axial_mount_force_order2_n", peaks)
    ctx.report(
        "Table 4's 225 kg powertrain (inertia read as documented in "
        "`mountctl.powertrain.presets`) on three identical Table 2 mounts in the default "
        "transverse FWD layout (timing-side and gearbox-side mounts 0.20 m above the CG, a rear "
        "mount 0.10 m below; equal static loads of "
        f"{data['static_load_kg'][0]:.1f} kg each, Table 3's M_en). Equivalent reciprocating "
        f"mass from Table 4: {pt.crank_train.reciprocating_mass:.3f} kg (Table 3: 1.67 kg).\n\n"
        "**Rubber mounts** (frequency-independent):\n\n" + mr.table() + "\n"
        "**Hydraulic mounts**, each mode iterated to consistency with the mounts' linear "
        "dynamic stiffness at its own frequency (energy in %):\n\n" + mh.table() + "\n"
    )
    alt = [
        f"mode {k + 1}: " + ", ".join(f"{f:.2f}" for f in a) + " Hz"
        for k, a in enumerate(mh.alternatives)
        if a
    ]
    if alt:
        ctx.report(
            "Near the track's fluid resonance (11.1 Hz) the consistency equation has further "
            "roots (the mode pairs with the fluid column): " + "; ".join(alt) + ".\n"
        )
    ctx.report("| quantity | value |\n|---|---|\n" + _axis_table(mh))
    if "modes_amplitude" in data["hydraulic"]:
        ma = data["hydraulic"]["modes_amplitude"]
        ctx.record("powertrain.hydraulic_frequencies_hz_at_amplitude", ma.frequencies)
        ctx.report(
            f"**Hydraulic mounts at {1e3 * data['amplitude']:g} mm modal amplitude** (each "
            "mode consistent with the harmonic-balance stiffness of every mount at its own "
            "deflection in the mode):\n\n" + ma.table() + "\n"
        )
    text = "Largest second-order axial mount force, 150-3000 rpm (inertia excitation only): " + (
        ", ".join(
            f"{k.replace('_hb', ' (harmonic balance)')} {peaks[k]:.0f} N at {at[k]:.0f} rpm"
            for k in peaks
        )
    )
    ctx.report(text + ".\n")
    fig1, fig2, fig3 = plot(data)
    ctx.report(ctx.savefig(fig1, "powertrain_energy.png", "Modal kinetic-energy distribution"))
    ctx.report(ctx.savefig(fig2, "powertrain_mount_force.png", "Second-order axial mount forces"))
    ctx.report(ctx.savefig(fig3, "powertrain_cg_response.png", "CG heave and roll, order 2"))
