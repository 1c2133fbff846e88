"""What the figures of every wing share: new Axes, length units, the cavitation crosses, the
marks of the model's limits and the rings of unstable periodic orbits.

matplotlib loads with the first figure a plot function makes, not with the package: a computed
result does not pay for it.
"""

from __future__ import annotations

import numpy as np

__all__: list[str] = []

# --unit -> metres per unit of a length
_LENGTHS = {"mm": 1e-3, "m": 1.0}
# the crosses sit behind the curves (lines are at zorder 2), small, thin and translucent: on
# a dense grid they make a light band along the cavitating stretch that the curve, drawn on
# top of it, stays visible through
_CROSS = dict(marker="x", ls="none", ms=4.5, mew=0.8, alpha=0.6, zorder=1.5)


def _axes(ax, nrows=1):
    if ax is not None:
        return ax
    # matplotlib loads with the first figure: computing a result does not pay for it
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, 1, sharex=True, figsize=(6.4, 2.6 + 2.2 * nrows))
    fig.set_layout_engine("constrained")
    return axes


def _quantity_axes(ax, quantity, both, singles):
    """Validate ``quantity`` ("both" or one of ``singles``); return (axes, quantities drawn)."""
    valid = ("both", *singles)
    if quantity not in valid:
        raise ValueError(f"quantity must be one of {valid}, got {quantity!r}")
    wanted = list(both) if quantity == "both" else [quantity]
    axes = _axes(ax, len(wanted))
    got = np.atleast_1d(axes).size
    if got != len(wanted):
        raise ValueError(
            f"quantity={quantity!r} draws on {len(wanted)} Axes, got {got}; with a single "
            "Axes pass one quantity"
        )
    return axes, wanted


def _amplitude_label(a: float, unit: str = "mm") -> str:
    return "linear (X -> 0)" if a == 0 else f"X = {a / _LENGTHS[unit]:g} {unit}"


def _length_unit(unit) -> float:
    """Metres per ``unit`` ("mm" or "m"); another unit raises, naming the valid ones."""
    if unit not in _LENGTHS:
        raise ValueError(f"unit must be one of {tuple(_LENGTHS)}, got {unit!r}")
    return _LENGTHS[unit]


def _cavitation_mask(result, cavitation, shape) -> np.ndarray | None:
    """The points to cross out: None for ``cavitation=False``, the result's own
    ``cavitation`` for True, else the boolean array given (of the result's shape)."""
    if cavitation is False or cavitation is None:
        return None
    mask = result.cavitation if cavitation is True else cavitation
    mask = np.asarray(mask)
    if mask.dtype != bool or mask.shape != shape:
        raise ValueError(
            f"cavitation must be True, False or a boolean array of shape {shape}, got "
            f"{cavitation!r}"
        )
    return mask


def _cavitation_label(mount) -> str:
    """The legend entry of the crosses, after the mount's ``cavitation`` field."""
    if getattr(mount, "cavitation", "flag") == "model":
        return "vapour floor acts"
    return "chamber cavitates (p_min < p_vapour)"


def _cross(ax, x, y, mask, color) -> bool:
    """Cross out the points of one curve where ``mask``, behind it; whether there were any."""
    mask = np.asarray(mask, bool)
    if not mask.any():
        return False
    ax.plot(np.asarray(x)[mask], np.asarray(y)[mask], color=color, **_CROSS)
    return True


def _cross_legend(ax, mount, color) -> None:
    """One legend entry for the crosses on ``ax`` (not repeated by later calls)."""
    label = _cavitation_label(mount)
    if label not in ax.get_legend_handles_labels()[1]:
        ax.plot([], [], label=label, color=color, **_CROSS)


def _two_axes(ax):
    if ax is not None:
        axes = np.atleast_1d(ax)
        if axes.size != 2:
            raise ValueError(f"give two Axes (magnitude, loss angle), got {axes.size}")
        return axes
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    fig.set_layout_engine("constrained")
    return axes


def _label(a: float) -> str:
    return "linear (X -> 0)" if a == 0 else f"X = {a * 1e3:g} mm"


_VALIDITY_MARKS = {
    "womersley": ("v", "quasi-steady track off by > 5 % (Womersley)"),
    "transition": ("s", "laminar friction past Re = 2300"),
    "stokes_layer": ("s", "laminar track past its Stokes layer"),
    "stroke": ("D", "fluid stroke longer than the track"),
}
"""Marker and legend entry of each kind of a result's ``.validity`` but cavitation (crossed
out instead): open markers in the colour of the curve, which they do not hide
(``mountctl.mount.plots.VALIDITY_MARKS``)."""


def _validity_masks(result, validity) -> dict:
    """The kinds to mark: none (False), every kind of ``_VALIDITY_MARKS`` (True) or those
    named, each with its mask where it has points."""
    if validity is False or validity is None:
        return {}
    kinds = list(_VALIDITY_MARKS) if validity is True else list(validity)
    unknown = [k for k in kinds if k not in _VALIDITY_MARKS]
    if unknown:
        raise ValueError(
            f"validity must be True, False or kinds of {tuple(_VALIDITY_MARKS)}, got {unknown!r} "
            "(cavitation is crossed out with cavitation=True)"
        )
    masks = result.validity
    return {k: np.asarray(masks[k], bool) for k in kinds if np.any(masks[k])}


def _mark(ax, x, y, mask, kind, color) -> None:
    """Open markers of ``kind`` on the points of one curve where ``mask``."""
    if np.any(mask):
        ax.plot(np.asarray(x)[mask], np.asarray(y)[mask], _VALIDITY_MARKS[kind][0], mfc="none",
                mec=color, ms=5, mew=0.9, zorder=1.5)  # fmt: skip


def _mark_legend(ax, kinds) -> None:
    """One legend entry per kind marked."""
    for kind in kinds:
        marker, label = _VALIDITY_MARKS[kind]
        ax.plot([], [], marker, mfc="none", mec="k", ms=5, mew=0.9, label=label)


def _unstable_mask(result, stability, shape) -> np.ndarray | None:
    """The points to ring as unstable orbits: the result's own (``True``), an array, or none."""
    if stability is False or stability is None:
        return None
    if stability is True:
        mask = ~np.asarray(getattr(result, "stable", np.ones(shape, bool)), dtype=bool)
    else:
        mask = np.asarray(stability, dtype=bool)
        if mask.shape != tuple(shape):
            raise ValueError(f"stability mask has shape {mask.shape}, the result {tuple(shape)}")
    return mask if mask.any() else None


def _ring(ax, x, y, mask, color) -> bool:
    """Open circles on the points of ``mask`` (unstable periodic orbits); True if any."""
    if mask is None or not np.any(mask):
        return False
    ax.plot(np.asarray(x)[mask], np.asarray(y)[mask], "o", mfc="none", mec=color, ms=7, mew=1.2,
            zorder=3)  # fmt: skip
    return True


def _ring_legend(ax, color) -> None:
    """One legend entry for the rings."""
    ax.plot([], [], "o", mfc="none", mec=color, ms=7, mew=1.2,
            label="unstable periodic orbit (Floquet)")  # fmt: skip


def _point_masks(result, cavitation, stability, validity, shape, orbits=None):
    """The points a plot marks: the crosses (:func:`_cavitation_mask`, of ``shape``), the rings
    (:func:`_unstable_mask`, of ``orbits``, default ``shape``) and the masks of the kinds of
    limit (:func:`_validity_masks`)."""
    return (
        _cavitation_mask(result, cavitation, shape),
        _unstable_mask(result, stability, shape if orbits is None else orbits),
        _validity_masks(result, validity),
    )


def _point_marks(ax, x, y, color, crosses=None, rings=None, marks=(), cross_color=None):
    """Cross out (``crosses``: cavitating), ring (``rings``: unstable orbits) and mark (each
    kind's mask of ``marks``: past a limit) the points of one curve, in its ``color`` (the
    crosses in ``cross_color`` when given); whether any were crossed, and ringed."""
    crossed = crosses is not None and _cross(ax, x, y, crosses, cross_color or color)
    ringed = _ring(ax, x, y, rings, color)
    for kind, mask in dict(marks).items():
        _mark(ax, x, y, mask, kind, color)
    return crossed, ringed


def _marks_legend(ax, mount, crossed, ringed, marks) -> None:
    """The legend entries of :func:`_point_marks`'s crosses, rings and kinds of marks."""
    if crossed:
        _cross_legend(ax, mount, "k")
    if ringed:
        _ring_legend(ax, "k")
    _mark_legend(ax, marks)
