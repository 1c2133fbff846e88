"""Results of the powertrain analyses: modes and the steady-state forced response."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import orbit_summary
from ..mount.results import (
    VALIDITY_KINDS,
    ValidityNumbers,
    _Result,
    frd,
    limit_columns,
    max_multiplier,
    span,
    stability_columns,
    stable_points,
)
from ..nonlinear.floquet import classify
from ..nonlinear.harmonic_balance import HBOptions
from .excitation import EngineExcitation
from .geometry import COORDINATES
from .model import Powertrain
from .plots import energy_plot, order_response_plot

_COORD_UNITS = ("m", "m", "m", "rad", "rad", "rad")

__all__ = ["ModesResult", "OrderResponseResult"]


@dataclass(frozen=True, repr=False)
class ModesResult(_Result):
    """Undamped modes of a powertrain.

    Attributes
    ----------
    powertrain : Powertrain
        The powertrain the modes are of.
    frequencies : ndarray (6,)
        Natural frequencies, Hz, ascending.
    shapes : ndarray (6, 6)
        Mode shapes, columns in the order of ``frequencies``; rows x, y, z (m), rx, ry, rz
        (rad) about the CG; mass-normalized (phi^T M phi = 1); sign: largest entry positive.
    energy : ndarray (6, 6)
        Kinetic energy distribution: entry (j, k) = phi_jk (M phi_k)_j / (phi_k^T M phi_k), the
        fraction of mode k's kinetic energy in coordinate j; each column sums to 1.
    stiffness : ndarray (6, 6, 6)
        The (real) stiffness matrix each mode was solved with, ``stiffness[k]``.
    iterations : ndarray (6,) of int
        Consistency iterations per mode (0 for frequency-independent mounts).
    amplitude : float or None
        The modal amplitude the hydraulic mounts were evaluated at (m), or None (linear).
    torque_roll_axis : ndarray (3,)
        Unit direction of J^-1 e_crank.
    elastic_centre : ndarray (3,)
        See :func:`~mountctl.powertrain.modes.elastic_centre`, m.
    alternatives : tuple of tuple of float
        For each mode, the *other* frequencies (Hz) consistent with the mounts' dynamic
        stiffness found by a scan over 0.3-3 times its static-stiffness frequency (linear
        stiffness only; empty when the root is unique or the scan was not made).
    """

    powertrain: Powertrain
    frequencies: np.ndarray
    shapes: np.ndarray
    energy: np.ndarray
    stiffness: np.ndarray
    iterations: np.ndarray
    amplitude: float | None
    torque_roll_axis: np.ndarray
    elastic_centre: np.ndarray
    alternatives: tuple = ()

    _plotter = staticmethod(energy_plot)

    def _summary(self):
        freqs = ", ".join(f"{f:.2f}" for f in self.frequencies)
        return [f"modes at [{freqs}] Hz", f"dominant: {', '.join(self.dominant)}"]

    def _columns(self):
        """One row per mode: ``mode, freq_hz``, the shape (``{coordinate}_m`` or ``_rad``,
        mass-normalized) and the kinetic energy fractions ``energy_{coordinate}``."""
        cols = {"mode": np.arange(1, 7), "freq_hz": self.frequencies}
        for j, (c, u) in enumerate(zip(COORDINATES, _COORD_UNITS, strict=True)):
            cols[f"shape_{c}_{u}"] = self.shapes[j]
        for j, c in enumerate(COORDINATES):
            cols[f"energy_{c}"] = self.energy[j]
        return cols

    @property
    def energy_fraction_max(self) -> np.ndarray:
        """For each mode, its largest single-coordinate kinetic-energy fraction (6,)."""
        return self.energy.max(axis=0)

    @property
    def dominant(self) -> list[str]:
        """For each mode, the coordinate holding most of its kinetic energy."""
        return [COORDINATES[j] for j in self.energy.argmax(axis=0)]

    @property
    def decoupling_index(self) -> float:
        """Mean of :attr:`energy_fraction_max`: 1 for fully decoupled modes."""
        return float(self.energy_fraction_max.mean())

    @property
    def tra_decoupling(self) -> float:
        """Largest mass-weighted MAC of a mode with pure rotation about the torque roll axis.

        1 when one mode is exactly a rotation about the TRA (the mount system is decoupled
        about it).
        """
        psi = np.concatenate([np.zeros(3), self.torque_roll_axis])
        m = self.powertrain.mass_matrix()
        num = (self.shapes.T @ m @ psi) ** 2
        den = (psi @ m @ psi) * np.einsum("jk,jl,lk->k", self.shapes, m, self.shapes)
        return float((num / den).max())

    @property
    def roll_mode(self) -> int:
        """Index (0-based) of the mode closest to rotation about the torque roll axis."""
        psi = np.concatenate([np.zeros(3), self.torque_roll_axis])
        m = self.powertrain.mass_matrix()
        return int(np.argmax(np.abs(self.shapes.T @ m @ psi)))

    def table(self) -> str:
        """The mode table with energy distribution as markdown."""
        head = "| mode | f (Hz) | " + " | ".join(COORDINATES) + " | dominant |\n"
        head += "|---" * (len(COORDINATES) + 3) + "|\n"
        rows = []
        for k in range(6):
            e = " | ".join(f"{100 * v:.1f}" for v in self.energy[:, k])
            rows.append(f"| {k + 1} | {self.frequencies[k]:.2f} | {e} | {self.dominant[k]} |")
        return head + "\n".join(rows) + "\n"


@dataclass(frozen=True, repr=False)
class OrderResponseResult(_Result):
    """Steady-state response to an engine excitation, one engine order at a time.

    Attributes
    ----------
    powertrain : Powertrain
        The powertrain.
    excitation : EngineExcitation
        The engine's loads at the CG.
    rpm : ndarray (n_rpm,)
        Crank speeds, rev/min.
    orders : ndarray (n_orders,)
        Engine orders, each solved on its own.
    freq : ndarray (n_orders, n_rpm)
        Excitation frequencies, Hz.
    load : ndarray (n_orders, n_rpm, 6), complex
        Generalized load at the CG (N, N m).
    displacement : ndarray (n_orders, n_rpm, 6), complex
        CG displacement (m) and rotation (rad).
    mount_force : ndarray (n_orders, n_rpm, n_mounts, 3), complex
        Force on each mount's base along its axes u, v, w, N.
    mount_names : list of str
        Names of the mounts, in the order of ``mount_force``.
    track : str or float
        The linear track damping used for hydraulic mounts (linear response).
    amplitude_dependent : bool
        True if the hydraulic mounts' nonlinear tracks were balanced at the response's own
        amplitude (:func:`mountctl.nonlinear.harmonic_balance.solve_periodic`).
    harmonics : int
        Harmonics of each order's frequency balanced (amplitude-dependent only; the response
        fields hold the first).
    options : HBOptions or None
        The solver options (amplitude-dependent only).
    solutions : tuple of PeriodicSolution
        One per order (amplitude-dependent only): all harmonics of the CG coordinates, mount
        forces and hydraulic chamber pressures (the performance outputs ``x..rz``, then
        ``fu_n, fv_n, fw_n`` of every mount, then ``p_chamber_n`` of each hydraulic mount),
        the channels and the residuals.
    chamber_velocity : ndarray, complex (n_orders, n_rpm, n_mounts) or None
        First harmonic of each hydraulic mount's chamber velocity v_c, m/s (chamber
        coordinates, the track's channel input); zero for a mount without a chamber. Linear
        response: from the mount's exact linear chamber gain at its axial deflection.
    chamber_pressure : ndarray (n_orders, n_rpm, n_mounts) or None
        First-harmonic chamber gauge pressure amplitude, Pa (zero without a chamber).
    min_pressure : ndarray (n_orders, n_rpm, n_mounts) or None
        Minimum absolute chamber pressure over the cycle, Pa: the linear chamber law in the
        linear response, the balanced waveform (after the vapour floor of a mount with
        ``cavitation="model"``) in the amplitude-dependent one; NaN for a mount without a
        chamber.
    min_linear_pressure : ndarray (n_orders, n_rpm, n_mounts) or None
        Amplitude-dependent, for the mounts with ``cavitation="model"``: the minimum of the
        linear chamber law's absolute pressure, Pa (below p_v where the floor holds the
        chamber; NaN for the other mounts); None when no mount's floor was balanced.
    floquet_multipliers : ndarray, complex (n_orders, n_rpm, n_x) or None
        Floquet multipliers of each order's periodic orbit at each speed, largest modulus
        first (amplitude-dependent only; :mod:`mountctl.nonlinear.floquet`, on the causal
        block with its rubber matched at the order's frequency); None for the linear
        response (a passive linear powertrain is stable) or when not computed.

    Notes
    -----
    The mounts' validity numbers (:attr:`reynolds`, :attr:`stroke_ratio`,
    :attr:`stokes_reynolds`, :attr:`quasi_steady_error`, :attr:`laminar_breakdown`,
    :attr:`cavitation` and the masks of :attr:`validity`) are arrays (n_orders, n_rpm,
    n_mounts), indexed like ``mount_force``: ``res.reynolds[0, :, 1]`` is the second
    mount's track Reynolds number over the speeds of the first order (zero, or False, for a
    mount without a chamber). :meth:`validity_numbers` gives one mount's numbers as its own
    :class:`~mountctl.mount.results.ValidityNumbers` (n_orders, n_rpm).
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
    harmonics: int = 1
    options: HBOptions | None = None
    solutions: tuple = ()
    chamber_velocity: np.ndarray | None = None
    chamber_pressure: np.ndarray | None = None
    min_pressure: np.ndarray | None = None
    min_linear_pressure: np.ndarray | None = None
    floquet_multipliers: np.ndarray | None = None

    _plotter = staticmethod(order_response_plot)

    def _summary(self):
        extra = orbit_summary(self)
        if self.chamber_velocity is not None and self.hydraulic_mounts:
            passed = {k: int(m.sum()) for k, m in self.validity.items() if m.any()}
            extra.append(
                f"(mount, speed, order) points past the model's limits: {passed or 'none'}"
            )
        return [
            f"{len(self.mount_names)} mounts, orders {[float(o) for o in self.orders]}, "
            f"amplitude_dependent={self.amplitude_dependent}, harmonics={self.harmonics}",
            f"rpm: {span(self.rpm, 'rpm')}; "
            f"|mount force|: {span(self.mount_force_magnitude, 'N')}",
            *extra,
        ]

    def _columns(self):
        """One row per (order, speed): ``order, rpm, freq_hz``, the CG amplitudes
        ``{coordinate}_m`` / ``_rad``, each mount's force amplitudes ``f{axis}_{mount}_n``;
        each hydraulic mount's chamber pressure amplitude ``pressure_{mount}_kpa``,
        ``min_pressure_{mount}_kpa``, ``cavitation_{mount}`` (0/1),
        ``min_linear_pressure_{mount}_kpa`` (its vapour floor balanced) and
        ``model_limits_{mount}`` (the kinds of :attr:`validity` it passes, ``"stroke;womersley"``,
        empty where none); amplitude-dependent, ``stable`` (0/1) and ``max_multiplier``."""
        n_o, n_r = self.freq.shape
        cols = {
            "order": np.repeat(self.orders, n_r),
            "rpm": np.tile(self.rpm, n_o),
            "freq_hz": self.freq,
        }
        for j, (c, u) in enumerate(zip(COORDINATES, _COORD_UNITS, strict=True)):
            cols[f"{c}_{u}"] = np.abs(self.displacement[..., j])
        for m, name in enumerate(self.mount_names):
            for a, axis in enumerate("uvw"):
                cols[f"f{axis}_{name}_n"] = self.mount_force_magnitude[:, :, m, a]
        if self.chamber_velocity is not None:
            for name in self.hydraulic_mounts:
                m = self.mount_names.index(name)
                cols[f"pressure_{name}_kpa"] = 1e-3 * self.chamber_pressure[..., m]
                cols |= limit_columns(self.validity_numbers(name), name)
        return cols | stability_columns(self)

    @property
    def hydraulic_mounts(self) -> list[str]:
        """Names of the mounts with a fluid chamber (the validity numbers' mounts)."""
        return [m.name for m in self.powertrain.mounts if m.frequency_dependent]

    @property
    def mount_deflection(self) -> np.ndarray:
        """Complex deflection of each mount's top over its (fixed) base along its axes u, v, w,
        m: ``R_i^T T(r_i) q``, shape (n_orders, n_rpm, n_mounts, 3)."""
        trans = np.array([m.transform for m in self.powertrain.mounts])  # (n_m, 3, 6)
        return np.einsum("mai,ori->orma", trans, self.displacement)

    def validity_numbers(self, name: str) -> ValidityNumbers:
        """The validity numbers of the hydraulic mount ``name``, each (n_orders, n_rpm).

        From its first-harmonic chamber velocity, its axial deflection (axis w) and axial
        force on the base, and its chamber pressures.

        Parameters
        ----------
        name : str
            One of :attr:`hydraulic_mounts`.

        Returns
        -------
        ValidityNumbers
        """
        if name not in self.hydraulic_mounts:
            raise ValueError(f"no hydraulic mount {name!r}; hydraulic mounts: "
                             f"{self.hydraulic_mounts}")  # fmt: skip
        if self.chamber_velocity is None:
            raise ValueError("the result carries no chamber velocities (chamber_velocity=None)")
        m = self.mount_names.index(name)
        mount = self.powertrain.mounts[m].stiffness
        lin = self.min_linear_pressure
        floor = lin is not None and mount.cavitation == "model"
        return ValidityNumbers(
            mount=mount,
            freq=self.freq,
            chamber_velocity=self.chamber_velocity[..., m],
            displacement=self.mount_deflection[..., m, 2],
            force=self.mount_force[..., m, 2],
            min_pressure=None if self.min_pressure is None else self.min_pressure[..., m],
            min_linear_pressure=lin[..., m] if floor else None,
        )

    def _per_mount(self, name: str, dtype=float) -> np.ndarray:
        """A validity number of every mount, (n_orders, n_rpm, n_mounts); zero (False) for a
        mount without a chamber."""
        out = np.zeros((*self.freq.shape, len(self.mount_names)), dtype=dtype)
        for mt in self.hydraulic_mounts if self.chamber_velocity is not None else ():
            out[..., self.mount_names.index(mt)] = getattr(self.validity_numbers(mt), name)
        return out

    @property
    def reynolds(self) -> np.ndarray:
        """Track Reynolds number rho U D_h / mu of each mount's first harmonic,
        (n_orders, n_rpm, n_mounts)."""
        return self._per_mount("reynolds")

    @property
    def stroke_ratio(self) -> np.ndarray:
        """Peak-to-peak fluid stroke in each mount's track over its length,
        2 (A_c/A_t) |x_c| / L_t, (n_orders, n_rpm, n_mounts)."""
        return self._per_mount("stroke_ratio")

    @property
    def stokes_reynolds(self) -> np.ndarray:
        """Stokes-layer Reynolds number U delta / nu of each mount's first harmonic,
        (n_orders, n_rpm, n_mounts)."""
        return self._per_mount("stokes_reynolds")

    @property
    def quasi_steady_error(self) -> np.ndarray:
        """First-order relative change of each quasi-steady track's axial force that its
        oscillating laminar (Womersley) impedance would bring, |x_c|^2 |Delta Z_f| / (|X| |F|)
        with its axial deflection X and force F, (n_orders, n_rpm, n_mounts); zero for an
        unsteady track."""
        return self._per_mount("quasi_steady_error")

    @property
    def laminar_breakdown(self) -> np.ndarray:
        """Where an unsteady track's laminar solution is doubtful, (n_orders, n_rpm,
        n_mounts)."""
        return self._per_mount("laminar_breakdown", bool)

    @property
    def cavitation(self) -> np.ndarray:
        """Where a mount's chamber cavitates (below the vapour pressure; where the floor acts
        for a balanced ``cavitation="model"``), (n_orders, n_rpm, n_mounts)."""
        return self._per_mount("cavitation", bool)

    @property
    def validity(self) -> dict:
        """Where a mount passes a limit of its model, one mask (n_orders, n_rpm, n_mounts) per
        kind of :data:`~mountctl.mount.results.VALIDITY_KINDS`, each mount's by the one rule
        :func:`~mountctl.mount.results.model_limits` (False for a mount without a
        chamber)."""
        shape = (*self.freq.shape, len(self.mount_names))
        out = {k: np.zeros(shape, dtype=bool) for k in VALIDITY_KINDS}
        for mt in self.hydraulic_mounts if self.chamber_velocity is not None else ():
            m = self.mount_names.index(mt)
            for k, mask in self.validity_numbers(mt).validity.items():
                out[k][..., m] = mask
        return out

    @property
    def max_multiplier(self) -> np.ndarray:
        """Largest Floquet multiplier modulus per order and speed; NaN for the linear response
        (no periodic orbit, hence no multiplier) and where not computed."""
        return max_multiplier(self.floquet_multipliers, self.freq.shape)

    @property
    def stable(self) -> np.ndarray:
        """Where the periodic orbit is stable, (n_orders, n_rpm); True for the linear response,
        a small-amplitude answer with no orbit to be unstable (its :attr:`max_multiplier` is
        NaN), and where not computed."""
        return stable_points(self.floquet_multipliers, self.freq.shape)

    @property
    def instability(self) -> np.ndarray:
        """``""``, ``"fold"``, ``"period doubling"`` or ``"Neimark-Sacker"`` per order and
        speed."""
        mu = self.floquet_multipliers
        return np.full(self.freq.shape, "") if mu is None else classify(mu)

    @property
    def acceleration(self) -> np.ndarray:
        """CG acceleration amplitudes (m/s^2, rad/s^2), -omega^2 q, like ``displacement``."""
        w = 2 * math.pi * self.freq
        return -(w**2)[..., None] * self.displacement

    @property
    def mount_force_magnitude(self) -> np.ndarray:
        """``|f|`` per order, speed, mount and axis, N."""
        return np.abs(self.mount_force)

    @property
    def total_transmitted_force(self) -> np.ndarray:
        """Amplitude of the sum of all mounts' forces on the base (powertrain axes), N.

        Shape (n_orders, n_rpm, 3).
        """
        rot = np.array([m.orientation for m in self.powertrain.mounts])
        glob = np.einsum("mij,ormj->ormi", rot, self.mount_force)
        return np.abs(glob.sum(axis=2))

    def to_frd(self, order=None):
        """The response to each engine order as ``ct.FrequencyResponseData`` in rad/s.

        The input ``order_{k}`` is the order's load at the CG (a unit excitation, so the data
        are the response phasors); the outputs are the CG coordinates ``x ... rz`` (m, rad) and
        the mount forces ``f{axis}_{mount}`` (N); the frequencies are 2 pi k rpm / 60.

        Parameters
        ----------
        order : float, optional
            One engine order of ``orders``; default all of them.

        Returns
        -------
        control.FrequencyResponseData or list of them
            One system for a single order, else a list in the order of ``orders``.
        """
        picked = range(len(self.orders)) if order is None else [self._order_index(order)]
        outputs = list(COORDINATES) + [f"f{a}_{n}" for n in self.mount_names for a in "uvw"]
        out = []
        for o in picked:
            omega = 2 * math.pi * self.freq[o]
            if omega.size < 1 or omega[0] <= 0 or np.any(np.diff(omega) <= 0):
                raise ValueError("to_frd needs increasing, positive engine speeds (rpm)")
            resp = np.concatenate(
                [self.displacement[o], self.mount_force[o].reshape(omega.size, -1)], 1
            )
            name = f"order_{self.orders[o]:g}".replace(".", "p")
            out.append(frd(resp.T[:, None, :], omega, [name], outputs, f"order_response_{name}"))
        return out[0] if len(out) == 1 else out

    def _order_index(self, order) -> int:
        idx = np.flatnonzero(np.isclose(np.asarray(self.orders, float), float(order)))
        if idx.size == 0:
            raise ValueError(f"no engine order {order!r}; orders: {list(self.orders)}")
        return int(idx[0])

    def mount(self, name: str) -> np.ndarray:
        """Complex force (n_orders, n_rpm, 3) on the base of the mount ``name``, N."""
        if name not in self.mount_names:
            raise ValueError(f"no mount {name!r}; mounts: {self.mount_names}")
        return self.mount_force[:, :, self.mount_names.index(name)]
