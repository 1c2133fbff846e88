"""Main rubber by finite elements: Table 2 from Table 1 and a shape, and the mount it makes.

>>> res = compute(n_freq=10)
>>> round(res.fe.vertical.storage_stiffness / 1e3)  # N/mm, Table 2: 393
393
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fe import (
    MainRubber,
    MainRubberStiffness,
    deformed_shape_plot,
    fe_hydraulic_mount,
    main_rubber_stiffness,
    mesh_plot,
)
from ..mount.params import HydraulicMount
from ..mount.plots import dynamic_stiffness_plot
from ..mount.results import DynamicStiffnessResult
from ..mount.stiffness import dynamic_stiffness
from ..presets import yim2002_mount, yim2002_rubber_material
from ..warnings import limits_expected
from .context import quiet
from .figures import legend_below, subplots
from .limits import limits_sentence, limits_summary
from .markdown import figures, table

__all__ = [
    "CONVERGENCE_MESH_SIZES",
    "FIGURES",
    "TABLE2",
    "ConvergenceResult",
    "RubberFEResult",
    "compute",
    "convergence",
    "plot",
    "report",
    "settings",
    "summary",
]

#: Yim et al., Table 2 (N/m, loss factor) and Table 3's piston area (m^2).
TABLE2 = {
    "vertical": (393e3, 0.077),
    "bulge": (110e3, 0.077),
    "horizontal": (116e3, 0.050),
    "chamber_area": 1250e-6,
}

CONVERGENCE_MESH_SIZES = (0.004, 0.002, 0.001, 0.0005)
"""Element sizes of the mesh convergence study, m (each half the previous)."""

FIGURES = {
    "rubber_fe_mesh.png": "FE mesh of the main rubber",
    "rubber_fe_deformed.png": "Deformed shapes of the three load cases (Fig. 3), pressure colour",
    "rubber_fe_mount_stiffness.png": "Mount dynamic stiffness: Table 2's rubber and the FE rubber",
}
"""File name and caption of each figure of :func:`plot`."""

_CASES = ("vertical", "bulge", "horizontal")


@dataclass(frozen=True, eq=False)
class ConvergenceResult:
    """Storage stiffnesses and piston area on a sequence of meshes, with Richardson.

    Attributes
    ----------
    mesh_size : ndarray
        Element sizes, m (each half the previous).
    grading : float
        Mesh grading towards the corners.
    n_dofs : list of (int, int)
        Unknowns of the axisymmetric (n = 0) and the n = 1 problems on each mesh.
    values : ndarray (n_mesh, 4)
        Rows: vertical, bulge, horizontal storage stiffness (N/m) and piston area (m^2).
    rate : ndarray (4,)
        Observed convergence rate of the last three meshes.
    extrapolated : ndarray (4,)
        Richardson extrapolation of the last three meshes (N/m, m^2).
    """

    mesh_size: np.ndarray
    grading: float
    n_dofs: list
    values: np.ndarray
    rate: np.ndarray
    extrapolated: np.ndarray


@dataclass(frozen=True, eq=False)
class RubberFEResult:
    """The FE main rubber and the hydraulic mount built on it.

    Attributes
    ----------
    fe : MainRubberStiffness
        The three load cases of the default main rubber with Table 1's material.
    paper_mount : HydraulicMount
        The mount of Tables 2-3.
    fe_mount : HydraulicMount
        The same mount with the FE main rubber.
    stiffness_paper, stiffness_fe : DynamicStiffnessResult
        Linear dynamic stiffness of the two mounts, 0.5-50 Hz.
    convergence : ConvergenceResult or None
        The mesh convergence study, if computed.
    """

    fe: MainRubberStiffness
    paper_mount: HydraulicMount
    fe_mount: HydraulicMount
    stiffness_paper: DynamicStiffnessResult
    stiffness_fe: DynamicStiffnessResult
    convergence: ConvergenceResult | None = None


def convergence(mesh_sizes=CONVERGENCE_MESH_SIZES, grading: float = 0.5) -> ConvergenceResult:
    """Storage stiffnesses and piston area on a sequence of meshes, with Richardson.

    Parameters
    ----------
    mesh_sizes : sequence of float
        Element sizes, m, each half the previous (the extrapolation uses the last three).
    grading : float
        Mesh grading towards the corners, in [0, 1).

    Returns
    -------
    ConvergenceResult
    """
    mat = yim2002_rubber_material()
    vals, dofs = [], []
    for h in mesh_sizes:
        r = main_rubber_stiffness(MainRubber(), mat, mesh_size=h, grading=grading)
        vals.append([*(getattr(r, c).storage_stiffness for c in _CASES), r.chamber_area])
        dofs.append((r.vertical.n_dofs, r.horizontal.n_dofs))
    v = np.array(vals)
    d1, d2 = v[-2] - v[-3], v[-1] - v[-2]
    rate = np.log2(d1 / d2)
    return ConvergenceResult(
        mesh_size=np.array(mesh_sizes),
        grading=grading,
        n_dofs=dofs,
        values=v,
        rate=rate,
        extrapolated=v[-1] + d2 / (2**rate - 1),
    )


def settings(quick: bool) -> dict:
    """Keyword arguments of :func:`compute` for ``mountctl reproduce``.

    Parameters
    ----------
    quick : bool
        Coarse frequency grid and no mesh convergence study.

    Returns
    -------
    dict
    """
    if quick:
        return {"n_freq": 100, "convergence_mesh_sizes": None}
    return {"n_freq": 300, "convergence_mesh_sizes": CONVERGENCE_MESH_SIZES}


@limits_expected()  # the linear mounts pass the quasi-steady limit: the figure and report say so
def compute(
    mesh_size=None, n_freq: int = 300, convergence_mesh_sizes=None, *, log=quiet
) -> RubberFEResult:
    """FE stiffnesses of the default main rubber and the two mounts' dynamic stiffness.

    Parameters
    ----------
    mesh_size : float, optional
        Element size, m (default: the geometry's).
    n_freq : int
        Frequencies between 0.5 and 50 Hz of the dynamic stiffness.
    convergence_mesh_sizes : sequence of float, optional
        Element sizes (m) of a mesh convergence study (:func:`convergence`); ``None``: none.
    log : callable
        Progress lines, ``log(str)``.

    Returns
    -------
    RubberFEResult
    """
    log("  FE: vertical, bulge, horizontal (Taylor-Hood P2/P1, n = 0 and n = 1)")
    fe_res = main_rubber_stiffness(MainRubber(), yim2002_rubber_material(), mesh_size=mesh_size)
    paper = yim2002_mount()
    fe_mount = fe_hydraulic_mount(fe_res, paper)
    freq = np.linspace(0.5, 50.0, n_freq)
    return RubberFEResult(
        fe=fe_res,
        paper_mount=paper,
        fe_mount=fe_mount,
        stiffness_paper=dynamic_stiffness(paper, freq, amplitude=None),
        stiffness_fe=dynamic_stiffness(fe_mount, freq, amplitude=None),
        convergence=None
        if convergence_mesh_sizes is None
        else convergence(convergence_mesh_sizes),
    )


def plot(result: RubberFEResult) -> dict:
    """The mesh, the deformed shapes and the two mounts' dynamic stiffness.

    Parameters
    ----------
    result : RubberFEResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    res = result.fe
    fig1, ax = subplots(figsize=(7.0, 3.6))
    mesh_plot(res.vertical, ax)
    ax.set_title(f"Main rubber section (Fig. 2): {res.vertical.mesh.t.shape[1]} P2 triangles")
    fig2, axs = subplots(3, 1, figsize=(7.0, 10.0))
    for a, case in zip(axs, _CASES, strict=True):
        deformed_shape_plot(getattr(res, case), a)
    fig3, axs = subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    dynamic_stiffness_plot(result.stiffness_paper, axs, label="Table 2 values", color="k",
                           validity=True, legend=False)  # fmt: skip
    dynamic_stiffness_plot(result.stiffness_fe, axs, label="FE main rubber", ls="--",
                           validity=True, legend=False)  # fmt: skip
    legend_below(fig3, axs[0], ncols=2)  # one entry per kind of mark of the two curves
    axs[0].set_title("Linear dynamic stiffness of the hydraulic mount")
    return dict(zip(FIGURES, (fig1, fig2, fig3), strict=True))


def summary(result: RubberFEResult) -> dict:
    """Headline numbers for ``summary.json``.

    Parameters
    ----------
    result : RubberFEResult
        From :func:`compute`.

    Returns
    -------
    dict of str to float
        Dotted keys (units in the names).
    """
    res, out = result.fe, {}
    for case in _CASES:
        r = getattr(res, case)
        out[f"rubber_fe.{case}.stiffness_n_per_m"] = r.storage_stiffness
        out[f"rubber_fe.{case}.loss_factor"] = r.loss_factor
    out["rubber_fe.chamber_area_m2"] = res.chamber_area
    if result.convergence is not None:
        e = result.convergence.extrapolated
        for i, case in enumerate(_CASES):
            out[f"rubber_fe.converged.{case}.stiffness_n_per_m"] = e[i]
        out["rubber_fe.converged.chamber_area_m2"] = e[3]
    out |= limits_summary(result.stiffness_paper, "rubber_fe.paper_mount")
    out |= limits_summary(result.stiffness_fe, "rubber_fe.fe_mount")
    return out


def _table(res) -> str:
    rows = []
    for case in _CASES:
        k, eta = TABLE2[case]
        r = getattr(res, case)
        rows.append(
            f"{case} stiffness | {k / 1e3:.0f} N/mm | {r.storage_stiffness / 1e3:.1f} N/mm | "
            f"{r.storage_stiffness / k - 1:+.2%} | {eta:.3f} | {r.loss_factor:.3f}"
        )
    a = TABLE2["chamber_area"]
    rows.append(
        f"piston area A_c | {a * 1e6:.0f} mm^2 | {res.chamber_area * 1e6:.1f} mm^2 | "
        f"{res.chamber_area / a - 1:+.2%} | |"
    )
    header = (
        "quantity | paper (Tables 2-3) | FE | FE / paper - 1 | paper loss factor | FE loss factor"
    )
    return table(header, rows)


def _convergence_table(conv: ConvergenceResult) -> str:
    rows = [
        f"{h * 1e3:.2g} | {n0} / {n1} | {v[0] / 1e3:.2f} | {v[1] / 1e3:.2f} "
        f"| {v[2] / 1e3:.2f} | {v[3] * 1e6:.1f}"
        for h, (n0, n1), v in zip(conv.mesh_size, conv.n_dofs, conv.values, strict=True)
    ]
    e, r = conv.extrapolated, conv.rate
    rows.append(
        f"Richardson | | {e[0] / 1e3:.2f} | {e[1] / 1e3:.2f} | {e[2] / 1e3:.2f} | {e[3] * 1e6:.1f}"
    )
    rows.append(f"observed rate | | {r[0]:.2f} | {r[1]:.2f} | {r[2]:.2f} | {r[3]:.2f}")
    header = (
        "h (mm) | unknowns n=0 / n=1 | vertical (N/mm) | bulge (N/mm) | horizontal (N/mm) "
        "| A_c (mm^2)"
    )
    grading = f"Mesh convergence (grading {conv.grading:g} towards the corners):\n\n"
    return grading + table(header, rows)


def report(result: RubberFEResult) -> list[str]:
    """The report: the FE model, Table 2 beside the FE values, the figures.

    Parameters
    ----------
    result : RubberFEResult
        From :func:`compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    res = result.fe
    g = res.geometry
    out = [
        "The main rubber is an axisymmetric body on its meridian section (scikit-fem, mixed "
        "Taylor-Hood P2/P1 displacement-pressure elements: locking-free at Table 1's "
        "nu = 0.5). Vertical and bulge cases use the axisymmetric harmonic, the horizontal case "
        "the Fourier n = 1 harmonic (u_r, u_z ~ cos theta, u_theta ~ sin theta), which is exact "
        "for a lateral load on a body of revolution at the cost of a 2-D mesh. Bulge stiffness "
        "K_b = A_c^2 / (dV/dp) with A_c = |dV/dx_core| from the vertical case. The default "
        "shape (core radius "
        f"{g.core_radius * 1e3:.1f} mm, can radii {g.can_radius * 1e3:.1f}-"
        f"{g.can_top_radius * 1e3:.1f} mm, height {(g.core_height + g.core_bond_length) * 1e3:.1f}"
        " mm) was fitted once to Table 2's stiffnesses and Table 3's piston area (see "
        "`mountctl.fe.shape_search`): the paper gives no dimensions, so the agreement of the FE "
        "stiffnesses with Table 2 below is a **calibration**, not a validation; the loss "
        "factors are the model's prediction. Mesh: "
        f"{res.vertical.mesh.t.shape[1]} triangles, {res.vertical.n_dofs} unknowns (n = 0) and "
        f"{res.horizontal.n_dofs} (n = 1); all three cases in {res.solve_time:.2f} s.\n",
        _table(res),
        "The loss factors cannot match: a homogeneous rubber with the hysteretic modulus "
        "G (1 + 0.08 i) gives every quasi-static stiffness the loss factor 0.08 exactly (each "
        "stiffness is proportional to G). Table 2's 0.077 (vertical, bulge) and 0.050 "
        "(horizontal) need something the paper does not give (frequency-dependent or "
        "inhomogeneous rubber, or its identification from a time-domain run); the FE values "
        "are reported as they come, not fitted.\n",
    ]
    if result.convergence is not None:
        out.append(_convergence_table(result.convergence))
    out += figures(FIGURES)
    sp, sf = result.stiffness_paper, result.stiffness_fe
    ratio = sf.magnitude[0] / sp.magnitude[0]
    out.append(
        f"With the FE rubber the mount's |K*| stays within {np.max(np.abs(ratio - 1)):.1%} of "
        "the Table 2 mount over 0.5-50 Hz; the loss angle differs by at most "
        f"{np.max(np.abs(sf.loss_angle - sp.loss_angle)):.2f} deg, mostly the 0.080 versus "
        "0.077 rubber loss factor. Fluid resonance sqrt(K_b/M_e)/2pi: "
        f"{result.fe_mount.fluid_resonance_hz:.2f} Hz (FE) versus "
        f"{result.paper_mount.fluid_resonance_hz:.2f} Hz (Tables 2-3).\n\n"
        + limits_sentence(sp, "The Table 2 mount")
        + " "
        + limits_sentence(sf, "The FE-rubber mount")
        + " The figure marks those points.\n"
    )
    return out
