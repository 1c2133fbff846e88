"""Dynamic stiffness of the powertrain's mounts and of the whole mount system.

Each mount's local stiffness along its axes u, v, w: hysteretic rubber ``K (1 + i eta)``
transverse (u, v) and, along w, the rubber's, or a hydraulic mount's exact linear dynamic
stiffness (:func:`mountctl.linear_dynamic_stiffness`), or with an ``amplitude`` its
harmonic-balance stiffness at that axial deflection (:func:`mountctl.dynamic_stiffness`).
Assembled about the CG:

.. math:: K^*(f) = \\sum_i T_i^T R_i\\, \\mathrm{diag}(k^*_i(f))\\, R_i^T T_i
"""

from __future__ import annotations

import numpy as np

from .._validate import frequency_grid, nonnegative, positive
from ..mount.linear import linear_dynamic_stiffness
from ..mount.params import HydraulicMount, RubberMount
from ..mount.stiffness import dynamic_stiffness
from .model import Powertrain
from .mounts import Mount

__all__ = ["mount_stiffness", "static_deflection", "stiffness_matrix"]


def mount_stiffness(
    mount: Mount, freq=None, *, amplitude=None, harmonics: int = 1, track="small_amplitude"
) -> np.ndarray:
    """Complex local stiffnesses of a mount along its axes u, v, w, N/m.

    Parameters
    ----------
    mount : Mount
        The mount.
    freq : float, array_like or None
        Frequencies, Hz. ``None``: the static (0 Hz) storage stiffness, real, shape (3,).
    amplitude : float or None
        Axial deflection amplitude, m, for the amplitude-dependent dynamic stiffness of a
        hydraulic mount (harmonic balance, :func:`mountctl.dynamic_stiffness`). ``None``:
        the linear (small-amplitude) dynamic stiffness.
    harmonics : int
        Harmonics of the harmonic balance (with ``amplitude``).
    track : str or float
        Linear track damping for the linear hydraulic stiffness (see
        :func:`mountctl.track_damping`); ignored with ``amplitude``.

    Returns
    -------
    ndarray
        N/m, shape (n_freq, 3), complex (or (3,), real, for ``freq=None``).

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_rubber_mount
    >>> k = mount_stiffness(Mount((0.0, 0.0, 0.0), yim2002_rubber_mount()), [10.0])
    >>> complex(k[0, 2])  # K_m (1 + i eta_m), N/m
    (393000+30261j)
    """
    if not isinstance(mount, Mount):
        raise ValueError(f"mount must be a Mount, got {mount!r}")
    if freq is None:
        return mount.static_stiffness
    f = frequency_grid(freq)
    s = mount.stiffness
    out = np.empty((f.size, 3), dtype=complex)
    if isinstance(s, RubberMount | HydraulicMount):
        out[:, :2] = s.k_horizontal * (1 + 1j * s.eta_horizontal)
        if isinstance(s, RubberMount):
            out[:, 2] = s.k_rubber * (1 + 1j * s.eta_rubber)
        elif amplitude is None:
            out[:, 2] = linear_dynamic_stiffness(s, f, track=track).stiffness[0]
        else:
            res = dynamic_stiffness(s, f, amplitude=amplitude, harmonics=harmonics)
            out[:, 2] = res.stiffness[0]
    else:
        out[:] = np.array(s) * (1 + 1j * np.array(mount.loss_factor))
    return out


def _amplitudes(powertrain: Powertrain, amplitude):
    n = len(powertrain.mounts)
    if amplitude is None:
        return [None] * n
    if np.ndim(amplitude) == 0:
        return [positive("amplitude", amplitude)] * n
    amps = list(amplitude)
    if len(amps) != n:
        raise ValueError(f"amplitude needs one value per mount ({n}), got {len(amps)}")
    return [None if a is None else positive(f"amplitude[{i}]", a) for i, a in enumerate(amps)]


def stiffness_matrix(
    powertrain: Powertrain,
    freq=None,
    *,
    amplitude=None,
    harmonics: int = 1,
    track="small_amplitude",
) -> np.ndarray:
    """6 x 6 stiffness matrix of the mounts about the CG (N/m, N, N m/rad).

    Parameters
    ----------
    powertrain : Powertrain
        The powertrain on its mounts.
    freq : float or None
        Hz. ``None``: the static (0 Hz) real stiffness (:meth:`Powertrain.stiffness_matrix`).
        Otherwise the complex dynamic stiffness at that frequency (hysteretic rubber, exact
        linear hydraulic mount or, with ``amplitude``, the harmonic balance).
    amplitude : float, sequence or None
        Axial deflection amplitude (m) of each frequency-dependent mount: one value for
        all, or one per mount (``None`` entries: linear).
    harmonics : int
        Harmonics of the harmonic balance.
    track : str or float
        Linear track damping of the linear hydraulic stiffness.

    Returns
    -------
    ndarray (6, 6)
        Real for ``freq=None``, complex otherwise.
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    amps = _amplitudes(powertrain, amplitude)
    if freq is None:
        return powertrain.stiffness_matrix()
    freq = nonnegative("freq", freq)  # one frequency: the matrix is at a single point
    k = np.zeros((6, 6), dtype=complex)
    for m, a in zip(powertrain.mounts, amps, strict=True):
        kl = mount_stiffness(m, freq, amplitude=a, harmonics=harmonics, track=track)[0]
        t = m.transform
        k += t.T @ (kl[:, None] * t)
    return k


def static_deflection(powertrain: Powertrain, gravity: float = 9.81):
    """CG deflection and mount forces under the powertrain's weight (along -z).

    Parameters
    ----------
    powertrain : Powertrain
        The powertrain on its mounts (static stiffness).
    gravity : float
        Gravitational acceleration, m/s^2.

    Returns
    -------
    q : ndarray (6,)
        CG deflection (m) and rotation (rad).
    forces : ndarray (n_mounts, 3)
        The force each mount applies to the powertrain, N, in mount axes (the support
        force, +w up for an upright mount).
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    g = positive("gravity", gravity)
    load = np.zeros(6)
    load[2] = -powertrain.mass * g
    q = np.linalg.solve(powertrain.stiffness_matrix(), load)
    forces = np.array([-(m.static_stiffness * (m.transform @ q)) for m in powertrain.mounts])
    return q, forces
