"""Study: the paper's Figs. 5-8 by harmonic balance.

Run ``python analyses/nonlinear_mount.py --out DIR``. Computes the engine displacement and the
transmitted force against engine speed on the hydraulic and the rubber mount (eq. 9, Figs. 5-6)
and the amplitude-dependent dynamic stiffness and loss factor (Figs. 7-8), prints the headline
numbers and writes two PNG figures.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import mountctl


def compute(n_rpm: int = 300, n_freq: int = 200, harmonics: int = 1):
    """Engine response (50-3000 rpm) and dynamic stiffness (1-50 Hz, 0.1-2 mm)."""
    mount = mountctl.presets.yim2002_mount()
    rubber = mountctl.presets.yim2002_rubber_mount()
    engine = mountctl.presets.yim2002_engine()
    rpm = np.linspace(50.0, 3000.0, n_rpm)
    freq = np.linspace(1.0, 50.0, n_freq)
    return {
        "hydraulic": mountctl.engine_response(mount, engine, rpm, harmonics),
        "rubber": mountctl.engine_response(rubber, engine, rpm, harmonics),
        "stiffness": mountctl.dynamic_stiffness(
            mount, freq, [0.1e-3, 0.5e-3, 1e-3, 2e-3], harmonics
        ),
    }


def headline(data, rpm=300.0):
    """Displacement and force of both mounts at ``rpm`` (the paper's comparison point)."""
    hyd, rub = data["hydraulic"], data["rubber"]
    i = int(np.argmin(np.abs(hyd.rpm - rpm)))
    return {
        "rpm": float(hyd.rpm[i]),
        "hydraulic_displacement_m": float(hyd.displacement[i]),
        "rubber_displacement_m": float(rub.displacement[i]),
        "hydraulic_force_n": float(hyd.transmitted_force[i]),
        "rubber_force_n": float(rub.transmitted_force[i]),
    }


def plot(data):
    """Figs. 5-6 and Figs. 7-8; returns the two Figures."""
    import matplotlib.pyplot as plt

    fig1, axs = plt.subplots(2, 1, sharex=True, layout="constrained")
    mountctl.engine_response_plot(data["rubber"], axs, label="rubber", color="k")
    mountctl.engine_response_plot(data["hydraulic"], axs, label="hydraulic", ls=":")
    for ax in axs:
        ax.set_yscale("log")
    fig2, axs2 = plt.subplots(2, 1, sharex=True, layout="constrained")
    mountctl.dynamic_stiffness_plot(data["stiffness"], axs2[0], quantity="magnitude")
    mountctl.dynamic_stiffness_plot(data["stiffness"], axs2[1], quantity="loss_factor")
    return fig1, fig2


def main(argv=None):
    """Command line: compute, print the comparison at 300 rpm, save the figures."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default=".", help="output folder")
    p.add_argument("--n-rpm", type=int, default=300)
    p.add_argument("--n-freq", type=int, default=200)
    p.add_argument("--harmonics", type=int, default=1)
    args = p.parse_args(argv)
    data = compute(args.n_rpm, args.n_freq, args.harmonics)
    h = headline(data)
    print(
        f"at {h['rpm']:.0f} rpm: engine displacement {h['hydraulic_displacement_m'] * 1e3:.3f}"
        f" mm (hydraulic) vs {h['rubber_displacement_m'] * 1e3:.3f} mm (rubber); force "
        f"{h['hydraulic_force_n']:.0f} N vs {h['rubber_force_n']:.0f} N"
    )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig1, fig2 = plot(data)
    fig1.savefig(out / "fig5_6.png", dpi=120)
    fig2.savefig(out / "fig7_8.png", dpi=120)
    data["headline"] = h
    return data


if __name__ == "__main__":
    import matplotlib

    matplotlib.use("Agg")
    main()
