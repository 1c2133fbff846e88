"""``mountctl sweep``: the loss peak of many designs (a DOE or a tolerance Monte Carlo)."""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import json
import os
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd

from .._validate import MAX_PLAUSIBLE_AMPLITUDE
from ..design.spec import load_spec
from ..sweeps import sweep
from ..sweeps.designs import PEAK_ABOVE_BAND, PEAK_BELOW_BAND
from ..sweeps.run import abandon, exit_with_parent
from ._options import add_study_options, count, log_lines, output_folder, write_csv, write_text

__all__ = ["add_arguments", "run"]

NAME = "sweep"
HELP = "sweep the loss peak over designs (SPEC.toml [sweep]) on a process pool or dask"
DESCRIPTION = (
    "Evaluate the loss-angle peak (frequency, height) of every design of the [sweep] table:\n"
    'method = "grid" or "lhs" over the [design] ranges, or "monte_carlo" over relative\n'
    "tolerances around the initial mount. Serial by default, --workers N on a process pool,\n"
    "--scheduler ADDRESS on a dask.distributed cluster. Writes into --out: sweep.csv (one row\n"
    "per design), journal.jsonl (a sweep started again skips the finished rows; the journal\n"
    "of a spec that differs in more than n is refused) and report.md. One log line per\n"
    "finished chunk on stderr. Every chunk is in the journal as soon as it finishes: a kill\n"
    "loses only the chunks in flight, and Ctrl-C stops at once (exit 130) with the finished\n"
    "designs kept; the same command resumes. --workers, --n and --chunk-size are whole\n"
    "numbers >= 1; n counts the designs of lhs and monte_carlo, and the values of each\n"
    "[design] field of a grid (n = 3 over two fields: 9 designs). Exit status 1 when a\n"
    "design failed or when no design has its loss peak inside the band.\n\n"
    "examples:\n"
    "  mountctl sweep analyses/data/sweep_spec.toml --out spread --workers 2\n"
    "  mountctl sweep analyses/data/sweep_spec.toml --out spread --scheduler tcp://host:8786"
)


def add_arguments(parser) -> None:
    """Add the command's arguments.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The subcommand's parser.
    """
    add_study_options(parser)
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=count(), metavar="N", help="a process pool of N workers")
    where.add_argument("--scheduler", metavar="ADDRESS", help="a dask.distributed scheduler")
    parser.add_argument(
        "--n",
        type=count(),
        metavar="N",
        help="designs (lhs, monte_carlo), or values per [design] field (grid: N**fields "
        "designs), >= 1; overrides [sweep] n",
    )
    parser.add_argument(
        "--chunk-size",
        type=count(),
        metavar="N",
        help="designs per task, >= 1 (default: measured)",
    )
    parser.add_argument("--quiet", action="store_true", help="no log lines")


def _executor(args):
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
        return client.get_executor(), client.close
    if args.workers is not None:
        pool = cf.ProcessPoolExecutor(
            args.workers, initializer=exit_with_parent, initargs=(os.getpid(),)
        )
        return pool, pool.shutdown
    return None, lambda: None


def run(args) -> int:
    """Run the sweep and write the table and the report.

    Parameters
    ----------
    args : argparse.Namespace
        ``spec``, ``out``, ``workers``, ``scheduler``, ``n``, ``chunk_size``, ``quiet``.

    Returns
    -------
    int
        0, 1 when a design failed (the rows say why) or no design has its loss peak in the
        band (the column ``peak`` says on which side it lies), 130 on Ctrl-C (the finished designs
        are in the journal; the same command resumes).
    """
    log = log_lines(args.quiet)
    spec = load_spec(args.spec)
    if args.n is not None:
        spec = dataclasses.replace(spec, sweep={**spec.sweep, "n": args.n})
    designs = spec.designs()
    out = output_folder(args.out)

    def progress(done, total, elapsed):
        log(f"mountctl sweep: {done}/{total} designs, {elapsed:.1f} s")

    journal = out / "journal.jsonl"
    executor, close = _executor(args)
    t = time.perf_counter()
    try:
        table = sweep(
            spec.function(),
            designs,
            executor,
            path=journal,
            chunk_size=args.chunk_size,
            progress=progress,
            study=_study(spec),
        )
    except KeyboardInterrupt:
        abandon(executor)
        close = None
        print(
            f"mountctl sweep: interrupted after {time.perf_counter() - t:.1f} s; the finished "
            f"designs are in {journal}: the same command resumes",
            file=sys.stderr,
        )
        return 130
    finally:
        if close is not None:
            close()
    wall = time.perf_counter() - t
    write_csv(out / "sweep.csv", table)  # written atomically
    text = _report(table, spec, wall)
    write_text(out / "report.md", text)
    log(f"mountctl sweep: wrote sweep.csv, report.md to {out} ({wall:.1f} s)")
    failed = int((table["error"] != "").sum())
    if failed:
        print(f"mountctl: error: {failed} of {len(table)} designs failed", file=sys.stderr)
        return 1
    if not _found(table).any():
        print(f"mountctl: error: {_outside(table, spec)}", file=sys.stderr)
        return 1
    return 0


def _found(table) -> np.ndarray:
    """True for the designs whose loss peak was found inside the band."""
    f = table.get("peak_freq_hz", pd.Series(np.nan, index=table.index))
    return np.isfinite(f.to_numpy(float))


def _outside(table, spec) -> str:
    """One sentence: for how many designs the loss peak lies outside the band, and where."""
    ok = (table["error"] == "").to_numpy()
    missing = ok & ~_found(table)
    side = table.get("peak", pd.Series("", index=table.index)).to_numpy(object)
    sides = [s for s in (PEAK_BELOW_BAND, PEAK_ABOVE_BAND) if (side[missing] == s).any()]
    lo, hi = spec.function().keywords["freq"]
    where = f" ({' or '.join(sides)})" if sides else ""
    text = (
        f"loss peak outside the band {lo:g}-{hi:g} Hz{where} for {int(missing.sum())} of "
        f"{len(table)} designs (column `peak`)"
    )
    amp = spec.sweep.get("amplitude")
    if amp is not None and amp > MAX_PLAUSIBLE_AMPLITUDE:
        text += (
            f"; the amplitude {amp:g} m is over {MAX_PLAUSIBLE_AMPLITUDE * 1e3:g} mm (a value "
            "in mm?)"
        )
    return text


def _study(spec) -> str:
    """The spec's content as the journal's study: parsed (comments and layout do not count),
    the initial mount by value (not by file name), and without ``[sweep] n`` (more designs
    extend the same study)."""
    data = tomllib.loads(Path(spec.source).read_text(encoding="utf-8"))
    data["initial"] = repr(spec.initial)
    data["sweep"] = {k: v for k, v in data.get("sweep", {}).items() if k != "n"}
    return json.dumps(data, sort_keys=True, default=str)


def _report(table, spec, wall) -> str:
    f = table.get("peak_freq_hz", pd.Series(np.nan, index=table.index)).to_numpy(float)
    ok = np.isfinite(f)
    lines = [
        "# Design sweep",
        "",
        f"Spec: `{spec.source}`, method {spec.sweep.get('method')}, {len(table)} designs, "
        f"{wall:.1f} s, chunk size {table.attrs['chunk_size']}.",
        "",
    ]
    if ok.any():
        lo, med, hi = np.percentile(f[ok], [2.5, 50, 97.5])
        lines.append(
            f"Loss-peak frequency: median {med:.3f} Hz, 95 % of designs in {lo:.3f} - {hi:.3f} Hz."
        )
    if (~ok & (table["error"] == "").to_numpy()).any():
        lines.append(f"No loss peak: {_outside(table, spec)}.")
    if "cavitation" in table:
        cav = table["cavitation"].fillna(False).astype(bool)
        lines.append(
            f"Designs whose chamber cavitates on the band: {int(cav.sum())} of {len(table)} "
            "(column `cavitation`, from `cavitation_from_hz`)."
        )
    if "stable" in table:
        bad = (table["stable"] == 0).to_numpy()
        lines.append(
            f"Designs with an unstable periodic orbit on the band: {int(bad.sum())} of "
            f"{len(table)} (column `stable`, from `unstable_from_hz`; `max_multiplier` the "
            "largest Floquet multiplier)."
        )
    if "model_limits" in table:
        passed = table["model_limits"].fillna("").astype(str)
        for kind in sorted({k for v in passed for k in v.split(";") if k}):
            n = int(passed.map(lambda v, k=kind: k in v.split(";")).sum())
            lines.append(
                f"Designs past the model's {kind} limit on the band: {n} of {len(table)}."
            )
    lines.append(f"Failed designs: {int((table['error'] != '').sum())}.")
    return "\n".join(lines) + "\n"
