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
from scipy.optimize import brentq

from .._validate import positive
from ..nonlinear.describing import first_harmonic_gain
from ..nonlinear.static_law import StaticLaw
from .friction import loss_pressure
from .params import Decoupler, HydraulicMount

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


def track_law(mount: HydraulicMount) -> StaticLaw:
    """The track loss force of :func:`loss_force` as a :class:`StaticLaw`.

    Its structure is the friction model (a name, or ``"constant"`` for a constant factor);
    its parameters are (A_c/A_t, A_c (m^2), L_t (m), D_h (m), nu (m^2/s), rho (kg/m^3), K,
    f), so that compiled solvers serve every mount with the same friction model.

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
        _loss_law,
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
    """d f_track / d v_c at v_c = 0, N s/m (chamber coordinates): the laminar limit."""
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
    return math.exp(brentq(gap, lo, hi, xtol=1e-12, rtol=1e-12))


def _smooth_plus(x, width):
    """Smooth max(x, 0): 0.5 (x + sqrt(x^2 + w^2)); tends to 0 for x << -w and to x for x >> w."""
    sqrt = np.sqrt if isinstance(x, np.ndarray | numbers.Real) else _ca_sqrt
    return 0.5 * (x + sqrt(x * x + width * width))


def _ca_sqrt(x):
    import casadi as ca  # heavy; loaded only for symbolic arguments

    return ca.sqrt(x)


def cage_force(decoupler: Decoupler, x_plate):
    """Contact force of the decoupler cage on the plate, N (acts against the plate's motion).

    Parameters
    ----------
    decoupler : Decoupler
        The plate and its cage (gap g, smoothing w, contact stiffness k_c).
    x_plate : float, array or CasADi symbol
        Plate displacement from the centre of the gap, m.

    .. math::

        f = k_c [s(x - g) - s(-x - g)],\\qquad s(y) = \\tfrac12(y + \\sqrt{y^2 + w^2})

    with gap g, smoothing w and contact stiffness k_c: a smooth dead zone, odd and monotone.
    Inside the gap the force is at most about k_c w^2 |x| / (2 (g^2 - x^2)) (its slope at the
    centre, :func:`cage_small_signal_stiffness`, is k_c (1 - g / sqrt(g^2 + w^2))); beyond it
    the force tends to k_c (|x| - g) sign(x).
    """
    return cage_law(decoupler)(x_plate)


def _cage_law(kind, x_plate, p):
    """The cage force of :func:`cage_force` with (g, w, k_c) = ``p``."""
    g, w, k = p[0], p[1], p[2]
    return k * (_smooth_plus(x_plate - g, w) - _smooth_plus(-x_plate - g, w))


def cage_law(decoupler: Decoupler) -> StaticLaw:
    """The cage force of :func:`cage_force` as a :class:`StaticLaw` (structure ``"cage"``).

    Parameters
    ----------
    decoupler : Decoupler
        The plate and its cage: parameters (gap g in m, smoothing w in m, k_c in N/m).

    Returns
    -------
    StaticLaw
        ``law(x_plate)`` in N, x_plate in m.
    """
    return StaticLaw(
        _cage_law, "cage", (decoupler.gap, decoupler.smoothing, decoupler.cage_stiffness)
    )


def cage_small_signal_stiffness(decoupler: Decoupler) -> float:
    """Slope of :func:`cage_force` at the centre of the gap, N/m.

    Parameters
    ----------
    decoupler : Decoupler
        The plate and its cage.

    Returns
    -------
    float
        k_c (1 - g / sqrt(g^2 + w^2)), N/m.
    """
    g, w = decoupler.gap, decoupler.smoothing
    return decoupler.cage_stiffness * (1.0 - g / math.sqrt(g * g + w * w))
