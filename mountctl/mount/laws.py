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
from collections.abc import Callable
from functools import partial

import numpy as np

from .._validate import positive
from ..nonlinear.describing import first_harmonic_gain
from ..nonlinear.static_law import StaticLaw
from .decoupler import cage_force, cage_law, cage_small_signal_stiffness
from .friction import loss_pressure
from .params import HydraulicMount

__all__ = [
    "PAPER_TRACK_DAMPING",
    "TRACK_DAMPING_METHODS",
    "cage_force",
    "cage_law",
    "cage_small_signal_stiffness",
    "equivalent_damping",
    "loss_force",
    "register_track_linearization",
    "track_damping",
    "track_law",
    "track_velocity_for_damping",
]

PAPER_TRACK_DAMPING = 0.24
"""The paper's linear track damping for the vehicle simulation, N s/m in track coordinates."""

TRACK_DAMPING_METHODS = ("small_amplitude", "paper", "equivalent", "harmonic_balance")

_N_QUAD = 4096  # samples of the describing-function quadrature (periodic trapezoid)

_LINEARIZATIONS: dict[str, Callable] = {}


def register_track_linearization(method: str, linearize: Callable) -> None:
    """Make ``track_damping(mount, method, ...)`` call ``linearize``.

    The linearizations that need a solver of the periodic steady state (``"harmonic_balance"``,
    registered by :mod:`mountctl.mount.stiffness`) live above the solver; this table lets the
    blocks, which the solver builds on, still accept them by name.

    Parameters
    ----------
    method : str
        The method name, one of :data:`TRACK_DAMPING_METHODS`.
    linearize : callable
        ``linearize(mount, *, amplitude, frequency) -> float``: the damping, N s/m in chamber
        coordinates, at top amplitude ``amplitude`` (m) and frequency ``frequency`` (Hz).
    """
    if method not in TRACK_DAMPING_METHODS:
        raise ValueError(f"method must be one of {TRACK_DAMPING_METHODS}, got {method!r}")
    _LINEARIZATIONS[method] = linearize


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


def _loss_law(kind, v_chamber, p):
    """The loss force of :func:`loss_force` with the mount's numbers ``p`` (see
    :func:`track_law`); ``kind`` is the friction model's name or ``"constant"``."""
    friction = p[7] if kind == "constant" else kind
    return p[1] * loss_pressure(
        friction,
        p[0] * v_chamber,
        length=p[2],
        diameter=p[3],
        viscosity=p[4],
        density=p[5],
        minor_loss=p[6],
    )


def _unsteady_loss_law(kind, v_chamber, p):
    """:func:`_loss_law` less its laminar part, (64 nu / D_h) (L_t / D_h) (rho / 2) u A_c."""
    laminar = kind in ("laminar", "churchill")
    lam = 32.0 * p[5] * p[4] * p[2] / (p[3] * p[3]) * p[0] * p[1] if laminar else 0.0
    return _loss_law(kind, v_chamber, p) - lam * v_chamber


def track_law(mount: HydraulicMount) -> StaticLaw:
    """The track loss force of :func:`loss_force` as a :class:`StaticLaw`.

    Its structure is the friction model (a name, or ``"constant"`` for a constant factor);
    its parameters are (A_c/A_t, A_c (m^2), L_t (m), D_h (m), nu (m^2/s), rho (kg/m^3), K,
    f), so that compiled solvers serve every mount with the same friction model. With
    ``track_flow="unsteady"`` the laminar loss is in the track impedance
    (:mod:`mountctl.mount.track_flow`), so the law keeps the minor loss and the friction less
    its laminar part, f - 64/Re ("laminar": none; "churchill": the transitional and
    turbulent excess; "blasius" and a constant f have no laminar part and stay as they are).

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
    return StaticLaw(
        _unsteady_loss_law if mount.track_flow == "unsteady" else _loss_law,
        kind,
        (
            mount.area_ratio,
            mount.chamber_area,
            mount.track_length,
            mount.track_diameter,
            mount.viscosity,
            mount.density,
            mount.minor_loss,
            0.0 if isinstance(friction, str) else friction,
        ),
    )


def _small_amplitude(mount: HydraulicMount) -> float:
    """d f_track / d v_c at v_c = 0, N s/m (chamber coordinates): the laminar limit.

    Zero for ``track_flow="unsteady"``, whose impedance carries the laminar damping.
    """
    if mount.track_flow == "unsteady":
        return 0.0
    if mount.friction in ("laminar", "churchill"):
        return (
            32.0
            * mount.density
            * mount.viscosity
            * mount.track_length
            * mount.chamber_area**2
            / (mount.track_diameter**2 * mount.track_area)
        )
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
TRACK_ARGUMENTS = {
    "equivalent": ("chamber_amplitude", "frequency"),
    "harmonic_balance": ("amplitude", "frequency"),
}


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
        ``"harmonic_balance"``: the equivalent damping of the one-term harmonic-balance solution
        of the mount driven at ``amplitude`` (m, top displacement, base fixed) and
        ``frequency`` (Hz): the amplitude-dependent linear mount.
        A number is taken as the damping itself (N s/m, chamber coordinates).
    chamber_amplitude : float
        X_c (m), for ``"equivalent"``.
    frequency : float
        Hz, for ``"equivalent"`` and ``"harmonic_balance"``.
    amplitude : float
        Top displacement amplitude X (m), for ``"harmonic_balance"``.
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
    if method in _LINEARIZATIONS:
        return float(_LINEARIZATIONS[method](mount, amplitude=amplitude, frequency=frequency))
    raise ValueError(
        f"track damping method must be one of {TRACK_DAMPING_METHODS} or a number "
        f"(or 'open' for a block's nonlinear channel), got {method!r}"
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
    # scipy.optimize loads here, not with the laws (about 0.5 s that the maps do not need)
    from scipy.optimize import brentq

    return math.exp(brentq(gap, lo, hi, xtol=1e-12, rtol=1e-12))
