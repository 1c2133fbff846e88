"""Nonlinear hydraulic mount: paper Figs. 5-8 by harmonic balance, decoupler, cavitation.

The study in three steps: :func:`compute` (:mod:`.parts`) returns a frozen
:class:`NonlinearMountResult`, :func:`plot` (:mod:`.plots`) draws its figures and
:func:`~.report.report` / :func:`~.report.summary` (:mod:`.report`) write its Markdown and
headline numbers; :func:`run` hands them to ``mountctl reproduce``.
"""

from .parts import (
    AMPLITUDES,
    DECOUPLER_AMPLITUDES,
    CavitationPart,
    DecouplerPart,
    EnginePart,
    NonlinearMountResult,
    StiffnessPart,
    compare_engine,
    compute,
    compute_cavitation,
    compute_decoupler,
    compute_engine,
    compute_stiffness,
    crossings,
    settings,
)
from .plots import FIGURES, plot
from .report import report, summary

__all__ = [
    "AMPLITUDES",
    "DECOUPLER_AMPLITUDES",
    "FIGURES",
    "CavitationPart",
    "DecouplerPart",
    "EnginePart",
    "NonlinearMountResult",
    "StiffnessPart",
    "compare_engine",
    "compute",
    "compute_cavitation",
    "compute_decoupler",
    "compute_engine",
    "compute_stiffness",
    "crossings",
    "plot",
    "report",
    "run",
    "settings",
    "summary",
]


def run(ctx):
    """The study: the four parts, their figures and report.

    Parameters
    ----------
    ctx : mountctl.studies.context.Context
        Output folder, quick flag and sinks.
    """
    result = compute(**settings(ctx.quick), log=ctx.log)
    ctx.publish(summary(result), plot(result), report(result))
