"""``mountctl engine``: an engine on one mount against engine speed (eq. 9, Figs. 5-6)."""

from __future__ import annotations

import mountctl

from .._results import runs
from .._validate import MAX_RPM
from ..engine.plots import engine_response_plot
from ..mount.params import HydraulicMount
from ..mount.results import limit_names, stability_columns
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
    report_points,
    write_outputs,
)

__all__ = ["add_arguments", "run"]

NAME = "engine"
HELP = "engine displacement and transmitted force on a mount (TOML) against engine speed"
DESCRIPTION = (
    "An in-line four on one mount with a rigid base (the paper's eq. 9): first-harmonic\n"
    "(zero-to-peak) engine displacement and force transmitted to the base against engine\n"
    "speed; the second-order excitation is at 2 x rpm / 60 Hz. MOUNT.toml holds a\n"
    "[hydraulic_mount] or [rubber_mount] table, ENGINE.toml an [engine] table, in SI units\n"
    "(see analyses/data/). The CSV goes to standard output unless --csv or --plot."
)
EPILOG = """examples:
  mountctl engine analyses/data/yim2002_mount.toml analyses/data/yim2002_engine.toml
  mountctl engine analyses/data/yim2002_mount.toml analyses/data/yim2002_engine.toml \\
      --rpm 100:3000:300 --harmonics 3 --csv run.csv --plot run.png
  mountctl engine analyses/data/yim2002_rubber_mount.toml analyses/data/yim2002_engine.toml \\
      --force exact --unit m --csv rubber.csv

CSV columns (--unit mm): rpm, frequency_hz (the excitation), displacement_mm,
transmitted_force_n, chamber_pressure_kpa (first-harmonic amplitude) and, for a hydraulic
mount, min_pressure_kpa (absolute; below the vapour pressure, even below zero, where the model
flags cavitation), cavitation (1 below the vapour pressure) and model_limits (the other limits of
the model each speed passes, ";"-joined); then stable (1 where the periodic orbit is stable),
max_multiplier (its largest Floquet multiplier), harmonics (each speed's H) and, with
--harmonics auto, truncation (the change of the first harmonic from H - 2 to H).
"""


def add_arguments(parser) -> None:
    """Add the command's arguments.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    parser.add_argument("mount", metavar="MOUNT.toml", help="the mount's parameters (SI units)")
    parser.add_argument("engine", metavar="ENGINE.toml", help="the engine's parameters (SI)")
    parser.add_argument(
        "--rpm",
        type=grid("rev/min", "engine speeds", positive=True, maximum=MAX_RPM),
        default="100:3000:300",
        metavar="START:STOP:COUNT",
        help="engine speeds, rev/min (> 0), as numpy.linspace (default: 100:3000:300)",
    )
    add_harmonics_option(parser, 1, "speed", ": the paper's method")
    parser.add_argument(
        "--force",
        choices=("paper", "exact"),
        default="paper",
        help="the paper's second-order force or the exact crank-slider series",
    )
    add_output_options(parser)


def run(args) -> int:
    """Compute the engine response and write the CSV and the figure.

    Parameters
    ----------
    args : argparse.Namespace
        ``mount``, ``engine``, ``rpm``, ``harmonics``, ``force``, ``unit``, ``csv``, ``plot``,
        ``quiet``.

    Returns
    -------
    int
        0; a bad file or argument raises (:func:`mountctl.cli.main` tells it in one line).
    """
    scale, length, _ = UNITS[args.unit]
    mount = load_params(args.mount, MOUNTS, "a mount")
    engine = load_params(args.engine, mountctl.Engine, "an engine")
    with limits_expected():  # the command reports the points past the limits itself
        res = mountctl.engine_response(mount, engine, args.rpm, args.harmonics, force=args.force)
    if not args.quiet:
        report_points(res, lambda mask: runs(res.rpm, mask, "rpm"))
    return write_outputs(args, _table(res, scale, length), lambda: engine_figure(res, args.unit))


def _table(res, scale, length) -> dict:
    """The columns of the tidy CSV of an EngineResponseResult, lengths in the command's unit."""
    cols = {
        "rpm": res.rpm,
        "frequency_hz": res.frequency,
        f"displacement_{length}": res.displacement / scale,
        "transmitted_force_n": res.transmitted_force,
        "chamber_pressure_kpa": res.chamber_pressure / 1e3,
    }
    if res.min_pressure is not None:
        cols["min_pressure_kpa"] = res.min_pressure / 1e3
        cols["cavitation"] = res.cavitation
    if res.min_linear_pressure is not None:
        cols["min_linear_pressure_kpa"] = res.min_linear_pressure / 1e3
    if isinstance(res.mount, HydraulicMount):
        cols["model_limits"] = limit_names(res.validity)
    return cols | stability_columns(res)


def engine_figure(res, unit: str = "mm"):
    """Displacement and transmitted force against engine speed, cavitating speeds marked.

    Parameters
    ----------
    res : EngineResponseResult
    unit : {"mm", "m"}
        Display unit of the displacement.

    Returns
    -------
    matplotlib Figure
    """
    fig, axs = subplots(2, 1, sharex=True, figsize=(7.0, 6.0))
    engine_response_plot(
        res, axs, label="engine on the mount", legend=False, cavitation="span", unit=unit,
        validity=True,
    )  # fmt: skip
    axs[0].set_xlabel("")
    axs[1].set_xlabel("engine speed (rpm); excitation at 2 x rpm / 60 Hz")
    axs[0].set_title(f"Engine on the mount ({res.force_model} force, {harmonics_label(res)})")
    legend_below(fig, axs[0], ncols=2)
    return fig
