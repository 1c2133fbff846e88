"""Steady-state forced response of the powertrain to the engine excitation.

For each engine order k at crank speed omega the CG response solves

.. math:: \\left(K^*(k\\omega) - (k\\omega)^2 M\\right) \\hat q = \\hat Q

with the mounts' exact complex stiffness K* (hysteretic rubber K (1 + i eta); the hydraulic
mount's exact linear dynamic stiffness, :func:`mountctl.frequency.linear_dynamic_stiffness`).
The force each mount transmits to its (fixed) base, in mount axes, is
``f_i = diag(k*_i) R_i^T T(r_i) q``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .excitation import EngineExcitation, _rpm, engine_excitation
from .model import Powertrain

__all__ = ["ForcedResponseResult", "forced_response"]


@dataclass(frozen=True)
class ForcedResponseResult:
    """Steady-state response to an engine excitation, one engine order at a time.

    Attributes
    ----------
    powertrain : Powertrain
    excitation : EngineExcitation
    rpm : ndarray (n_rpm,)
        Crank speeds, rev/min.
    orders : ndarray (n_orders,)
    freq : ndarray (n_orders, n_rpm)
        Excitation frequencies, Hz.
    load : ndarray (n_orders, n_rpm, 6), complex
        Generalized load at the CG (N, N m).
    displacement : ndarray (n_orders, n_rpm, 6), complex
        CG displacement (m) and rotation (rad).
    mount_force : ndarray (n_orders, n_rpm, n_mounts, 3), complex
        Force on each mount's base along its axes u, v, w, N.
    mount_names : list of str
    track : str or float
        The linear track damping used for hydraulic mounts.
    """

    powertrain: Powertrain
    excitation: EngineExcitation
    rpm: np.ndarray
    orders: np.ndarray
    freq: np.ndarray
    load: np.ndarray
    displacement: np.ndarray
    mount_force: np.ndarray
    mount_names: list
    track: object = "small_amplitude"

    @property
    def acceleration(self) -> np.ndarray:
        """CG acceleration amplitudes (m/s^2, rad/s^2), -omega^2 q, like ``displacement``."""
        w = 2 * math.pi * self.freq
        return -(w**2)[..., None] * self.displacement

    @property
    def mount_force_magnitude(self) -> np.ndarray:
        """|f| per order, speed, mount and axis, N."""
        return np.abs(self.mount_force)

    @property
    def total_transmitted_force(self) -> np.ndarray:
        """Amplitude of the sum of all mounts' forces on the base (powertrain axes), N.

        Shape (n_orders, n_rpm, 3).
        """
        rot = np.array([m.rotation for m in self.powertrain.mounts])
        glob = np.einsum("mij,ormj->ormi", rot, self.mount_force)
        return np.abs(glob.sum(axis=2))

    def mount(self, name: str) -> np.ndarray:
        """Complex force (n_orders, n_rpm, 3) on the base of the mount ``name``, N."""
        if name not in self.mount_names:
            raise ValueError(f"no mount {name!r}; mounts: {self.mount_names}")
        return self.mount_force[:, :, self.mount_names.index(name)]


def forced_response(
    powertrain: Powertrain,
    rpm,
    excitation: EngineExcitation | None = None,
    *,
    track="small_amplitude",
) -> ForcedResponseResult:
    """Steady-state response of the powertrain to its engine's excitation.

    Parameters
    ----------
    powertrain : Powertrain
    rpm : array_like
        Crank speeds, rev/min.
    excitation : EngineExcitation, optional
        Default: :func:`engine_excitation` of the powertrain (second-order inertia loads of
        its crank train, no firing torque).
    track : str or float
        Linear track damping of hydraulic mounts (see :func:`mountctl.track.track_damping`).

    Returns
    -------
    ForcedResponseResult
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    r = _rpm(rpm)
    exc = engine_excitation(powertrain) if excitation is None else excitation
    if not isinstance(exc, EngineExcitation):
        raise ValueError(f"excitation must be an EngineExcitation, got {exc!r}")
    freq = exc.frequencies(r)
    load = exc.load(r)
    m = powertrain.mass_matrix()
    n_o, n_r = freq.shape
    f_flat = freq.ravel()
    safe = np.where(f_flat > 0, f_flat, 1e-9)
    local = np.stack(
        [mt.local_stiffness(safe, track=track) for mt in powertrain.mounts], axis=1
    )  # (n_f, n_m, 3)
    trans = np.array([mt.transform for mt in powertrain.mounts])  # (n_m, 3, 6)
    k = np.einsum("mai,fma,maj->fij", trans, local, trans)
    w2 = (2 * math.pi * f_flat) ** 2
    z = k - w2[:, None, None] * m[None]
    q = np.linalg.solve(z, load.reshape(-1, 6)[..., None])[..., 0]
    defl = np.einsum("mai,fi->fma", trans, q)
    force = local * defl
    return ForcedResponseResult(
        powertrain=powertrain,
        excitation=exc,
        rpm=r,
        orders=exc.orders,
        freq=freq,
        load=load,
        displacement=q.reshape(n_o, n_r, 6),
        mount_force=force.reshape(n_o, n_r, len(powertrain.mounts), 3),
        mount_names=powertrain.mount_names,
        track=track,
    )
