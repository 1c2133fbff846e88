"""Registry of the analyses that ``mountctl reproduce`` runs.

An analysis is a function ``run(ctx) -> None``; the table :data:`ANALYSES` names each with its
title and run order (a new study is a new module of :mod:`mountctl.studies` and a new row). A
study module defines ``settings(quick)``, ``compute(**settings, log=...)`` returning a frozen
result, and ``plot``, ``summary`` and ``report`` of that result; :func:`run_study` is the
analysis of each: it hands the three to :meth:`Context.publish`, which saves the figures, adds
the headline numbers to ``summary.json`` (dotted keys become nested objects) and appends the
sections of ``report.md``.

>>> [a.name for a in analyses()]
['rubber_fe', 'linear_mount', 'nonlinear_mount', 'powertrain', 'vehicle', 'beyond_paper',
 'active_mount']
"""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import matplotlib

from .._version import __version__
from . import (
    active_mount,
    beyond_paper,
    linear_mount,
    nonlinear_mount,
    powertrain,
    rubber_fe,
    vehicle,
)
from . import rundir as _rundir
from .context import Context, StudyError, figure_markdown, save_figures

__all__ = [
    "ANALYSES",
    "Analysis",
    "Context",
    "StudyError",
    "analyses",
    "figure_markdown",
    "run_all",
    "run_study",
    "save_figures",
]


@dataclass(frozen=True)
class Analysis:
    """A registered analysis.

    Attributes
    ----------
    name : str
        Short name, used by ``mountctl reproduce --only``.
    title : str
        Section title in ``report.md``.
    run : callable
        ``run(ctx)`` with a :class:`Context`.
    order : int
        Sort key of the run order (smaller first).
    """

    name: str
    title: str
    run: Callable
    order: int = 100


def run_study(study, ctx: Context) -> None:
    """The analysis of a study module: compute at the run's grids, publish the three outputs.

    Parameters
    ----------
    study : module
        With ``settings(quick) -> dict``, ``compute(**settings, log=...)`` (``log(str)``
        receives progress lines) and ``plot``, ``summary``, ``report`` of its result.
    ctx : Context
        Output folder, quick flag and sinks.
    """
    result = study.compute(**study.settings(ctx.quick), log=ctx.log)
    ctx.publish(study.summary(result), study.plot(result), study.report(result))


#: The paper's studies, each with its ``mountctl reproduce --only`` name (the module's) and
#: report title.
ANALYSES = tuple(
    Analysis(study.__name__.rpartition(".")[2], title, partial(run_study, study), order)
    for study, title, order in (
        (rubber_fe, "Main rubber by finite elements (Tables 1-2, Figs. 2-3)", 5),
        (linear_mount, "Linear mount: Table 3 derived quantities", 10),
        (nonlinear_mount, "Nonlinear hydraulic mount: Figs. 5-8, decoupler, cavitation", 20),
        (
            powertrain,
            "Powertrain on three mounts: modes, energy decoupling, torque roll axis (Table 4)",
            40,
        ),
        (vehicle, "Vehicle over a rough road: Figs. 9-10, ride comfort, run-up", 60),
        (
            beyond_paper,
            "Beyond the paper: cavitation, unsteady track flow and the engine's torques",
            70,
        ),
        (
            active_mount,
            "Active and semi-active mounts: passive, switchable and active (assumed actuator)",
            80,
        ),
    )
)

_REGISTRY: dict[str, Analysis] = {a.name: a for a in ANALYSES}


def analyses() -> list[Analysis]:
    """The analyses of :data:`ANALYSES`, in run order.

    Returns
    -------
    list of Analysis
    """
    return sorted(_REGISTRY.values(), key=lambda a: (a.order, a.name))


def _select(only) -> list[Analysis]:
    todo = analyses()
    if only:
        names = {a.name for a in todo}
        unknown = [n for n in only if n not in names]
        if unknown:
            raise ValueError(f"unknown analysis {unknown[0]!r} in only; known: {sorted(names)}")
        todo = [a for a in todo if a.name in only]
    return todo


def _check_out(out: Path, state: str, only, force: bool) -> None:
    if state == "foreign" and not force:
        raise ValueError(
            f"out {str(out)!r} is a non-empty folder that is not a mountctl output: choose "
            "another folder, or pass --force (force=True) to replace it"
        )
    if state == "legacy" and only and not force:
        raise ValueError(
            f"out {str(out)!r} was written by an older mountctl without a run manifest, so "
            "--only cannot carry its other studies over: run all studies once, or pass --force "
            "(force=True) to keep only these"
        )


def _header(quick: bool) -> str:
    return (
        "# mountctl: reproduction of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic "
        "Analysis of Hydraulic Engine Mount System*\n\n"
        + ("Quick run (coarse grids).\n" if quick else "")
    )


def _run_one(a: Analysis, build: Path, quick: bool, progress: bool, run_id: str) -> dict:
    stage = _rundir.stage(build, a.name)  # moved into the build only when the study finished
    sub = Context(out=stage, quick=quick, progress=progress)
    t = time.perf_counter()
    try:
        a.run(sub)
    except Exception as exc:
        shutil.rmtree(stage, ignore_errors=True)
        raise StudyError(a.name, exc) from exc
    _rundir.promote(stage, build)
    return {
        "title": a.title,
        "summary": sub.entries,
        "figures": sub.figures,
        "report": sub.sections,
        "seconds": round(time.perf_counter() - t, 3),
        "date": _rundir.now(),
        "quick": quick,
        "run_id": run_id,
        "carried_over": False,
    }


def _assemble(ctx: Context, studies: dict, meta: dict) -> None:
    for entry in studies.values():
        ctx.report(f"## {entry['title']}")
        for key, value in entry["summary"].items():
            ctx.record(key, value)
        ctx.figures.extend(entry["figures"])
        ctx.sections.extend(entry["report"])
    ctx.record("meta", meta)


def run_all(
    out, *, quick: bool = False, only=None, progress=None, verbose: bool = False, force=False
) -> Context:
    """Run the registered analyses (or those named in ``only``) and write the outputs.

    The run is built in a sibling folder and replaces ``out`` atomically when it is complete
    (:mod:`mountctl.studies.rundir`): a kill at any moment leaves the previous run or the new one.
    With ``only``, the other studies' figures, summary entries and report sections are carried
    over from the previous run. If a study raises, the studies finished before it are kept,
    the failed one and the rest are carried over whole from the previous run (none of the
    failed study's new figures) and :class:`StudyError` names it. Runs on one ``out`` wait for
    each other (a lock file beside it); a symbolic link ``out`` is resolved.

    Parameters
    ----------
    out : path-like
        Output folder: PNG figures, ``summary.json`` (with a ``meta`` object: versions, quick,
        date, wall time, each study's time) and ``report.md``. Missing, empty or a previous
        mountctl output; any other folder is refused unless ``force``.
    quick : bool
        Coarse grids, for a fast check.
    only : sequence of str, optional
        Names of the analyses to run (default: all); an unknown name raises.
    progress : bool, optional
        Live progress on stderr (default: when stderr is a terminal).
    verbose : bool
        One line per finished study (with its time) and a closing line on stderr.
    force : bool
        Replace a non-empty folder that is not a mountctl output.

    Returns
    -------
    Context
        With the summary and the report sections; ``out`` is the output folder.
    """
    matplotlib.use("Agg")
    t0 = time.perf_counter()
    out = _rundir.out_path(out)
    todo = _select(only)
    with _rundir.lock(out):  # runs on one folder one after the other
        return _run_locked(out, todo, t0, quick, only, progress, verbose, force)


def _run_locked(out, todo, t0, quick, only, progress, verbose, force) -> Context:
    _rundir.recover(out)
    state = _rundir.kind(out)
    _check_out(out, state, only, force)
    previous = (_rundir.read_manifest(out) or {}).get("studies", {}) if state == "run" else {}
    progress = sys.stderr.isatty() if progress is None else progress
    _rundir.remove_abandoned(out)
    build = _rundir.new_build(out)
    run_id = build.name[len(out.name) + 1 :]
    done: dict = {}
    failure = None
    try:
        for i, a in enumerate(todo, 1):
            if progress:
                print(
                    f"\r\x1b[K[{i}/{len(todo)}] {a.name} ...", end="", file=sys.stderr, flush=True
                )
            try:
                done[a.name] = _run_one(a, build, quick, progress, run_id)
            except StudyError as exc:
                failure = exc
                break
            if verbose:
                pre = "\r\x1b[K" if progress else ""
                print(
                    f"{pre}mountctl: {a.name} done in {done[a.name]['seconds']:.1f} s",
                    file=sys.stderr,
                )
        if failure is not None and not done:
            raise failure
        studies = {}
        for a in analyses():
            if a.name in done:
                studies[a.name] = done[a.name]
            elif a.name in previous:
                entry = dict(previous[a.name], carried_over=True)
                entry["figures"] = _rundir.carry_figures(entry, out, build)
                studies[a.name] = entry
        ctx = Context(out=build, quick=quick, progress=progress)
        ctx.report(_header(quick))
        meta = {
            "mountctl": __version__,
            "versions": _rundir.versions(),
            "quick": quick,
            "date": _rundir.now(),
            "wall_time_s": round(time.perf_counter() - t0, 3),
            "run_id": run_id,
            "failed": failure.study if failure else None,
            "studies": {
                n: {k: e.get(k) for k in ("seconds", "date", "quick", "run_id", "carried_over")}
                for n, e in studies.items()
            },
        }
        _assemble(ctx, studies, meta)
        _rundir.write_run(build, ctx.summary, "\n".join(ctx.sections), studies)
        _rundir.commit(build, out)
    finally:
        if build.exists():
            shutil.rmtree(build, ignore_errors=True)
    ctx.out = out
    if failure is not None:
        raise failure
    if verbose:
        carried = len(studies) - len(done)
        print(
            f"mountctl: wrote {out} ({len(done)} run, {carried} carried over, "
            f"{time.perf_counter() - t0:.1f} s)",
            file=sys.stderr,
        )
    return ctx
