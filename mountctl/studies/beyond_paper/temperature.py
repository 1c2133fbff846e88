"""Beyond the paper: the mount at -30, 20 and 100 deg C (fill viscosity and rubber by WLF).

The paper's numbers hold at one temperature, taken here as 20 deg C. A mount under the bonnet
runs from a cold start to about 100 deg C: the water-glycol fill's viscosity changes tenfold
(:func:`mountctl.mount.params.fluid_at_temperature`) and the rubbers stiffen and lose more
when cold (:func:`mountctl.mount.rubber.rubber_at_temperature`, a WLF-shifted master curve).
Both data sets are assumed (the paper gives none; see their constants). This study recomputes
the small-amplitude and the 1 mm dynamic stiffness at the three temperatures.

>>> res = compute(quick=True)
>>> bool(res.stiffness_10hz[0] > res.stiffness_10hz[1] > res.stiffness_10hz[2])  # cold: stiffer
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...mount.params import mount_at_temperature
from ...mount.plots import dynamic_stiffness_plot
from ...mount.stiffness import dynamic_stiffness
from ...presets import yim2002_mount
from ...warnings import limits_expected
from ..figures import subplots
from ..limits import limits_sentence
from ..markdown import figure, table
from ..nonlinear_mount.parts import LinearLossPeaks

__all__ = [
    "AMPLITUDE",
    "FIGURES",
    "TEMPERATURES",
    "TemperatureStudyResult",
    "compute",
    "plot",
    "report",
    "summary",
]

TEMPERATURES = (-30.0, 20.0, 100.0)
"""deg C: a cold start, the paper's (assumed) temperature, a hot engine bay."""
AMPLITUDE = 1e-3
"""m, the amplitude of the harmonic-balance curves."""

FIGURES = {
    "beyond_temperature_stiffness.png": "Dynamic stiffness at -30, 20 and 100 deg C: small "
    "amplitude (solid) and 1 mm (dashed), fill viscosity and rubber by assumed temperature laws",
}
"""File name and caption of each figure of :func:`plot`."""

_PREFIX = "beyond_paper.temperature."


@dataclass(frozen=True, eq=False)
class TemperatureStudyResult(LinearLossPeaks):
    """Table 3's mount at :data:`TEMPERATURES`.

    Attributes
    ----------
    mounts : tuple of HydraulicMount
        The mount at each temperature (:func:`~mountctl.mount.params.mount_at_temperature`).
    linear : tuple of DynamicStiffnessResult
        Small-amplitude K* on 1-50 Hz per temperature.
    nonlinear : tuple of DynamicStiffnessResult
        K* at :data:`AMPLITUDE` by harmonic balance per temperature.
    """

    mounts: tuple
    linear: tuple
    nonlinear: tuple

    @property
    def stiffness_10hz(self) -> np.ndarray:
        """Small-amplitude |K*| at 10 Hz per temperature, N/m."""
        return np.array([np.interp(10.0, r.freq, r.magnitude[0]) for r in self.linear])


@limits_expected()
def compute(quick: bool = True) -> TemperatureStudyResult:
    """Compute the study.

    Parameters
    ----------
    quick : bool
        Coarse grids and the one-term balance; otherwise finer grids and 7 harmonics.

    Returns
    -------
    TemperatureStudyResult
    """
    mounts = tuple(mount_at_temperature(yim2002_mount(), t) for t in TEMPERATURES)
    fine = np.linspace(1.0, 50.0, 491 if quick else 4901)
    freq = np.linspace(1.0, 50.0, 50 if quick else 246)
    h = 1 if quick else 7
    return TemperatureStudyResult(
        mounts=mounts,
        linear=tuple(dynamic_stiffness(m, fine) for m in mounts),
        nonlinear=tuple(dynamic_stiffness(m, freq, AMPLITUDE, h) for m in mounts),
    )


def plot(result: TemperatureStudyResult) -> dict:
    """The study's figure.

    Parameters
    ----------
    result : TemperatureStudyResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    fig, axs = subplots(2, 1, sharex=True, figsize=(6.8, 6.8))
    for i, t in enumerate(TEMPERATURES):
        dynamic_stiffness_plot(result.linear[i], axs, label=f"{t:g} deg C", legend=False,
                               color=f"C{i}")  # fmt: skip
        dynamic_stiffness_plot(result.nonlinear[i], axs, label="_1 mm", legend=False,
                               color=f"C{i}", ls="--", validity=True,
                               cavitation=True)  # fmt: skip
    axs[0].set_title("Small amplitude (solid) and 1 mm (dashed)", fontsize="medium")
    handles, labels = axs[0].get_legend_handles_labels()
    # the dashed lines are "_..." (not in the legend): the temperatures and one entry per mark
    keep = {lab.split(",")[0]: h for h, lab in zip(handles, labels, strict=True)}
    keep = [(h, lab) for lab, h in keep.items()]
    fig.legend(*zip(*keep, strict=True), loc="outside lower center", ncols=3, fontsize="small")
    return dict(zip(FIGURES, [fig], strict=True))


def summary(result: TemperatureStudyResult) -> dict:
    """Headline numbers, dotted keys ``beyond_paper.temperature.<name>`` (units in the names).

    Parameters
    ----------
    result : TemperatureStudyResult
        From :func:`compute`.

    Returns
    -------
    dict
    """
    out = {}
    for i, t in enumerate(TEMPERATURES):
        key = f"{t:g}C"
        m = result.mounts[i]
        out[f"{key}.viscosity_m2_s"] = float(m.viscosity)
        out[f"{key}.k_rubber_n_m"] = float(m.k_rubber)
        out[f"{key}.eta_rubber"] = float(m.eta_rubber)
        out[f"{key}.stiffness_10hz_n_m"] = float(result.stiffness_10hz[i])
        out[f"{key}.peak_loss_angle_deg"] = float(result.peak_loss_angle[i])
        out[f"{key}.peak_loss_frequency_hz"] = float(result.peak_loss_frequency[i])
        out[f"{key}.peak_loss_angle_1mm_deg"] = float(result.nonlinear[i].loss_angle[0].max())
    return {_PREFIX + k: v for k, v in out.items()}


def report(result: TemperatureStudyResult) -> list[str]:
    """The study's Markdown report.

    Parameters
    ----------
    result : TemperatureStudyResult
        From :func:`compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    rows = (
        f"{t:g} deg C | {m.viscosity * 1e6:.2f} | {m.k_rubber / 1e3:.0f} | "
        f"{m.eta_rubber:.3f} | {result.stiffness_10hz[i] / 1e3:.0f} | "
        f"{result.peak_loss_angle[i]:.1f} deg at {result.peak_loss_frequency[i]:.1f} Hz | "
        f"{result.nonlinear[i].loss_angle[0].max():.1f} deg"
        for i, (t, m) in enumerate(zip(TEMPERATURES, result.mounts, strict=True))
    )
    header = (
        "temperature | fill viscosity (mm^2/s) | K_m (N/mm) | eta_m | K* at 10 Hz (N/mm) | "
        "loss peak | loss peak, 1 mm"
    )
    text = (
        "## Temperature\n\n"
        "The paper's parameters are taken as those at 20 deg C. The fill's viscosity follows an "
        "assumed water-glycol curve (Vogel-Fulcher-Tammann through 32, 3.7 and 0.75 mPa s at "
        "-30, 20 and 100 deg C), the rubbers a fractional Zener master curve shifted by WLF's "
        "universal constants (T_g = -70 deg C assumed), evaluated at 10 Hz. Both are assumptions "
        "for illustration, to be replaced by the compound's and the fill's data.\n\n"
        + table(header, rows)
        + "\n"
        + figure(FIGURES, "beyond_temperature_stiffness.png")
    )
    limits = " ".join(
        limits_sentence(r, f"At {t:g} deg C the 1 mm stiffness")
        for t, r in zip(TEMPERATURES, result.nonlinear, strict=True)
    )
    return [text, limits + " The figure marks them on the dashed curves.\n"]
