"""What the figures of every wing share: new Axes, length units, and the cavitation crosses.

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
