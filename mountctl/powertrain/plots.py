"""Plot twins of the powertrain analyses. Each returns the matplotlib Axes it drew on."""

from __future__ import annotations

import numpy as np

from .._plotting import _marks_legend, _point_marks, _point_masks
from .geometry import COORDINATES

__all__ = ["energy_plot", "order_response_plot"]


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=(6.4, 3.8), layout="constrained")
    return ax


def energy_plot(result, ax=None, *, title=None):
    """Stacked bars of each mode's kinetic-energy distribution over the six coordinates.

    Parameters
    ----------
    result : ModesResult
    ax : Axes, optional
    title : str, optional

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    x = np.arange(6)
    bottom = np.zeros(6)
    energy = np.clip(result.energy, 0.0, None)
    for j, name in enumerate(COORDINATES):
        ax.bar(x, 100 * energy[j], bottom=bottom, label=name)
        bottom += 100 * energy[j]
    ax.set_xticks(x, [f"{k + 1}\n{f:.1f} Hz" for k, f in enumerate(result.frequencies)])
    ax.set_ylabel("kinetic energy (%)")
    ax.set_ylim(0, 105)
    ax.legend(ncols=6, fontsize="small", loc="lower center", bbox_to_anchor=(0.5, 1.0))
    if title:
        ax.set_title(title, pad=24)
    return ax


def order_response_plot(
    result, ax=None, *, quantity="mount_force", axis="w", coordinate="z", order=None,
    label=None, title=None, validity=False, stability=True, cavitation=False, **line_kw,
):  # fmt: skip
    """Response amplitude (zero-to-peak: the phasor's modulus) against engine speed.

    Parameters
    ----------
    result : OrderResponseResult
    ax : Axes, optional
    quantity : {"mount_force", "displacement", "acceleration"}
        ``"mount_force"``: |force on the base| along mount ``axis`` for every mount, shown
        in kN; otherwise the CG ``coordinate``, displacements shown in mm or mrad,
        accelerations in m/s^2 or rad/s^2 (the result itself stays in SI).
    axis : {"u", "v", "w"}
        Mount axis for ``"mount_force"``.
    coordinate : str
        One of x, y, z, rx, ry, rz.
    order : int, optional
        Engine order to plot (default: the first of the result).
    label : str, optional
        Prefix of the legend entries.
    title : str, optional
        Axes title (default ``"engine order <order>"``; ``""`` for none).
    validity : bool or sequence of str
        Mark (open markers in the colour of each curve, one legend entry per kind, as
        :func:`~mountctl.mount.plots.dynamic_stiffness_plot`) the speeds where a hydraulic
        mount passes a limit of its model (``result.validity``): True for every kind but
        cavitation, or the kinds named. A mount's force curve carries its own mount's marks;
        a CG curve the marks of every mount.
    stability : bool
        Ring (open circles) the speeds whose periodic orbit is unstable (``result.stable``;
        the amplitude-dependent response); False draws none.
    cavitation : bool
        Cross out (in black) the speeds where a mount's chamber cavitates
        (``result.cavitation``), as ``validity`` marks.
    **line_kw
        Passed to ``Axes.plot``. Mount forces draw mount k in colour ``C{k}`` unless ``color``
        is given, so that two responses on one Axes show each mount in one colour.

    Returns
    -------
    Axes

    Examples
    --------
    >>> from mountctl.powertrain import order_response, yim2002_powertrain
    >>> res = order_response(yim2002_powertrain("hydraulic"), [300.0, 445.0, 600.0])
    >>> ax = order_response_plot(res, validity=True, cavitation=True)
    >>> sorted(t.get_text() for t in ax.get_legend().get_texts())[:2]
    ['chamber cavitates (p_min < p_vapour)', 'engine']
    """
    valid = ("mount_force", "displacement", "acceleration")
    if quantity not in valid:
        raise ValueError(f"quantity must be one of {valid}, got {quantity!r}")
    if axis not in ("u", "v", "w"):
        raise ValueError(f"axis must be 'u', 'v' or 'w', got {axis!r}")
    if coordinate not in COORDINATES:
        raise ValueError(f"coordinate must be one of {COORDINATES}, got {coordinate!r}")
    orders = list(result.orders)
    order = orders[0] if order is None else order
    if order not in orders:
        raise ValueError(f"order {order!r} not in the result's orders {orders}")
    i = orders.index(order)
    ax = _axes(ax)
    prefix = f"{label}, " if label else ""
    shape = (*result.freq.shape, len(result.mount_names))
    crosses, rings, marks = _point_masks(result, bool(cavitation), stability, validity, shape,
                                         result.freq.shape)  # fmt: skip
    crosses, rings = (None if a is None else a[i] for a in (crosses, rings))  # order i's
    marks = {k: m[i] for k, m in marks.items()}  # (n_rpm, n_mounts)
    curves = []  # (values, label, the mounts whose marks it carries, line options)
    if quantity == "mount_force":
        a = "uvw".index(axis)
        for m, name in enumerate(result.mount_names):
            values = 1e-3 * np.abs(result.mount_force[i, :, m, a])
            # each mount its colour, whatever else the Axes holds: two responses drawn on one
            # Axes (line styles apart) show each mount in the same colour
            curves.append((values, f"{prefix}{name}", [m], {"color": f"C{m}", **line_kw}))
        ax.set_ylabel(f"force on base along mount axis {axis} (kN, 0-pk)")
    else:
        data = result.displacement if quantity == "displacement" else result.acceleration
        j = COORDINATES.index(coordinate)
        if quantity == "displacement":
            scale, unit = 1e3, ("mm" if j < 3 else "mrad")
        else:
            scale, unit = 1.0, ("m/s^2" if j < 3 else "rad/s^2")
        every = list(range(len(result.mount_names)))
        curves.append((scale * np.abs(data[i, :, j]), f"{prefix}{coordinate}", every, line_kw))
        ax.set_ylabel(f"|{coordinate}| ({unit}, 0-pk)")
    crossed = ringed = False
    for values, name, mounts, kw in curves:
        (line,) = ax.plot(result.rpm, values, label=name, **kw)
        crossed_c, ringed_c = _point_marks(
            ax, result.rpm, values, line.get_color(),
            None if crosses is None else crosses[:, mounts].any(axis=1), rings,
            {kind: mask[:, mounts].any(axis=1) for kind, mask in marks.items()}, cross_color="k",
        )  # fmt: skip
        crossed, ringed = crossed or crossed_c, ringed or ringed_c
    _marks_legend(ax, _cavitating_mount(result), crossed, ringed, marks)
    ax.set_yscale("log")
    ax.set_xlabel("engine speed (rpm)")
    title = f"engine order {order}" if title is None else title
    if title:
        ax.set_title(title, fontsize="medium")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def _cavitating_mount(result):
    """A hydraulic mount of the result, whose ``cavitation`` field names the crosses."""
    hydraulic = [m.stiffness for m in result.powertrain.mounts if m.frequency_dependent]
    return hydraulic[0] if hydraulic else None
