"""``mountctl fit``: the mount parameters that reproduce a measured dynamic-stiffness table."""

from __future__ import annotations

import sys
import time
import warnings

import numpy as np

from .._fields import specs
from ..identify import fit_mount, fit_plot
from ..identify.fit import interval_digits
from ..identify.fit_statistics import MisfitWarning
from ..io import read_stiffness_csv, save_toml
from ..mount.params import HydraulicMount
from ..warnings import VALIDITY_WARNINGS, ModelValidityWarning, limits_expected
from ._options import (
    add_harmonics_option,
    count,
    harmonics_label,
    load_params,
    log_lines,
    output_folder,
    write_atomic,
    write_csv,
    write_figure,
    write_text,
)

__all__ = ["add_arguments", "run"]

NAME = "fit"
HELP = "fit a hydraulic mount (TOML) to a measured |K*| and loss-angle table (CSV)"
DESCRIPTION = (
    "Least squares on ln|K*| and the loss angle (rad) of the fields named by --free, the\n"
    "others fixed at --initial, through the multi-harmonic balance. DATA.csv has the columns\n"
    "freq_hz, amplitude_mm (or amplitude_m; 0 for the small-amplitude limit),\n"
    "stiffness_n_per_mm (or _n_per_m) and loss_angle_deg. Writes into --out: mount.toml (the\n"
    "fitted mount, SI units), residuals.csv, fit.png and report.md (values, 95 % intervals,\n"
    "unidentifiable parameters and those on a bound); each file through a temporary name.\n"
    "Exit status 1 when the fit did not converge or misses the data by more than their\n"
    "scatter explains (the files are written all the same).\n\n"
    "example:\n"
    "  mountctl fit analyses/data/yim2002_measured.csv \\\n"
    "      --initial analyses/data/yim2002_mount.toml --free k_rubber,k_bulge --out fitted"
)


def add_arguments(parser) -> None:
    """Add the command's arguments.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    parser.add_argument("data", metavar="DATA.csv", help="the measured table")
    parser.add_argument("--initial", required=True, metavar="MOUNT.toml", help="start mount")
    parser.add_argument(
        "--free", required=True, help="comma-separated fields fitted, e.g. k_rubber,k_bulge"
    )
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    add_harmonics_option(parser, 7, "table row")
    parser.add_argument(
        "--max-iter",
        type=count(),
        default=50,
        metavar="N",
        help="least-squares model evaluations, >= 1 (default 50)",
    )
    parser.add_argument("--quiet", action="store_true", help="no log lines")


def run(args) -> int:
    """Fit and write the mount, residuals, plot and report.

    Parameters
    ----------
    args : argparse.Namespace
        ``data``, ``initial``, ``free``, ``out``, ``harmonics``, ``max_iter``, ``quiet``.

    Returns
    -------
    int
        0; 1 when the fit did not converge or its misfit exceeds the data's scatter (the
        files written, one line on stderr), or on an error (raised to
        :func:`mountctl.cli.main`, one line on stderr).
    """
    log = log_lines(args.quiet)
    data = read_stiffness_csv(args.data)
    initial = load_params(args.initial, HydraulicMount, "a hydraulic mount")
    log(f"mountctl fit: read {len(data)} points at {data.amplitudes.size} amplitudes")
    t = time.perf_counter()
    with warnings.catch_warnings():  # reported below and in report.md
        warnings.simplefilter("ignore", ModelValidityWarning)
        warnings.simplefilter("ignore", MisfitWarning)
        res = fit_mount(data, initial, args.free, harmonics=args.harmonics, max_iter=args.max_iter)
    log(
        f"mountctl fit: fitted {', '.join(res.free)} in {time.perf_counter() - t:.1f} s "
        f"({res.nfev} evaluations, converged: {res.converged})"
    )
    out = output_folder(args.out)
    comment = f"fitted to {data.source} by mountctl fit (free: {', '.join(res.free)})"
    write_atomic(out / "mount.toml", lambda tmp: save_toml(res.mount, tmp, comment=comment))
    log(
        f"mountctl fit: rms misfit {res.rms_stiffness_percent:.3g} % of |K*|, "
        f"{res.rms_loss_angle_deg:.3g} deg of loss angle"
    )
    if res.misfit_exceeds_scatter:
        log(f"mountctl fit: warning: {_misfit_text(res)}")
    n = len(data)
    cav = res.cavitation
    if cav.any():
        log(
            f"mountctl fit: note: the fitted mount cavitates at {int(cav.sum())} of {n} points "
            "(beyond the incompressible model; crossed out in fit.png, 1 in residuals.csv's "
            "cavitation column)"
        )
    for _, what, passed in _limits(res):
        log(f"mountctl fit: note: {what} at {passed} of {n} points (report.md names them)")
    if not np.all(res.stable):
        log(
            f"mountctl fit: note: the fitted mount's periodic orbit is unstable at "
            f"{int(np.count_nonzero(~np.asarray(res.stable, bool)))} of {n} points (report.md "
            "names them; residuals.csv's stable column)"
        )
    residuals = {
        "freq_hz": data.freq,
        "amplitude_mm": data.amplitude * 1e3,
        "measured_stiffness_n_per_mm": data.magnitude * 1e-3,
        "fitted_stiffness_n_per_mm": res.predicted_magnitude * 1e-3,
        "measured_loss_angle_deg": data.loss_angle,
        "fitted_loss_angle_deg": res.predicted_loss_angle,
        "residual_ln_stiffness": res.residuals[:n],
        "residual_loss_angle_deg": np.degrees(res.residuals[n : 2 * n]),
        "cavitation": np.asarray(cav, bool),
        "stable": np.asarray(res.stable, bool),
        "max_multiplier": np.asarray(res.max_multiplier, float),
    }
    write_csv(out / "residuals.csv", residuals, float_format="%.6g")
    with limits_expected():  # the figure crosses the cavitating points out itself
        axes = fit_plot(res)
    write_figure(axes[0].figure, out / "fit.png")
    text = _report(res, args)
    write_text(out / "report.md", text)
    log(f"mountctl fit: wrote mount.toml, residuals.csv, fit.png, report.md to {out}")
    if not res.converged or res.misfit_exceeds_scatter:
        print(
            "mountctl fit: error: "
            + ("the fit did not converge" if not res.converged else "the model misses the data")
            + f" (see {out / 'report.md'})",
            file=sys.stderr,
        )
        return 1
    return 0


def _report(res, args) -> str:
    lines = [
        "# Fit of a hydraulic mount",
        "",
        f"Data: `{args.data}` ({len(res.data)} points), start: `{args.initial}`, "
        f"{harmonics_label(res)}.",
        f"Converged: {res.converged} ({res.message}); {res.nfev} model evaluations.",
        "",
        f"Misfit (RMS): {res.rms_stiffness_percent:.3g} % of |K*| and "
        f"{res.rms_loss_angle_deg:.3g} deg of loss angle; the data's scatter about a smooth "
        f"curve: {res.scatter_stiffness_percent:.3g} % and {res.scatter_loss_angle_deg:.3g} "
        f"deg (RSS of ln|K*| and loss angle in rad: {res.rss:.4g}).",
    ]
    if res.misfit_exceeds_scatter:
        lines += ["", f"**Warning:** {_misfit_text(res)}"]
    h2 = res.truncation_harmonics
    lines += [
        "",
        "| parameter | unit | initial | fitted | 95 % interval | statistical only | "
        f"shift at H = {h2 or '-'} |",
        "|---|---|---|---|---|---|---|",
    ]
    units = specs(type(res.mount))
    for name in res.free:
        value = getattr(res.mount, name)
        lines.append(
            f"| {name} | {units[name].unit} | {getattr(res.initial, name):.6g} | "
            f"{value:.6g} | "
            f"{_interval(res, name, res.intervals)} | "
            f"{_interval(res, name, res.statistical_intervals or res.intervals)} | "
            f"{_shift(res, name)} |"
        )
    lines.append("")
    if h2:
        lines.append(
            f"The 95 % intervals include the model's truncation: the fit repeated at H = {h2} "
            f"moves each parameter by the shift shown, which is added to the statistical "
            "half-width (on data without scatter the residual is the truncation itself)."
        )
    if res.truncation_exceeds:
        lines.append(
            f"The truncation shift exceeds the statistical interval for "
            f"{', '.join(res.truncation_exceeds)}: the interval given is the wider one; fit at "
            "a higher --harmonics to narrow it."
        )
    for text, value, (lo, hi) in res.combinations:
        d = interval_digits(value, lo, hi)
        lines.append(f"The data determine {text} = {value:.{d}g} (95 %: {lo:.{d}g} - {hi:.{d}g}).")
    if res.at_bound:
        lines.append(
            f"On a bound (the data ask for a value beyond it; no interval, the others' "
            f"intervals hold it fixed): {', '.join(res.at_bound)}."
        )
    cav = res.cavitation
    if cav.any():
        where = ", ".join(
            f"X = {1e3 * a:g} mm from {res.data.freq[cav & (res.data.amplitude == a)].min():g} Hz"
            for a in np.unique(res.data.amplitude[cav])
        )
        lines.append(
            f"Cavitation: the fitted mount cavitates at {int(cav.sum())} of {len(cav)} points "
            f"({where}), beyond the incompressible model (crossed out in fit.png, 1 in "
            "residuals.csv's cavitation column)."
        )
    for kind, what, passed in _limits(res):
        mask = res.validity[kind]
        where = ", ".join(
            f"X = {1e3 * a:g} mm at {_span(res.data.freq[mask & (res.data.amplitude == a)])} Hz"
            for a in np.unique(res.data.amplitude[mask])
        )
        lines.append(f"Model limit: {what} at {passed} of {len(mask)} points ({where}).")
    if res.unstable:
        lines.append(
            f"Unstable periodic orbits of the fitted mount (Floquet): {', '.join(res.unstable)}."
        )
    if res.unidentifiable:
        lines.append(f"Unidentifiable from these data: {', '.join(res.unidentifiable)}.")
    else:
        lines.append("Every fitted parameter is identifiable from these data.")
    return "\n".join(lines) + "\n"


def _span(freq) -> str:
    lo, hi = float(np.min(freq)), float(np.max(freq))
    return f"{lo:g}" if lo == hi else f"{lo:g}-{hi:g}"


def _limits(res):
    """(kind, what passes the limit, count) of each model limit other than cavitation that the
    fitted mount passes at the table's points."""
    return [
        (kind, VALIDITY_WARNINGS[kind][1], int(mask.sum()))
        for kind, mask in res.validity.items()
        if kind != "cavitation" and mask.any()
    ]


def _misfit_text(res) -> str:
    return (
        f"the fitted model misses the data by {res.rms_stiffness_percent:.3g} % of |K*| and "
        f"{res.rms_loss_angle_deg:.3g} deg of loss angle (RMS), more than twice the data's "
        f"scatter ({res.scatter_stiffness_percent:.3g} %, {res.scatter_loss_angle_deg:.3g} "
        "deg): the model (its laws or fixed fields) does not describe this mount, and the "
        "intervals assume it does"
    )


def _interval(res, name, intervals) -> str:
    if name in res.at_bound:
        return "none: on a bound"
    lo, hi = intervals[name]
    if name in res.unidentifiable:
        return "none: unidentifiable"
    d = max(6, interval_digits(getattr(res.mount, name), lo, hi))
    return f"{lo:.{d}g} - {hi:.{d}g}"


def _shift(res, name) -> str:
    d = (res.truncation_shift or {}).get(name)
    if d is None or not res.truncation_harmonics:
        return "-"
    return f"{100 * d:+.3g} %"
