"""``mountctl tune``: the smallest change of a mount's design that meets the targets of a spec."""

from __future__ import annotations

import sys
import time

from ..design import tune_mount, tune_plot
from ..design.spec import load_spec
from ..io import save_toml
from ..warnings import limits_expected
from ._options import (
    add_study_options,
    count,
    log_lines,
    output_folder,
    write_atomic,
    write_figure,
    write_text,
)

__all__ = ["add_arguments", "run"]

NAME = "tune"
HELP = "tune a mount's design (SPEC.toml: initial, [design], [[target]]) with IPOPT"
DESCRIPTION = (
    "Change the [design] fields of the initial mount as little as possible (in logarithms)\n"
    "so that every [[target]] is met (loss_peak_at, min_peak_loss_angle, stiffness_below,\n"
    "transmitted_force_below), by IPOPT through CasADi; each target is then checked by an\n"
    "independent evaluation. Writes into --out: mount.toml (the tuned mount), tune.png\n"
    "(before and after) and report.md. Exit status 1 when a target is missed, naming it.\n\n"
    "example:\n"
    "  mountctl tune analyses/data/tune_spec.toml --out tuned"
)


def add_arguments(parser) -> None:
    """Add the command's arguments.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    add_study_options(parser)
    parser.add_argument(
        "--max-iter",
        type=count(),
        default=60,
        metavar="N",
        help="IPOPT iterations per stage, >= 1 (default 60)",
    )
    parser.add_argument("--quiet", action="store_true", help="no log lines")


def run(args) -> int:
    """Tune and write the mount, the plot and the report.

    Parameters
    ----------
    args : argparse.Namespace
        ``spec``, ``out``, ``max_iter``, ``quiet``.

    Returns
    -------
    int
        0 when every target is met, 1 otherwise (the missed targets named on stderr).
    """
    log = log_lines(args.quiet)
    spec = load_spec(args.spec)
    if not spec.design or not spec.targets:
        raise ValueError(f"{args.spec}: tune needs a [design] table and a [[target]]")
    out = output_folder(args.out)  # before the solve: a bad --out is told at once
    n = len(spec.targets)
    log(f"mountctl tune: {n} target{'s' if n != 1 else ''}, design {', '.join(spec.design)}")
    t = time.perf_counter()
    with limits_expected():  # the tuned design's cavitation is reported below
        res = tune_mount(
            spec.initial,
            list(spec.design),
            spec.design,
            spec.targets,
            harmonics=spec.harmonics,
            max_iter=args.max_iter,
        )
    log(
        f"mountctl tune: solved in {time.perf_counter() - t:.1f} s ({res.iterations} IPOPT "
        f"iterations, {res.evaluations} evaluations)"
    )
    for c in res.checks:
        log(f"mountctl tune: {c.text}")
    if not res.feasible:
        log(
            f"mountctl tune: no design meets the targets ({res.missed} of {len(res.checks)} "
            f"missed); the least-violating design found is from: {res.selected}"
        )
        for b in res.active_bounds:
            log(f"mountctl tune: active bound: {b}")
        for c in res.best:
            log(f"mountctl tune: best achievable within the bounds: {c.summary}")
    if res.cavitation_text:
        log(f"mountctl tune: note: {res.cavitation_text} (shaded in tune.png)")
    if res.stability_text:
        log(f"mountctl tune: note: {res.stability_text}")
    comment = f"tuned by mountctl tune from {args.spec}: {res.message}"
    write_atomic(out / "mount.toml", lambda tmp: save_toml(res.mount, tmp, comment=comment))
    write_figure(tune_plot(res)[0].figure, out / "tune.png")
    text = _report(res, args)
    write_text(out / "report.md", text)
    log(f"mountctl tune: wrote mount.toml, tune.png, report.md to {out}")
    if not res.feasible:
        print(f"mountctl: error: {res.message}", file=sys.stderr)
        return 1
    return 0


def _report(res, args) -> str:
    lines = [
        "# Tuning of a hydraulic mount",
        "",
        f"Spec: `{args.spec}`, H = {res.harmonics}. {res.message}.",
        "",
        "| field | initial | tuned |",
        "|---|---|---|",
    ]
    lines += [f"| {n} | {a:.6g} | {b:.6g} |" for n, (a, b) in res.values.items()]
    lines += ["", "Independent check of each target:", ""]
    lines += [f"- {c.text}" for c in res.checks]
    if not res.feasible:
        lines += [
            "",
            f"**No design meets the targets within the bounds: {res.missed} of "
            f"{len(res.checks)} targets missed.** The design above is the least-violating "
            f"design found (from: {res.selected}), not IPOPT's last iterate.",
            "",
            "Active bounds (widen them to go further):",
            "",
        ]
        lines += [f"- {b}" for b in res.active_bounds] or ["- none"]
        lines += ["", "Best value achievable within the bounds, per target:", ""]
        lines += [f"- {c.summary}" for c in res.best]
    cav = res.cavitation_text
    lines += ["", f"Cavitation: {cav} (shaded in tune.png)." if cav else (
        "Cavitation: none at the targets' amplitudes on 1-40 Hz.")]  # fmt: skip
    return "\n".join(lines) + "\n"
