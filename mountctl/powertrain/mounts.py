"""A mount of the powertrain: where it sits, how it is turned, what it is made of.

A mount with axes ``R`` (columns: its axes u, v, w in powertrain axes) and local stiffnesses
``k_u, k_v, k_w`` at ``r`` contributes ``T^T R diag(k) R^T T`` to the powertrain's stiffness
matrix, ``T = T(r)`` (:func:`~mountctl.powertrain.geometry.point_transform`). Its frequency-
and amplitude-dependent stiffness is computed by :func:`mountctl.powertrain.mount_stiffness`;
the parameters here are data only.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from .._fields import field_spec, parameter_set, spec, unit_hints, warn_hints
from .._validate import _float_array, positive
from .._validate import loss_factor as _check_loss
from ..mount.params import HydraulicMount, RubberMount
from .geometry import _rotation, _vector3, point_transform

__all__ = ["Mount"]

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def _as_tuple(a: np.ndarray) -> tuple:
    """A vector or a matrix as (nested) tuples of Python floats: a field's value, whose repr is
    plain numbers (``1.0``, not ``np.float64(1.0)``)."""
    values = np.asarray(a, dtype=float).tolist()
    return tuple(map(tuple, values)) if np.ndim(a) == 2 else tuple(values)


@parameter_set
@dataclass(frozen=True)
class Mount:
    """A mount acting in three directions at a point of the powertrain.

    Warns
    -----
    UserWarning
        For a coordinate of ``position`` over 10 m, naming it: most likely given in mm.
    """

    position: tuple = field_spec(
        "m",
        "Elastic centre of the mount relative to the powertrain CG (powertrain axes).",
        None,
        domain="finite (x, y, z)",
        kind="sequence of 3 float",
        plausible=(0.0, 10.0),
        paper_unit="mm",
        components="xyz",
    )
    stiffness: tuple | RubberMount | HydraulicMount = field(
        metadata=spec(
            "N/m",
            "Local stiffnesses along the mount's axes u, v, w (a torque rod can be given a "
            "small transverse stiffness). Or a mount of the foundation: its axial (vertical) "
            "part along w (for a hydraulic mount the frequency- and amplitude-dependent dynamic "
            "stiffness of :func:`mountctl.dynamic_stiffness`; ``K_m`` at 0 Hz), its horizontal "
            "stiffness ``k_horizontal (1 + i eta_horizontal)`` along u and v.",
            None,
            domain="three > 0, a RubberMount or a HydraulicMount",
            kind="sequence of 3 float, RubberMount or HydraulicMount",
        )
    )
    orientation: tuple | None = field_spec(
        "1",
        "Rotation from mount axes to powertrain axes: its columns are the mount's u, v, w axes "
        "in powertrain axes. None: the identity (w along z, up).",
        None,
        domain="a rotation matrix",
        optional=True,
        kind="3 x 3 array",
        default=None,
    )
    loss_factor: float | tuple = field_spec(
        "1",
        "Hysteretic loss factors of numeric stiffnesses (K (1 + i eta)), one or one per axis. "
        "A foundation mount carries its own loss factors; give 0 then.",
        None,
        domain="[0, 1)",
        kind="float or sequence of 3 float",
        default=0.0,
    )
    name: str | None = field_spec(
        "-",
        "Identifier used in signal names. :class:`Powertrain` names unnamed mounts "
        "``mount1``, ``mount2``, ...",
        None,
        domain="letters, digits and underscores",
        optional=True,
        kind="str",
        default=None,
    )

    def __post_init__(self):
        label = f"mount {self.name!r}" if self.name else "mount"
        position = _as_tuple(_vector3(f"{label} position", self.position))
        object.__setattr__(self, "position", position)
        hints = unit_hints(Mount, {"position": position}, label, "m, from the powertrain CG")
        s = self.stiffness
        eta = _float_array(self.loss_factor, f"{label} loss_factor", "[0, 1)")
        if eta.size not in (1, 3) or eta.ndim != 1:
            raise ValueError(
                f"{label} loss_factor must be one value or one per axis (u, v, w), "
                f"got {self.loss_factor!r}"
            )
        if isinstance(s, RubberMount | HydraulicMount):
            if np.any(eta != 0):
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
            eta = np.broadcast_to(eta, (3,))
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
        warn_hints(hints, stacklevel=3)  # valid, but a coordinate over 10 m (mm?)

    # --- geometry -----------------------------------------------------------------------
    @property
    def transform(self) -> np.ndarray:
        """3 x 6 map from CG coordinates to the mount deflection in mount axes (u, v, w)."""
        return np.asarray(self.orientation).T @ point_transform(self.position)

    @property
    def frequency_dependent(self) -> bool:
        """True for a hydraulic mount (its axial stiffness depends on frequency)."""
        return isinstance(self.stiffness, HydraulicMount)

    @property
    def static_stiffness(self) -> np.ndarray:
        """Local storage stiffnesses (u, v, w) at 0 Hz, N/m."""
        s = self.stiffness
        if isinstance(s, RubberMount | HydraulicMount):
            return np.array([s.k_horizontal, s.k_horizontal, s.k_rubber])
        return np.array(s)
