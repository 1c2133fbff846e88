"""Engine run-up through the 300-400 rpm resonance: on a rigid base and on the quarter car.

The time models sweep the engine speed (:func:`mountctl.vehicle.run_up`) with the Prony rubber,
a loss factor constant over frequency like the harmonic balance's exact hysteretic
K (1 + i eta). The steady-state references: the linear frequency response
(:func:`mountctl.vehicle.linear_steady_state`) and the harmonic balance, on the rigid base
(:func:`mountctl.engine_response`) and on the quarter car (the same call with the quarter car as
its ``build``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import partial

import numpy as np

from ...engine.on_mount import engine_response
from ...engine.params import Engine
from ...mount.params import HydraulicMount
from ...presets import yim2002_engine, yim2002_mount, yim2002_rubber_mount
from ...vehicle import (
    QuarterCarParams,
    RunUpResult,
    default_quarter_car,
    engine_on_mount,
    linear_steady_state,
    quarter_car,
    run_up,
)
from ...vehicle.plots import run_up_plot as response_run_up_plot
from ...warnings import limits_expected
from ..figures import legend_below, subplots

__all__ = [
    "BASES",
    "RunUpCase",
    "RunUpStudyResult",
    "compute_run_up",
    "quarter_car_hb",
    "run_up_plot",
]

BASES = ("rigid", "quarter_car")
"""What the mount stands on: a rigid base (eq. 9) or the body of the quarter car."""


@dataclass(frozen=True, eq=False)
class RunUpCase:
    """The run-up of the engine on one base, and its steady-state references.

    Attributes
    ----------
    base : {"rigid", "quarter_car"}
        What the mount stands on.
    hydraulic, rubber : RunUpResult
        Windowed amplitudes along the sweep (hydraulic: nonlinear track).
    rpm : ndarray
        Speeds of the steady-state references, rev/min.
    rubber_steady : ndarray
        Linear steady-state engine displacement amplitude on the rubber mount, m.
    hydraulic_small_amplitude_steady : ndarray
        The same on the hydraulic mount in its small-amplitude limit, m.
    hydraulic_hb : ndarray
        Engine displacement amplitude on the hydraulic mount by the one-term harmonic
        balance, m.
    """

    base: str
    hydraulic: RunUpResult
    rubber: RunUpResult
    rpm: np.ndarray
    rubber_steady: np.ndarray
    hydraulic_small_amplitude_steady: np.ndarray
    hydraulic_hb: np.ndarray


@dataclass(frozen=True, eq=False)
class RunUpStudyResult:
    """Run-ups on both bases.

    Attributes
    ----------
    duration : float
        Duration of each sweep, s.
    rpm_range : tuple of float
        Start and end speed of the sweep, rev/min.
    quarter_car : QuarterCarParams
        The quarter car of the second base.
    rigid, on_quarter_car : RunUpCase
        The two bases.
    """

    duration: float
    rpm_range: tuple
    quarter_car: QuarterCarParams
    rigid: RunUpCase
    on_quarter_car: RunUpCase

    def case(self, base: str) -> RunUpCase:
        """The case of a base.

        Parameters
        ----------
        base : {"rigid", "quarter_car"}
            What the mount stands on.

        Returns
        -------
        RunUpCase
        """
        return {"rigid": self.rigid, "quarter_car": self.on_quarter_car}[base]


@limits_expected()
def quarter_car_hb(params: QuarterCarParams, engine: Engine, mount: HydraulicMount, rpm):
    """Engine displacement amplitude on the quarter car by the one-term harmonic balance.

    Parameters
    ----------
    params : QuarterCarParams
        The quarter car.
    engine : Engine
        The engine; its eq. (9) force excites the plant.
    mount : HydraulicMount
        The mount.
    rpm : array_like
        Crank speeds, rev/min.

    Returns
    -------
    ndarray
        m, at each speed.
    """
    build = partial(quarter_car, **asdict(params))
    return engine_response(mount, engine, rpm, 1, build=build).displacement


@limits_expected()
def compute_run_up(duration: float = 30.0, rpm=(250.0, 500.0)) -> RunUpStudyResult:
    """Engine run-up on a rigid base and on the quarter car, hydraulic and rubber.

    Parameters
    ----------
    duration : float
        Duration of each sweep, s.
    rpm : (float, float)
        Start and end speed, rev/min.

    Returns
    -------
    RunUpStudyResult
    """
    eng, hyd, rub = yim2002_engine(), yim2002_mount(), yim2002_rubber_mount()
    params = default_quarter_car()
    qc = asdict(params)
    grid = np.linspace(rpm[0], rpm[1], 200)
    cases = {}
    for base in BASES:

        def build(mount, base=base, **kw):
            if base == "rigid":
                return engine_on_mount(eng, mount, rubber="prony", **kw)
            return quarter_car(**qc, engine=eng, mount=mount, rubber="prony", **kw)

        if base == "rigid":
            hb = engine_response(hyd, eng, grid, harmonics=1).displacement
        else:
            hb = quarter_car_hb(params, eng, hyd, grid)
        cases[base] = RunUpCase(
            base=base,
            hydraulic=run_up(build(hyd, track="open"), eng, *rpm, duration, mounts={"mount": hyd}),
            rubber=run_up(build(rub), eng, *rpm, duration),
            rpm=grid,
            rubber_steady=linear_steady_state(build(rub), eng, grid, "z_engine"),
            hydraulic_small_amplitude_steady=linear_steady_state(
                build(hyd), eng, grid, "z_engine"
            ),
            hydraulic_hb=hb,
        )
    return RunUpStudyResult(
        duration=duration,
        rpm_range=tuple(rpm),
        quarter_car=params,
        rigid=cases["rigid"],
        on_quarter_car=cases["quarter_car"],
    )


def run_up_plot(result: RunUpStudyResult):
    """Run-up amplitudes against their steady-state references, one panel per base.

    One legend for both panels, below them: inside a panel it would cover the rubber peaks.

    Parameters
    ----------
    result : RunUpStudyResult
        From :func:`compute_run_up`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axs = subplots(1, 2, figsize=(10.0, 4.6))
    for ax, base in zip(axs, BASES, strict=True):
        d = result.case(base)
        runs = ((d.rubber, d.rubber_steady, "k", "rubber", "rubber, steady state"),
                (d.hydraulic, d.hydraulic_small_amplitude_steady, "C3", "hydraulic (nonlinear)",
                 "hydraulic, small-amplitude steady state"))  # fmt: skip
        for run, steady, color, name, steady_label in runs:
            response_run_up_plot(
                run, "z_engine", ax, label=f"{name}, run-up", scale=1e3, color=color
            )
            ax.plot(d.rpm, 1e3 * steady, color=color, ls="--", lw=0.8, label=steady_label)
        ax.plot(d.rpm, 1e3 * d.hydraulic_hb, "C0:", label="hydraulic, harmonic balance")
        ax.get_legend().remove()  # one legend for both panels, below them
        ax.set_ylabel("engine displacement (mm, 0-pk)")
        ax.set_title(
            "engine on a rigid base (eq. 9)" if base == "rigid" else "engine on the quarter car",
            fontsize="medium",
        )
    legend_below(fig, axs[0])
    return fig
