"""Powertrain study: Table 4's engine on three mounts: modes, energy, TRA, engine response.

>>> res = compute(n_rpm=8, amplitude=None)
>>> round(float(res.rubber.modes.frequencies[3]), 2)  # heave: 75 kg on 393 N/mm
11.52
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..powertrain import (
    ModesResult,
    OrderResponseResult,
    Powertrain,
    energy_plot,
    engine_excitation,
    modes,
    order_response,
    order_response_plot,
    static_deflection,
    yim2002_powertrain,
)
from ..warnings import limits_expected
from .context import quiet
from .figures import legend_below, speed_ticks, subplots
from .limits import limits_sentence, limits_summary
from .markdown import figures

__all__ = [
    "FIGURES",
    "PowertrainCase",
    "PowertrainStudyResult",
    "compute",
    "plot",
    "report",
    "settings",
    "summary",
]

FIGURES = {
    "powertrain_energy.png": "Modal kinetic-energy distribution",
    "powertrain_mount_force.png": "Second-order axial mount forces",
    "powertrain_cg_response.png": "CG heave and roll, order 2",
}
"""File name and caption of each figure of :func:`plot`."""

GRAVITY = 9.81
"""Acceleration of gravity for the static mount loads, m/s^2."""


@dataclass(frozen=True, eq=False)
class PowertrainCase:
    """One powertrain on its mounts: its modes and its second/fourth-order response.

    Attributes
    ----------
    powertrain : Powertrain
        The Table 4 powertrain on rubber or on hydraulic mounts.
    modes : ModesResult
        Undamped modes (each consistent with the mounts' linear dynamic stiffness).
    response : OrderResponseResult
        Linear response to the orders 2 and 4 of the inertia excitation.
    """

    powertrain: Powertrain
    modes: ModesResult
    response: OrderResponseResult


@dataclass(frozen=True, eq=False)
class PowertrainStudyResult:
    """The Table 4 powertrain on rubber and on hydraulic mounts.

    Attributes
    ----------
    rpm : ndarray
        Crank speeds of the forced responses, rev/min.
    rubber, hydraulic : PowertrainCase
        The two mount kinds.
    static_load_kg : ndarray
        Static load of each mount, kg (vertical support force over g).
    amplitude : float or None
        Modal amplitude of the amplitude-dependent hydraulic results, m.
    modes_amplitude : ModesResult or None
        Hydraulic modes at ``amplitude`` (harmonic-balance mount stiffness).
    response_hb : OrderResponseResult or None
        Amplitude-dependent (harmonic-balance) order-2 response of the hydraulic powertrain.
    """

    rpm: np.ndarray
    rubber: PowertrainCase
    hydraulic: PowertrainCase
    static_load_kg: np.ndarray
    amplitude: float | None = None
    modes_amplitude: ModesResult | None = None
    response_hb: OrderResponseResult | None = None

    @property
    def reciprocating_mass(self) -> float:
        """Equivalent reciprocating mass of the crank train, kg (Table 3: 1.67)."""
        return self.hydraulic.powertrain.crank_train.reciprocating_mass

    def responses(self) -> dict:
        """The order-2 responses by case: ``rubber``, ``hydraulic`` and ``hydraulic_hb``."""
        out = {"rubber": self.rubber.response, "hydraulic": self.hydraulic.response}
        if self.response_hb is not None:
            out["hydraulic_hb"] = self.response_hb
        return out

    def peak_axial_force(self) -> tuple[dict, dict]:
        """Largest second-order axial mount force by case, N, and its speed, rev/min."""
        peaks, at = {}, {}
        for key, res in self.responses().items():
            axial = np.abs(res.mount_force[0, :, :, 2]).max(axis=1)
            peaks[key], at[key] = float(axial.max()), float(res.rpm[int(axial.argmax())])
        return peaks, at


def settings(quick: bool) -> dict:
    """Keyword arguments of :func:`compute` for ``mountctl reproduce``.

    Parameters
    ----------
    quick : bool
        Coarse speed grid.

    Returns
    -------
    dict
    """
    return {"n_rpm": 60 if quick else 300}


def _case(pt: Powertrain, rpm) -> PowertrainCase:
    exc = engine_excitation(pt, orders=(2, 4))
    return PowertrainCase(pt, modes(pt), order_response(pt, rpm, exc))


@limits_expected()  # the amplitude-dependent modes pass through cavitating mount states
def compute(
    n_rpm: int = 300, *, amplitude: float | None = 1e-3, log=quiet
) -> PowertrainStudyResult:
    """Modes and second/fourth-order response of the Table 4 powertrain, rubber and hydraulic.

    Parameters
    ----------
    n_rpm : int
        Engine speeds between 150 and 3000 rpm, plus ``2 n_rpm`` between 150 and 650 rpm:
        the six modes (5.6-15 Hz) are excited by order 2 at 170-455 rpm, and the three lowest
        (5.6-7.1 Hz, 170-215 rpm) have half-power widths of only about 15 rpm.
    amplitude : float, optional
        Modal amplitude (m) of the amplitude-dependent hydraulic modes; with it also the
        amplitude-dependent (harmonic-balance) forced response. ``None``: linear results only.
    log : callable
        Progress lines, ``log(str)``.

    Returns
    -------
    PowertrainStudyResult
    """
    log("powertrain: modes and forced response ...")
    rubber, hydraulic = yim2002_powertrain("rubber"), yim2002_powertrain("hydraulic")
    rpm = np.union1d(np.linspace(150.0, 3000.0, n_rpm), np.linspace(150.0, 650.0, 2 * n_rpm))
    modes_a = response_hb = None
    if amplitude is not None:
        modes_a = modes(hydraulic, amplitude=amplitude)
        response_hb = order_response(
            hydraulic, rpm, engine_excitation(hydraulic, orders=(2,)), amplitude_dependent=True
        )
    return PowertrainStudyResult(
        rpm=rpm,
        rubber=_case(rubber, rpm),
        hydraulic=_case(hydraulic, rpm),
        static_load_kg=static_deflection(hydraulic, GRAVITY)[1][:, 2] / GRAVITY,
        amplitude=amplitude,
        modes_amplitude=modes_a,
        response_hb=response_hb,
    )


def plot(result: PowertrainStudyResult) -> dict:
    """Energy distributions, mount forces and CG response.

    The speed axes are logarithmic, ticked at round speeds: the six modes (5.6-15 Hz) sit at
    170-455 rpm, which a linear axis to 3000 rpm squeezes into its first sixth. "HB" is the
    harmonic balance of the hydraulic mounts' nonlinear track losses; the mount forces are
    along each mount's axis w (its axial direction, vertical here).

    Parameters
    ----------
    result : PowertrainStudyResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    rub, hyd, hb = result.rubber.response, result.hydraulic.response, result.response_hb
    hb_note = "" if hb is None else "; HB: harmonic balance of the nonlinear track losses"
    band = "\nshaded: 170-455 rpm, where order 2 excites the six modes"
    fig1, axs = subplots(2, 1, figsize=(6.4, 7.0))
    energy_plot(result.rubber.modes, axs[0], title="rubber mounts")
    energy_plot(result.hydraulic.modes, axs[1], title="hydraulic mounts (linear)")
    fig2, axs = subplots(1, 2, figsize=(10, 4.0), sharey=True)
    fig2.suptitle(
        "Second-order mount forces along each mount's axial axis w (inertia excitation)"
        + hb_note
        + band,
        fontsize="medium",
    )
    order_response_plot(rub, axs[0], label="rubber", order=2, title="rubber mounts")
    hydraulic = (
        [(hyd, "hydraulic", "-")] if hb is None else [(hb, "HB", "-"), (hyd, "linear", "--")]
    )
    # the amplitude-dependent response carries the marks of the model's limits and the rings
    # of unstable orbits; the linear one (report.md names its limits) stays a plain line
    marks = {"validity": True, "cavitation": True}
    for res, label, ls in hydraulic:
        order_response_plot(res, axs[1], label=label, order=2, ls=ls, title="hydraulic mounts",
                            **(marks if res is hb else {}))  # fmt: skip
    fig3, axs = subplots(1, 2, figsize=(10, 4.6))
    fig3.suptitle("CG response, engine order 2" + hb_note + band, fontsize="medium")
    curves = [("rubber", rub, "-"), ("hydraulic, linear", hyd, "--")]
    if hb is not None:
        curves.append(("hydraulic, HB (nonlinear track)", hb, ":"))
    for key, res, ls in curves:
        for ax, (coordinate, title) in zip(
            axs, (("z", "heave z"), ("ry", "rotation ry")), strict=True
        ):
            kw = {"quantity": "displacement", "coordinate": coordinate, "title": title}
            order_response_plot(res, ax, label=key, ls=ls, **kw, **(marks if res is hb else {}))
    for ax in (*fig2.axes, *fig3.axes):
        _log_rpm(ax)
    fig2.axes[0].legend(fontsize="x-small", loc="lower right", ncols=2)
    fig2.axes[1].set_ylabel("")  # the axis is shared with the rubber panel's
    for ax in (fig2.axes[1], *fig3.axes):  # one legend below the figure instead of the Axes'
        ax.get_legend().remove()
    legend_below(fig2, fig2.axes[1], ncols=3)
    for ax in fig3.axes:  # the legend below names the curves; the coordinate is in the title
        for line in ax.get_lines():
            line.set_label(line.get_label().removesuffix(f", {ax.get_title().split()[-1]}"))
    legend_below(fig3, fig3.axes[0], ncols=3)
    return dict(zip(FIGURES, (fig1, fig2, fig3), strict=True))


def _log_rpm(ax) -> None:
    """A logarithmic speed axis ticked at round speeds, the modes' band marked."""
    ax.set_xscale("log")
    speed_ticks(ax, [150, 200, 300, 500, 1000, 2000, 3000])
    ax.axvspan(170.0, 455.0, color="0.93", lw=0, zorder=0)
    ax.set_xlabel("engine speed (rpm, log scale)")


def summary(result: PowertrainStudyResult) -> dict:
    """Headline numbers for ``summary.json``.

    Parameters
    ----------
    result : PowertrainStudyResult
        From :func:`compute`.

    Returns
    -------
    dict
        Dotted keys (units in the names).
    """
    mr, mh = result.rubber.modes, result.hydraulic.modes
    out = {
        "powertrain.frequencies_hz": mh.frequencies,
        "powertrain.energy_fraction_max": mh.energy_fraction_max,
        "powertrain.rubber_frequencies_hz": mr.frequencies,
        "powertrain.rubber_energy_fraction_max": mr.energy_fraction_max,
        "powertrain.torque_roll_axis": mh.torque_roll_axis,
        "powertrain.reciprocating_mass_kg": result.reciprocating_mass,
        "powertrain.static_load_per_mount_kg": result.static_load_kg,
        "powertrain.peak_axial_mount_force_order2_n": result.peak_axial_force()[0],
    }
    if result.modes_amplitude is not None:
        out["powertrain.hydraulic_frequencies_hz_at_amplitude"] = (
            result.modes_amplitude.frequencies
        )
    for key, res in result.responses().items():
        if key != "rubber":
            out |= limits_summary(res, f"powertrain.{key}")
    return out


_RESPONSE_NAMES = {
    "hydraulic": "The linear order-2 response on hydraulic mounts",
    "hydraulic_hb": "The harmonic-balance order-2 response on hydraulic mounts",
}


def _axis_table(modes) -> str:
    tra = modes.torque_roll_axis
    pt = modes.powertrain
    angle = math.degrees(math.acos(min(1.0, float(tra @ np.asarray(pt.crank_axis)))))
    ec = modes.elastic_centre
    return (
        f"| torque roll axis J^-1 e_crank | ({tra[0]:+.3f}, {tra[1]:+.3f}, {tra[2]:+.3f}), "
        f"{angle:.1f} deg from the crank axis |\n"
        f"| elastic centre (m from CG) | ({ec[0]:+.3f}, {ec[1]:+.3f}, {ec[2]:+.3f}) |\n"
        f"| TRA decoupling (best MAC with roll about the TRA) | {modes.tra_decoupling:.3f}, "
        f"mode {modes.roll_mode + 1} |\n"
        f"| decoupling index (mean largest energy fraction) | {modes.decoupling_index:.3f} |\n"
    )


def report(result: PowertrainStudyResult) -> list[str]:
    """The report: the mode tables, the torque roll axis, the mount forces, the figures.

    Parameters
    ----------
    result : PowertrainStudyResult
        From :func:`compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    mr, mh = result.rubber.modes, result.hydraulic.modes
    out = [
        "Table 4's 225 kg powertrain (inertia read as documented in "
        "`mountctl.powertrain.presets`) on three identical Table 2 mounts in an **assumed** "
        "transverse FWD layout (the paper gives no mount positions: timing-side and "
        "gearbox-side mounts 0.20 m above the CG, a rear mount 0.10 m below; equal static "
        "loads of "
        f"{result.static_load_kg[0]:.1f} kg each, Table 3's M_en). Equivalent reciprocating "
        f"mass from Table 4: {result.reciprocating_mass:.3f} kg (Table 3: 1.67 kg).\n\n"
        "**Rubber mounts** (frequency-independent):\n\n" + mr.table() + "\n"
        "**Hydraulic mounts**, each mode iterated to consistency with the mounts' linear "
        "dynamic stiffness at its own frequency (energy in %):\n\n" + mh.table() + "\n"
    ]
    alt = [
        f"mode {k + 1}: " + ", ".join(f"{f:.2f}" for f in a) + " Hz"
        for k, a in enumerate(mh.alternatives)
        if a
    ]
    if alt:
        out.append(
            "Near the track's fluid resonance (11.1 Hz) the consistency equation has further "
            "roots (the mode pairs with the fluid column): " + "; ".join(alt) + ".\n"
        )
    out.append("| quantity | value |\n|---|---|\n" + _axis_table(mh))
    if result.modes_amplitude is not None:
        out.append(
            f"**Hydraulic mounts at {1e3 * result.amplitude:g} mm modal amplitude** (each "
            "mode consistent with the harmonic-balance stiffness of every mount at its own "
            "deflection in the mode):\n\n" + result.modes_amplitude.table() + "\n"
        )
    peaks, at = result.peak_axial_force()
    out.append(
        "Largest second-order axial mount force, 150-3000 rpm (inertia excitation only): "
        + ", ".join(
            f"{k.replace('_hb', ' (harmonic balance)')} {peaks[k]:.0f} N at {at[k]:.0f} rpm"
            for k in peaks
        )
        + ".\n"
    )
    out.append(
        " ".join(
            limits_sentence(res, _RESPONSE_NAMES[key])
            for key, res in result.responses().items()
            if key != "rubber"
        )
        + " The rubber mounts have no fluid and no such limit. The figures mark each limit on "
        "the harmonic-balance curves (a mount's force with its own mount's, the CG with every "
        "mount's) and would ring unstable orbits.\n"
    )
    return out + figures(FIGURES)
