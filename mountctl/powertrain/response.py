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
orders).
"""

from __future__ import annotations

import math
from dataclasses import replace

import control as ct
import numpy as np

from .._validate import harmonics_count, speed_grid
from ..nonlinear.harmonic_balance import HBOptions, hb_options, solve_periodic
from ..nonlinear.lure import LurePlant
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
    fields = {}
    if nonlinear:
        opts = _options(options, tol, max_iter)
        h = harmonics_count(harmonics)
        q, force, sols = _periodic_response(powertrain, exc, r, h, opts)
        fields = {"harmonics": h, "options": opts, "solutions": sols}
    else:
        q, force = _linear_response(powertrain, freq.ravel(), load.reshape(-1, 6), track)
    return OrderResponseResult(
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
        **fields,
    )


def _linear_response(pt: Powertrain, freq, loads, track):
    """CG response (n_f, 6) and mount forces (n_f, n_m, 3), one batched complex solve."""
    safe = np.where(freq > 0, freq, 1e-9)
    local = np.stack([mount_stiffness(mt, safe, track=track) for mt in pt.mounts], axis=1)
    trans = np.array([mt.transform for mt in pt.mounts])  # (n_m, 3, 6)
    k = np.einsum("mai,fma,maj->fij", trans, local, trans)
    z = k - ((2 * math.pi * freq) ** 2)[:, None, None] * pt.mass_matrix()[None]
    q = np.linalg.solve(z, loads[..., None])[..., 0]
    return q, local * np.einsum("mai,fi->fma", trans, q)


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
    forces (n_o n_r, n_m, 3), and the solutions.
    """
    mounts = pt.mount_names
    outputs = list(COORDINATES) + [f"f{a}_{n}" for n in mounts for a in "uvw"]
    channels = [ch for _, ch in powertrain_channels(pt)]
    blocks = {}

    def build(f_ref, constant):
        if f_ref not in blocks:
            blocks[f_ref] = powertrain_block(
                pt, track="open", rubber="viscous", reference_frequency=f_ref
            )  # exact hysteresis: matched at each harmonic by the plant
        return _with_constant_load(blocks[f_ref]) if constant else blocks[f_ref]

    forcing = np.zeros((1, rpm.size, 2), complex)
    forcing[..., 1] = 1.0
    qs, fs, sols = [], [], []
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
        )
        where = lambda ia, jf, k=k: f"{rpm[jf]:g} rpm, order {k}"  # noqa: E731
        sol = solve_periodic(plant, k * rpm / 60.0, forcing, harmonics, options, describe=where)
        z = sol.z[0, :, 1]  # first harmonic, (n_r, n_z)
        qs.append(z[:, :6])
        fs.append(z[:, 6:].reshape(rpm.size, len(mounts), 3))
        sols.append(sol)
    return np.concatenate(qs), np.concatenate(fs), tuple(sols)
