"""Engine excitation of an in-line four: exact crank-slider inertia series and a firing order.

At constant crank speed omega every inertia load of the crank train scales with omega^2, so the
loads are stored per omega^2 as Fourier coefficients in engine orders k (cycles per crank
revolution), real signals ``F(t) = omega^2 Re sum_k F_k exp(i k omega t)`` (phasors
e^{+i omega t}, crank angle theta = omega t from top dead centre of cylinder 1).

Kinematics of one cylinder, exact (no series truncation): with cylinder axis u, crank axis n
and s = n x u, crank angle theta and lambda = R/L, the crank pin is at R (cos theta u +
sin theta s), the piston pin at (R cos theta + L cos phi) u with sin phi = lambda sin theta,
the rod's CG a distance d_big from the crank pin along the rod, the rod's angle alpha = -phi
about n. On the engine block (the crankshaft turning at constant speed, the output torque
steady) the moving parts exert

.. math::

    F = -\\frac{d^2}{dt^2} \\sum m\\, r_{cg}, \\qquad
    T_n = \\frac{1}{\\omega}\\frac{dE_k}{dt} - \\frac{dH_n}{dt}

with E_k the kinetic energy and H_n the angular momentum about the crank axis of the pistons
and rods: the first term of T_n is the classical inertia torque (its reaction through the
flywheel), the second the rods' own swing. The samples are exact; the Fourier coefficients
come from the FFT of a smooth periodic function (spectrally accurate) and the derivatives are
taken in the Fourier domain. For the in-line four (crank throws 0, 180, 180, 0 deg) the odd
orders and the rocking couples cancel; the shaking force acts along the cylinder axis through
the crank axis, its second order 4 M_p omega^2 R^2/L cos 2 omega t to leading order in lambda
(paper eq. 9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import nonnegative, positive
from .model import CrankTrain, Powertrain, _unit

__all__ = [
    "CrankSeries",
    "EngineExcitation",
    "crank_train_series",
    "engine_excitation",
]

_THROWS_I4 = (0.0, math.pi, math.pi, 0.0)


@dataclass(frozen=True)
class CrankSeries:
    """Inertia loads of the whole crank train on the block per omega^2, by engine order.

    Attributes
    ----------
    crank_train : CrankTrain
    orders : ndarray of int
        Engine orders 1..n_max.
    force : ndarray, complex
        Shaking force along the cylinder axis, N s^2 (times omega^2 in rad/s).
    lateral_force : ndarray, complex
        Force along s = n x u (zero for the in-line four up to round-off), N s^2.
    torque : ndarray, complex
        Inertia torque about the crank axis on the block, N m s^2.
    """

    crank_train: CrankTrain
    orders: np.ndarray
    force: np.ndarray
    lateral_force: np.ndarray
    torque: np.ndarray

    def coefficient(self, order: int, quantity: str = "force") -> complex:
        """The coefficient of one order (``"force"``, ``"lateral_force"`` or ``"torque"``)."""
        if quantity not in ("force", "lateral_force", "torque"):
            raise ValueError(
                f"quantity must be 'force', 'lateral_force' or 'torque', got {quantity!r}"
            )
        idx = np.flatnonzero(self.orders == order)
        if idx.size == 0:
            raise ValueError(f"order {order!r} not in the series (1..{self.orders.max()})")
        return complex(getattr(self, quantity)[idx[0]])


def _spectral_derivative(x: np.ndarray, times: int = 1) -> np.ndarray:
    n = x.shape[-1]
    k = np.fft.fftfreq(n, d=1.0 / n)
    if n % 2 == 0:
        k[n // 2] = 0.0
    return np.fft.ifft((1j * k) ** times * np.fft.fft(x, axis=-1), axis=-1).real


def crank_train_series(crank_train: CrankTrain, *, n_samples: int = 256) -> CrankSeries:
    """Exact inertia loads of an in-line four's crank train, as engine-order coefficients.

    Parameters
    ----------
    crank_train : CrankTrain
    n_samples : int
        Samples per revolution (even, >= 32); the coefficients converge spectrally (256
        gives round-off for lambda < 0.4).

    Returns
    -------
    CrankSeries
        Orders 1..n_samples/4.
    """
    if not isinstance(crank_train, CrankTrain):
        raise ValueError(f"crank_train must be a CrankTrain, got {crank_train!r}")
    if int(n_samples) != n_samples or n_samples < 32 or n_samples % 2:
        raise ValueError(f"n_samples must be an even integer >= 32, got {n_samples!r}")
    n = int(n_samples)
    ct = crank_train
    r, length, d = ct.crank_radius, ct.rod_length, ct.rod_cg_big_end
    theta = 2 * math.pi * np.arange(n) / n
    mom_u = np.zeros(n)  # sum m r_cg . u
    mom_s = np.zeros(n)
    energy = np.zeros(n)  # kinetic energy per omega^2
    ang = np.zeros(n)  # angular momentum about n per omega
    for throw in _THROWS_I4[: ct.cylinders]:
        th = theta + throw
        sin_phi = ct.rod_ratio * np.sin(th)
        cos_phi = np.sqrt(1.0 - sin_phi**2)
        pin_u, pin_s = r * np.cos(th), r * np.sin(th)
        pist_u = pin_u + length * cos_phi
        e_u, e_s = (pist_u - pin_u) / length, -pin_s / length
        cg_u, cg_s = pin_u + d * e_u, pin_s + d * e_s
        alpha = np.arctan2(e_s, e_u)
        d_pist = _spectral_derivative(pist_u)
        d_cgu, d_cgs = _spectral_derivative(cg_u), _spectral_derivative(cg_s)
        d_alpha = _spectral_derivative(alpha)
        mom_u += ct.piston_mass * pist_u + ct.rod_mass * cg_u
        mom_s += ct.rod_mass * cg_s
        energy += 0.5 * (
            ct.piston_mass * d_pist**2
            + ct.rod_mass * (d_cgu**2 + d_cgs**2)
            + ct.rod_inertia * d_alpha**2
        )
        # (r x v) . n with r = a u + b s and u x s = n: a v_b - b v_a (piston: b = 0)
        ang += ct.rod_mass * (cg_u * d_cgs - cg_s * d_cgu) + ct.rod_inertia * d_alpha
    force_u = -_spectral_derivative(mom_u, 2)
    force_s = -_spectral_derivative(mom_s, 2)
    torque = _spectral_derivative(energy) - _spectral_derivative(ang)
    kmax = n // 4
    orders = np.arange(1, kmax + 1)

    def coef(x):
        return 2.0 * np.fft.fft(x)[1 : kmax + 1] / n

    return CrankSeries(
        crank_train=ct,
        orders=orders,
        force=coef(force_u),
        lateral_force=coef(force_s),
        torque=coef(torque),
    )


@dataclass(frozen=True)
class EngineExcitation:
    """The generalized load of the engine on the powertrain CG, by engine order.

    ``load(rpm)[i, j] = per_omega2[i] * omega_j^2 + constant[i]``, the complex amplitude of
    order ``orders[i]`` at crank speed ``rpm[j]``: forces (N) then moments (N m) about the CG,
    powertrain axes, phasors e^{+i k omega t}.

    Attributes
    ----------
    orders : ndarray
        Engine orders (cycles per crank revolution).
    per_omega2 : ndarray (n_orders, 6), complex
        Inertia part, N s^2 and N m s^2.
    constant : ndarray (n_orders, 6), complex
        Speed-independent part (the firing torque), N and N m.
    description : str
    """

    orders: np.ndarray
    per_omega2: np.ndarray
    constant: np.ndarray
    description: str = ""

    def load(self, rpm) -> np.ndarray:
        """Generalized load amplitudes, shape (n_orders, n_rpm, 6), at crank speeds (rpm)."""
        w = 2 * math.pi * _rpm(rpm) / 60.0
        return self.per_omega2[:, None, :] * (w**2)[None, :, None] + self.constant[:, None, :]

    def frequencies(self, rpm) -> np.ndarray:
        """Excitation frequencies (Hz), shape (n_orders, n_rpm)."""
        return self.orders[:, None] * _rpm(rpm)[None, :] / 60.0


def _rpm(rpm) -> np.ndarray:
    r = np.atleast_1d(np.asarray(rpm, dtype=float))
    if r.ndim != 1 or r.size == 0:
        raise ValueError(f"rpm must be a scalar or a non-empty 1-D array, got {rpm!r}")
    bad = ~np.isfinite(r) | (r < 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"rpm[{i}] = {r[i]!r} is not a finite non-negative crank speed")
    return r


def engine_excitation(
    powertrain: Powertrain,
    *,
    orders=(2,),
    cylinder_axis=(0.0, 0.0, 1.0),
    crank_position=(0.0, 0.0, 0.0),
    firing_torque: float = 0.0,
    firing_phase: float = 0.0,
    n_samples: int = 256,
) -> EngineExcitation:
    """The engine's inertia loads (and optionally a firing torque) at the powertrain CG.

    Parameters
    ----------
    powertrain : Powertrain
        Supplies the crank axis and the crank train (``crank_train`` must be set).
    orders : sequence of int
        Engine orders of the inertia series to keep (even orders for the in-line four;
        default the second).
    cylinder_axis : sequence of 3 float
        Direction of the cylinders (TDC side), perpendicular to the crank axis; upright by
        default.
    crank_position : sequence of 3 float
        Centre of the crankshaft's mid-plane relative to the CG, m, where the shaking force
        acts (the paper gives none: at the CG by default).
    firing_torque : float
        Amplitude of the gas torque on the crankshaft at the firing order (cylinders/2 = 2 for
        a four-stroke four), N m; the block receives its reaction. The paper has no
        gas-pressure data: a user value, 0 by default.
    firing_phase : float
        Phase of the gas torque (rad) relative to cos(2 theta).
    n_samples : int
        Samples per revolution of :func:`crank_train_series`.

    Returns
    -------
    EngineExcitation
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    if powertrain.crank_train is None:
        raise ValueError("the powertrain has no crank_train: give Powertrain(crank_train=...)")
    n = powertrain.crank
    u = _unit("cylinder_axis", cylinder_axis)
    if abs(u @ n) > 1e-9:
        raise ValueError(
            f"cylinder_axis {u.tolist()} must be perpendicular to the crank axis {n.tolist()}"
        )
    from .model import _vector3

    rc = _vector3("crank_position", crank_position)
    series = crank_train_series(powertrain.crank_train, n_samples=n_samples)
    firing_torque = nonnegative("firing_torque", firing_torque)
    firing_order = powertrain.crank_train.cylinders // 2
    wanted = []
    if np.ndim(orders) == 0:
        orders = (orders,)
    for k in orders:
        if int(k) != k or k < 1 or k > series.orders.max():
            raise ValueError(f"orders must be integers in 1..{series.orders.max()}, got {k!r}")
        wanted.append(int(k))
    if firing_torque > 0 and firing_order not in wanted:
        wanted.append(firing_order)
    wanted = sorted(set(wanted))
    s_axis = np.cross(n, u)
    per = np.zeros((len(wanted), 6), dtype=complex)
    const = np.zeros((len(wanted), 6), dtype=complex)
    for i, k in enumerate(wanted):
        f_vec = (
            series.coefficient(k, "force") * u + series.coefficient(k, "lateral_force") * s_axis
        )
        per[i, :3] = f_vec
        per[i, 3:] = series.coefficient(k, "torque") * n + np.cross(rc, f_vec)
        if k == firing_order and firing_torque > 0:
            const[i, 3:] = -firing_torque * np.exp(1j * firing_phase) * n
    desc = f"in-line four inertia orders {wanted}"
    if firing_torque > 0:
        desc += f", firing torque {firing_torque:g} N m at order {firing_order}"
    positive("n_samples", n_samples)
    return EngineExcitation(
        orders=np.array(wanted), per_omega2=per, constant=const, description=desc
    )
