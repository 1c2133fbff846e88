"""The powertrain as a 6-DOF rigid body on three-directional mounts: its parameters.

Axes and coordinates are those of :mod:`mountctl.powertrain.geometry`. The mass matrix is
``M = diag(m I, J)`` with ``J`` the inertia tensor about the CG; each mount contributes
``T^T R diag(k) R^T T`` to the stiffness matrix (:mod:`mountctl.powertrain.mounts`).

The inertia tensor is the tensor itself: its off-diagonal entries are *minus* the products of
inertia, ``J_xy = -P_xy = -int x y dm``. The parameters here are data: the analyses take them
(:func:`~mountctl.powertrain.modes`, :func:`~mountctl.powertrain.order_response`,
:func:`~mountctl.powertrain.stiffness_matrix`, ...).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .._fields import checked, field_spec, parameter_set, unit_hints, warn_hints
from .._validate import inertia_tensor as check_inertia
from .._validate import positive
from ..engine.params import Engine
from .geometry import COORDINATES, _vector3, point_transform, skew
from .mounts import Mount, _as_tuple

__all__ = ["COORDINATES", "Mount", "Powertrain", "crank_train", "point_transform", "skew"]


@parameter_set
@dataclass(frozen=True)
class Powertrain:
    """A powertrain (engine and transmission) as a rigid body on mounts.

    Raises
    ------
    ValueError
        On a bad inertia tensor, duplicate mount names, or a mount layout whose static
        stiffness matrix has rank below 6.

    Warns
    -----
    UserWarning
        For a mass outside 10-3000 kg (most likely given in g) or a moment of inertia
        ``inertia[i][i]`` outside 0.05-500 kg m^2 (most likely in kg mm^2, g cm^2 or g mm^2),
        naming the field, the value and the likely unit.
    """

    mass: float = field_spec(
        "kg",
        "Mass of the engine and transmission (Table 4: 225 kg); from a motorcycle's engine "
        "to a truck's powertrain.",
        plausible=(10.0, 3000.0),
        paper_unit="g",
    )
    inertia: tuple = field_spec(
        "kg m^2",
        "Inertia tensor about the CG in powertrain axes: the tensor itself, its off-diagonal "
        "entries minus the products of inertia. Its moments (the diagonal) are hinted.",
        None,
        domain="symmetric, positive definite, principal moments with I1 + I2 >= I3",
        kind="3 x 3 array",
        plausible=(0.05, 500.0),
        paper_unit=("kg mm^2", "g cm^2", "g mm^2"),
        components=("xx", "yy", "zz"),
    )
    mounts: tuple = field_spec(
        "-",
        "The mounts; together they must restrain all six rigid-body motions.",
        None,
        domain="at least three Mount",
        kind="sequence of Mount",
    )
    crank_axis: tuple = field_spec(
        "1",
        "Direction of the crankshaft (normalized here); the crank turns in the positive sense "
        "about it. A transverse engine's crank runs along y (the default).",
        None,
        domain="a non-zero vector",
        kind="sequence of 3 float",
        default=(0.0, 1.0, 0.0),
    )
    crank_train: Engine | None = field_spec(  # noqa: RUF009 (a Field, as dataclasses.field)
        "-",
        "The engine's crank train, for the engine excitation "
        "(:func:`mountctl.powertrain.engine_excitation`); its ``mass`` is not used.",
        None,
        domain="an Engine",
        optional=True,
        default=None,
    )

    def __post_init__(self):
        with checked(self):  # the mass's unit hint with the field checks
            self._check()
        moments = tuple(np.diag(np.asarray(self.inertia)).tolist())
        warn_hints(unit_hints(Powertrain, {"inertia": moments}, "Powertrain"), stacklevel=3)

    def _check(self):
        object.__setattr__(self, "inertia", _as_tuple(check_inertia("inertia", self.inertia)))
        n = _vector3("crank_axis", self.crank_axis)
        if np.linalg.norm(n) == 0:
            raise ValueError("crank_axis must be a non-zero vector")
        object.__setattr__(self, "crank_axis", _as_tuple(n / np.linalg.norm(n)))
        if self.crank_train is not None and not isinstance(self.crank_train, Engine):
            raise ValueError(f"crank_train must be an Engine or None, got {self.crank_train!r}")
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
        ev, vec = np.linalg.eigh(self.stiffness_matrix())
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
        m[3:, 3:] = self.inertia
        return m

    def stiffness_matrix(self) -> np.ndarray:
        """6 x 6 static (0 Hz) stiffness matrix about the CG (N/m, N, N m/rad), real.

        The dynamic (complex, frequency- and amplitude-dependent) matrix is
        :func:`mountctl.powertrain.stiffness_matrix`.
        """
        k = np.zeros((6, 6))
        for m in self.mounts:
            t = m.transform
            k += t.T @ (m.static_stiffness[:, None] * t)
        return k


def crank_train(
    piston_mass: float,
    rod_mass: float,
    rod_inertia: float,
    rod_cg_big_end: float,
    rod_cg_small_end: float,
    crank_radius: float,
    rod_length: float,
    cylinders: int = 4,
) -> Engine:
    """The crank train of Table 4 (piston and connecting rod) as the package's engine class.

    The piston and the rod's share at the crank pin make up the reciprocating mass
    ``M_p = piston_mass + rod_mass rod_cg_big_end / rod_length``; the rod's own mass, inertia
    and CG position feed the inertia torque.

    Parameters
    ----------
    piston_mass : float
        Piston with pin and rings, kg (Table 4: 1.34 kg).
    rod_mass : float
        Connecting rod, kg (1.13 kg).
    rod_inertia : float
        Rod's moment of inertia about its CG, kg m^2 (0.00349 kg m^2).
    rod_cg_big_end : float
        Distance of the rod's CG from the crank-pin centre, m (0.045 m).
    rod_cg_small_end : float
        Distance of the rod's CG from the piston-pin centre, m (0.11 m); the two distances
        must add up to the rod length.
    crank_radius : float
        Crank radius R, m (0.0445 m).
    rod_length : float
        Rod length L between the pin centres, m (0.155 m).
    cylinders : int
        The in-line four, 4.

    Returns
    -------
    Engine
        Without ``mass``.
    """
    for f, v in (("piston_mass", piston_mass), ("rod_mass", rod_mass)):
        positive(f, v)
    big = positive("rod_cg_big_end", rod_cg_big_end)
    small = positive("rod_cg_small_end", rod_cg_small_end)
    length = positive("rod_length", rod_length)
    if abs(big + small - length) > 1e-6 * length:
        raise ValueError(
            f"rod_cg_big_end + rod_cg_small_end = {big + small!r} m must equal rod_length "
            f"= {length!r} m"
        )
    return Engine(
        mass=None,
        reciprocating_mass=piston_mass + rod_mass * big / length,
        crank_radius=crank_radius,
        rod_length=length,
        cylinders=cylinders,
        rod_mass=rod_mass,
        rod_inertia=rod_inertia,
        rod_cg_big_end=big,
    )
