"""The mount's static laws: the track loss force, the decoupler cage, their linearizations.

Chamber coordinates (paper eq. 4): the chamber displacement x_c is the fluid volume pumped
through the track divided by A_c, so the track velocity is u = (A_c/A_t) v_c. The loss force on
the fluid in chamber coordinates is the pressure drop of eq. (5) times A_c:

.. math::

    f_{track} = A_c \\left(f \\frac{L_t}{D_h} + K\\right) \\frac{\\rho}{2} |u| u,
    \\qquad u = \\frac{A_c}{A_t} v_c

A damping c_t in track coordinates (force on the track fluid per track velocity, as the paper's
c = 0.24 N s/m of eq. 10) is c_t (A_c/A_t)^2 in chamber coordinates.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from functools import partial

import numpy as np
from scipy.optimize import brentq

from .._validate import positive
from ..nonlinear.describing import first_harmonic_gain
from ..nonlinear.static_law import Similarity, StaticLaw
from .decoupler import cage_force, cage_law, cage_small_signal_stiffness
from .friction import friction_loss, loss_pressure
from .params import HydraulicMount
from .two_port import laminar_track_damping

__all__ = [
    "PAPER_TRACK_DAMPING",
    "TRACK_DAMPING_METHODS",
    "TrackNumbers",
    "cage_force",
    "cage_law",
    "cage_small_signal_stiffness",
    "equivalent_damping",
    "loss_force",
    "track_damping",
    "track_law",
    "track_velocity_for_damping",
]

PAPER_TRACK_DAMPING = 0.24
"""The paper's linear track damping for the vehicle simulation, N s/m in track coordinates."""

TRACK_DAMPING_METHODS = ("small_amplitude", "paper", "equivalent")
"""The linearizations of :func:`track_damping`; the blocks also accept ``"harmonic_balance"``
(:func:`mountctl.mount.stiffness.harmonic_balance_track_damping`)."""

_N_QUAD = 4096  # samples of the describing-function quadrature (periodic trapezoid)


@dataclass(frozen=True)
class TrackNumbers:
    """The numbers of the track loss law (SI units; floats or CasADi scalars).

    Attributes
    ----------
    area_ratio : float
        A_c / A_t (eq. 4).
    chamber_area : float
        A_c, m^2.
    track_length, track_diameter : float
        L_t, D_h, m.
    viscosity, density : float
        nu (m^2/s), rho (kg/m^3).
    minor_loss : float
        K of eq. (5).
    friction : float
        A constant Darcy friction factor (0, unread, for a friction model given by name).
    """

    area_ratio: object
    chamber_area: object
    track_length: object
    track_diameter: object
    viscosity: object
    density: object
    minor_loss: object
    friction: object

    @classmethod
    def of(cls, p) -> TrackNumbers:
        """The law's numbers of a :class:`HydraulicMount` (or of any record with its field
        names, e.g. :class:`~mountctl.mount.two_port.MountNumbers` of CasADi symbols)."""
        friction = p.friction
        return cls(
            area_ratio=p.chamber_area / p.track_area,
            chamber_area=p.chamber_area,
            track_length=p.track_length,
            track_diameter=p.track_diameter,
            viscosity=p.viscosity,
            density=p.density,
            minor_loss=p.minor_loss,
            friction=0.0 if isinstance(friction, str) else friction,
        )

    @property
    def track_area(self):
        """A_t = A_c / (A_c/A_t), m^2."""
        return self.chamber_area / self.area_ratio


def loss_force(mount: HydraulicMount, v_chamber):
    """Track loss force in chamber coordinates, N, at chamber velocity ``v_chamber``.

    Works on NumPy arrays and CasADi symbols; see :mod:`mountctl.mount.friction`.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (track geometry, fluid, friction law).
    v_chamber : float, array or CasADi symbol
        Chamber velocity v_c, m/s (the track velocity is (A_c/A_t) v_c).

    Returns
    -------
    float, array or CasADi symbol
        N.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()
    >>> bool(loss_force(m, -0.1) == -loss_force(m, 0.1))  # odd in the velocity
    True
    """
    return track_law(mount)(v_chamber)


def _loss_law(kind, v_chamber, p: TrackNumbers):
    """The loss force of :func:`loss_force` with the mount's :class:`TrackNumbers` ``p``;
    ``kind`` is the friction model's name or ``"constant"``."""
    friction = p.friction if kind == "constant" else kind
    return p.chamber_area * loss_pressure(
        friction,
        p.area_ratio * v_chamber,
        length=p.track_length,
        diameter=p.track_diameter,
        viscosity=p.viscosity,
        density=p.density,
        minor_loss=p.minor_loss,
    )


def _unsteady_loss_law(kind, v_chamber, p: TrackNumbers):
    """:func:`_loss_law` less its laminar part c_t v_c
    (:func:`~mountctl.mount.two_port.laminar_track_damping`)."""
    if kind not in ("laminar", "churchill"):
        return _loss_law(kind, v_chamber, p)
    return _loss_law(kind, v_chamber, p) - laminar_track_damping(p) * v_chamber


def track_law(mount: HydraulicMount) -> StaticLaw:
    """The track loss force of :func:`loss_force` as a :class:`StaticLaw`.

    Its structure is the friction model (a name, or ``"constant"`` for a constant factor);
    its parameters are the mount's :class:`TrackNumbers`, so that compiled solvers serve
    every mount with the same friction model. With
    ``track_flow="unsteady"`` the laminar loss is in the track impedance
    (:mod:`mountctl.mount.track_flow`), so the law keeps the minor loss and the friction less
    its laminar part, f - 64/Re ("laminar": none; "churchill": the transitional and
    turbulent excess; "blasius" and a constant f have no laminar part and stay as they are).
    The excess is quasi-steady and adds to the full Womersley resistance, which is above the
    steady 64/Re from about 1.5 Hz for Table 3's track: a modelling assumption that counts the
    Stokes layer's extra laminar loss on top of the turbulent wall shear that partly replaces
    it once the flow is turbulent, so it errs towards too much loss at mm amplitudes (of the
    order of 5 % of the loss near the track resonance by an independent estimate).

    Parameters
    ----------
    mount : HydraulicMount
        The mount (track geometry, fluid, friction law).

    Returns
    -------
    StaticLaw
        ``law(v_chamber)`` in N, v_chamber in m/s.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> law = track_law(yim2002_mount())
    >>> law.kind, bool(law(0.1) == loss_force(yim2002_mount(), 0.1))
    ('churchill', True)
    """
    friction = mount.friction
    kind = friction if isinstance(friction, str) else "constant"
    unsteady = mount.track_flow == "unsteady"
    return StaticLaw(
        _unsteady_loss_law if unsteady else _loss_law,
        kind,
        TrackNumbers.of(mount),
        similarity=_similarity(mount, kind, unsteady),
    )


def _unit_friction(kind, x, p):
    """The friction loss f |x| x of the model ``kind`` at D_h = nu = 1 (x: the signed Reynolds
    number)."""
    return friction_loss(kind, x, 1.0, 1.0)


def _similarity(mount: HydraulicMount, kind, unsteady: bool) -> Similarity:
    """The loss force through the friction model's unit law.

    With u = (A_c/A_t) v_c and Re = u D_h / nu, every model has f |u| u = (nu/D_h)^2
    phi_1(Re), phi_1 its loss at D_h = nu = 1, so f_track = A_c (rho/2) [(L_t/D_h)
    (nu/D_h)^2 phi_1((A_c/A_t) (D_h/nu) v_c) + K (A_c/A_t)^2 |v_c| v_c], less the laminar
    c_t v_c for an unsteady track.
    """
    a, d, nu = mount.area_ratio, mount.track_diameter, mount.viscosity
    half = 0.5 * mount.density * mount.chamber_area
    quadratic = half * mount.minor_loss * a * a
    lam = laminar_track_damping(mount) if kind in ("laminar", "churchill") else 0.0
    linear = -lam if unsteady else 0.0
    if kind == "constant":
        return Similarity(
            None, quadratic=quadratic + half * mount.friction * mount.track_length / d * a * a
        )
    if kind == "laminar":
        return Similarity(None, quadratic=quadratic, linear=lam + linear)
    unit = StaticLaw(_unit_friction, kind, ())
    gain = half * mount.track_length / d * (nu / d) ** 2
    return Similarity(unit, scale=a * d / nu, gain=gain, quadratic=quadratic, linear=linear)


def _small_amplitude(mount: HydraulicMount) -> float:
    """d f_track / d v_c at v_c = 0, N s/m (chamber coordinates): the laminar limit.

    Zero for ``track_flow="unsteady"``, whose impedance carries the laminar damping.
    """
    if mount.track_flow == "unsteady":
        return 0.0
    if mount.friction in ("laminar", "churchill"):
        return float(laminar_track_damping(mount))
    return 0.0


def equivalent_damping(mount: HydraulicMount, chamber_amplitude, frequency):
    """One-term equivalent damping C_e of the track, N s/m (chamber coordinates), eq. (7).

    For a chamber motion x_c = X_c sin(omega t) it is the first Fourier coefficient of the loss
    force divided by the velocity amplitude X_c omega (a describing function). For a constant
    friction factor f this is exactly the paper's

    .. math::

        C_e = \\frac{4}{3\\pi}\\left(f\\frac{L_t}{D_h} + K\\right)\\rho A_t
              \\left(\\frac{A_c}{A_t}\\right)^3 X_c \\omega \\qquad (7)

    and for Reynolds-dependent friction it is evaluated by quadrature over the cycle.

    Parameters
    ----------
    mount : HydraulicMount
    chamber_amplitude : float or array
        X_c, m (> 0).
    frequency : float or array
        Frequency of the motion, Hz (> 0); for the engine this is twice the crank frequency.
    """
    xc = np.asarray(chamber_amplitude, dtype=float)
    f = np.asarray(frequency, dtype=float)
    for name, val in (("chamber_amplitude", xc), ("frequency", f)):
        if np.any(~np.isfinite(val)) or np.any(val <= 0):
            raise ValueError(f"{name} must be finite and positive, got {val!r}")
    with np.errstate(over="ignore", invalid="ignore"):
        v = xc * 2 * math.pi * f
        out = _describing(mount, v)
    if not np.all(np.isfinite(out)):
        raise ValueError(
            f"equivalent damping is not finite for chamber_amplitude={xc.tolist()!r} m and "
            f"frequency={f.tolist()!r} Hz (a chamber velocity of {np.max(v):.3g} m/s)"
        )
    return out


def _describing(mount: HydraulicMount, v_amp):
    """First-harmonic gain of the loss force for v_c = V sin(theta), N s/m."""
    v_amp = np.asarray(v_amp, dtype=float)
    if not isinstance(mount.friction, str):
        return 8.0 / (3.0 * math.pi) * mount._quadratic(mount.friction) * v_amp
    return first_harmonic_gain(partial(loss_force, mount), v_amp, _N_QUAD)


# the operating-point arguments of track_damping that each method reads (the others: none)
TRACK_ARGUMENTS = {"equivalent": ("chamber_amplitude", "frequency")}


def track_damping(
    mount: HydraulicMount,
    method="small_amplitude",
    *,
    chamber_amplitude: float | None = None,
    frequency: float | None = None,
    amplitude: float | None = None,
) -> float:
    """Linear track damping in chamber coordinates, N s/m: the one linearization of the track.

    An operating-point argument that the method does not read is an error, never ignored.

    Parameters
    ----------
    mount : HydraulicMount
    method : {"small_amplitude", "paper", "equivalent"} or float
        ``"small_amplitude"``: the slope of the loss law at zero flow (laminar Poiseuille
        friction 32 rho nu L_t A_c^2 / (D_h^2 A_t) for the ``"laminar"`` and ``"churchill"``
        models; zero for the others). ``"paper"``: the paper's vehicle value c = 0.24 N s/m in
        track coordinates (eq. 10), times (A_c/A_t)^2. ``"equivalent"``: eq. (7)'s C_e at
        ``chamber_amplitude`` (m) and ``frequency`` (Hz), see :func:`equivalent_damping`.
        A number is taken as the damping itself (N s/m, chamber coordinates).
    chamber_amplitude : float
        X_c (m), for ``"equivalent"``.
    frequency : float
        Hz, for ``"equivalent"``.
    amplitude : float
        Read by no method here (``"harmonic_balance"``, in the blocks, reads it).
    """
    given = zip(
        ("chamber_amplitude", "frequency", "amplitude"),
        (chamber_amplitude, frequency, amplitude),
        strict=True,
    )
    uses = TRACK_ARGUMENTS.get(method, ()) if isinstance(method, str) else ()
    for name in [k for k, v in given if v is not None and k not in uses]:
        if isinstance(method, numbers.Real) or method in TRACK_DAMPING_METHODS:
            raise ValueError(
                f"{name} is not used by track damping method {method!r}: leave it out"
            )
    if isinstance(method, numbers.Real) and not isinstance(method, bool | np.bool_):
        if not math.isfinite(method) or method < 0:
            raise ValueError(f"track damping must be finite and non-negative, got {method!r}")
        return float(method)
    if method == "small_amplitude":
        return _small_amplitude(mount)
    if method == "paper":
        return PAPER_TRACK_DAMPING * mount.area_ratio**2
    if method == "equivalent":
        if chamber_amplitude is None or frequency is None:
            raise ValueError("method='equivalent' needs chamber_amplitude (m) and frequency (Hz)")
        if np.ndim(chamber_amplitude) or np.ndim(frequency):
            raise ValueError(
                "track_damping gives one linear damping: pass scalar chamber_amplitude and "
                "frequency (use equivalent_damping for arrays)"
            )
        return float(equivalent_damping(mount, chamber_amplitude, frequency))
    if method == "harmonic_balance":
        raise ValueError(
            "track damping 'harmonic_balance' solves the mount's periodic steady state: call "
            "mountctl.mount.stiffness.harmonic_balance_track_damping(mount, amplitude=..., "
            "frequency=...), or pass track='harmonic_balance' to hydraulic_mount"
        )
    raise ValueError(
        f"track damping method must be one of {TRACK_DAMPING_METHODS} or a number "
        f"(a block also takes 'open', its nonlinear channel, and 'harmonic_balance'), "
        f"got {method!r}"
    )


def track_velocity_for_damping(mount: HydraulicMount, damping: float = PAPER_TRACK_DAMPING):
    """Track velocity amplitude U (m/s) at which eq. (7)'s C_e equals a linear damping.

    In chamber coordinates the paper's 0.24 N s/m is damping (A_c/A_t)^2 (4630 N s/m for
    Table 3), which makes the fluid mode overdamped (damping ratio about 1.5).

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    damping : float
        Linear damping in track coordinates, N s/m (default the paper's 0.24, eq. 10).

    Returns
    -------
    float
        U, m/s.
    """
    c_target = positive("damping", damping) * mount.area_ratio**2
    ratio = mount.area_ratio

    def gap(log_u):
        return _describing(mount, math.exp(log_u) / ratio) - c_target

    lo, hi = math.log(1e-6), math.log(1e4)
    if gap(lo) > 0 or gap(hi) < 0:
        raise ValueError(
            f"no track velocity in [1e-6, 1e4] m/s gives C_e = {c_target:.4g} N s/m "
            f"(chamber coordinates) with friction={mount.friction!r}"
        )

    return math.exp(brentq(gap, lo, hi, xtol=1e-12, rtol=1e-12))
