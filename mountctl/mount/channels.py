"""The nonlinear channels of a hydraulic mount and its Lur'e plant, for the periodic solvers.

The mount's linear part is its one linear model (:func:`mountctl.mount.two_port.two_port`,
eqs. 4-7) with the channels open; each :class:`Channel` names an output it reads and an input
it drives, with the static law between them:

* the inertia track: ``f_track = loss_force(v_chamber)`` (eq. 5 in chamber coordinates);
* the decoupler cage, if any: ``f_cage = cage_force(x_plate)``: zero inside the free gap,
  a stiff contact beyond it, switched smoothly (width ``Decoupler.smoothing``) so that Newton
  stays well-posed;
* the chamber's vapour-pressure floor under ``cavitation="model"``:
  ``dp_cavitation = law(p_linear)`` (:mod:`mountctl.mount.cavitation`; not odd).

Every law is a :class:`~mountctl.nonlinear.static_law.StaticLaw` (the friction model or the
cage as its structure, the mount's numbers as its parameters) and works on NumPy arrays and on
CasADi symbols. The same signals name the inputs and outputs of the open python-control block
(``hydraulic_mount(params, track="open")``), which the time simulation closes.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..nonlinear.lure import Channel
from .cavitation import cavitation_channel
from .laws import cage_law, cage_small_signal_stiffness, track_damping, track_law
from .params import HydraulicMount, RubberMount
from .track_flow import chamber_impedance
from .two_port import MountNumbers, hysteretic, two_port

__all__ = [
    "Channel",
    "MountPlant",
    "block_channels",
    "mount_plant",
    "nonlinear_channels",
]


def nonlinear_channels(mount: HydraulicMount) -> list[Channel]:
    """The nonlinear channels of a hydraulic mount's open block, in block input order.

    Parameters
    ----------
    mount : HydraulicMount
        The mount's parameters.

    Returns
    -------
    list of Channel
        The track (``f_track`` from ``v_chamber``, the loss force of eq. 5 in chamber
        coordinates, N), with a decoupler the cage (``f_cage`` from ``x_plate``, N) and, under
        ``cavitation="model"``, the chamber's vapour-pressure floor (``dp_cavitation`` from
        ``p_linear``, Pa, :mod:`mountctl.mount.cavitation`).
    """
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"mount must be a HydraulicMount, got {mount!r}")
    out = [Channel("f_track", "v_chamber", track_law(mount), track_damping(mount), True)]
    if mount.decoupler is not None:
        d = mount.decoupler
        out.append(Channel("f_cage", "x_plate", cage_law(d), cage_small_signal_stiffness(d), True))
    cavitation = cavitation_channel(mount)
    if cavitation is not None:
        out.append(cavitation)
    return out


def block_channels(mount, name: str) -> list[Channel]:
    """The nonlinear channels of a mount block named ``name`` inside an interconnection.

    Interconnections prefix a mount's open signals with its block name (``f_track_<name>``,
    ``v_chamber_<name>``, ``f_cage_<name>``, ``x_plate_<name>``); a rubber mount has none.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    name : str
        The mount block's name in the interconnection.

    Returns
    -------
    list of Channel

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> [c.input for c in block_channels(yim2002_mount(), "front")]
    ['f_track_front']
    """
    if not isinstance(mount, HydraulicMount):
        return []
    return [c.renamed(name) for c in nonlinear_channels(mount)]


class MountPlant:
    """The Lur'e plant of a mount driven at the top, base fixed: the one linear model's gains.

    At each harmonic k omega the rubber is K (1 + i eta) (exact hysteresis; elastic at the
    mean, k = 0) and an unsteady track has its exact Womersley impedance; the gains are those
    of :func:`~mountctl.mount.two_port.two_port` with the channels open.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters (SI units).

    Attributes
    ----------
    mount : RubberMount or HydraulicMount
    channels : list of Channel
        :func:`nonlinear_channels` (none for a rubber mount).
    outputs : list of str
        ``f_base`` (N) and, for a hydraulic mount, ``p_chamber`` (Pa) and ``x_chamber`` (m).

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> plant = MountPlant(yim2002_mount())
    >>> g_yw, g_yu, g_zw, g_zu = plant.gains([0.0])
    >>> round(float(g_zw[0, 0].real) / 1e3)  # static stiffness K_m, N/mm
    393
    """

    def __init__(self, mount):
        if isinstance(mount, HydraulicMount):
            self.channels = nonlinear_channels(mount)
            self.outputs = ["f_base", "p_chamber", "x_chamber"]
            d = mount.decoupler
            self._numbers = MountNumbers.of(
                mount, None if d is None else cage_small_signal_stiffness(d)
            )
        elif isinstance(mount, RubberMount):
            self.channels, self.outputs, self._numbers = [], ["f_base"], None
        else:
            raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
        self.mount = mount

    @property
    def n_channels(self) -> int:
        """Number of nonlinear channels."""
        return len(self.channels)

    def gains(self, omega):
        """Gains at angular frequencies ``omega`` (rad/s, >= 0; 0 is the mean).

        Parameters
        ----------
        omega : array_like
            Angular frequencies, rad/s.

        Returns
        -------
        g_yw, g_yu, g_zw, g_zu : ndarray, complex
            Shapes (n, n_c), (n, n_c, n_c), (n, n_z), (n, n_z, n_c): channel outputs and
            performance outputs per unit top displacement phasor (per m) and per unit channel
            input phasor.
        """
        omega = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
        rubber = hysteretic(omega > 0)
        m = self.mount
        if self._numbers is None:
            g_zw = rubber(m.k_rubber, m.eta_rubber, omega)[:, None]
            empty = np.zeros((omega.size, 0), complex)
            return empty, np.zeros((omega.size, 0, 0), complex), g_zw, empty[:, None, :]
        fluid = chamber_impedance(m, omega) if m.track_flow == "unsteady" else None
        inputs = [c.input for c in self.channels]
        res = two_port(self._numbers, omega, rubber=rubber, fluid=fluid, inputs=["x_top", *inputs])
        ys = [getattr(res, c.output) for c in self.channels]
        zs = [getattr(res, name) for name in self.outputs]

        def stack(rows, cols):
            return np.stack(
                [np.stack([np.broadcast_to(r[c], omega.shape) for c in cols], -1) for r in rows],
                1,
            )

        g_yw, g_zw = stack(ys, ["x_top"])[..., 0], stack(zs, ["x_top"])[..., 0]
        return g_yw, stack(ys, inputs), g_zw, stack(zs, inputs)


def mount_plant(mount) -> MountPlant:
    """Lur'e plant of a mount driven at the top (x_top, v_top), base fixed.

    Plants are cached per parameter set (the last 64).

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters (SI units).

    Returns
    -------
    MountPlant
        Excited by the top displacement; performance outputs ``f_base`` (N) and, for a
        hydraulic mount, ``p_chamber`` (Pa) and ``x_chamber`` (m).
    """
    try:
        return _cached_plant(mount)
    except TypeError:  # an unhashable parameter set
        return MountPlant(mount)


@lru_cache(maxsize=64)
def _cached_plant(mount) -> MountPlant:
    return MountPlant(mount)
