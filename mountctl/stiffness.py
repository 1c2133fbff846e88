"""The one entry point for dynamic stiffness: linear (amplitude None) or amplitude-dependent."""

from __future__ import annotations

from ._validate import harmonics_count
from .frequency import DynamicStiffnessResult, linear_dynamic_stiffness
from .params import HydraulicMount, RubberMount

__all__ = ["dynamic_stiffness"]


def dynamic_stiffness(mount, freq, amplitude=None, harmonics: int = 1) -> DynamicStiffnessResult:
    """Dynamic stiffness K* = F_base / X of a mount driven x_top = X sin(2 pi f t), base fixed.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
    freq : array_like
        Frequencies, Hz (finite, non-negative, non-empty).
    amplitude : float, array_like or None
        Input amplitudes X, m (> 0). ``None`` gives the linear answer: the exact hysteretic
        rubber and the small-amplitude limit of the track loss law (laminar Poiseuille
        damping for ``friction="laminar"`` or ``"churchill"``; loss-free for ``"blasius"`` and
        a constant friction factor, whose losses vanish faster than linearly).
    harmonics : int
        Harmonics balanced for the nonlinear track (1: the paper's one-term method, eq. 7).
        A linear answer has only the first harmonic, whatever its value.

    Returns
    -------
    DynamicStiffnessResult
        ``.stiffness`` has shape (n_amplitude, n_freq).
    """
    if not isinstance(mount, RubberMount | HydraulicMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    harmonics = harmonics_count(harmonics)
    if amplitude is None:
        return linear_dynamic_stiffness(mount, freq)
    from .harmonic_balance import nonlinear_dynamic_stiffness

    return nonlinear_dynamic_stiffness(mount, freq, amplitude, harmonics=harmonics)
