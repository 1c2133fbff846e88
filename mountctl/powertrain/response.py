"""Steady-state order response of the powertrain: its periodic response to each engine order.

For each engine order k at crank speed omega the linear CG response solves

.. math:: \\left(K^*(k\\omega) - (k\\omega)^2 M\\right) \\hat q = \\hat Q

with the mounts' exact complex stiffness K* (hysteretic rubber K (1 + i eta); the hydraulic
mount's exact linear dynamic stiffness, :func:`mountctl.linear_dynamic_stiffness`). The force
each mount transmits to its (fixed) base, in mount axes, is ``f_i = diag(k*_i) R_i^T T(r_i) q``.

With ``amplitude_dependent=True`` the hydraulic mounts' tracks keep their nonlinear loss law:
the response is the periodic steady state of the Lur'e system made of the open LTI block
(:func:`~mountctl.powertrain.powertrain_block` with ``track="open"``, exact hysteretic rubber
at every harmonic) and its channels (:func:`~mountctl.powertrain.powertrain_channels`), solved
by the package's harmonic balance (:func:`mountctl.nonlinear.harmonic_balance.solve_periodic`)
over ``harmonics`` harmonics of each order's frequency. With one harmonic each mount's track
sees its own first harmonic: the one-term equivalent damping of the paper (eq. 7) at every
mount at once. Each engine order is solved on its own (a nonlinear mount does not superpose
orders). An unsteady track (``track_flow="unsteady"``) enters the balance with its exact
Womersley impedance at every harmonic (:func:`mountctl.mount.track_flow.track_elements` on
the plug-flow block), as in the single mount's balance; the blocks' rational fit of it
serves only the causal plant of the Floquet multipliers.

Stability and the model's limits. Each periodic orbit carries its Floquet multipliers (the
causal block, rubber matched at the order's frequency, linearised about the orbit;
:mod:`mountctl.nonlinear.floquet`). Each hydraulic mount carries its first-harmonic chamber
velocity and chamber pressure, and from them the validity numbers of the single mount
(:class:`~mountctl.mount.results.ValidityNumbers`, :func:`~mountctl.mount.results.model_limits`):
in the linear response from the mount's exact linear chamber gain X_c / X and pressure gain
P / X at its own axial deflection X, v_c = i omega (X_c / X) X. The call warns once per kind
of limit passed (:data:`mountctl.warnings.VALIDITY_WARNINGS`), naming the mounts, speeds and
orders, and once for the unstable orbits (:class:`~mountctl.warnings.UnstableOrbitWarning`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import control as ct
import numpy as np

from .._results import runs
from .._validate import harmonics_count, speed_grid
from ..mount.cavitation import CAVITATION_OUTPUT, min_floor_pressure, min_linear_pressure
from ..mount.linear import linear_dynamic_stiffness
from ..mount.results import VALIDITY_KINDS
from ..mount.track_flow import plug_flow_block, track_elements
from ..nonlinear.harmonic_balance import HBOptions, hb_options, solve_periodic
from ..nonlinear.lure import LurePlant
from ..warnings import warn_unstable, warn_validity
from .blocks import CG_INPUTS, powertrain_block, powertrain_channels
from .excitation import EngineExcitation, engine_excitation
from .geometry import COORDINATES
from .model import Powertrain
from .results import OrderResponseResult
from .stiffness import mount_stiffness

__all__ = ["OrderResponseResult", "order_response"]


def order_response(
    powertrain: Powertrain,
    rpm,
    excitation: EngineExcitation | None = None,
    *,
    track="small_amplitude",
    amplitude_dependent: bool = False,
    harmonics: int = 1,
    tol: float | None = None,
    max_iter: int | None = None,
    options: HBOptions | None = None,
) -> OrderResponseResult:
    """Steady-state response of the powertrain to its engine's excitation.

    Parameters
    ----------
    powertrain : Powertrain
        The powertrain on its mounts.
    rpm : array_like
        Crank speeds, rev/min (>= 0; > 0 with ``amplitude_dependent``).
    excitation : EngineExcitation, optional
        Default: :func:`engine_excitation` of the powertrain (second-order inertia loads of
        its crank train, no firing torque).
    track : str or float
        Linear track damping of hydraulic mounts (see :func:`mountctl.track_damping`) for
        the linear response.
    amplitude_dependent : bool
        Keep the hydraulic mounts' nonlinear track losses: the harmonic balance of the
        whole powertrain at each speed (see the module).
    harmonics : int
        Harmonics of each order's frequency balanced (with ``amplitude_dependent``).
    tol : float, optional
        Relative residual tolerance of the harmonic balance (overrides ``options.tol``).
    max_iter : int, optional
        Newton iterations of the harmonic balance (overrides ``options.max_iter``).
    options : HBOptions, optional
        Options of the harmonic-balance solver.

    Returns
    -------
    OrderResponseResult
        With each hydraulic mount's chamber velocity, chamber pressure and validity numbers
        and, amplitude-dependent, the orbits' Floquet multipliers. One warning of
        :data:`mountctl.warnings.VALIDITY_WARNINGS` per kind of limit passed names the mounts
        and their runs of speeds per order (``"mount 'front' at 2400-3000 rpm, order 2"``;
        cavitation of a mount with ``cavitation="model"`` only in the linear response, which
        has no vapour floor); an :class:`~mountctl.warnings.UnstableOrbitWarning` names the
        unstable orbits (``"2400 rpm, order 2 (fold, |multiplier| 1.2)"``).
        :func:`mountctl.warnings.limits_expected` silences the former.

    Examples
    --------
    >>> from mountctl.powertrain import yim2002_powertrain
    >>> res = order_response(yim2002_powertrain("hydraulic"), [600.0, 1200.0])
    >>> res.reynolds.shape  # (orders, speeds, mounts)
    (1, 2, 3)
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    r = speed_grid(rpm, allow_zero=True)
    exc = engine_excitation(powertrain) if excitation is None else excitation
    if not isinstance(exc, EngineExcitation):
        raise ValueError(f"excitation must be an EngineExcitation, got {exc!r}")
    nonlinear = amplitude_dependent and powertrain.frequency_dependent
    if amplitude_dependent and np.any(r <= 0):
        raise ValueError("amplitude_dependent=True needs positive engine speeds (rpm > 0)")
    freq = exc.frequencies(r)
    load = exc.load(r)
    n_o, n_r = freq.shape
    n_m = len(powertrain.mounts)
    if nonlinear:
        opts = _options(options, tol, max_iter)
        h = harmonics_count(harmonics)
        q, force, chamber, sols = _periodic_response(powertrain, exc, r, h, opts)
        mu = [s.floquet_multipliers for s in sols]
        fields = {
            "harmonics": h,
            "options": opts,
            "solutions": sols,
            "floquet_multipliers": None if any(m is None for m in mu) else np.concatenate(mu),
        }
    else:
        q, force, chamber = _linear_response(powertrain, freq.ravel(), load.reshape(-1, 6), track)
        fields = {}
    v_c, p_amp, p_min, p_lin = (None if a is None else a.reshape(n_o, n_r, n_m) for a in chamber)
    res = OrderResponseResult(
        powertrain=powertrain,
        excitation=exc,
        rpm=r,
        orders=exc.orders,
        freq=freq,
        load=load,
        displacement=q.reshape(n_o, n_r, 6),
        mount_force=force.reshape(n_o, n_r, n_m, 3),
        mount_names=powertrain.mount_names,
        track=track,
        amplitude_dependent=amplitude_dependent,
        chamber_velocity=v_c,
        chamber_pressure=p_amp,
        min_pressure=p_min,
        min_linear_pressure=p_lin,
        **fields,
    )
    _warn(res, nonlinear)
    return res


def _warn(res: OrderResponseResult, balanced: bool) -> None:
    """One warning per kind of the mounts' validity passed, naming each mount's runs of
    speeds per order (cavitation of a mount whose vapour floor the balance modelled aside),
    and one for the unstable orbits."""
    validity = res.validity
    for kind in VALIDITY_KINDS:
        mask = validity[kind].copy()
        if kind == "cavitation" and balanced:
            floor = [getattr(mt.stiffness, "cavitation", "flag") == "model" for mt in
                     res.powertrain.mounts]  # fmt: skip
            mask[..., np.asarray(floor, bool)] = False
        count = int(np.count_nonzero(mask))
        if count:
            warn_validity(kind, _runs(res, mask), "order_response", stacklevel=4, count=count,
                          runs=True, unit="(mount, speed, order) point(s)")  # fmt: skip
    bad = np.argwhere(~res.stable)
    kind, top = res.instability, res.max_multiplier
    warn_unstable(
        [f"{res.rpm[j]:g} rpm, order {res.orders[o]:g} ({kind[o, j]}, |multiplier| "
         f"{top[o, j]:.3g})" for o, j in bad[:5]],
        "order_response", stacklevel=4, count=len(bad),
    )  # fmt: skip


def _runs(res: OrderResponseResult, mask) -> list[str]:
    """The runs of neighbouring speeds where ``mask`` (n_orders, n_rpm, n_mounts), per mount
    and order, as text: ``"mount 'front' at 2400-3000 rpm (order 2)"``."""
    return [
        f"mount {name!r} at {speeds} (order {order:g})"
        for m, name in enumerate(res.mount_names)
        for o, order in enumerate(res.orders)
        for speeds in runs(res.rpm, mask[o, :, m], "rpm")
    ]


def _linear_response(pt: Powertrain, freq, loads, track):
    """CG response (n_f, 6) and mount forces (n_f, n_m, 3), one batched complex solve, and
    each hydraulic mount's chamber (:func:`_linear_chambers`)."""
    safe = np.where(freq > 0, freq, 1e-9)
    local = np.stack([mount_stiffness(mt, safe, track=track) for mt in pt.mounts], axis=1)
    trans = np.array([mt.transform for mt in pt.mounts])  # (n_m, 3, 6)
    k = np.einsum("mai,fma,maj->fij", trans, local, trans)
    z = k - ((2 * math.pi * freq) ** 2)[:, None, None] * pt.mass_matrix()[None]
    q = np.linalg.solve(z, loads[..., None])[..., 0]
    deflection = np.einsum("mai,fi->fma", trans, q)
    return q, local * deflection, _linear_chambers(pt, freq, safe, deflection[..., 2], track)


def _linear_chambers(pt: Powertrain, freq, safe, axial, track):
    """Each hydraulic mount's chamber in the linear response, from its exact linear chamber
    gain X_c / X and pressure gain P / X at its axial deflection X (n_f, n_m): the chamber
    velocity i omega X_c, the pressure amplitude |P| and minimum absolute pressure
    p_s - |P| (linear chamber law), each (n_f, n_m); zero velocity and pressure amplitude,
    NaN minimum pressure, for a mount without a chamber; no linear minimum (None)."""
    n_f, n_m = axial.shape
    v_c = np.zeros((n_f, n_m), complex)
    p_amp, p_min = np.zeros((n_f, n_m)), np.full((n_f, n_m), np.nan)
    for m, mt in enumerate(pt.mounts):
        if not mt.frequency_dependent:
            continue
        lin = linear_dynamic_stiffness(mt.stiffness, safe, track=track)
        v_c[:, m] = 2j * math.pi * freq * lin.chamber_gain[0] * axial[:, m]
        p = lin.pressure_gain[0] * axial[:, m]
        p_amp[:, m] = np.abs(p)
        p_min[:, m] = min_linear_pressure(mt.stiffness, np.stack([np.zeros(n_f), p], -1))
    return v_c, p_amp, p_min, None


def _options(options, tol, max_iter) -> HBOptions:
    opts = hb_options(options)
    change = {k: v for k, v in (("tol", tol), ("max_iter", max_iter)) if v is not None}
    return replace(opts, **change) if change else opts


def _with_constant_load(sys: ct.StateSpace) -> ct.StateSpace:
    """The block with a second set of CG inputs ``<input>_constant`` (the same columns)."""
    cols = [sys.input_labels.index(s) for s in CG_INPUTS]
    return ct.ss(
        sys.A, np.hstack([sys.B, sys.B[:, cols]]), sys.C, np.hstack([sys.D, sys.D[:, cols]]),
        inputs=[*sys.input_labels, *(f"{s}_constant" for s in CG_INPUTS)],
        outputs=sys.output_labels, states=sys.state_labels, name=sys.name,
    )  # fmt: skip


def _periodic_response(pt: Powertrain, exc: EngineExcitation, rpm, harmonics, options):
    """Harmonic balance of the open powertrain block, one engine order at a time.

    The order-k load ``Q = P omega^2 + C`` (inertia and firing parts) is the scalar excitation
    W = 1 at the order's frequency Omega = k omega: the inertia part enters the CG inputs as
    its second time derivative, -(P / k^2) (i Omega)^2 W, the constant part a second set of
    CG inputs. Returns the first harmonics of the CG coordinates (n_o n_r, 6) and of the mount
    forces (n_o n_r, n_m, 3), the mounts' chambers (:func:`_balanced_chambers`, (n_o n_r,
    n_m) each) and the solutions.
    """
    mounts = pt.mount_names
    hyd = [m.name for m in pt.mounts if m.frequency_dependent]
    outputs = list(COORDINATES) + [f"f{a}_{n}" for n in mounts for a in "uvw"]
    outputs += [f"p_chamber_{n}" for n in hyd]
    channels = [ch for _, ch in powertrain_channels(pt)]
    # an unsteady track: the plug-flow block and the exact Womersley impedance per harmonic,
    # the blocks' rational fit of it only in the causal plant of the Floquet multipliers
    elements = [e for mt in pt.mounts if mt.frequency_dependent
                for e in track_elements(mt.stiffness, mt.name)]  # fmt: skip
    plug = pt if not elements else replace(
        pt, mounts=tuple(replace(mt, stiffness=plug_flow_block(mt.stiffness)) for mt in pt.mounts)
    )  # fmt: skip
    blocks = {}

    def build(f_ref, constant, system=plug):
        if (f_ref, system is plug) not in blocks:
            blocks[f_ref, system is plug] = powertrain_block(
                system, track="open", rubber="viscous", reference_frequency=f_ref
            )  # exact hysteresis: matched at each harmonic by the plant
        block = blocks[f_ref, system is plug]
        return _with_constant_load(block) if constant else block

    forcing = np.zeros((1, rpm.size, 2), complex)
    forcing[..., 1] = 1.0
    qs, fs, cs, sols = [], [], [], []
    for k, per, const in zip(exc.orders, exc.per_omega2, exc.constant, strict=True):
        spec = {s: (2, -per[i] / k**2) for i, s in enumerate(CG_INPUTS)}
        has_constant = bool(np.any(const != 0))
        if has_constant:
            spec |= {f"{s}_constant": (0, const[i]) for i, s in enumerate(CG_INPUTS)}
        plant = LurePlant(
            lambda f_ref, c=has_constant: build(f_ref, c),
            excitation=spec,
            channels=channels,
            outputs=outputs,
            elements=elements,
        )
        causal = None
        if elements:
            causal = LurePlant(
                lambda f_ref, c=has_constant: build(f_ref, c, pt),
                excitation=spec, channels=channels, outputs=outputs,
            )  # fmt: skip
        where = lambda ia, jf, k=k: f"{rpm[jf]:g} rpm, order {k}"  # noqa: E731
        sol = solve_periodic(plant, k * rpm / 60.0, forcing, harmonics, options, describe=where,
                             linear=causal)  # fmt: skip
        z = sol.z[0, :, 1]  # first harmonic, (n_r, n_z)
        qs.append(z[:, :6])
        fs.append(z[:, 6 : 6 + 3 * len(mounts)].reshape(rpm.size, len(mounts), 3))
        cs.append(_balanced_chambers(pt, sol, channels, 6 + 3 * len(mounts)))
        sols.append(sol)
    chambers = tuple(None if c[0] is None else np.concatenate(c) for c in zip(*cs, strict=True))
    return np.concatenate(qs), np.concatenate(fs), chambers, tuple(sols)


def _balanced_chambers(pt: Powertrain, sol, channels, first_pressure: int):
    """Each hydraulic mount's chamber on the balanced orbits of one order, (n_r, n_m) each:
    the first harmonic of the chamber velocity (the track channel's input ``v_chamber_n``),
    the first-harmonic pressure amplitude (``p_chamber_n``, performance output
    ``first_pressure`` on), the minimum absolute pressure over the cycle and, when a mount's
    vapour floor is modelled (``cavitation="model"``), the minimum of its linear chamber law
    (NaN for the other mounts; None when no mount has it). Zero velocity and pressure
    amplitude, NaN pressures, for a mount without a chamber."""
    outs = [c.output for c in channels]
    n_r, n_m = sol.z.shape[1], len(pt.mounts)
    v_c = np.zeros((n_r, n_m), complex)
    p_amp, p_min, p_lin = np.zeros((n_r, n_m)), np.full((n_r, n_m), np.nan), None
    k = first_pressure
    for m, mt in enumerate(pt.mounts):
        if not mt.frequency_dependent:
            continue
        v_c[:, m] = sol.y[0, :, 1, outs.index(f"v_chamber_{mt.name}")]
        p_amp[:, m] = np.abs(sol.z[0, :, 1, k])
        if mt.stiffness.cavitation == "model":
            p_linear = sol.y[0, :, :, outs.index(f"{CAVITATION_OUTPUT}_{mt.name}")]
            p_lin = np.full((n_r, n_m), np.nan) if p_lin is None else p_lin
            p_lin[:, m] = min_linear_pressure(mt.stiffness, p_linear)
            p_min[:, m] = min_floor_pressure(mt.stiffness, p_linear)
        else:
            p_min[:, m] = min_linear_pressure(mt.stiffness, sol.z[0, :, :, k])
        k += 1
    return v_c, p_amp, p_min, p_lin
