"""Study: the vehicle over the paper's rough road, hydraulic against rubber mounts (Figs. 9-10).

Run ``python analyses/vehicle.py --out DIR``. Builds the full vehicle (default sedan, the
225 kg powertrain of Table 4 on three mounts) with the paper's hydraulic mounts and with its
rubber mounts, drives it at 18 mph over the 5 cm rough road with the engine at 1500 rpm,
simulates the hydraulic vehicle with the nonlinear track loss (CasADi/CVODES) and the rubber
one linearly (python-control), prints RMS, peak and ISO 2631 Wk-weighted accelerations, and
saves Figs. 9-10 (rubber solid, hydraulic dotted).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import mountctl
from mountctl import road, vehicle
from mountctl.powertrain import yim2002_powertrain


def compute(duration: float = 20.0, rpm: float = 1500.0, dt: float = 1e-3):
    """Time histories of the hydraulic and rubber vehicles over the rough road.

    Returns a dict with the two :class:`mountctl.vehicle.TimeResponse` and a table of
    statistics (RMS after 2 s, peak, Wk-weighted RMS; m/s^2).
    """
    params = vehicle.default_full_vehicle()
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    length = max(200.0, road.PAPER_SPEED * duration + 20.0)  # one realization for all
    z = road.road_inputs(
        road.paper_rough_road(length),
        t,
        road.PAPER_SPEED,
        wheelbase=params.wheelbase,
        right=road.paper_rough_road(length, seed=2003),
    )
    engine = vehicle.EngineDrive(mountctl.presets.yim2002_engine(), rpm)
    hyd_pt, rub_pt = yim2002_powertrain("hydraulic"), yim2002_powertrain("rubber")
    hydraulic = vehicle.simulate_nonlinear(
        vehicle.full_vehicle(params, hyd_pt, track="open"),
        t,
        mounts={m.name: m.stiffness for m in hyd_pt.mounts},
        road=z,
        engine=engine,
    )
    rubber = vehicle.simulate_linear(
        vehicle.full_vehicle(params, rub_pt), t, road=z, engine=engine
    )
    stats = {}
    for key, res in (("hydraulic", hydraulic), ("rubber", rubber)):
        stats[key] = {
            "engine_rms": res.rms("a_engine", transient=2.0),
            "engine_peak": res.peak("a_engine", transient=2.0),
            "body_rms": res.rms("a_body", transient=2.0),
            "body_peak": res.peak("a_body", transient=2.0),
            "body_wk": res.weighted_rms("a_body", "Wk", transient=2.0),
        }
    return {"hydraulic": hydraulic, "rubber": rubber, "stats": stats}


def plot(data):
    """Figs. 9 and 10: engine and body vertical acceleration; returns (fig9, fig10)."""
    import matplotlib.pyplot as plt

    figs = []
    for output, title in (
        ("a_engine", "Fig. 9: vertical acceleration of the engine"),
        ("a_body", "Fig. 10: vertical acceleration of the body"),
    ):
        fig, ax = plt.subplots(figsize=(7.0, 3.5), layout="constrained")
        vehicle.plots.time_response_plot(
            data["rubber"], output, ax, label="rubber mount", color="k", lw=0.6
        )
        vehicle.plots.time_response_plot(
            data["hydraulic"], output, ax, label="hydraulic mount", color="C3", ls=":", lw=0.9
        )
        ax.set_ylabel(f"{output} (m/s$^2$)")
        ax.set_title(title)
        figs.append(fig)
    return tuple(figs)


def main(argv=None):
    """Command line: compute, print the statistics, save the two figures."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default=".", help="output folder")
    p.add_argument("--duration", type=float, default=20.0, help="simulated time, s")
    p.add_argument("--rpm", type=float, default=1500.0, help="engine speed, rev/min")
    args = p.parse_args(argv)
    data = compute(args.duration, args.rpm)
    print(f"{'m/s^2':>22s} {'rubber':>9s} {'hydraulic':>9s} {'change':>8s}")
    for k in ("engine_rms", "engine_peak", "body_rms", "body_peak", "body_wk"):
        r, h = data["stats"]["rubber"][k], data["stats"]["hydraulic"][k]
        print(f"{k:>22s} {r:9.3f} {h:9.3f} {100 * (h - r) / r:+7.1f}%")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig9, fig10 = plot(data)
    fig9.savefig(out / "vehicle_fig9.png", dpi=120)
    fig10.savefig(out / "vehicle_fig10.png", dpi=120)
    return data


if __name__ == "__main__":
    import matplotlib

    matplotlib.use("Agg")
    main()
