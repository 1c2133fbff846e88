r"""Nonlinear time simulation of the vehicle models: the mounts' laws closed in compiled code.

A vehicle built with ``track="open"`` is a Lur'e system (:mod:`mountctl.nonlinear.lure`),

.. math::

    \dot x = A x + B_s s(t) + B_e F(t) + B_n \varphi(C_n x + D_{ns} s + D_{ne} F),

with the sampled inputs s (cubic spline), the engine force F (exact) and the channel laws phi
(the track's loss force of eq. 5 in chamber coordinates, the decoupler cage):
:func:`~mountctl.nonlinear.lure.lure_partition` splits the python-control system into these
matrices, the excitation w = (s, F) and the channels u = phi(y). This is exact about static
equilibrium: the laws depend on the chamber velocity and the decoupler plate position, which
are both zero there.

:func:`simulate_nonlinear`
    CasADi builds the right-hand side, generated to C and compiled once per model (cached on
    disk; CasADi's virtual machine without a C compiler). By default the explicit
    Dormand–Prince 5(4) pair steps it on the output grid, refining each output interval until
    every substep passes the local error test (:mod:`~mountctl.vehicle.explicit`); stiff
    models change to SUNDIALS CVODES (BDF, with the exact Jacobian) over the whole time grid
    in one call (:mod:`~mountctl.vehicle.implicit`).
:func:`nonlinear_iosys`
    the same model and excitation as a ``control.nlsys`` with a Python right-hand side, the
    reference for tests and benchmarks (``control.input_output_response``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import control as ct
import numpy as np

from .._validate import time_grid
from ..engine.drive import EngineDrive
from ..mount.channels import block_channels
from ..mount.params import HydraulicMount, RubberMount
from ..nonlinear.lure import LurePartition, lure_partition
from ._assembly import open_channel_inputs, open_mount_names
from .explicit import integrate_explicit
from .implicit import _excitation_blocks, implicit_states
from .results import (
    SimulationOptions,
    VehicleResponseData,
    _recorded_mounts,
    _time_response,
    _warn_cavitation,
)
from .sampled_inputs import _input_splines, _sampled_inputs

__all__ = ["nonlinear_iosys", "simulate_nonlinear"]

AUTO_SUBSTEPS = 64
"""Under ``integrator="auto"``, the substeps of one output interval that the explicit scheme
may always take; beyond them (and below :data:`AUTO_MIN_STEP`) the simulation changes to
CVODES (BDF)."""

AUTO_MIN_STEP = 1e-3 / 64
"""Under ``integrator="auto"``, the smallest substep (s) of the explicit scheme on an output
interval of more than :data:`AUTO_SUBSTEPS` substeps: a model that needs smaller steps is stiff
(a decoupler's cage) and goes to CVODES; a coarse output grid that only needs more substeps
per interval stays explicit (cheaper there, and some 1000 times closer to the converged
answer at the same tolerances)."""


def _mount_map(system, mounts) -> dict:
    """The mounts by block name: one set for every open mount, or the builder's record."""
    if mounts is None:
        return _recorded_mounts(system)
    if isinstance(mounts, HydraulicMount | RubberMount):
        names = open_mount_names(system)
        if not names and isinstance(mounts, HydraulicMount):
            raise ValueError(
                f"system {system.name!r} has no open mount channel for the hydraulic mount's "
                f"nonlinear track law: build it with track='open'"
            )
        return dict.fromkeys(names, mounts)
    if not isinstance(mounts, Mapping):
        raise ValueError(
            f"mounts must map mount names to parameters (or be one parameter set), got {mounts!r}"
        )
    return dict(mounts)


def _partition(system, mounts, sampled: list, engine_input) -> LurePartition:
    """The Lur'e partition of a vehicle: excitation (sampled inputs, engine force), channels."""
    labels_in, labels_out = system.input_labels, system.output_labels
    channels, opened = [], set(open_mount_names(system))
    for name, params in _mount_map(system, mounts).items():
        if isinstance(params, RubberMount) or (mounts is None and name not in opened):
            continue  # linear in the system: a rubber mount, a recorded mount's closed track
        if not isinstance(params, HydraulicMount):
            raise ValueError(f"mounts[{name!r}] must be a mount parameter set, got {params!r}")
        for ch in block_channels(params, name):
            if ch.input not in labels_in or ch.output not in labels_out:
                raise ValueError(
                    f"system {system.name!r} has no open channel {ch.input!r}/{ch.output!r} "
                    f"for mount {name!r}: build it with track='open'"
                )
            channels.append(ch)
    missing = sorted(set(open_channel_inputs(system)) - {c.input for c in channels})
    if missing:
        raise ValueError(
            f"open channels {missing} have no mount parameters: give mounts={{name: params}} "
            f"for the open mounts {open_mount_names(system)}"
        )
    excitation = [*sampled, *([engine_input] if engine_input is not None else [])]
    part = lure_partition(system, excitation=excitation, channels=channels)
    if part.algebraic_loop:
        raise ValueError("the channel outputs feed through directly from the channel inputs")
    return part


def _excitation(system, time, mounts, road, inputs, engine):
    """The output times, the sampled inputs at them (by input name) and the Lur'e partition
    with that excitation: the set-up both :func:`simulate_nonlinear` and
    :func:`nonlinear_iosys` start from."""
    t = time_grid(time)
    given = _sampled_inputs(system, t, road, inputs, engine)
    return t, given, _partition(system, mounts, list(given), engine.input if engine else None)


def _channel_forces(part: LurePartition, x, s, f) -> np.ndarray:
    """The channel laws phi(y), y = C_n x + D_ns s + D_ne F, at one time or along a grid.

    ``x`` is (n_x,) or (n_x, n_t), ``s`` the sampled inputs (n_s,) or (n_s, n_t), ``f`` the
    engine force (scalar or (n_t,)) or ``None``; returns (n_channels,) or (n_channels, n_t).
    """
    _, _, d_ns, d_ne = _excitation_blocks(part, len(s))
    y = part.c_y @ x
    for k in range(len(s)):
        y = y + np.multiply.outer(d_ns[:, k], s[k])
    if f is not None:
        y = y + np.multiply.outer(d_ne[:, 0], f)
    return np.array([np.asarray(law(y[k]), dtype=float) for k, law in enumerate(part.laws)])


def _full_inputs(system, part, t, given, engine, x):
    """Input matrix (n_inputs, n_time) including the channel forces on the trajectory."""
    labels = system.input_labels
    u = np.zeros((len(labels), t.size))
    for name, arr in given.items():
        u[labels.index(name)] = arr
    force = None
    if engine is not None:
        fe = engine.force(t - t[0])
        u[labels.index(engine.input)] = fe
        force = (engine.input, fe)
    if part.channels:
        phi = _channel_forces(part, x, list(given.values()), force[1] if force else None)
        u[list(part.channel_input_index)] = phi
    return u, force


def simulate_nonlinear(
    system,
    time,
    *,
    mounts=None,
    road: Mapping | None = None,
    engine: EngineDrive | None = None,
    inputs: Mapping | None = None,
    options: SimulationOptions | None = None,
) -> VehicleResponseData:
    """Nonlinear time response: the mounts' loss laws closed in a compiled integrator.

    .. math::

        \\dot x = A x + B_s s(t) + B_e F(t) + B_n \\varphi(C_n x + D_{ns} s + D_{ne} F)

    with the sampled inputs s (cubic spline), the engine force F (exact) and the channel laws
    phi (the track's loss force of eq. 5 in chamber coordinates, the decoupler cage).

    Parameters
    ----------
    system : control.StateSpace
        A vehicle built with ``track="open"`` (channels ``f_track_{mount}`` and
        ``v_chamber_{mount}``); a system without channels is integrated as it is.
    time : array_like
        Uniformly spaced output times, s.
    mounts : mapping of str to mount parameters, or one mount parameter set, optional
        The parameters of each open mount by block name: ``{"mount": params}`` for the
        quarter car and :func:`~mountctl.vehicle.engine_on_mount`,
        ``dict.fromkeys(mount_names(n), params)`` (``mount1 ...``) for the half car,
        ``{m.name: m.stiffness for m in powertrain.mounts}`` for the full vehicle. One
        parameter set applies to every open mount of ``system`` (a hydraulic one needs at
        least one, else ``ValueError``). ``None`` (default): the mounts the builder recorded
        (``system.params["mounts"]``: every builder of :mod:`mountctl.vehicle` records its
        mounts, whatever the track; the nonlinear laws close the open ones), none if it
        recorded none.
    road : mapping of str to array, optional
        Road heights (m) at the ``time`` points by input name, e.g. from
        :func:`mountctl.road.road_inputs`.
    engine : EngineDrive, optional
        The engine's shaking force, generated exactly inside the integrator.
    inputs : mapping of str to array, optional
        Any other sampled inputs (SI units of each input).
    options : SimulationOptions, optional
        Integrator and tolerances (default ``SimulationOptions()``).

    Returns
    -------
    VehicleResponseData
        A ``control.TimeResponseData`` with named signals; ``options`` records the solver,
        the tolerances, the number of steps and right-hand side evaluations; ``mounts`` the
        mounts (``mounts``, else the builder's record), whose track flow
        :meth:`~mountctl.vehicle.results.VehicleResponseData.validity` judges against the
        model's limits.

    Warns
    -----
    CavitationWarning
        A hydraulic mount's chamber (``cavitation="flag"``) goes below the vapour pressure
        in the record: one warning naming the mounts, with the line of
        :meth:`~mountctl.vehicle.results.VehicleResponseData.validity`, which then does not
        repeat it (the response's ``cavitation_warned``). The other limits are reported by
        ``validity()`` only.

    Examples
    --------
    The quarter car with the engine on the hydraulic mount over a 2 cm bump:

    >>> from dataclasses import asdict
    >>> import numpy as np
    >>> from mountctl import presets, road, vehicle
    >>> mount = presets.yim2002_mount()
    >>> qc = vehicle.quarter_car(**asdict(vehicle.default_quarter_car()),
    ...                          engine=presets.yim2002_engine(), mount=mount, track="open")
    >>> t = np.arange(0.0, 1.0, 2e-3)
    >>> z = road.road_inputs(road.Bump(0.02, 0.5), t, road.PAPER_SPEED)
    >>> res = simulate_nonlinear(qc, t, mounts=mount, road=z)  # = mounts={"mount": mount}
    >>> res.method, bool(res.peak("a_engine") > 0.0)
    ('nonlinear', True)
    """
    options = options or SimulationOptions()
    if not isinstance(options, SimulationOptions):
        raise ValueError(f"options must be SimulationOptions, got {options!r}")
    t, given, part = _excitation(system, time, mounts, road, inputs, engine)
    x, details = None, {}
    if options.integrator in ("auto", "dopri5"):
        limit = options.max_num_steps
        if options.integrator == "auto":
            limit = max(AUTO_SUBSTEPS, math.floor((t[1] - t[0]) / AUTO_MIN_STEP))
        try:
            run = integrate_explicit(part, t, given, engine, options, max_substeps=limit)
        except RuntimeError as exc:
            if options.integrator == "dopri5":
                raise RuntimeError(f"the nonlinear simulation of {system.name!r}: {exc}") from exc
            details["explicit"] = str(exc)
        else:
            x = run.states
            details.update(
                solver="dopri5 (compiled, refined output interval)",
                steps=run.substeps,
                rhs_evaluations=run.rhs_evaluations,
                max_substeps=run.max_substeps,
                error_estimate=run.error_estimate,
            )
    if x is None:
        try:
            x, stats = implicit_states(system, part, t, given, engine, options)
        except (ValueError, RuntimeError) as exc:
            if "explicit" not in details:
                raise
            why = f"{exc} (before it, the explicit scheme: {details['explicit']})"
            raise type(exc)(why) from exc
        details.update(stats)
    if not np.all(np.isfinite(x)):
        raise RuntimeError(f"the nonlinear simulation of {system.name!r} diverged")
    u_full, _ = _full_inputs(system, part, t, given, engine, x)
    res = _time_response(
        system,
        t,
        x,
        u_full,
        "nonlinear",
        {"reltol": options.reltol, "abstol": options.abstol, **details},
        _mount_map(system, mounts),
    )
    res.cavitation_warned = _warn_cavitation(res)
    return res


def nonlinear_iosys(
    system,
    time,
    *,
    mounts=None,
    road: Mapping | None = None,
    engine: EngineDrive | None = None,
    inputs: Mapping | None = None,
    name: str | None = None,
) -> ct.NonlinearIOSystem:
    """The model of :func:`simulate_nonlinear` as a ``control.nlsys`` with a Python RHS.

    The same A, B, C, D, laws and excitation (the sampled inputs' cubic spline on ``time``
    and the engine force are generated inside the update function, so the system has no
    inputs): the reference for tests and benchmarks, simulated by
    ``control.input_output_response(sys, time - time[0])``.

    Parameters
    ----------
    system : control.StateSpace
        As :func:`simulate_nonlinear`.
    time : array_like
        Uniformly spaced times of the sampled inputs, s.
    mounts : mapping of str to mount parameters, or one mount parameter set, optional
        As :func:`simulate_nonlinear`.
    road, inputs : mapping of str to array, optional
        Sampled inputs at the ``time`` points (road heights in m), as
        :func:`simulate_nonlinear`.
    engine : EngineDrive, optional
        The engine's shaking force.
    name : str, optional
        System name (default ``<system>_nlsys``).

    Returns
    -------
    control.NonlinearIOSystem
        No inputs; the outputs and states of ``system``.
    """
    t, given, part = _excitation(system, time, mounts, road, inputs, engine)
    b_s, b_e, _, _ = _excitation_blocks(part, len(given))
    splines = _input_splines(t, given)
    labels = system.input_labels
    sampled = list(given)
    i_s = [labels.index(s) for s in sampled]
    i_e = labels.index(engine.input) if engine else None
    i_n = list(part.channel_input_index)
    c, d = np.asarray(system.C), np.asarray(system.D)
    b_e = b_e[:, 0] if engine is not None else None

    def excitation(tt, x):
        s = np.array([float(splines[n](tt)) for n in sampled])
        f = float(engine.force(tt)) if engine is not None else 0.0
        phi = _channel_forces(part, x, s, f if engine is not None else None)
        return s, f, phi

    def updfcn(tt, x, u, params):
        s, f, phi = excitation(tt, x)
        dx = part.a @ x
        if s.size:
            dx = dx + b_s @ s
        if phi.size:
            dx = dx + part.b_u @ phi
        if engine is not None:
            dx = dx + b_e * f
        return dx

    def outfcn(tt, x, u, params):
        s, f, phi = excitation(tt, x)
        full = np.zeros(len(labels))
        full[i_s] = s
        if engine is not None:
            full[i_e] = f
        full[i_n] = phi
        return c @ x + d @ full

    return ct.nlsys(
        updfcn,
        outfcn,
        inputs=0,
        outputs=list(system.output_labels),
        states=list(system.state_labels),
        name=name or f"{system.name}_nlsys",
    )
