"""Plot twins of the FE results: the mesh and the deformed shapes. Each returns its Axes.

Axes are in mm. The section is drawn on both sides of the axis (x = +r is the plane
theta = 0, x = -r the plane theta = pi), so that the lateral (n = 1) case shows the core
moving sideways and tilting the wall.
"""

from __future__ import annotations

import numpy as np

__all__ = ["deformed_shape_plot", "mesh_plot"]

_COLORS = {
    "core": "tab:red",
    "inner": "tab:red",
    "can": "tab:blue",
    "outer": "tab:blue",
    "wetted": "tab:cyan",
}


def _ax(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    return ax


def _is_result(obj) -> bool:
    """An FEResult (duck-typed: :mod:`mountctl.fe.result` imports this module)."""
    return all(hasattr(obj, a) for a in ("case", "mesh", "displacement", "stiffness"))


def _mesh_of(obj):
    if _is_result(obj):
        return obj.mesh
    if hasattr(obj, "mesh") and callable(obj.mesh):
        return obj.mesh()
    if hasattr(obj, "t") and hasattr(obj, "p"):
        return obj
    raise ValueError(f"expected a geometry, an FEResult or a skfem mesh, got {obj!r}")


def _facet_lines(ax, mesh, facets, *, mirror: float = 1.0, **style):
    """Draw the ``facets`` of ``mesh`` (m) in mm, at x = ``mirror`` r."""
    import matplotlib.collections as mc

    seg = mesh.p[:, mesh.facets[:, facets]].transpose(2, 1, 0) * 1e3
    ax.add_collection(mc.LineCollection(seg * np.array([mirror, 1.0]), **style))


def _boundary_lines(ax, mesh, mirror):
    for name, facets in mesh.boundaries.items():
        for side in (1.0, -1.0) if mirror else (1.0,):
            _facet_lines(
                ax,
                mesh,
                facets,
                mirror=side,
                colors=_COLORS.get(name, "k"),
                linewidths=2.0,
                label=name if side > 0 else None,
            )


def mesh_plot(obj, ax=None, *, mirror: bool = True):
    """Draw the meridian-section mesh with its named boundaries coloured.

    Parameters
    ----------
    obj : MainRubber, AnnularBush, ThickTube, FEResult or skfem.MeshTri
        A geometry is meshed with its default mesh size (lengths in m, drawn in mm).
    ax : Axes, optional
        Axes to draw into (default: a new figure).
    mirror : bool
        Also draw the section at x = -r.

    Returns
    -------
    Axes
    """
    ax = _ax(ax)
    mesh = _mesh_of(obj)
    p = mesh.p * 1e3
    ax.triplot(p[0], p[1], mesh.t.T, color="0.55", lw=0.5)
    if mirror:
        ax.triplot(-p[0], p[1], mesh.t.T, color="0.55", lw=0.5)
        ax.axvline(0.0, color="k", lw=0.6, ls="-.")
    _boundary_lines(ax, mesh, mirror)
    ax.set_aspect("equal")
    ax.set_xlabel("x = r (mm)")
    ax.set_ylabel("z (mm)")
    ax.legend(fontsize="small", loc="upper left")
    ax.set_title(f"{mesh.t.shape[1]} triangles")
    return ax


def deformed_shape_plot(result, ax=None, *, scale=None, quantity: str = "pressure"):
    """Draw the deformed section of one FE result, coloured by pressure or displacement.

    Parameters
    ----------
    result : FEResult
        One load case (displacements in m per unit input).
    ax : Axes, optional
        Axes to draw into (default: a new figure).
    scale : float, optional
        Displacement magnification of the field per unit input; default: the largest
        displacement drawn as 8 % of the section's size. The result's displacements are per
        unit input (per m of core motion, or per Pa of chamber pressure), so the scale is the
        input drawn: the title gives it in mm of core motion or kPa of chamber pressure, and
        the dotted outline is the undeformed section.
    quantity : {"pressure", "displacement"}
        Colour: hydrostatic pressure (per unit input, Pa) or displacement magnitude.

    Returns
    -------
    Axes
    """
    if not _is_result(result):
        raise ValueError(f"result must be an FEResult, got {result!r}")
    valid = ("pressure", "displacement")
    if quantity not in valid:
        raise ValueError(f"quantity must be one of {valid}, got {quantity!r}")
    ax = _ax(ax)
    mesh = result.mesh
    u = dict(zip(result.components, result.displacement, strict=True))
    # the field at the phase of its largest entry (real for the quasi-static cases)
    big = result.displacement.flat[np.argmax(np.abs(result.displacement))]
    rot = np.conj(big) / abs(big) if big != 0 else 1.0
    ur = np.real(u.get("u_r", 0.0 * mesh.p[0]) * rot)
    uz = np.real(u.get("u_z", 0.0 * mesh.p[0]) * rot)
    if result.harmonic == "torsion":
        ur = uz = 0.0 * mesh.p[0]  # the motion is out of plane: drawn undeformed
    size = np.ptp(mesh.p, axis=1).max()
    umax = max(np.abs(ur).max(), np.abs(uz).max())
    if scale is None:
        scale = 0.08 * size / umax if umax > 0 else 0.0
    # theta = 0 half at x = r; theta = pi half at x = -r (n = 1: u_x keeps its sign and u_z
    # flips; n = 0: u_x flips and u_z keeps its sign)
    sx, sz = (1.0, -1.0) if result.harmonic == "fourier1" else (-1.0, 1.0)
    per_pressure = result.case in ("bulge", "pressure")
    if quantity == "pressure" and result.pressure is not None:
        # per unit pressure: Pa/Pa; per unit displacement: kPa per mm (1e-6 Pa/m)
        c = np.real(result.pressure * rot) * (1.0 if per_pressure else 1e-6)
        label = "rubber pressure / chamber pressure" if per_pressure else "pressure (kPa/mm)"
        c_mirror = c if result.harmonic != "fourier1" else -c
    else:
        c = (
            np.hypot(ur, uz)
            if result.harmonic != "torsion"
            else np.abs(np.real(u["u_theta"] * rot))
        )
        label = "|u| per chamber pressure (m/Pa)" if per_pressure else "|u| / core motion"
        c_mirror = c
    halves = (
        (mesh.p[0] + scale * ur, mesh.p[1] + scale * uz, c),
        (-mesh.p[0] + scale * sx * ur, mesh.p[1] + scale * sz * uz, c_mirror),
    )
    vmax = np.abs(c).max() or 1.0
    vmin = -vmax if quantity == "pressure" and result.pressure is not None else 0.0
    for x, z, col in halves:
        pc = ax.tripcolor(
            x * 1e3,
            z * 1e3,
            mesh.t.T,
            col,
            shading="gouraud",
            cmap="coolwarm",
            vmin=vmin,
            vmax=vmax,
        )
        ax.triplot(x * 1e3, z * 1e3, mesh.t.T, color="k", lw=0.2, alpha=0.4)
    for side in (1.0, -1.0):
        _facet_lines(
            ax,
            mesh,
            mesh.boundary_facets(),
            mirror=side,
            colors="0.4",
            linewidths=0.8,
            linestyles=":",
        )
    ax.figure.colorbar(pc, ax=ax, label=label, shrink=0.8)
    ax.axvline(0.0, color="k", lw=0.6, ls="-.")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    k = result.stiffness
    if not scale:
        shown = "(out-of-plane motion, colour only)"
    elif per_pressure:  # displacement per Pa: the scale is the chamber pressure drawn
        shown = f"\ndrawn at {scale / 1e3:.3g} kPa of chamber pressure; dotted: undeformed"
    else:  # displacement per m of core motion: the scale is the motion drawn
        shown = f"\ndrawn at {scale * 1e3:.3g} mm of core motion; dotted: undeformed"
    k_shown, units = (k.real / 1e3, "N/mm") if result.units == "N/m" else (k.real, result.units)
    ax.set_title(
        f"{result.case}: Re K* = {k_shown:.4g} {units}, eta = {result.loss_factor:.3f} {shown}",
        fontsize="medium",
    )
    return ax
