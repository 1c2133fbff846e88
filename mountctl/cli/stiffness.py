"""``mountctl stiffness``: the dynamic stiffness of a mount from its TOML file, to CSV and PNG."""

from __future__ import annotations

import numpy as np

import mountctl

from ..mount.plots import dynamic_stiffness_plot
from ..mount.stiffness import _runs
from ..studies.figures import legend_below, subplots
from ..warnings import limits_expected
from ._options import (
    MOUNTS,
    UNITS,
    add_harmonics_option,
    add_output_options,
    grid,
    harmonics_label,
    load_params,
    positive,
    report_points,
    write_outputs,
)

__all__ = ["add_arguments", "run"]

NAME = "stiffness"
HELP = "dynamic stiffness |K*| and loss angle of a mount (TOML) against frequency"
DESCRIPTION = (
    "Dynamic stiffness K* = F_base / X of a mount driven x_top = X sin(2 pi f t) with the base\n"
    "fixed: |K*| and the loss angle for each amplitude X (zero-to-peak) and frequency. Without\n"
    "--amplitude the linear (small-amplitude) answer; with it the harmonic balance of the\n"
    "nonlinear inertia track. MOUNT.toml holds one [hydraulic_mount] or [rubber_mount] table in\n"
    "SI units (see analyses/data/). The CSV goes to standard output unless --csv or --plot."
)
EPILOG = """examples:
  mountctl stiffness analyses/data/yim2002_mount.toml --amplitude 0.1 1 2
  mountctl stiffness analyses/data/yim2002_mount.toml --amplitude 0.1 1 2 --unit mm \\
      --freq 1:50:200 --harmonics 7 --csv k.csv --plot k.png
  mountctl stiffness analyses/data/yim2002_rubber_mount.toml --csv rubber.csv

CSV columns (--unit mm): freq_hz, amplitude_mm, stiffness_n_per_mm, loss_angle_deg and, for a
hydraulic mount driven at an amplitude, pressure_kpa (the chamber pressure's first-harmonic
amplitude), min_pressure_kpa (absolute; below the vapour pressure, even below zero, where the
model flags cavitation) and cavitation (1 where the chamber falls below the vapour pressure;
with cavitation = "model" in the TOML, where the vapour floor acts, and then also
min_linear_pressure_kpa, the minimum without the floor), model_limits (the other limits of the
model each point passes, ";"-joined), stable (1 where the periodic orbit is stable),
max_multiplier (its largest Floquet multiplier) and, with --harmonics auto, harmonics (each
point's H) and truncation (the change of the first harmonic from H - 2 to H).
"""


def add_arguments(parser) -> None:
    """Add the command's arguments.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    parser.add_argument("mount", metavar="MOUNT.toml", help="the mount's parameters (SI units)")
    parser.add_argument(
        "--amplitude",
        nargs="+",
        type=positive(
            "a zero-to-peak amplitude, finite and > 0",
            zero="omit --amplitude for the linear (small-amplitude) answer",
        ),
        metavar="X",
        help="zero-to-peak amplitudes in --unit, > 0 (default, without --amplitude: the "
        "linear, small-amplitude answer)",
    )
    parser.add_argument(
        "--freq",
        type=grid("Hz", "frequencies"),
        default="1:50:200",
        metavar="START:STOP:COUNT",
        help="frequencies, Hz (>= 0), as numpy.linspace (default: 1:50:200)",
    )
    add_harmonics_option(parser, 1, "point", ": the paper's one-term method")
    add_output_options(parser)


def run(args) -> int:
    """Compute the dynamic stiffness and write the CSV and the figure.

    Parameters
    ----------
    args : argparse.Namespace
        ``mount``, ``amplitude``, ``unit``, ``freq``, ``harmonics``, ``csv``, ``plot``, ``quiet``.

    Returns
    -------
    int
        0; a bad file or argument raises (:func:`mountctl.cli.main` tells it in one line).
    """
    scale, length, stiff = UNITS[args.unit]
    mount = load_params(args.mount, MOUNTS, "a mount")
    amplitude = None if args.amplitude is None else np.asarray(args.amplitude) * scale
    with limits_expected():  # the command reports the points past the limits itself
        res = mountctl.dynamic_stiffness(mount, args.freq, amplitude, args.harmonics)
    if not args.quiet:  # runs of neighbouring frequencies, amplitudes in the unit given
        report_points(res, lambda mask: _runs(res, mask, length, scale))
    table = _table(res, scale, length, stiff)
    return write_outputs(args, table, lambda: stiffness_figure(res, args.unit))


def _table(res, scale, length, stiff) -> dict:
    """The columns of the tidy CSV of a DynamicStiffnessResult: the result's own (those of
    ``to_csv``), amplitude and stiffness in the command's unit."""
    cols = {}
    for name, values in res._columns().items():
        if name == "amplitude_mm":
            name, values = f"amplitude_{length}", values * 1e-3 / scale
        elif name == "stiffness_n_per_mm":
            name, values = f"stiffness_{stiff}", values * 1e3 * scale
        cols[name] = np.ravel(values)
    return cols


def stiffness_figure(res, unit: str = "mm"):
    """|K*| and the loss angle against frequency, one line per amplitude, cavitation marked.

    Parameters
    ----------
    res : DynamicStiffnessResult
    unit : {"mm", "m"}
        Display unit of amplitudes and stiffness.

    Returns
    -------
    matplotlib Figure
    """
    fig, axs = subplots(2, 1, sharex=True, figsize=(7.0, 6.0))
    dynamic_stiffness_plot(res, axs, legend=False, cavitation=True, validity=True, unit=unit)
    axs[0].set_xlabel("")
    axs[0].set_title(f"Dynamic stiffness, base fixed ({res.method}, {harmonics_label(res)})")
    curves = len(res.amplitude)  # the curves in a row (up to 4), the marks' kinds below them
    legend_below(fig, axs[0], ncols=max(2, min(4, curves)))
    return fig
