"""Steady-state forced response of the powertrain to the engine excitation.

For each engine order k at crank speed omega the CG response solves

.. math:: \\left(K^*(k\\omega) - (k\\omega)^2 M\\right) \\hat q = \\hat Q

with the mounts' exact complex stiffness K* (hysteretic rubber K (1 + i eta); the hydraulic
mount's exact linear dynamic stiffness, :func:`mountctl.frequency.linear_dynamic_stiffness`).
The force each mount transmits to its (fixed) base, in mount axes, is
``f_i = diag(k*_i) R_i^T T(r_i) q``.

With ``amplitude_dependent=True`` each hydraulic mount's axial stiffness is its one-term
harmonic-balance stiffness at its own axial deflection amplitude
(:func:`mountctl.dynamic_stiffness` with ``amplitude``), iterated to consistency at every speed
(fixed point on the log amplitudes with Anderson(1) acceleration): with one harmonic this is the
harmonic balance of the whole powertrain (each mount's nonlinear track sees only its own
harmonic deflection). Each engine order is then solved on its own (a nonlinear mount does not
superpose orders).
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
    amplitude_dependent : bool
        True if the hydraulic mounts were evaluated at their own amplitudes (harmonic balance).
    iterations : int
        Consistency iterations (amplitude-dependent only).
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
    amplitude_dependent: bool = False
    iterations: int = 0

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
    amplitude_dependent: bool = False,
    harmonics: int = 1,
    tol: float = 1e-8,
    max_iter: int = 50,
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
    amplitude_dependent : bool
        Evaluate each hydraulic mount at its own axial deflection amplitude (harmonic balance,
        ``harmonics``), iterated to consistency at each speed (rpm > 0).
    harmonics : int
        Harmonics of the mounts' harmonic balance.
    tol : float
        Relative tolerance on the mount amplitudes of that iteration.
    max_iter : int
        Iterations before giving up (raises ``RuntimeError``).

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
    if amplitude_dependent and np.any(r <= 0):
        raise ValueError("amplitude_dependent=True needs positive engine speeds (rpm > 0)")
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
    loads = load.reshape(-1, 6)

    w2 = (2 * math.pi * f_flat) ** 2

    def solve(loc, idx):
        k = np.einsum("mai,fma,maj->fij", trans, loc, trans)
        z = k - w2[idx, None, None] * m[None]
        q = np.linalg.solve(z, loads[idx][..., None])[..., 0]
        return q, np.einsum("mai,fi->fma", trans, q)

    everything = np.arange(f_flat.size)
    q, defl = solve(local, everything)
    n_iter = 0
    hyd = [i for i, mt in enumerate(powertrain.mounts) if mt.frequency_dependent]
    if amplitude_dependent and hyd:
        n_iter = _amplitude_iteration(
            powertrain, hyd, local, q, defl, solve, f_flat, harmonics, tol, max_iter
        )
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
        amplitude_dependent=amplitude_dependent,
        iterations=n_iter,
    )


def _amplitude_iteration(pt, hyd, local, q, defl, solve, freq, harmonics, tol, max_iter):
    """Fixed point of the hydraulic mounts' axial amplitudes, in place; returns iterations.

    x = log(amplitudes) per speed; G(x) = log of the amplitudes the response to the stiffness
    at exp(x) gives. Anderson(1) per speed, on the speeds not yet converged.
    """
    floor = 1e-12

    def g_map(x, idx):
        for j, i in enumerate(hyd):
            local[idx, i, 2] = _hb_stiffness(pt.mounts[i].stiffness, freq[idx], np.exp(x[:, j]),
                                             harmonics)  # fmt: skip
        qi, di = solve(local[idx], idx)
        q[idx], defl[idx] = qi, di
        return np.log(np.maximum(np.abs(di[:, hyd, 2]), floor))

    x = np.log(np.maximum(np.abs(defl[:, hyd, 2]), floor))
    active = np.arange(freq.size)
    prev = None  # (x_prev, g_prev) on the active set
    n = 0
    while active.size:
        if n >= max_iter:
            raise RuntimeError(
                f"the hydraulic mounts' amplitudes did not converge in {max_iter} iterations "
                f"at {active.size} engine speed(s), e.g. {freq[active[0]]:.4g} Hz"
            )
        xa = x[active]
        ga = g_map(xa, active)
        n += 1
        res = ga - xa
        done = np.max(np.abs(res), axis=1) <= tol  # relative change of the amplitudes
        new = ga.copy()
        if prev is not None:
            dx_res = res - (prev[1] - prev[0])
            den = np.einsum("ij,ij->i", dx_res, dx_res)
            gamma = np.where(den > 0, np.einsum("ij,ij->i", res, dx_res) / np.where(
                den > 0, den, 1.0), 0.0)  # fmt: skip
            new = ga - gamma[:, None] * (ga - prev[1])
        x[active] = np.where(done[:, None], ga, new)
        keep = ~done
        prev = (xa[keep], ga[keep])
        active = active[keep]
    return n


def _hb_stiffness(mount, freq, amplitude, harmonics, chunk: int = 20):
    """Axial HB stiffness at matched (frequency, amplitude) pairs, N/m (n,)."""
    from ..mount.stiffness import dynamic_stiffness

    out = np.empty(freq.size, dtype=complex)
    amp = np.maximum(amplitude, 1e-12)
    for start in range(0, freq.size, chunk):
        sl = slice(start, start + chunk)
        res = dynamic_stiffness(mount, freq[sl], amplitude=amp[sl], harmonics=harmonics)
        out[sl] = np.diagonal(res.stiffness)
    return out
