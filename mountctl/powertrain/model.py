"""The powertrain as a 6-DOF rigid body on three-directional mounts: parameters and matrices.

Axes are ISO 8855 (x forward, y left, z up), centred at the powertrain's centre of gravity (CG).
The generalized coordinates are ``q = (x, y, z, rx, ry, rz)``: the CG displacement (m) and a
small rotation vector (rad). A point at ``r`` (m, from the CG) moves by ``x + theta x r``, i.e.
``u = T(r) q`` with ``T(r) = [I, -[r]_x]``. The mass matrix is ``M = diag(m I, J)`` with ``J``
the inertia tensor about the CG; a mount with axes ``R`` (columns: its axes u, v, w in
powertrain axes) and local stiffnesses ``k_u, k_v, k_w`` contributes
``T^T R diag(k) R^T T`` to the stiffness matrix.

The inertia tensor is the tensor itself: its off-diagonal entries are *minus* the products of
inertia, ``J_xy = -P_xy = -int x y dm``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from .._validate import loss_factor as _check_loss
from .._validate import positive
from ..mount.params import Engine, HydraulicMount, RubberMount

__all__ = ["COORDINATES", "CrankTrain", "Mount", "Powertrain", "point_transform", "skew"]

COORDINATES = ("x", "y", "z", "rx", "ry", "rz")
"""Names of the six generalized coordinates about the CG (m and rad)."""

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def skew(r) -> np.ndarray:
    """The cross-product matrix ``[r]_x`` with ``[r]_x a = r x a``."""
    x, y, z = np.asarray(r, dtype=float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def point_transform(r) -> np.ndarray:
    """3 x 6 map from the CG coordinates q to the displacement of the point ``r`` (m)."""
    return np.hstack([np.eye(3), -skew(r)])


def _vector3(name: str, value) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be three numbers, got {value!r}") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be three finite numbers, got {value!r}")
    return v


def _rotation(name: str, value) -> np.ndarray:
    try:
        r = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a 3 x 3 rotation matrix, got {value!r}") from None
    if r.shape != (3, 3) or not np.all(np.isfinite(r)):
        raise ValueError(f"{name} must be a finite 3 x 3 rotation matrix, got {value!r}")
    err = np.abs(r.T @ r - np.eye(3)).max()
    if err > 1e-8:
        raise ValueError(
            f"{name} is not a rotation matrix: R^T R differs from I by {err:.3g} "
            "(columns must be orthonormal)"
        )
    det = float(np.linalg.det(r))
    if det < 0:
        raise ValueError(f"{name} is a reflection (det = {det:.6f}), not a rotation")
    return r


def check_inertia(name: str, value) -> np.ndarray:
    """Return a validated inertia tensor (kg m^2): symmetric, positive definite, physical."""
    try:
        j = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a 3 x 3 inertia tensor, got {value!r}") from None
    if j.shape != (3, 3) or not np.all(np.isfinite(j)):
        raise ValueError(f"{name} must be a finite 3 x 3 tensor (kg m^2), got {value!r}")
    asym = np.abs(j - j.T).max()
    if asym > 1e-9 * np.abs(j).max():
        raise ValueError(f"{name} is not symmetric: max |J - J^T| = {asym:.3g} kg m^2")
    j = 0.5 * (j + j.T)
    p = np.linalg.eigvalsh(j)
    if p[0] <= 0:
        raise ValueError(
            f"{name} is not positive definite: principal moments {np.round(p, 6).tolist()} "
            "kg m^2 (off-diagonal entries are minus the products of inertia)"
        )
    if p[0] + p[1] < p[2] * (1 - 1e-9):
        raise ValueError(
            f"{name} is not the inertia of a body: principal moments "
            f"{np.round(p, 6).tolist()} kg m^2 violate I1 + I2 >= I3"
        )
    return j


def _as_tuple(a: np.ndarray):
    return tuple(map(tuple, a)) if a.ndim == 2 else tuple(a.tolist())


@dataclass(frozen=True)
class Mount:
    """A mount acting in three directions at a point of the powertrain.

    Parameters
    ----------
    position : sequence of 3 float
        Elastic centre of the mount relative to the powertrain CG, m (powertrain axes).
    stiffness : sequence of 3 float, RubberMount or HydraulicMount
        Local stiffnesses along the mount's axes u, v, w, N/m (all positive; a torque rod can
        be given a small transverse stiffness). Or a mount of the foundation: its axial
        (vertical) part along w (for a hydraulic mount the frequency- and amplitude-dependent
        dynamic stiffness of :func:`mountctl.dynamic_stiffness`; ``K_m`` at 0 Hz), its
        horizontal stiffness ``k_horizontal (1 + i eta_horizontal)`` along u and v.
    orientation : 3 x 3 array, optional
        Rotation from mount axes to powertrain axes: its columns are the mount's u, v, w axes in
        powertrain axes. Identity (w along z, up) by default.
    loss_factor : float or sequence of 3 float
        Hysteretic loss factors of numeric stiffnesses, in [0, 1) (K (1 + i eta)). A
        foundation mount carries its own loss factors; give 0 then.
    name : str, optional
        Identifier used in signal names (letters, digits, underscores). :class:`Powertrain`
        names unnamed mounts ``mount1``, ``mount2``, ...
    """

    position: tuple
    stiffness: tuple | RubberMount | HydraulicMount
    orientation: tuple | None = None
    loss_factor: float | tuple = 0.0
    name: str | None = None

    def __post_init__(self):
        label = f"mount {self.name!r}" if self.name else "mount"
        object.__setattr__(
            self, "position", _as_tuple(_vector3(f"{label} position", self.position))
        )
        s = self.stiffness
        if isinstance(s, RubberMount | HydraulicMount):
            if np.any(np.asarray(self.loss_factor, dtype=float) != 0):
                raise ValueError(
                    f"{label}: loss_factor must be 0 with a {type(s).__name__} (it carries "
                    f"its own loss factors), got {self.loss_factor!r}"
                )
            object.__setattr__(self, "loss_factor", (0.0, 0.0, 0.0))
        else:
            k = _vector3(f"{label} stiffness", s)
            for axis, ki in zip("uvw", k, strict=True):
                positive(f"{label} stiffness along {axis} (N/m)", ki)
            object.__setattr__(self, "stiffness", _as_tuple(k))
            eta = np.broadcast_to(np.asarray(self.loss_factor, dtype=float), (3,))
            eta = [
                _check_loss(f"{label} loss_factor along {a}", e)
                for a, e in zip("uvw", eta, strict=True)
            ]
            object.__setattr__(self, "loss_factor", tuple(eta))
        rot = np.eye(3) if self.orientation is None else self.orientation
        object.__setattr__(self, "orientation", _as_tuple(_rotation(f"{label} orientation", rot)))
        bad_name = not isinstance(self.name, str) or not _NAME.match(self.name)
        if self.name is not None and bad_name:
            raise ValueError(
                f"mount name must be letters, digits and underscores, got {self.name!r}"
            )

    # --- geometry -----------------------------------------------------------------------
    @property
    def r(self) -> np.ndarray:
        """Position relative to the CG, m."""
        return np.array(self.position)

    @property
    def rotation(self) -> np.ndarray:
        """Rotation matrix from mount axes to powertrain axes."""
        return np.array(self.orientation)

    @property
    def transform(self) -> np.ndarray:
        """3 x 6 map from CG coordinates to the mount deflection in mount axes (u, v, w)."""
        return self.rotation.T @ point_transform(self.position)

    @property
    def frequency_dependent(self) -> bool:
        """True for a hydraulic mount (its axial stiffness depends on frequency)."""
        return isinstance(self.stiffness, HydraulicMount)

    # --- stiffness ----------------------------------------------------------------------
    @property
    def static_stiffness(self) -> np.ndarray:
        """Local storage stiffnesses (u, v, w) at 0 Hz, N/m."""
        s = self.stiffness
        if isinstance(s, RubberMount | HydraulicMount):
            return np.array([s.k_horizontal, s.k_horizontal, s.k_rubber])
        return np.array(s)

    def local_stiffness(
        self, freq=None, *, amplitude=None, harmonics: int = 1, track="small_amplitude"
    ) -> np.ndarray:
        """Complex local stiffnesses along u, v, w, N/m, shape (n_freq, 3) (or (3,) for None).

        Parameters
        ----------
        freq : float, array_like or None
            Frequencies, Hz. ``None``: the static (0 Hz) storage stiffness, real.
        amplitude : float or None
            Axial deflection amplitude, m, for the amplitude-dependent dynamic stiffness of a
            hydraulic mount (harmonic balance, :func:`mountctl.dynamic_stiffness`). ``None``:
            the linear (small-amplitude) dynamic stiffness.
        harmonics : int
            Harmonics of the harmonic balance (with ``amplitude``).
        track : str or float
            Linear track damping for the linear hydraulic stiffness (see
            :func:`mountctl.track.track_damping`); ignored with ``amplitude``.
        """
        if freq is None:
            return self.static_stiffness
        from .._validate import frequency_grid

        f = frequency_grid(freq)
        s = self.stiffness
        out = np.empty((f.size, 3), dtype=complex)
        if isinstance(s, RubberMount | HydraulicMount):
            out[:, :2] = s.k_horizontal * (1 + 1j * s.eta_horizontal)
            if isinstance(s, RubberMount):
                out[:, 2] = s.k_rubber * (1 + 1j * s.eta_rubber)
            elif amplitude is None:
                from ..mount.linear import linear_dynamic_stiffness

                out[:, 2] = linear_dynamic_stiffness(s, f, track=track).stiffness[0]
            else:
                from ..mount.stiffness import dynamic_stiffness

                res = dynamic_stiffness(s, f, amplitude=amplitude, harmonics=harmonics)
                out[:, 2] = res.stiffness[0]
        else:
            out[:] = np.array(s) * (1 + 1j * np.array(self.loss_factor))
        return out


@dataclass(frozen=True)
class CrankTrain:
    """The crank train of an in-line engine: one cylinder's moving parts (paper Table 4).

    Parameters
    ----------
    piston_mass : float
        Piston with pin and rings, kg (Table 4: 1.34 kg).
    rod_mass : float
        Connecting rod, kg (1.13 kg).
    rod_inertia : float
        Rod's moment of inertia about its CG, about the axis parallel to the crankshaft,
        kg m^2 (0.00349 kg m^2).
    rod_cg_big_end : float
        Distance of the rod's CG from the crank-pin (big-end) centre, m (0.045 m).
    rod_cg_small_end : float
        Distance of the rod's CG from the piston-pin (small-end) centre, m (0.11 m); the two
        distances add up to the rod length.
    crank_radius : float
        Crank radius R, m (0.0445 m).
    rod_length : float
        Rod length L between the pin centres, m (0.155 m).
    cylinders : int
        Number of cylinders; only the in-line four (crank throws 0, 180, 180, 0 deg) is
        modelled.
    """

    piston_mass: float
    rod_mass: float
    rod_inertia: float
    rod_cg_big_end: float
    rod_cg_small_end: float
    crank_radius: float
    rod_length: float
    cylinders: int = 4

    def __post_init__(self):
        for f in ("piston_mass", "rod_mass", "rod_cg_big_end", "rod_cg_small_end"):
            object.__setattr__(self, f, positive(f, getattr(self, f)))
        for f in ("crank_radius", "rod_length"):
            object.__setattr__(self, f, positive(f, getattr(self, f)))
        from .._validate import nonnegative

        object.__setattr__(self, "rod_inertia", nonnegative("rod_inertia", self.rod_inertia))
        total = self.rod_cg_big_end + self.rod_cg_small_end
        if abs(total - self.rod_length) > 1e-6 * self.rod_length:
            raise ValueError(
                f"rod_cg_big_end + rod_cg_small_end = {total!r} m must equal rod_length "
                f"= {self.rod_length!r} m"
            )
        if self.crank_radius >= self.rod_length:
            raise ValueError(
                f"crank_radius ({self.crank_radius!r} m) must be smaller than rod_length "
                f"({self.rod_length!r} m)"
            )
        if (
            not isinstance(self.cylinders, int)
            or isinstance(self.cylinders, bool)
            or (self.cylinders != 4)
        ):
            raise ValueError(
                f"cylinders = {self.cylinders!r}: only the in-line four (the integer 4) is "
                "modelled"
            )

    @property
    def reciprocating_mass(self) -> float:
        """Equivalent reciprocating mass M_p = m_piston + m_rod d_big/L, kg (Table 3: 1.67)."""
        return self.piston_mass + self.rod_mass * self.rod_cg_big_end / self.rod_length

    @property
    def rotating_mass(self) -> float:
        """The rod's share at the crank pin, m_rod d_small/L, kg."""
        return self.rod_mass * self.rod_cg_small_end / self.rod_length

    @property
    def two_mass_inertia(self) -> float:
        """Rod inertia of the two-point-mass model, m_rod d_big d_small, kg m^2.

        A rod with exactly this inertia about its CG is dynamically equivalent to two point
        masses at its pins; the real rod's difference from it adds an inertia-torque term.
        """
        return self.rod_mass * self.rod_cg_big_end * self.rod_cg_small_end

    @property
    def rod_ratio(self) -> float:
        """lambda = R / L."""
        return self.crank_radius / self.rod_length

    def engine(self, mass: float) -> Engine:
        """The foundation's single-mount :class:`mountctl.Engine` with this crank train, kg."""
        return Engine(
            mass=mass,
            reciprocating_mass=self.reciprocating_mass,
            crank_radius=self.crank_radius,
            rod_length=self.rod_length,
            cylinders=self.cylinders,
        )


@dataclass(frozen=True)
class Powertrain:
    """A powertrain (engine and transmission) as a rigid body on mounts.

    Parameters
    ----------
    mass : float
        kg.
    inertia : 3 x 3 array
        Inertia tensor about the CG in powertrain axes, kg m^2: the tensor itself, its
        off-diagonal entries minus the products of inertia. Must be symmetric, positive
        definite and physical (principal moments obey I1 + I2 >= I3).
    mounts : sequence of Mount
        At least two; together they must restrain all six rigid-body motions.
    crank_axis : sequence of 3 float
        Direction of the crankshaft (normalized here); the crank turns in the positive sense
        about it. A transverse engine's crank runs along y (the default).
    crank_train : CrankTrain, optional
        For the engine excitation (:func:`mountctl.powertrain.engine_excitation`).

    Raises
    ------
    ValueError
        On a bad inertia tensor, duplicate mount names, or a mount layout whose static
        stiffness matrix has rank below 6.
    """

    mass: float
    inertia: tuple
    mounts: tuple
    crank_axis: tuple = (0.0, 1.0, 0.0)
    crank_train: CrankTrain | None = None

    def __post_init__(self):
        object.__setattr__(self, "mass", positive("mass", self.mass))
        object.__setattr__(self, "inertia", _as_tuple(check_inertia("inertia", self.inertia)))
        n = _vector3("crank_axis", self.crank_axis)
        if np.linalg.norm(n) == 0:
            raise ValueError("crank_axis must be a non-zero vector")
        object.__setattr__(self, "crank_axis", _as_tuple(n / np.linalg.norm(n)))
        if self.crank_train is not None and not isinstance(self.crank_train, CrankTrain):
            raise ValueError(f"crank_train must be a CrankTrain or None, got {self.crank_train!r}")
        mounts = tuple(self.mounts) if not isinstance(self.mounts, Mount) else (self.mounts,)
        if len(mounts) < 3:
            raise ValueError(
                f"a powertrain needs at least three mounts (two leave the rotation about the "
                f"line through them free), got {len(mounts)}"
            )
        named = []
        for i, m in enumerate(mounts, 1):
            if not isinstance(m, Mount):
                raise ValueError(f"mounts[{i - 1}] must be a Mount, got {m!r}")
            named.append(m if m.name is not None else replace(m, name=f"mount{i}"))
        names = [m.name for m in named]
        dup = sorted({x for x in names if names.count(x) > 1})
        if dup:
            raise ValueError(f"duplicate mount names {dup}")
        object.__setattr__(self, "mounts", tuple(named))
        k = self.stiffness_matrix()
        ev, vec = np.linalg.eigh(k)
        rank = int(np.sum(ev > 1e-9 * ev.max()))
        if rank < 6:
            free = vec[:, 0]
            desc = ", ".join(f"{c} {v:+.3f}" for c, v in zip(COORDINATES, free, strict=True))
            raise ValueError(
                f"the mount layout's stiffness matrix has rank {rank} < 6: the powertrain is "
                f"free to move along ({desc}); add or move mounts"
            )

    # --- properties ---------------------------------------------------------------------
    @property
    def inertia_tensor(self) -> np.ndarray:
        """The inertia tensor about the CG, kg m^2."""
        return np.array(self.inertia)

    @property
    def crank(self) -> np.ndarray:
        """Unit vector of the crank axis."""
        return np.array(self.crank_axis)

    @property
    def mount_names(self) -> list[str]:
        """Names of the mounts, in order."""
        return [m.name for m in self.mounts]

    @property
    def frequency_dependent(self) -> bool:
        """True if any mount's stiffness depends on frequency (hydraulic)."""
        return any(m.frequency_dependent for m in self.mounts)

    # --- matrices -----------------------------------------------------------------------
    def mass_matrix(self) -> np.ndarray:
        """6 x 6 mass matrix diag(m I, J) about the CG (kg, kg m^2)."""
        m = np.zeros((6, 6))
        m[:3, :3] = self.mass * np.eye(3)
        m[3:, 3:] = self.inertia_tensor
        return m

    def stiffness_matrix(self, freq=None, *, amplitude=None, harmonics=1, track="small_amplitude"):
        """6 x 6 stiffness matrix about the CG (N/m, N, N m/rad).

        Parameters
        ----------
        freq : float or None
            Hz. ``None``: the static (0 Hz) real stiffness. Otherwise the complex dynamic
            stiffness at that frequency (hysteretic rubber, exact linear hydraulic mount or,
            with ``amplitude``, the harmonic balance).
        amplitude : float, sequence or None
            Axial deflection amplitude (m) of each frequency-dependent mount: one value for
            all, or one per mount (``None`` entries: linear).
        harmonics : int
            Harmonics of the harmonic balance.
        track : str or float
            Linear track damping of the linear hydraulic stiffness.
        """
        amps = self._amplitudes(amplitude)
        dtype = float if freq is None else complex
        k = np.zeros((6, 6), dtype=dtype)
        for m, a in zip(self.mounts, amps, strict=True):
            if freq is None:
                kl = m.static_stiffness
            else:
                kl = m.local_stiffness(float(freq), amplitude=a, harmonics=harmonics, track=track)[
                    0
                ]
            t = m.transform
            k += t.T @ (kl[:, None] * t)
        return k

    def _amplitudes(self, amplitude):
        n = len(self.mounts)
        if amplitude is None:
            return [None] * n
        if np.ndim(amplitude) == 0:
            return [positive("amplitude", amplitude)] * n
        amps = list(amplitude)
        if len(amps) != n:
            raise ValueError(f"amplitude needs one value per mount ({n}), got {len(amps)}")
        return [None if a is None else positive(f"amplitude[{i}]", a) for i, a in enumerate(amps)]

    # --- analyses (see modes.py and response.py) ----------------------------------------
    def torque_roll_axis(self) -> np.ndarray:
        """Unit direction of the torque roll axis, J^-1 e_crank / |J^-1 e_crank|.

        The axis (through the CG) about which the free body starts to rotate under a torque
        about the crankshaft; oriented with a positive component along the crank axis.
        """
        from .modes import torque_roll_axis

        return torque_roll_axis(self)

    def elastic_centre(self):
        """Point (m, from the CG) of least translation-rotation stiffness coupling.

        See :func:`mountctl.powertrain.elastic_centre`.
        """
        from .modes import elastic_centre

        return elastic_centre(self)

    def modes(self, **kwargs):
        """Undamped modes, see :func:`mountctl.powertrain.modes`."""
        from .modes import modes

        return modes(self, **kwargs)

    def forced_response(self, rpm, excitation=None, **kwargs):
        """Response to the engine excitation, see :func:`mountctl.powertrain.forced_response`."""
        from .response import forced_response

        return forced_response(self, rpm, excitation, **kwargs)

    def static_deflection(self, gravity: float = 9.81):
        """CG deflection (m, rad) and mount forces (N, mount axes) under the weight, -z.

        Returns ``(q, forces)`` with ``forces`` of shape (n_mounts, 3): the force each mount
        applies to the powertrain, in mount axes (the support force, +w up for an upright
        mount), from the static stiffness.
        """
        g = positive("gravity", gravity)
        load = np.zeros(6)
        load[2] = -self.mass * g
        q = np.linalg.solve(self.stiffness_matrix(), load)
        forces = np.array([-(m.static_stiffness * (m.transform @ q)) for m in self.mounts])
        return q, forces


def _unit(name, v) -> np.ndarray:
    v = _vector3(name, v)
    n = np.linalg.norm(v)
    if n == 0 or not math.isfinite(n):
        raise ValueError(f"{name} must be a non-zero vector, got {v.tolist()!r}")
    return v / n
