"""Beyond the paper's physics: cavitation, unsteady track flow, engine torques, temperature.

The paper's model, which the other studies reproduce, has three limits an NVH engineer meets in
practice. Each has its own module here (compute a frozen result, plot it, summarize it, report
it), side by side with the paper's model:

* :mod:`.cavitation`: the upper chamber's pressure cannot fall below the vapour pressure
  (``HydraulicMount(cavitation="model")``), Figs. 5-8 recomputed with the floor;
* :mod:`.track_flow`: the track's oscillating laminar flow (Womersley) instead of the
  quasi-steady plug (``HydraulicMount(track_flow="unsteady")``), Figs. 5-8 recomputed;
* :mod:`.engine_torque`: the crank train's second-order inertia torque and the firing torque
  acting on the powertrain in the vehicle, Figs. 9-10 with engine roll and mount forces;
* :mod:`.temperature`: the mount at -30, 20 and 100 deg C (the fill's viscosity, the rubbers
  by a WLF shift; assumed data).

:func:`mountctl.studies.registry.run_study` publishes them together.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..context import quiet
from . import cavitation, engine_torque, temperature, track_flow
from .cavitation import CavitationStudyResult
from .engine_torque import EngineTorqueStudyResult
from .temperature import TemperatureStudyResult
from .track_flow import TrackFlowStudyResult

__all__ = [
    "EFFECTS",
    "FIGURES",
    "BeyondPaperResult",
    "compute",
    "plot",
    "report",
    "settings",
    "summary",
]

EFFECTS = (
    ("cavitation", cavitation),
    ("track_flow", track_flow),
    ("engine_torque", engine_torque),
    ("temperature", temperature),
)
"""Name (the result's attribute) and module of each effect, in the order of the report."""

FIGURES = {name: caption for _, module in EFFECTS for name, caption in module.FIGURES.items()}
"""File name and caption of each figure of :func:`plot`."""


@dataclass(frozen=True, eq=False)
class BeyondPaperResult:
    """The three effects beyond the paper, each against the paper's model.

    Attributes
    ----------
    cavitation : CavitationStudyResult
        The vapour-pressure floor of the upper chamber against the flagged linear chamber.
    track_flow : TrackFlowStudyResult
        The Womersley track impedance against the quasi-steady plug flow.
    engine_torque : EngineTorqueStudyResult
        The vehicle and the powertrain with the engine's torques against the force only.
    temperature : TemperatureStudyResult
        The mount at -30, 20 and 100 deg C.
    """

    cavitation: CavitationStudyResult
    track_flow: TrackFlowStudyResult
    engine_torque: EngineTorqueStudyResult
    temperature: TemperatureStudyResult


def settings(quick: bool) -> dict:
    """Keyword arguments of :func:`compute` for a quick or a full run.

    Parameters
    ----------
    quick : bool
        Coarse grids and short runs (seconds) instead of the report's (about a minute).

    Returns
    -------
    dict
    """
    return {"quick": bool(quick)}


def compute(quick: bool = True, *, log=quiet) -> BeyondPaperResult:
    """Compute every effect beyond the paper.

    Parameters
    ----------
    quick : bool
        Coarse grids and short runs.
    log : callable
        Progress lines, ``log(str)``.

    Returns
    -------
    BeyondPaperResult
    """
    log("beyond_paper: cavitation, unsteady track flow, engine torques, temperature ...")
    return BeyondPaperResult(**{name: module.compute(quick=quick) for name, module in EFFECTS})


def plot(result: BeyondPaperResult) -> dict:
    """The figures of every effect, keyed by the file names of :data:`FIGURES`.

    Parameters
    ----------
    result : BeyondPaperResult

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    return {k: v for name, mod in EFFECTS for k, v in mod.plot(getattr(result, name)).items()}


def summary(result: BeyondPaperResult) -> dict:
    """Headline numbers of every effect, dotted keys under ``beyond_paper``.

    Parameters
    ----------
    result : BeyondPaperResult

    Returns
    -------
    dict
    """
    return {k: v for name, mod in EFFECTS for k, v in mod.summary(getattr(result, name)).items()}


def report(result: BeyondPaperResult) -> list[str]:
    """Markdown sections: each effect beside the paper's model, with the differences.

    Parameters
    ----------
    result : BeyondPaperResult

    Returns
    -------
    list of str
    """
    intro = (
        "The paper's model, reproduced above, has four limits. Each is lifted here on its own "
        "and set beside the paper's model: the chamber's vapour-pressure floor "
        '(`cavitation="model"`), the track\'s oscillating laminar flow '
        '(`track_flow="unsteady"`), the engine\'s torques in the vehicle and the temperature '
        "of the fill and the rubbers. The paper's "
        "defaults are unchanged; the other studies use them."
    )
    return [intro] + [s for name, mod in EFFECTS for s in mod.report(getattr(result, name))]
