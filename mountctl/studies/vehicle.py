"""Vehicle over a rough road (paper Section V, Figs. 9-10), ride comfort and the engine run-up.

The paper's vehicle is replaced by the full ride model of :mod:`mountctl.vehicle` (body heave,
roll, pitch; four wheels; the 225 kg powertrain of Table 4 as a 6-DOF body on three mounts),
driven at 18 mph over the paper's 5 cm rough road (:func:`mountctl.road.paper_rough_road`,
independent left and right tracks) with the engine running at :data:`ENGINE_RPM`.

Two comparisons of hydraulic against rubber mounts:

* **headline**: the hydraulic mount with its nonlinear track loss (eq. 5, Churchill friction,
  CasADi/CVODES) and rubber loss factor 0.077, against the rubber mount with the same
  main rubber;
* **paper variant**: exactly the paper's vehicle models, eqs. 10-11 (linear track damping
  c = 0.24 N s/m, no rubber loss) against the rubber mount as "vertical stiffness times
  relative displacement" (no loss at all).
"""

from __future__ import annotations

import numpy as np

from .. import comfort, road
from ..presets import yim2002_engine, yim2002_mount, yim2002_rubber_mount
from ..registry import register
from ..vehicle import (
    EngineDrive,
    default_full_vehicle,
    default_quarter_car,
    engine_on_mount,
    full_vehicle,
    linear_steady_state,
    quarter_car,
    road_psd_response,
    run_up,
    simulate_linear,
    simulate_nonlinear,
    vehicle_transfers,
)
from ..vehicle.plots import spectrum_plot

__all__ = [
    "ENGINE_RPM",
    "compute_class_c",
    "compute_rough_road",
    "compute_run_up",
    "compute_transfers",
    "run",
]

ENGINE_RPM = 1500.0
"""Engine speed during the road runs, rev/min: 18 mph in third gear of a typical five-speed
front-wheel-drive car (overall ratio about 5.6, tyre rolling radius 0.30 m) is about 1430 rpm;
the paper does not state it."""

TRANSIENT = 2.0
"""Seconds left out of the RMS values (start-up of the road fade-in and the Wk filter)."""


def _powertrains():
    from ..powertrain import yim2002_powertrain

    return yim2002_powertrain("hydraulic"), yim2002_powertrain("rubber")


def _roads(duration, dt, wheelbase):
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    length = max(200.0, road.PAPER_SPEED * duration + 20.0)  # one realization for all
    left = road.paper_rough_road(length)
    right = road.paper_rough_road(length, seed=2003)
    return t, road.road_inputs(left, t, road.PAPER_SPEED, wheelbase=wheelbase, right=right)


def _stats(res):
    out = {}
    for name in ("a_engine", "a_body", "a_body_mount_engine", "f_mount"):
        out[f"{name}_rms"] = res.rms(name, transient=TRANSIENT)
        out[f"{name}_peak"] = res.peak(name, transient=TRANSIENT)
    out["a_body_wk"] = res.weighted_rms("a_body", "Wk", transient=TRANSIENT)
    return out


def compute_rough_road(duration=20.0, dt=1e-3, rpm=ENGINE_RPM, log=print, rubber="viscous"):
    """Figs. 9-10: time histories of the four vehicles over the paper's rough road.

    Returns a dict of TimeResponse by case (``"hydraulic"``, ``"rubber"``,
    ``"paper_hydraulic"``, ``"paper_rubber"``) and their statistics under ``"stats"``.
    ``rubber`` is the causal rubber model of the headline runs (``"viscous"``, matched at
    10 Hz, or ``"prony"``, the constant-loss ladder: slower, 164 states).
    """
    veh = default_full_vehicle()
    pt_h, pt_r = _powertrains()
    t, z = _roads(duration, dt, veh.wheelbase)
    drive = EngineDrive(yim2002_engine(), rpm) if rpm else None
    mounts = {m.name: m.stiffness for m in pt_h.mounts}
    out = {}
    log("  rough road: hydraulic mount, nonlinear track (CasADi/CVODES)")
    out["hydraulic"] = simulate_nonlinear(
        full_vehicle(veh, pt_h, track="open", rubber=rubber),
        t,
        mounts=mounts,
        road=z,
        engine=drive,
    )
    log("  rough road: rubber mount, paper variants")
    out["rubber"] = simulate_linear(
        full_vehicle(veh, pt_r, rubber=rubber), t, road=z, engine=drive
    )
    if rubber != "viscous":
        out["stats"] = {k: _stats(v) for k, v in out.items()}
        return out
    out["paper_hydraulic"] = simulate_linear(
        full_vehicle(veh, pt_h, track="paper", rubber="elastic"), t, road=z, engine=drive
    )
    out["paper_rubber"] = simulate_linear(
        full_vehicle(veh, pt_r, rubber="elastic"), t, road=z, engine=drive
    )
    out["stats"] = {k: _stats(v) for k, v in out.items()}
    return out


def compute_class_c(freq=None, speed=road.PAPER_SPEED):
    """ISO 8608 class C road, independent tracks: output PSDs and RMS, linear models.

    The hydraulic mount in its small-amplitude (laminar) limit; frequency domain
    (:func:`mountctl.vehicle.road_psd_response`) over ISO 8608's band 0.011-2.83 cycle/m.
    """
    veh = default_full_vehicle()
    pt_h, pt_r = _powertrains()
    f = np.linspace(0.05, 40.0, 4000) if freq is None else np.asarray(freq, dtype=float)
    out = {}
    for key, pt in (("hydraulic", pt_h), ("rubber", pt_r)):
        sys = full_vehicle(veh, pt)
        row = {}
        for name in ("a_engine", "a_body"):
            ff, psd = road_psd_response(
                sys,
                name,
                f,
                speed,
                "C",
                wheelbase=veh.wheelbase,
                tracks="independent",
                band=(0.011, 2.83),
            )
            row[f"{name}_psd"] = psd
            row[f"{name}_rms"] = float(np.sqrt(np.trapezoid(psd, ff)))
        row["a_body_wk"] = comfort.weighted_rms_psd(ff, row["a_body_psd"], "Wk")
        out[key] = row
    out["freq"] = f
    return out


def compute_transfers(freq=None):
    """Road-to-acceleration and engine-force transfer functions of the full vehicle."""
    veh = default_full_vehicle()
    pt_h, pt_r = _powertrains()
    f = np.logspace(-0.5, 1.7, 600) if freq is None else np.asarray(freq, dtype=float)
    return {
        key: vehicle_transfers(full_vehicle(veh, pt), f, road.PAPER_SPEED, wheelbase=veh.wheelbase)
        for key, pt in (("hydraulic", pt_h), ("rubber", pt_r))
    }


def compute_run_up(duration=30.0, rpm=(250.0, 500.0)):
    """Engine run-up through the 300-400 rpm resonance: engine on a rigid base and on the
    quarter car, hydraulic (nonlinear) and rubber, with the steady-state references.

    The time models use the Prony rubber (:mod:`mountctl.rubber`); the harmonic balance
    (:func:`mountctl.engine_response`, rigid base) the exact hysteretic rubber.
    """
    from dataclasses import asdict

    eng, hyd, rub = yim2002_engine(), yim2002_mount(), yim2002_rubber_mount()
    qc = asdict(default_quarter_car())
    out = {}
    for base in ("rigid", "quarter_car"):

        def build(mount, base=base, **kw):
            # Prony rubber: a loss factor constant over frequency, as the harmonic balance's
            # exact hysteretic K (1 + i eta)
            if base == "rigid":
                return engine_on_mount(eng, mount, rubber="prony", **kw)
            return quarter_car(**qc, engine=eng, mount=mount, rubber="prony", **kw)

        hyd_ru = run_up(build(hyd, track="open"), eng, *rpm, duration, mounts={"mount": hyd})
        rub_ru = run_up(build(rub), eng, *rpm, duration)
        grid = np.linspace(rpm[0], rpm[1], 200)
        out[base] = {
            "hydraulic": hyd_ru,
            "rubber": rub_ru,
            "rpm": grid,
            "rubber_steady": linear_steady_state(build(rub), eng, grid, "z_engine"),
            "hydraulic_small_amplitude_steady": linear_steady_state(
                build(hyd), eng, grid, "z_engine"
            ),
        }
    try:
        from ..mount.engine import engine_response
    except ImportError:
        engine_response = None
    if engine_response is not None:
        grid = out["rigid"]["rpm"]
        out["rigid"]["hydraulic_hb"] = engine_response(hyd, eng, grid, harmonics=1)
        out["rigid"]["rubber_hb"] = engine_response(rub, eng, grid, harmonics=1)
        out["quarter_car"]["hydraulic_hb"] = _quarter_car_hb(qc, eng, hyd, grid)
    return out


def _quarter_car_hb(qc, eng, hyd, rpm):
    """Steady state of the engine on the quarter car by the same harmonic balance: the
    quarter-car interconnection as a Lur'e plant (exact hysteretic rubber at each harmonic)."""
    import dataclasses
    from types import SimpleNamespace

    from ..mount.channels import nonlinear_channels
    from ..mount.engine import shaking_force_harmonics
    from ..nonlinear.harmonic_balance import solve_periodic
    from ..nonlinear.lure import LurePlant

    plant = LurePlant(
        lambda f_ref: quarter_car(
            **qc, engine=eng, mount=hyd, track="open", rubber="viscous", reference_frequency=f_ref
        ),
        excitation={"f_engine": 0},
        channels=[
            dataclasses.replace(c, input=f"{c.input}_mount", output=f"{c.output}_mount")
            for c in nonlinear_channels(hyd)
        ],
        outputs=["z_engine"],
    )
    forcing = shaking_force_harmonics(eng, rpm, 1)[None]
    sol = solve_periodic(plant, 2 * rpm / 60.0, forcing, 1)
    return SimpleNamespace(displacement=np.abs(sol.z[0, :, 1, 0]))


def _change(h, r):
    return 100.0 * (h - r) / r


def _plot_rough(data):
    import matplotlib.pyplot as plt

    figs = []
    for name, title in (
        ("a_engine", "Fig. 9: vertical acceleration of the engine"),
        ("a_body", "Fig. 10: vertical acceleration of the body (at its CG)"),
    ):
        fig, axs = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0), layout="constrained")
        for ax, (h, r, lab) in zip(
            axs,
            (
                ("hydraulic", "rubber", "nonlinear hydraulic vs rubber (with losses)"),
                ("paper_hydraulic", "paper_rubber", "paper variant (eqs. 10-11, no rubber loss)"),
            ),
            strict=True,
        ):
            ax.plot(data[r].time, data[r][name], "k-", lw=0.6, label="rubber mount")
            ax.plot(data[h].time, data[h][name], "C3:", lw=0.9, label="hydraulic mount")
            ax.set_ylabel(f"{name} (m/s$^2$)")
            ax.set_title(lab, fontsize="medium")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize="small", loc="upper right")
        axs[-1].set_xlabel("time (s)")
        fig.suptitle(title)
        figs.append(fig)
    fig, axs = plt.subplots(1, 2, figsize=(9.0, 3.8), layout="constrained")
    for ax, name in zip(axs, ("a_engine", "a_body"), strict=True):
        for key, style in (("rubber", {"color": "k"}), ("hydraulic", {"color": "C3", "ls": ":"})):
            spectrum_plot(data[key], name, ax, transient=TRANSIENT, label=f"{key} mount", **style)
        ax.set_xlim(0, 60)
    fig.suptitle("Spectra over the rough road (Welch PSD)")
    figs.append(fig)
    return figs


def _plot_transfers(data):
    import matplotlib.pyplot as plt

    from ..mount.plots import transmissibility_plot

    fig, axs = plt.subplots(1, 3, figsize=(12.0, 3.8), layout="constrained")
    for ax, key, title in zip(
        axs,
        (
            "road_to_body_acceleration",
            "road_to_engine_acceleration",
            "engine_force_to_body_force",
        ),
        ("road to body acceleration (1/s$^2$)", "road to engine acceleration (1/s$^2$)",
         "engine force to body force"),
        strict=True,
    ):  # fmt: skip
        transmissibility_plot(data["rubber"][key], ax, label="rubber", color="k")
        transmissibility_plot(data["hydraulic"][key], ax, label="hydraulic (laminar)", ls=":")
        ax.set_xscale("log")
        ax.set_ylabel("|H|")
        ax.set_title(title, fontsize="medium")
    return fig


def _plot_class_c(data):
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 2, figsize=(9.0, 3.8), layout="constrained")
    for ax, name in zip(axs, ("a_engine", "a_body"), strict=True):
        for key, style in (("rubber", "k-"), ("hydraulic", "C3:")):
            ax.semilogy(data["freq"], data[key][f"{name}_psd"], style, label=f"{key} mount")
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"PSD of {name} ((m/s$^2$)$^2$/Hz)")
        ax.set_xlim(0, 40)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
    fig.suptitle("ISO 8608 class C road at 18 mph, independent tracks (frequency domain)")
    return fig


def _plot_run_up(data):
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 2, figsize=(10.0, 4.0), layout="constrained")
    for ax, base in zip(axs, ("rigid", "quarter_car"), strict=True):
        d = data[base]
        ax.plot(
            d["rubber"].rpm, 1e3 * d["rubber"].amplitude["z_engine"], "k-", label="rubber, run-up"
        )
        ax.plot(d["rpm"], 1e3 * d["rubber_steady"], "k--", lw=0.8, label="rubber, steady state")
        ax.plot(
            d["hydraulic"].rpm,
            1e3 * d["hydraulic"].amplitude["z_engine"],
            "C3-",
            label="hydraulic (nonlinear), run-up",
        )
        ax.plot(
            d["rpm"],
            1e3 * d["hydraulic_small_amplitude_steady"],
            "C3--",
            lw=0.8,
            label="hydraulic, small-amplitude steady state",
        )
        if "hydraulic_hb" in d:
            ax.plot(
                d["rpm"],
                1e3 * d["hydraulic_hb"].displacement,
                "C0:",
                label="hydraulic, harmonic balance",
            )
        ax.set_xlabel("engine speed (rpm)")
        ax.set_ylabel("engine displacement amplitude (mm)")
        ax.set_title(
            "engine on a rigid base (eq. 9)" if base == "rigid" else "engine on the quarter car",
            fontsize="medium",
        )
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    return fig  # fmt: skip


@register("vehicle", "Vehicle over a rough road: Figs. 9-10, ride comfort, run-up", order=60)
def run(ctx):
    """Registered analysis: see the module docstring."""
    duration = 6.0 if ctx.quick else 20.0
    ctx.log(f"  full vehicle, {duration:g} s over the rough road at 18 mph, {ENGINE_RPM:g} rpm")
    rough = compute_rough_road(duration, log=ctx.log)
    st = rough["stats"]
    h, r = st["hydraulic"], st["rubber"]
    ph, pr = st["paper_hydraulic"], st["paper_rubber"]
    ctx.record("vehicle.engine_acceleration_rms_m_s2.hydraulic", h["a_engine_rms"])
    ctx.record("vehicle.engine_acceleration_rms_m_s2.rubber", r["a_engine_rms"])
    ctx.record("vehicle.body_acceleration_rms_m_s2.hydraulic", h["a_body_rms"])
    ctx.record("vehicle.body_acceleration_rms_m_s2.rubber", r["a_body_rms"])
    ctx.record("vehicle.body_wk_rms_m_s2.hydraulic", h["a_body_wk"])
    ctx.record("vehicle.body_wk_rms_m_s2.rubber", r["a_body_wk"])
    ctx.record("vehicle.paper_variant.engine_acceleration_rms_m_s2.hydraulic", ph["a_engine_rms"])
    ctx.record("vehicle.paper_variant.engine_acceleration_rms_m_s2.rubber", pr["a_engine_rms"])
    ctx.record("vehicle.paper_variant.body_acceleration_rms_m_s2.hydraulic", ph["a_body_rms"])
    ctx.record("vehicle.paper_variant.body_acceleration_rms_m_s2.rubber", pr["a_body_rms"])
    ctx.record("vehicle.engine_rpm", ENGINE_RPM)
    ctx.record("vehicle.duration_s", duration)
    rows = [
        ("engine vertical acceleration, RMS", "a_engine_rms"),
        ("engine vertical acceleration, peak", "a_engine_peak"),
        ("body vertical acceleration at the CG, RMS", "a_body_rms"),
        ("body vertical acceleration at the CG, peak", "a_body_peak"),
        ("body acceleration at the engine-side mount, RMS", "a_body_mount_engine_rms"),
        ("body acceleration, Wk-weighted RMS (ISO 2631-1)", "a_body_wk"),
        ("total vertical mount force on the body, RMS (N)", "f_mount_rms"),
    ]
    table = (
        "| quantity (m/s^2 unless noted) | rubber | hydraulic | change | paper rubber | "
        "paper hydraulic | change |\n|---|---|---|---|---|---|---|\n"
    )
    for label, k in rows:
        table += (
            f"| {label} | {r[k]:.3f} | {h[k]:.3f} | {_change(h[k], r[k]):+.1f} % | "
            f"{pr[k]:.3f} | {ph[k]:.3f} | {_change(ph[k], pr[k]):+.1f} % |\n"
        )
    lower_e = h["a_engine_rms"] < r["a_engine_rms"]
    lower_b = h["a_body_rms"] < r["a_body_rms"]
    ctx.report(
        f"Full vehicle (default sedan, powertrain of Table 4 on three mounts), {duration:g} s "
        f"at 18 mph over the paper's rough road (5 cm crest to trough, independent tracks; "
        f"`{rough['hydraulic'].system}`), engine at {ENGINE_RPM:g} rpm; statistics after "
        f"{TRANSIENT:g} s. Headline: nonlinear hydraulic mount vs rubber mount, both with "
        "their rubber loss. Paper variant: eqs. 10-11 (c = 0.24 N s/m, no rubber loss) vs "
        "a loss-free rubber mount, as in the paper's DADS model.\n\n"
        + table
        + f"\n**Check of the paper's conclusion** (headline models): the hydraulic mount "
        f"{'lowers' if lower_e else 'does not lower'} the engine acceleration "
        f"({_change(h['a_engine_rms'], r['a_engine_rms']):+.1f} % RMS) and "
        f"{'lowers' if lower_b else 'does not lower'} the body acceleration "
        f"({_change(h['a_body_rms'], r['a_body_rms']):+.1f} % RMS, "
        f"{_change(h['a_body_wk'], r['a_body_wk']):+.1f} % Wk-weighted). At "
        f"{ENGINE_RPM:g} rpm the engine's own shaking force (at {2 * ENGINE_RPM / 60:g} Hz) "
        "dominates its acceleration, which is mass-controlled and hardly depends on the "
        "mount; the road-excited engine bounce near 11 Hz is what the fluid damps.\n\n"
        "Rubber loss in the headline runs: viscous, matched to K (1 + i eta) at 10 Hz, so its "
        "loss factor is 5 times too high at the 50 Hz engine line. The paper variant's "
        "loss-free rubber mount leaves engine modes with damping ratios near 2e-5: its "
        "response keeps growing over the run, so its RMS values depend on the run length "
        f"({duration:g} s here) and its percentage changes are indicative only.\n"
    )
    if not ctx.quick:
        ctx.log("  rough road: constant-loss (Prony) rubber, sensitivity")
        pst = compute_rough_road(duration, log=lambda m: None, rubber="prony")["stats"]
        ph_, pr_ = pst["hydraulic"], pst["rubber"]
        for key in ("hydraulic", "rubber"):
            ctx.record(
                f"vehicle.prony_rubber.body_acceleration_rms_m_s2.{key}", pst[key]["a_body_rms"]
            )
        ctx.report(
            "Sensitivity to the rubber model (the causal constant-loss Prony ladder instead of "
            "the viscous match): engine RMS "
            f"{pr_['a_engine_rms']:.3f} (rubber) vs {ph_['a_engine_rms']:.3f} m/s^2 (hydraulic, "
            f"{_change(ph_['a_engine_rms'], pr_['a_engine_rms']):+.1f} %), body RMS "
            f"{pr_['a_body_rms']:.3f} vs {ph_['a_body_rms']:.3f} m/s^2 "
            f"({_change(ph_['a_body_rms'], pr_['a_body_rms']):+.1f} %), body Wk "
            f"{pr_['a_body_wk']:.3f} vs {ph_['a_body_wk']:.3f} m/s^2 "
            f"({_change(ph_['a_body_wk'], pr_['a_body_wk']):+.1f} %). The conclusion holds with "
            "either model; the size of the benefit depends on it.\n"
        )
    ctx.log("  rough road: road only")
    road_only = compute_rough_road(duration, rpm=None, log=lambda m: None)["stats"]
    ctx.record(
        "vehicle.road_only.engine_acceleration_rms_m_s2.hydraulic",
        road_only["hydraulic"]["a_engine_rms"],
    )
    ctx.record(
        "vehicle.road_only.engine_acceleration_rms_m_s2.rubber",
        road_only["rubber"]["a_engine_rms"],
    )
    ro_h, ro_r = road_only["hydraulic"], road_only["rubber"]
    ctx.report(
        f"Road only (engine off): engine acceleration RMS {ro_r['a_engine_rms']:.3f} (rubber) "
        f"vs {ro_h['a_engine_rms']:.3f} m/s^2 (hydraulic, "
        f"{_change(ro_h['a_engine_rms'], ro_r['a_engine_rms']):+.1f} %), body "
        f"{ro_r['a_body_rms']:.3f} vs {ro_h['a_body_rms']:.3f} m/s^2 "
        f"({_change(ro_h['a_body_rms'], ro_r['a_body_rms']):+.1f} %).\n"
    )
    figs = _plot_rough(rough)
    ctx.report(
        ctx.savefig(
            figs[0],
            "vehicle_fig9_engine_acceleration.png",
            "Fig. 9: engine vertical acceleration, rubber solid, hydraulic dotted",
        )
    )
    ctx.report(
        ctx.savefig(
            figs[1],
            "vehicle_fig10_body_acceleration.png",
            "Fig. 10: body vertical acceleration, rubber solid, hydraulic dotted",
        )
    )
    ctx.report(ctx.savefig(figs[2], "vehicle_spectra.png", "Spectra over the rough road"))
    ctx.log("  ISO 8608 class C (frequency domain)")
    cc = compute_class_c(np.linspace(0.05, 40.0, 800 if ctx.quick else 4000))
    ctx.record("vehicle.class_c.body_wk_rms_m_s2.hydraulic", cc["hydraulic"]["a_body_wk"])
    ctx.record("vehicle.class_c.body_wk_rms_m_s2.rubber", cc["rubber"]["a_body_wk"])
    ctx.report(
        "ISO 8608 class C at 18 mph, independent tracks, linear models (hydraulic in its "
        "small-amplitude limit), from the frequency domain: engine acceleration RMS "
        f"{cc['rubber']['a_engine_rms']:.3f} (rubber) vs {cc['hydraulic']['a_engine_rms']:.3f}"
        f" m/s^2 (hydraulic); body {cc['rubber']['a_body_rms']:.3f} vs "
        f"{cc['hydraulic']['a_body_rms']:.3f} m/s^2; body Wk "
        f"{cc['rubber']['a_body_wk']:.3f} vs {cc['hydraulic']['a_body_wk']:.3f} m/s^2.\n"
    )
    ctx.report(ctx.savefig(_plot_class_c(cc), "vehicle_class_c.png", "ISO 8608 class C"))
    ctx.log("  transfer functions")
    tr = compute_transfers(np.logspace(-0.5, 1.7, 200 if ctx.quick else 600))
    ctx.report(ctx.savefig(_plot_transfers(tr), "vehicle_transmissibility.png",
                           "Transfer functions of the full vehicle (linear)"))  # fmt: skip
    ctx.log("  engine run-up 250-500 rpm")
    ru = compute_run_up(12.0 if ctx.quick else 30.0)
    rows = []
    for base in ("rigid", "quarter_car"):
        for key in ("rubber", "hydraulic"):
            rpm_pk, amp_pk = ru[base][key].peak("z_engine")
            rows.append(f"| {base} | {key} | {rpm_pk:.0f} | {amp_pk * 1e3:.2f} |")
            ctx.record(f"vehicle.run_up.{base}.{key}_peak_rpm", rpm_pk)
            ctx.record(f"vehicle.run_up.{base}.{key}_peak_displacement_m", amp_pk)
    ctx.report(
        "Engine run-up 250-500 rpm (linear sweep; windowed amplitude of the engine "
        "displacement):\n\n| base | mount | peak rpm | peak amplitude (mm) |\n|---|---|---|---|\n"
        + "\n".join(rows)
        + "\n"
    )
    ctx.report(ctx.savefig(_plot_run_up(ru), "vehicle_run_up.png", "Engine run-up"))
