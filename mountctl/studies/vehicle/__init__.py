"""Vehicle over a rough road (paper Section V, Figs. 9-10), ride comfort and the engine run-up.

The paper's vehicle is replaced by the full ride model of :mod:`mountctl.vehicle` (body heave,
roll, pitch; four wheels; the 225 kg powertrain of Table 4 as a 6-DOF body on three mounts),
driven at 18 mph over the paper's 5 cm rough road (:func:`mountctl.road.paper_rough_road`,
independent left and right tracks) with the engine running at ``ENGINE_RPM``.

Two comparisons of hydraulic against rubber mounts:

* **headline**: the hydraulic mount with its nonlinear track loss (eq. 5, Churchill friction,
  compiled Dormand–Prince) and rubber loss factor 0.077, against the rubber mount with the same
  main rubber;
* **paper variant**: exactly the paper's vehicle models, eqs. 10-11 (linear track damping
  c = 0.24 N s/m, no rubber loss) against the rubber mount as "vertical stiffness times
  relative displacement" (no loss at all).

The parts, each computed into a frozen result: the rough road in the time domain
(:mod:`.road`), the class C road and the transfer functions in the frequency domain
(:mod:`.frequency`), the engine run-up (:mod:`.runup`); :mod:`.study` gathers them
(:func:`compute`, :func:`plot`, :func:`summary`, :func:`report`) for
:func:`mountctl.studies.registry.run_study`.
"""

from .frequency import (
    ClassCCase,
    ClassCResult,
    TransfersResult,
    class_c_plot,
    compute_class_c,
    compute_transfers,
    transfers_plot,
)
from .road import (
    ENGINE_RPM,
    TRANSIENT,
    RideStats,
    RoughRoadResult,
    compute_rough_road,
    powertrains,
    rough_road_plots,
)
from .runup import RunUpCase, RunUpStudyResult, compute_run_up, quarter_car_hb, run_up_plot
from .study import FIGURES, VehicleResult, compute, plot, report, settings, summary

__all__ = [
    "ENGINE_RPM",
    "FIGURES",
    "TRANSIENT",
    "ClassCCase",
    "ClassCResult",
    "RideStats",
    "RoughRoadResult",
    "RunUpCase",
    "RunUpStudyResult",
    "TransfersResult",
    "VehicleResult",
    "class_c_plot",
    "compute",
    "compute_class_c",
    "compute_rough_road",
    "compute_run_up",
    "compute_transfers",
    "plot",
    "powertrains",
    "quarter_car_hb",
    "report",
    "rough_road_plots",
    "run_up_plot",
    "settings",
    "summary",
    "transfers_plot",
]
