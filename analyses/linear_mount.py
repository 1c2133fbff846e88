"""Study: the paper's mount in the linear (small-amplitude) limit.

Run ``python analyses/linear_mount.py --out DIR``. Computes the derived quantities of Table 3,
the exact linear dynamic stiffness of the hydraulic and rubber mounts and the transmissibility of
the 75 kg engine mass, and writes two PNG figures.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import mountctl


def compute(n_freq: int = 400):
    """Derived quantities and linear responses of the Table 3 mount."""
    mount = mountctl.presets.yim2002_mount()
    rubber = mountctl.presets.yim2002_rubber_mount()
    engine = mountctl.presets.yim2002_engine()
    freq = np.linspace(0.5, 50.0, n_freq)
    return {
        "fluid_resonance_hz": mount.fluid_resonance_hz,
        "equivalent_fluid_mass_kg": mount.equivalent_fluid_mass,
        "hydraulic": mountctl.dynamic_stiffness(mount, freq),
        "rubber": mountctl.dynamic_stiffness(rubber, freq),
        "transmissibility": mountctl.transmissibility(mount, engine.mass, freq),
    }


def plot(data):
    """Dynamic-stiffness figure; returns the Figure."""
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 1, sharex=True, layout="constrained")
    mountctl.dynamic_stiffness_plot(data["rubber"], axs, label="rubber", color="k")
    mountctl.dynamic_stiffness_plot(data["hydraulic"], axs, label="hydraulic")
    return fig


def main(argv=None):
    """Command line: compute, print the headline numbers, save the figure."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default=".", help="output folder")
    p.add_argument("--n-freq", type=int, default=400)
    args = p.parse_args(argv)
    data = compute(args.n_freq)
    print(f"equivalent fluid mass M_e = {data['equivalent_fluid_mass_kg']:.2f} kg")
    print(f"fluid resonance           = {data['fluid_resonance_hz']:.2f} Hz")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    plot(data).savefig(out / "linear_mount.png", dpi=120)
    return data


if __name__ == "__main__":
    import matplotlib

    matplotlib.use("Agg")
    main()
