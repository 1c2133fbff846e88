"""Main rubber by finite elements: Table 2 from Table 1 and a shape, and the mount it makes."""

from __future__ import annotations

import numpy as np

from ..fe import (
    MainRubber,
    deformed_shape_plot,
    fe_hydraulic_mount,
    main_rubber_stiffness,
    mesh_plot,
)
from ..mount.plots import dynamic_stiffness_plot
from ..mount.stiffness import dynamic_stiffness
from ..presets import yim2002_mount, yim2002_rubber_material
from ..registry import register

__all__ = ["TABLE2", "compute", "convergence", "run"]

#: Yim et al., Table 2 (N/m, loss factor) and Table 3's piston area (m^2).
TABLE2 = {
    "vertical": (393e3, 0.077),
    "bulge": (110e3, 0.077),
    "horizontal": (116e3, 0.050),
    "chamber_area": 1250e-6,
}


def compute(mesh_size=None, n_freq: int = 300):
    """FE stiffnesses of the default main rubber and the two mounts' dynamic stiffness."""
    fe_res = main_rubber_stiffness(MainRubber(), yim2002_rubber_material(), mesh_size=mesh_size)
    paper = yim2002_mount()
    fe_mount = fe_hydraulic_mount(fe_res, paper)
    freq = np.linspace(0.5, 50.0, n_freq)
    return {
        "fe": fe_res,
        "paper_mount": paper,
        "fe_mount": fe_mount,
        "stiffness_paper": dynamic_stiffness(paper, freq, amplitude=None),
        "stiffness_fe": dynamic_stiffness(fe_mount, freq, amplitude=None),
    }


def convergence(mesh_sizes=(0.004, 0.002, 0.001, 0.0005), grading=0.5):
    """Storage stiffnesses and piston area on a sequence of meshes, with Richardson.

    Returns a dict: ``mesh_size`` (m), ``n_dofs`` (axisymmetric, n = 1), ``values`` (rows:
    vertical, bulge, horizontal N/m, area m^2), ``rate`` and ``extrapolated`` (last three
    meshes, halving h).
    """
    mat = yim2002_rubber_material()
    vals, dofs = [], []
    for h in mesh_sizes:
        r = main_rubber_stiffness(MainRubber(), mat, mesh_size=h, grading=grading)
        vals.append(
            [
                r.vertical.storage_stiffness,
                r.bulge.storage_stiffness,
                r.horizontal.storage_stiffness,
                r.chamber_area,
            ]
        )
        dofs.append((r.vertical.n_dofs, r.horizontal.n_dofs))
    v = np.array(vals)
    d1, d2 = v[-2] - v[-3], v[-1] - v[-2]
    rate = np.log2(d1 / d2)
    return {
        "mesh_size": np.array(mesh_sizes),
        "n_dofs": dofs,
        "values": v,
        "rate": rate,
        "extrapolated": v[-1] + d2 / (2**rate - 1),
    }


def _table(res, ext=None) -> str:
    rows = [
        "| quantity | paper (Tables 2-3) | FE | FE / paper - 1 | paper loss factor | FE loss "
        "factor |",
        "|---|---|---|---|---|---|",
    ]
    for case in ("vertical", "bulge", "horizontal"):
        k, eta = TABLE2[case]
        r = getattr(res, case)
        rows.append(
            f"| {case} stiffness | {k / 1e3:.0f} N/mm | {r.storage_stiffness / 1e3:.1f} N/mm | "
            f"{r.storage_stiffness / k - 1:+.2%} | {eta:.3f} | {r.loss_factor:.3f} |"
        )
    a = TABLE2["chamber_area"]
    rows.append(
        f"| piston area A_c | {a * 1e6:.0f} mm^2 | {res.chamber_area * 1e6:.1f} mm^2 | "
        f"{res.chamber_area / a - 1:+.2%} | | |"
    )
    return "\n".join(rows) + "\n"


@register("rubber_fe", "Main rubber by finite elements (Tables 1-2, Figs. 2-3)", order=5)
def run(ctx):
    """Registered analysis: Table 2 by FE, mesh, deformed shapes, the mount's stiffness."""
    import matplotlib.pyplot as plt

    ctx.log("  FE: vertical, bulge, horizontal (Taylor-Hood P2/P1, n = 0 and n = 1)")
    data = compute(n_freq=100 if ctx.quick else 300)
    res = data["fe"]
    for case in ("vertical", "bulge", "horizontal"):
        r = getattr(res, case)
        ctx.record(f"rubber_fe.{case}.stiffness_n_per_m", r.storage_stiffness)
        ctx.record(f"rubber_fe.{case}.loss_factor", r.loss_factor)
    ctx.record("rubber_fe.chamber_area_m2", res.chamber_area)
    g = res.geometry
    ctx.report(
        "The main rubber is an axisymmetric body on its meridian section (scikit-fem, mixed "
        "Taylor-Hood P2/P1 displacement-pressure elements: locking-free at Table 1's "
        "nu = 0.5). Vertical and bulge cases use the axisymmetric harmonic, the horizontal case "
        "the Fourier n = 1 harmonic (u_r, u_z ~ cos theta, u_theta ~ sin theta), which is exact "
        "for a lateral load on a body of revolution at the cost of a 2-D mesh. Bulge stiffness "
        "K_b = A_c^2 / (dV/dp) with A_c = |dV/dx_core| from the vertical case. The default "
        "shape (core radius "
        f"{g.core_radius * 1e3:.1f} mm, can radii {g.can_radius * 1e3:.1f}-"
        f"{g.can_top_radius * 1e3:.1f} mm, height {(g.core_height + g.core_bond_length) * 1e3:.1f}"
        " mm) was fitted once to Tables 2-3 (see `mountctl.fe.shape_search`). Mesh: "
        f"{res.vertical.mesh.t.shape[1]} triangles, {res.vertical.n_dofs} unknowns (n = 0) and "
        f"{res.horizontal.n_dofs} (n = 1); all three cases in {res.solve_time:.2f} s.\n"
    )
    ctx.report(_table(res))
    ctx.report(
        "The loss factors cannot match: a homogeneous rubber with the hysteretic modulus "
        "G (1 + 0.08 i) gives every quasi-static stiffness the loss factor 0.08 exactly (each "
        "stiffness is proportional to G). Table 2's 0.077 (vertical, bulge) and 0.050 "
        "(horizontal) need something the paper does not give (frequency-dependent or "
        "inhomogeneous rubber, or its identification from a time-domain run); the FE values "
        "are reported as they come, not fitted.\n"
    )
    if not ctx.quick:
        ctx.log("  FE mesh convergence")
        conv = convergence()
        rows = [
            "| h (mm) | unknowns n=0 / n=1 | vertical (N/mm) | bulge (N/mm) | horizontal "
            "(N/mm) | A_c (mm^2) |",
            "|---|---|---|---|---|---|",
        ]
        for h, (n0, n1), v in zip(conv["mesh_size"], conv["n_dofs"], conv["values"], strict=True):
            rows.append(
                f"| {h * 1e3:.2g} | {n0} / {n1} | {v[0] / 1e3:.2f} | {v[1] / 1e3:.2f} "
                f"| {v[2] / 1e3:.2f} | {v[3] * 1e6:.1f} |"
            )
        e, r = conv["extrapolated"], conv["rate"]
        rows.append(
            f"| Richardson | | {e[0] / 1e3:.2f} | {e[1] / 1e3:.2f} | {e[2] / 1e3:.2f} "
            f"| {e[3] * 1e6:.1f} |"
        )
        rows.append(f"| observed rate | | {r[0]:.2f} | {r[1]:.2f} | {r[2]:.2f} | {r[3]:.2f} |")
        ctx.report(
            "Mesh convergence (grading 0.5 towards the corners):\n\n" + "\n".join(rows) + "\n"
        )
        for i, case in enumerate(("vertical", "bulge", "horizontal")):
            ctx.record(f"rubber_fe.converged.{case}.stiffness_n_per_m", e[i])
        ctx.record("rubber_fe.converged.chamber_area_m2", e[3])
    fig, ax = plt.subplots(figsize=(7.0, 3.6), layout="constrained")
    mesh_plot(res.vertical, ax)
    ax.set_title(f"Main rubber section (Fig. 2): {res.vertical.mesh.t.shape[1]} P2 triangles")
    ctx.report(ctx.savefig(fig, "rubber_fe_mesh.png", "FE mesh of the main rubber"))
    fig, axs = plt.subplots(3, 1, figsize=(7.0, 10.0), layout="constrained")
    for a, case in zip(axs, ("vertical", "bulge", "horizontal"), strict=True):
        deformed_shape_plot(getattr(res, case), a)
    ctx.report(
        ctx.savefig(
            fig,
            "rubber_fe_deformed.png",
            "Deformed shapes of the three load cases (Fig. 3), pressure colour",
        )
    )
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0), layout="constrained")
    dynamic_stiffness_plot(data["stiffness_paper"], axs, label="Table 2 values", color="k")
    dynamic_stiffness_plot(data["stiffness_fe"], axs, label="FE main rubber", ls="--")
    axs[0].set_title("Linear dynamic stiffness of the hydraulic mount")
    ctx.report(
        ctx.savefig(
            fig,
            "rubber_fe_mount_stiffness.png",
            "Mount dynamic stiffness: Table 2's rubber and the FE rubber",
        )
    )
    sp, sf = data["stiffness_paper"], data["stiffness_fe"]
    ratio = sf.magnitude[0] / sp.magnitude[0]
    ctx.report(
        f"With the FE rubber the mount's |K*| stays within {np.max(np.abs(ratio - 1)):.1%} of "
        "the Table 2 mount over 0.5-50 Hz; the loss angle differs by at most "
        f"{np.max(np.abs(sf.loss_angle - sp.loss_angle)):.2f} deg, mostly the 0.080 versus "
        "0.077 rubber loss factor. Fluid resonance sqrt(K_b/M_e)/2pi: "
        f"{data['fe_mount'].fluid_resonance_hz:.2f} Hz (FE) versus "
        f"{data['paper_mount'].fluid_resonance_hz:.2f} Hz (Tables 2-3).\n"
    )
