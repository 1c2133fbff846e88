"""Nonlinear hydraulic mount: paper Figs. 5-8 by harmonic balance, decoupler, cavitation.

The study in three steps: :func:`compute` (:mod:`.parts`) returns a frozen
:class:`NonlinearMountResult`, :func:`plot` (:mod:`.plots`) draws its figures and
:func:`~.report.report` / :func:`~.report.summary` (:mod:`.report`) write its Markdown and
headline numbers; :func:`mountctl.studies.registry.run_study` hands them to ``mountctl
reproduce``.
"""

from .parts import NonlinearMountResult, compute, settings
from .plots import FIGURES, plot
from .report import report, summary

__all__ = ["FIGURES", "NonlinearMountResult", "compute", "plot", "report", "settings", "summary"]
