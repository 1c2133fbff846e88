"""Engine excitation of an in-line four at the powertrain CG: inertia series and firing torque.

The crank train's inertia loads per omega^2 are the one crank-slider series of the single-mount
engine (:func:`mountctl.engine.crank_train.crank_train_series`, re-exported here): forces along the
cylinder axis u and along s = n x u (crank axis n), the torque about n. Placed at the crank's
mid-plane and summed with an optional firing torque, they become the generalized load of the
powertrain's six coordinates, by engine order. For the in-line four (crank throws 0, 180, 180,
0 deg) the odd orders and the rocking couples cancel; the second order is
4 M_p omega^2 R^2/L cos 2 omega t to leading order in lambda (paper eq. 9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import nonnegative, positive, speed_grid
from ..engine.crank_train import crank_train_series
from ..engine.torque import FiringTorque
from .geometry import _unit, _vector3
from .model import Powertrain

__all__ = [
    "EngineExcitation",
    "engine_excitation",
]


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
        What the loads are (orders, firing torque).
    """

    orders: np.ndarray
    per_omega2: np.ndarray
    constant: np.ndarray
    description: str = ""

    def load(self, rpm) -> np.ndarray:
        """Generalized load amplitudes, shape (n_orders, n_rpm, 6), N and N m.

        Parameters
        ----------
        rpm : float or array_like
            Crank speeds, rev/min (>= 0).
        """
        w = 2 * math.pi * speed_grid(rpm, allow_zero=True) / 60.0
        return self.per_omega2[:, None, :] * (w**2)[None, :, None] + self.constant[:, None, :]

    def frequencies(self, rpm) -> np.ndarray:
        """Excitation frequencies (Hz), shape (n_orders, n_rpm).

        Parameters
        ----------
        rpm : float or array_like
            Crank speeds, rev/min (>= 0).
        """
        return self.orders[:, None] * speed_grid(rpm, allow_zero=True)[None, :] / 60.0


def engine_excitation(
    powertrain: Powertrain,
    *,
    orders=(2,),
    cylinder_axis=(0.0, 0.0, 1.0),
    crank_position=(0.0, 0.0, 0.0),
    firing_torque: float = 0.0,
    firing_phase: float = 0.0,
    n_samples: int = 256,
    firing: FiringTorque | None = None,
    inertia_torque: bool = True,
) -> EngineExcitation:
    """The engine's inertia loads (and optionally a firing torque) at the powertrain CG.

    Parameters
    ----------
    powertrain : Powertrain
        Supplies the crank axis and the crank train (``crank_train`` must be set, an
        :class:`~mountctl.engine.params.Engine`).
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
        Phase of the gas torque (rad) relative to cos(2 theta), 0 by default (a
        :class:`~mountctl.engine.torque.FiringTorque` carries its own, assumed -96 deg).
    n_samples : int
        Samples per revolution of :func:`crank_train_series`.
    firing : FiringTorque, optional
        The gas torque's second order (:class:`~mountctl.engine.torque.FiringTorque`,
        phase against cos 2 theta); the block receives its reaction. Not with
        ``firing_torque``. Its mean is a static load and is not part of the orders.
    inertia_torque : bool
        Keep the crank train's inertia torque about the crank axis (``False``: the shaking
        forces only, to compare).

    Returns
    -------
    EngineExcitation
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    if powertrain.crank_train is None:
        raise ValueError("the powertrain has no crank_train: give Powertrain(crank_train=...)")
    n = np.asarray(powertrain.crank_axis)
    u = _unit("cylinder_axis", cylinder_axis)
    if abs(u @ n) > 1e-9:
        raise ValueError(
            f"cylinder_axis {u.tolist()} must be perpendicular to the crank axis {n.tolist()}"
        )
    rc = _vector3("crank_position", crank_position)
    series = crank_train_series(powertrain.crank_train, n_samples=n_samples)
    firing_torque = nonnegative("firing_torque", firing_torque)
    firing_order = powertrain.crank_train.cylinders // 2
    if firing is not None:
        if not isinstance(firing, FiringTorque):
            raise ValueError(f"firing must be a FiringTorque, got {firing!r}")
        if firing_torque > 0:
            raise ValueError("give firing or firing_torque, not both")
        firing_torque, firing_phase = firing.amplitude, firing.phase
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
        torque = series.coefficient(k, "torque") if inertia_torque else 0.0
        per[i, 3:] = torque * n + np.cross(rc, f_vec)
        if k == firing_order and firing_torque > 0:
            const[i, 3:] = -firing_torque * np.exp(1j * firing_phase) * n
    desc = f"in-line four inertia orders {wanted}" + ("" if inertia_torque else ", no torque")
    if firing_torque > 0:
        desc += f", firing torque {firing_torque:g} N m at order {firing_order}"
    positive("n_samples", n_samples)
    return EngineExcitation(
        orders=np.array(wanted), per_omega2=per, constant=const, description=desc
    )
