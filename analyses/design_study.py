"""Study: fit, tune and tolerance a hydraulic mount.

Run ``python analyses/design_study.py --out DIR [--designs 1000] [--quick]``. Three steps on
the Table 3 mount:

1. fit its rubber and bulge stiffnesses to a synthetic "measured" table (the multi-harmonic
   model at H = 7 with 1 % noise on |K*| and 0.2 deg on the loss angle, seeded), starting 25 %
   off (:func:`mountctl.identify.fit_mount`, Gauss-Newton with the exact Jacobian through the
   harmonic balance);
2. tune the track length and area of the fitted mount so that its 1 mm loss peak moves from
   about 8.4 Hz to 9 Hz (:func:`mountctl.design.tune_mount`, IPOPT with exact gradients),
   checked independently;
3. a tolerance Monte Carlo of the tuned mount, +-5 % on the rubber stiffnesses and the track
   dimensions, on a local dask cluster (:func:`mountctl.sweeps.run`), and the spread of
   the loss-peak frequency plotted.

Headline check: the tuned 1 mm loss peak is within 0.1 Hz of 9 Hz and the tolerance spread of
the peak frequency (2.5-97.5 %) is a few tenths of a hertz around it.
"""

import argparse
import dataclasses
import functools
from pathlib import Path

import numpy as np

from mountctl.design import (
    LossPeakAt,
    tune_mount,
)
from mountctl.identify import (
    fit_mount,
)
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.sweeps import (
    loss_peak,
    monte_carlo,
    sweep,
)

TOLERANCES = {"k_rubber": 0.05, "k_bulge": 0.05, "track_length": 0.05, "track_area": 0.05}


def synthetic_table(mount, freq, amplitudes, *, seed=2002, harmonics=7):
    """A "measured" table: the model at H = ``harmonics`` plus 1 % / 0.2 deg noise (seeded)."""
    res = dynamic_stiffness(mount, freq, amplitudes, harmonics=harmonics)
    rng = np.random.default_rng(seed)
    f, a = np.meshgrid(freq, amplitudes)
    mag = res.magnitude * (1 + 0.01 * rng.standard_normal(res.magnitude.shape))
    ang = res.loss_angle + 0.2 * rng.standard_normal(res.loss_angle.shape)
    return StiffnessTable(f.ravel(), a.ravel(), mag.ravel(), ang.ravel(), source="synthetic")


def compute(designs=1000, *, quick=False, workers=2):
    """Fit, tune, tolerance; a dict of the three results and the sweep table."""
    true = yim2002_mount()
    n_freq, harmonics = (8, 3) if quick else (15, 7)
    data = synthetic_table(true, np.linspace(2.0, 30.0, n_freq), [0.5e-3, 1e-3, 2e-3])
    start = dataclasses.replace(true, k_rubber=0.75 * true.k_rubber, k_bulge=1.25 * true.k_bulge)
    fit = fit_mount(data, start, ["k_rubber", "k_bulge"], harmonics=harmonics)
    tuned = tune_mount(
        fit.mount, ["track_length", "track_area"], targets=[LossPeakAt(9.0, 1e-3)], harmonics=3
    )
    spread = functools.partial(loss_peak, amplitude=1e-3, freq=(6.0, 12.0), points=61)
    sample = monte_carlo(tuned.mount, TOLERANCES, designs, seed=11)
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        table = sweep(spread, sample, client.get_executor(), progress=False)
    return {"fit": fit, "tune": tuned, "table": table, "true": true}


def report(result):
    """Lines of text: fitted values, the tuned track, the spread of the peak frequency."""
    fit, tuned, table = result["fit"], result["tune"], result["table"]
    failed = int((table["error"] != "").sum())
    f = table["peak_freq_hz"][table["error"] == ""]
    lo, med, hi = np.percentile(f, [2.5, 50, 97.5])
    lines = [
        f"Fit ({fit.jacobian_method} Jacobian, {fit.nfev} harmonic balances; true: k_rubber "
        "393000, k_bulge 110000 N/m):"
    ]
    lines += [
        f"  {n} = {v:.6g} N/m  (95 %: {a:.6g}-{b:.6g})"
        for n, v, (a, b) in ((n, fit.values[n], fit.intervals[n]) for n in fit.free)
    ]
    lines.append(f"Tune ({tuned.evaluations} target evaluations): {tuned.message}")
    lines += [f"  {n}: {a:.6g} -> {b:.6g}" for n, (a, b) in tuned.values.items()]
    lines += [f"  {c.text}" for c in tuned.checks]
    lines.append(
        f"Tolerances (+-5 %, {len(table)} designs, {failed} failed): 1 mm loss "
        f"peak median {med:.3f} Hz, 95 % in {lo:.3f}-{hi:.3f} Hz"
    )
    return lines


def plot(result):
    """Figures: the fit, before/after tuning, the histogram of the peak frequency."""
    import matplotlib.pyplot as plt

    from mountctl.design import tune_plot
    from mountctl.identify import fit_plot

    figs = {"design_fit": fit_plot(result["fit"])[0].figure}
    figs["design_tune"] = tune_plot(result["tune"], freq=(2.0, 20.0))[0].figure
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    table = result["table"]
    ax.hist(table["peak_freq_hz"][table["error"] == ""], bins=30, color="C0")
    ax.axvline(9.0, color="k", ls=":", label="target 9 Hz")
    ax.set_xlabel("1 mm loss-peak frequency (Hz)")
    ax.set_ylabel("designs")
    ax.set_title("Tuned mount, +-5 % on K_r, K_b, L_t, A_t")
    ax.legend()
    figs["design_spread"] = fig
    return figs


def main(argv=None):
    """Command line: compute, print the report, save the figures; returns the result."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=".", help="output folder")
    parser.add_argument("--designs", type=int, default=1000, help="Monte Carlo designs")
    parser.add_argument("--workers", type=int, default=2, help="dask worker processes")
    parser.add_argument("--quick", action="store_true", help="coarse data, 40 designs")
    args = parser.parse_args(argv)
    n = min(args.designs, 40) if args.quick else args.designs
    result = compute(n, quick=args.quick, workers=args.workers)
    print("\n".join(report(result)))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    import matplotlib.pyplot as plt

    for name, fig in plot(result).items():
        fig.savefig(out / f"{name}.png", dpi=120)
        plt.close(fig)
    return result


if __name__ == "__main__":
    main()
