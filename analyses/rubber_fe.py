"""Study: the main rubber's complex stiffness by finite elements (paper Tables 1-2, Figs. 2-3).

Run ``python analyses/rubber_fe.py --out DIR``. Solves the default main rubber with Table 1's
material for the vertical, bulge and horizontal load cases (scikit-fem, Taylor-Hood P2/P1),
prints Table 2 beside the FE values, builds the hydraulic mount from the FE rubber and
compares its linear dynamic stiffness with the Table 2 mount; writes three PNG figures.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import mountctl
from mountctl import fe

#: Yim et al., Table 2 (N/mm, loss factor) and Table 3's piston area (mm^2).
PAPER = {"vertical": (393.0, 0.077), "bulge": (110.0, 0.077), "horizontal": (116.0, 0.050)}
PAPER_AREA_MM2 = 1250.0


def compute(mesh_size=None, n_freq: int = 300):
    """FE stiffnesses of the default main rubber and the mount's dynamic stiffness."""
    material = mountctl.presets.yim2002_rubber_material()
    rubber = fe.main_rubber_stiffness(fe.MainRubber(), material, mesh_size=mesh_size)
    paper_mount = mountctl.presets.yim2002_mount()
    fe_mount = fe.fe_hydraulic_mount(rubber, paper_mount)
    freq = np.linspace(0.5, 50.0, n_freq)
    return {
        "rubber": rubber,
        "fe_mount": fe_mount,
        "stiffness_paper": mountctl.dynamic_stiffness(paper_mount, freq, amplitude=None),
        "stiffness_fe": mountctl.dynamic_stiffness(fe_mount, freq, amplitude=None),
    }


def table(data) -> str:
    """Table 2 beside the FE values, as text."""
    res = data["rubber"]
    lines = [f"{'case':<11} {'paper N/mm':>10} {'FE N/mm':>9} {'paper eta':>9} {'FE eta':>7}"]
    for case, (k, eta) in PAPER.items():
        r = getattr(res, case)
        lines.append(
            f"{case:<11} {k:>10.0f} {r.storage_stiffness / 1e3:>9.1f} {eta:>9.3f} "
            f"{r.loss_factor:>7.3f}"
        )
    lines.append(f"{'A_c (mm^2)':<11} {PAPER_AREA_MM2:>10.0f} {res.chamber_area * 1e6:>9.1f}")
    return "\n".join(lines)


def plot(data):
    """Mesh, deformed shapes and mount stiffness figures; returns (fig1, fig2, fig3)."""
    import matplotlib.pyplot as plt

    res = data["rubber"]
    fig1, ax = plt.subplots(figsize=(7.0, 3.6), layout="constrained")
    fe.mesh_plot(res.vertical, ax)
    fig2, axs = plt.subplots(3, 1, figsize=(7.0, 10.0), layout="constrained")
    for a, case in zip(axs, ("vertical", "bulge", "horizontal"), strict=True):
        fe.deformed_shape_plot(getattr(res, case), a)
    fig3, axs = plt.subplots(2, 1, sharex=True, layout="constrained")
    mountctl.dynamic_stiffness_plot(data["stiffness_paper"], axs, label="Table 2", color="k")
    mountctl.dynamic_stiffness_plot(data["stiffness_fe"], axs, label="FE rubber", ls="--")
    return fig1, fig2, fig3


def main(argv=None):
    """Command line: compute, print the table, save the figures."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default=".", help="output folder")
    p.add_argument("--mesh-size", type=float, default=None, help="element size, m")
    p.add_argument("--n-freq", type=int, default=300)
    args = p.parse_args(argv)
    data = compute(args.mesh_size, args.n_freq)
    print(table(data))
    print(f"fluid resonance with the FE rubber: {data['fe_mount'].fluid_resonance_hz:.2f} Hz")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for fig, name in zip(plot(data), ("mesh", "deformed", "mount_stiffness"), strict=True):
        fig.savefig(out / f"rubber_fe_{name}.png", dpi=120)
    return data


if __name__ == "__main__":
    import matplotlib

    matplotlib.use("Agg")
    main()
