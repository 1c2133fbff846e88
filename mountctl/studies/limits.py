"""What the studies say about their results' model limits and the stability of their orbits.

Every amplitude-dependent result of a mount carries ``.validity`` (one mask per kind of
:data:`~mountctl.mount.results.VALIDITY_KINDS`) and, where the harmonic balance computed them,
Floquet multipliers (``.stable``, ``.max_multiplier``). :func:`limits_summary` turns them into
``summary.json`` keys and :func:`limits_sentence` into the report's sentences, with the points
in the user's units: Hz at each input amplitude (mm) for a dynamic stiffness, rev/min for the
engine on its mount and for the powertrain's order response (the runs of neighbouring points
by :func:`mountctl._results.run_bounds`, as the warnings find them).
"""

from __future__ import annotations

import numpy as np

from .._results import run_bounds
from ..engine.results import EngineResponseResult
from ..mount.results import VALIDITY_KINDS, DynamicStiffnessResult
from ..powertrain.results import OrderResponseResult

__all__ = ["LIMIT_NAMES", "limits_sentence", "limits_summary"]

LIMIT_NAMES = {
    "womersley": "quasi-steady track (Womersley change > 5 %)",
    "transition": "laminar friction (Re > 2300)",
    "stokes_layer": "laminar Stokes layer (Re_delta > 500)",
    "stroke": "fluid stroke (longer than the track)",
    "cavitation": "cavitation (below the vapour pressure)",
}
"""Each kind of a result's ``.validity``, as the report names the limit it passes."""


def _grid(result):
    """The result's masks as rows of points: (row labels, row amplitudes in m or None,
    abscissae, their unit, the masks (n_rows, n_x) by kind, the stability (n_rows, n_x))."""
    if isinstance(result, DynamicStiffnessResult):
        amps = np.asarray(result.amplitude, float)
        labels = [f"X = {a * 1e3:.3g} mm" if a else "" for a in amps]
        masks = {k: np.asarray(m, bool) for k, m in result.validity.items()}
        return labels, amps, np.asarray(result.freq), "Hz", masks, np.asarray(result.stable)
    if isinstance(result, EngineResponseResult):
        masks = {k: np.asarray(m, bool)[None] for k, m in result.validity.items()}
        return [""], None, np.asarray(result.rpm), "rpm", masks, np.asarray(result.stable)[None]
    if isinstance(result, OrderResponseResult):
        labels = [f"order {o:g}" for o in result.orders]
        masks = {k: np.asarray(m, bool).any(axis=-1) for k, m in result.validity.items()}
        return labels, None, np.asarray(result.rpm), "rpm", masks, np.asarray(result.stable)
    raise ValueError(
        "result must be a DynamicStiffnessResult, EngineResponseResult or OrderResponseResult, "
        f"got {type(result).__name__}"
    )


def limits_summary(result, prefix: str) -> dict:
    """``summary.json`` keys of a result's model limits and the stability of its orbits.

    For each kind of :data:`~mountctl.mount.results.VALIDITY_KINDS`:
    ``<prefix>.model_limits.<kind>_points`` (how many points pass it) and
    ``<prefix>.model_limits.<kind>_<unit>`` (the lowest and highest abscissa of those points,
    Hz or rev/min; None when there are none), and for a dynamic stiffness
    ``<kind>_amplitude_m`` (the smallest and largest input amplitude, m). Then
    ``<prefix>.stability.all_stable`` (every periodic orbit stable; True when no multiplier was
    computed), ``.unstable_points`` and ``.max_multiplier`` (the largest Floquet multiplier
    modulus over all points; None when not computed, as for a linear response).

    Parameters
    ----------
    result : DynamicStiffnessResult, EngineResponseResult or OrderResponseResult
        The result.
    prefix : str
        The dotted key the entries go under.

    Returns
    -------
    dict
        Dotted keys and JSON values.
    """
    _, amps, x, unit, masks, stable = _grid(result)
    out = {}
    for kind in VALIDITY_KINDS:
        m = masks[kind]
        key = f"{prefix}.model_limits.{kind}"
        out[f"{key}_points"] = int(m.sum())
        hit = np.broadcast_to(x, m.shape)[m]
        out[f"{key}_{unit.lower()}"] = [float(hit.min()), float(hit.max())] if m.any() else None
        if amps is not None:
            a = amps[m.any(axis=1)]
            out[f"{key}_amplitude_m"] = [float(a.min()), float(a.max())] if a.size else None
    top = result.max_multiplier
    out[f"{prefix}.stability.all_stable"] = bool(np.all(stable))
    out[f"{prefix}.stability.unstable_points"] = int((~stable).sum())
    out[f"{prefix}.stability.max_multiplier"] = (
        None if np.all(np.isnan(top)) else float(np.nanmax(top))
    )
    return out


def _where(labels, amps, x, unit, mask) -> str:
    """The points of ``mask`` (n_rows, n_x) as runs per row ("X = 1 mm at 6-9 Hz"); more than
    :data:`ROWS` rows with points as the span of their amplitudes and abscissae."""
    rows = [i for i in range(len(labels)) if mask[i].any()]
    if amps is not None and len(rows) > ROWS:
        hit = np.broadcast_to(x, mask.shape)[mask]
        a = 1e3 * amps[rows]
        return f"X = {a.min():.3g}-{a.max():.3g} mm at {hit.min():.3g}-{hit.max():.3g} {unit}"
    digits = ".0f" if unit == "rpm" else ".3g"
    parts = []
    for i in rows:
        spans = run_bounds(x, mask[i])
        text = ", ".join(
            f"{a:{digits}}" if a == b else f"{a:{digits}}-{b:{digits}}" for a, b in spans
        )
        parts.append(f"{labels[i] + ' at ' if labels[i] else ''}{text} {unit}")
    return "; ".join(parts)


ROWS = 4
"""The most amplitudes a sentence names one by one."""


def limits_sentence(result, name: str) -> str:
    """One or two sentences: which model limits a result passes and where, and whether every
    periodic orbit is stable (its largest Floquet multiplier).

    Parameters
    ----------
    result : DynamicStiffnessResult, EngineResponseResult or OrderResponseResult
        The result.
    name : str
        What the result is, the subject of the sentence ("The one-term hydraulic mount").

    Returns
    -------
    str
        Markdown text, ending with a full stop.
    """
    labels, amps, x, unit, masks, stable = _grid(result)
    n = masks["cavitation"].size
    passed = [
        f"{LIMIT_NAMES[kind]} at {int(masks[kind].sum())} of {n} points "
        f"({_where(labels, amps, x, unit, masks[kind])})"
        for kind in VALIDITY_KINDS
        if masks[kind].any()
    ]
    text = (
        f"{name} passes the model's limits of " + "; ".join(passed)
        if passed
        else f"{name} stays within every model limit at its {n} points"
    )
    top = result.max_multiplier
    if np.all(np.isnan(top)):
        return text + "; linear, it has no periodic orbit to test."
    biggest = float(np.nanmax(top))
    if np.all(stable):
        return text + f"; every periodic orbit is stable (largest multiplier {biggest:.3f})."
    return text + (
        f"; **{int((~stable).sum())} of {n} periodic orbits are unstable** "
        f"({_where(labels, amps, x, unit, ~stable)}; largest multiplier {biggest:.3f})."
    )
