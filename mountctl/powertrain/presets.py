"""The powertrain of Yim, Choi, Lee (Table 4) on a default three-mount transverse FWD layout.

Reading of Table 4
------------------
Table 4 lists fifteen values without names. They are read, in order, as:

=============  ==========================================================================
1.34 kg        piston mass (with pin and rings)
1.13 kg        connecting-rod mass
0.00349 kg m2  rod moment of inertia about its CG
0.0445 m       crank radius R (Table 3)
0.155 m        rod length L (Table 3)
0.0563 m       **unidentified**; close to, but not equal to, the rod's radius of gyration
               sqrt(0.00349/1.13) = 0.0556 m; not used
0.045 m        rod CG from the crank-pin (big-end) centre
0.11 m         rod CG from the piston-pin (small-end) centre (0.045 + 0.11 = 0.155 = L)
225 kg         powertrain mass
8.51, 24.18,   moments of inertia I_xx, I_yy, I_zz (kg m2) in Table 4's axes
19.09
0.54, 5.39,    products of inertia P_xy, P_xz, P_yz (kg m2), lexicographic order
0.27
=============  ==========================================================================

The paper checks this reading itself: the equivalent reciprocating mass
1.34 + 1.13 * 0.045/0.155 = 1.668 kg is Table 3's M_p = 1.67 kg, which needs the big-end
distance 0.045 m.

**Products of inertia.** The last three values are taken as the products: a table of a body's
inertia lists the three moments then the three products (as DADS and ADAMS input does), the
three largest values pass the moments' triangle inequality, and the last three are small
against them. Which product is which matters: 5.39 as P_xz (the order P_xy, P_xz, P_yz, also
ADAMS's IXY, IZX, IYZ) gives principal moments 6.23, 21.35, 24.20 kg m2; as P_yz (the cyclic
order P_xy, P_yz, P_zx) 8.47, 15.71, 27.60 kg m2: the smallest 36 % higher, the middle one
26 % lower. We take P_xz: two
of the three common orders agree on it, and in the engine axes below it couples the crankshaft
direction with the vertical, which is where a transaxle hanging low at one end of the engine
puts its largest product. The sign of the products is not given; they are taken as printed,
P = int x y dm >= 0, so the tensor has -P off the diagonal.

**Axes.** The smallest moment, 8.51 kg m2, is read as the moment about the crankshaft: a
transverse in-line four with its transaxle is longest along the crank, so its moment about the
crank axis is the smallest (24.18 then is the moment about the fore-aft axis, which has the
long crank direction in its lever arms, and 19.09 the yaw moment). Table 4's axes are thus
taken as engine axes (x_E along the crank, y_E, z_E up); for a transverse engine in ISO 8855
vehicle axes x_E -> +y (left), z_E -> +z and so y_E -> -x (rearward).

Default mount layout
--------------------
The paper gives no mount positions. Its single-mount model carries M_en = 75 kg (Table 3) =
225 kg / 3: one of three identical mounts, each carrying a third of the powertrain. The default
layout therefore puts three identical Table 2 mounts (393 N/mm vertical, 116 N/mm horizontal,
axes upright) so that they share the weight equally (the powertrain CG at the centroid of the
three mounts in plan view), in the usual transverse FWD three-point arrangement (timing-side
mount, gearbox-side mount, rear mount; e.g. Fiat's service documentation for its transverse
engines): the timing-side (engine, right) and gearbox-side (transmission, left) mounts on the
side rails at the ends of the crankshaft, 0.20 m above the CG, and a rear mount on the
subframe, 0.10 m below it. The distances are typical of a 2 L transverse powertrain and are
**assumed**. The heave mode then matches the paper's 75 kg single mount (11.5 Hz on the rubber
mount).
"""

from __future__ import annotations

import numpy as np

from ..engine.presets import yim2002_crank_train
from ..mount.params import HydraulicMount, RubberMount
from ..mount.presets import yim2002_mount, yim2002_rubber_mount
from .model import Powertrain
from .mounts import Mount

__all__ = [
    "DEFAULT_LAYOUT",
    "ENGINE_TO_VEHICLE",
    "default_mounts",
    "table4_inertia",
    "yim2002_inertia",
    "yim2002_powertrain",
]

TABLE4_UNIDENTIFIED_LENGTH = 0.0563
"""Table 4's 0.0563 m, not identified (not used)."""

ENGINE_TO_VEHICLE = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
"""Rotation from Table 4's engine axes (x_E along the crank) to ISO vehicle axes.

Columns: x_E -> +y, y_E -> -x, z_E -> +z.
"""

DEFAULT_LAYOUT = {
    "engine": (0.10, -0.40, 0.20),
    "transmission": (0.10, 0.40, 0.20),
    "rear": (-0.20, 0.0, -0.10),
}
"""Default mount positions relative to the CG, m (ISO vehicle axes; assumed, see module)."""


def table4_inertia(products: str = "xy-xz-yz") -> np.ndarray:
    """The inertia tensor of Table 4 in its own (engine) axes, kg m^2.

    Parameters
    ----------
    products : {"xy-xz-yz", "xy-yz-zx"}
        Which products the values 0.54, 5.39, 0.27 are (the default, see the module; the
        alternative is offered to show the effect of the reading).

    Returns
    -------
    ndarray (3, 3)
        kg m^2, off-diagonal minus the products.
    """
    ixx, iyy, izz = 8.51, 24.18, 19.09
    p1, p2, p3 = 0.54, 5.39, 0.27
    if products == "xy-xz-yz":
        pxy, pxz, pyz = p1, p2, p3
    elif products == "xy-yz-zx":
        pxy, pyz, pxz = p1, p2, p3
    else:
        raise ValueError(f"products must be 'xy-xz-yz' or 'xy-yz-zx', got {products!r}")
    return np.array([[ixx, -pxy, -pxz], [-pxy, iyy, -pyz], [-pxz, -pyz, izz]])


def yim2002_inertia(products: str = "xy-xz-yz") -> np.ndarray:
    """Table 4's inertia tensor in ISO vehicle axes (crank along y), kg m^2.

    Parameters
    ----------
    products : {"xy-xz-yz", "xy-yz-zx"}
        The reading of Table 4's products (see :func:`table4_inertia`).

    Returns
    -------
    ndarray (3, 3)
        kg m^2.
    """
    q = ENGINE_TO_VEHICLE
    return q @ table4_inertia(products) @ q.T


def default_mounts(mount: RubberMount | HydraulicMount | None = None) -> tuple[Mount, ...]:
    """The default three-mount layout (:data:`DEFAULT_LAYOUT`), all with ``mount``.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount, optional
        The mount at every position; the paper's hydraulic mount
        (:func:`mountctl.presets.yim2002_mount`) by default.

    Returns
    -------
    tuple of Mount
        Named ``engine``, ``transmission``, ``rear``, axes upright.
    """
    mount = yim2002_mount() if mount is None else mount
    return tuple(Mount(pos, mount, name=name) for name, pos in DEFAULT_LAYOUT.items())


def yim2002_powertrain(mount: str | RubberMount | HydraulicMount = "hydraulic") -> Powertrain:
    """The powertrain of Yim et al., Table 4, on the default three-mount layout.

    Parameters
    ----------
    mount : {"hydraulic", "rubber"} or a mount parameter set
        The mount at each of the three positions: the paper's hydraulic mount
        (:func:`mountctl.presets.yim2002_mount`, Tables 2-3) or its rubber mount
        (:func:`mountctl.presets.yim2002_rubber_mount`).

    Returns
    -------
    Powertrain
        225 kg, Table 4's inertia in vehicle axes, crank along y, the Table 4 crank train
        (:func:`yim2002_crank_train`, an :class:`~mountctl.engine.params.Engine`).

    Examples
    --------
    >>> pt = yim2002_powertrain("rubber")
    >>> pt.mass, pt.mount_names, round(pt.crank_train.reciprocating_mass, 3)
    (225.0, ['engine', 'transmission', 'rear'], 1.668)
    """
    if isinstance(mount, str):
        if mount == "hydraulic":
            params = yim2002_mount()
        elif mount == "rubber":
            params = yim2002_rubber_mount()
        else:
            raise ValueError(f"mount must be 'hydraulic', 'rubber' or a mount, got {mount!r}")
    elif isinstance(mount, RubberMount | HydraulicMount):
        params = mount
    else:
        raise ValueError(f"mount must be 'hydraulic', 'rubber' or a mount, got {mount!r}")
    return Powertrain(
        mass=225.0,
        inertia=yim2002_inertia(),
        mounts=default_mounts(params),
        crank_axis=(0.0, 1.0, 0.0),
        crank_train=yim2002_crank_train(),
    )
