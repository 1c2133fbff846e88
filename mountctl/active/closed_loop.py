r"""The active mount in a closed loop: linear stiffness, and the nonlinear track in the loop.

A linear controller K(s) from a mount output (``f_base``, N) to the drive (``u_act``, V)
interconnected with the active mount (base fixed, top driven) is again a linear system with
the track's channel open (``f_track`` from ``v_chamber``): a Lur'e plant. So the harmonic
balance of :func:`mountctl.nonlinear.harmonic_balance.solve_periodic` gives its dynamic
stiffness at amplitude,

.. math::

    K^*_{cl}(\omega, X) = F_{base,1} / X,

where the linear design (the small-amplitude track damping) promised
K*_cl(omega) = G_{f x}(i omega) + i omega G_{f v}(i omega).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass

import control as ct
import numpy as np

from .._results import orbit_summary, span
from .._validate import frequency_grid, harmonics_count
from ..mount.cavitation import min_linear_pressure
from ..mount.channels import nonlinear_channels
from ..mount.params import HydraulicMount
from ..mount.results import VALIDITY_KINDS, ValidityNumbers, max_multiplier, stable_points
from ..mount.stiffness import dynamic_stiffness
from ..nonlinear.floquet import classify
from ..nonlinear.harmonic_balance import HBOptions, hb_options, solve_periodic
from ..nonlinear.lure import LurePlant
from ..warnings import ModelValidityWarning, UnstableOrbitWarning, warn_unstable, warn_validity
from .actuators import active_hydraulic_mount
from .feedback import check_stable
from .params import VoiceCoil
from .paths import engine_on_active_mount
from .results import amplitude_limits

__all__ = [
    "ClosedLoopStiffness",
    "FeedforwardResponse",
    "active_mount_loop",
    "closed_loop_stiffness",
    "feedforward_response",
    "zero_controller",
]


# the engine-on-mount plant's f_mount is the mount block's f_base: the force on the fixed base
_SAME_SIGNAL = {"f_mount": "f_base"}


def zero_controller(measurement: str = "f_base", drive: str = "u_act") -> ct.StateSpace:
    """The actuator switched off: u = 0 (the coil shorted through the amplifier).

    Parameters
    ----------
    measurement, drive : str
        Signal names of the controller's input and output.

    Returns
    -------
    control.StateSpace
        A static zero gain named ``"controller"``.
    """
    return ct.ss([], [], [], [[0.0]], inputs=[measurement], outputs=[drive], name="controller")


def active_mount_loop(
    mount: HydraulicMount,
    actuator: VoiceCoil,
    controller: ct.StateSpace,
    *,
    track="open",
    rubber: str = "viscous",
    reference_frequency: float = 10.0,
    name: str = "active_loop",
) -> ct.StateSpace:
    """The active mount (base fixed) with a controller from a mount output to its drive.

    Parameters
    ----------
    mount : HydraulicMount
    actuator : VoiceCoil
    controller : control.StateSpace
        SISO; its input names a mount output (``f_base``, ``p_chamber``, ``x_act``...; or
        ``f_mount``, the name of the same force on the fixed base in
        :func:`~mountctl.active.paths.engine_on_active_mount`, so the LQR/LQG designs plug
        in), its output the drive (``u_act``, or ``i_act`` current-driven).
    track : str or float
        ``"open"`` (input ``f_track``, output ``v_chamber``) or a linear track option.
    rubber : {"viscous", "prony", "elastic"}
        Causal rubber model (``"viscous"`` matched at ``reference_frequency`` for the
        harmonic balance's exact hysteresis).
    reference_frequency : float
        Hz.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``x_top, v_top`` (m, m/s) and, open, ``f_track`` (N); outputs ``f_base`` (N),
        ``p_chamber`` (Pa), ``x_act`` (m), ``i_act`` (A, voltage-driven), open,
        ``v_chamber`` (m/s), and the drive.

    Raises
    ------
    UnstableLoopError
        If the linear loop (small-amplitude track) is unstable.
    """
    mats = [np.asarray(getattr(controller, m), dtype=float) for m in "ABCD"]
    if not all(np.all(np.isfinite(m)) for m in mats):
        raise ValueError(f"controller {controller.name!r} has a non-finite (NaN or inf) entry")
    meas, drive = controller.input_labels[0], controller.output_labels[0]
    port = _SAME_SIGNAL.get(meas, meas)
    mnt = active_hydraulic_mount(
        mount,
        actuator,
        name="mount",
        track=track,
        rubber=rubber,
        reference_frequency=reference_frequency,
        base="fixed",
    )
    if port not in mnt.output_labels or drive not in mnt.input_labels:
        raise ValueError(
            f"the controller must map a mount output {mnt.output_labels} (or f_mount, the "
            f"same force on the fixed base) to its drive {drive!r}; got {meas!r} -> {drive!r}"
        )
    ctrl = ct.ss(controller, name="controller", inputs=[meas], outputs=[drive])
    is_open = isinstance(track, str) and track == "open"
    coil = ["i_act"] if drive != "i_act" and "i_act" in mnt.output_labels else []
    outs = ["f_base", "p_chamber", "x_act", *coil, *(["v_chamber"] if is_open else [])]
    sys = ct.interconnect(
        [mnt, ctrl],
        connections=[
            [f"mount.{drive}", f"controller.{drive}"],
            [f"controller.{meas}", f"mount.{port}"],
        ],
        inplist=[["mount.x_top"], ["mount.v_top"], *([["mount.f_track"]] if is_open else [])],
        inputs=["x_top", "v_top", *(["f_track"] if is_open else [])],
        outlist=[*[f"mount.{o}" for o in outs], f"controller.{drive}"],
        outputs=[*outs, drive],
        name=name,
        check_unused=False,
    )
    if not is_open:
        check_stable(sys, "closed loop of the active mount")
    return sys


class _OrbitJudgement:
    """Stability and model limits of a loop's periodic orbits, from its
    ``floquet_multipliers`` and its track flow ``track`` (:class:`ValidityNumbers`), on the
    grid of shape ``_points``."""

    @property
    def max_multiplier(self) -> np.ndarray:
        """Largest Floquet multiplier modulus of the orbit per point (NaN where not computed:
        a linear result has no orbit)."""
        return max_multiplier(self.floquet_multipliers, self._points)

    @property
    def stable(self) -> np.ndarray:
        """Where the periodic orbit is stable (True where not computed)."""
        return stable_points(self.floquet_multipliers, self._points)

    @property
    def instability(self) -> np.ndarray:
        """``""``, ``"fold"``, ``"period doubling"`` or ``"Neimark-Sacker"`` per point."""
        mu = self.floquet_multipliers
        return np.full(self._points, "") if mu is None else classify(mu)

    @property
    def validity(self) -> dict:
        """Where the orbit passes a limit of the mount model, one mask per kind
        (:func:`mountctl.mount.results.model_limits`; all False when linear)."""
        if self.track is None:
            return dict.fromkeys(VALIDITY_KINDS, np.zeros(self._points, bool))
        return self.track.validity

    def __repr__(self) -> str:
        passed = [f"{k} {int(np.count_nonzero(m))}" for k, m in self.validity.items() if np.any(m)]
        lines = [
            f"{int(np.prod(self._points))} points, freq {span(self.freq, 'Hz')}",
            *orbit_summary(self),
            f"points past the model's limits: {', '.join(passed) or 'none'}",
        ]
        return f"{type(self).__name__}(" + ",\n    ".join(lines) + ")"


@dataclass(frozen=True, eq=False, repr=False)
class ClosedLoopStiffness(_OrbitJudgement):
    """Dynamic stiffness of the passive mount, the active mount switched off, and in the loop.

    Attributes
    ----------
    freq : ndarray (n_f,)
        Hz.
    amplitude : ndarray (n_a,) or None
        Top displacement amplitudes, m (None: linear, small-amplitude track).
    harmonics : int
        Harmonics balanced (0 for linear).
    passive, off, closed : ndarray (n_a, n_f), complex
        K* (N/m) of the passive mount, of the active mount with u = 0, and in the loop.
    drive : ndarray (n_a, n_f), complex
        The drive's first-harmonic phasor in the loop (V or A; per metre of top displacement
        when linear).
    over_limit : dict or None
        ``{"voltage" | "current", "current", "stroke": bool (n_a, n_f)}``: True where the
        first-harmonic drive, coil current or piston stroke in the loop exceeds the
        actuator's limit (an :class:`~mountctl.active.results.ActuatorLimitWarning` names
        them). None when linear (per unit displacement: no amplitude to judge).
    floquet_multipliers : ndarray, complex (n_a, n_f, n_x) or None
        Floquet multipliers of the loop's periodic orbits (mount, actuator and controller
        states, the track's law linearised about the orbit; largest modulus first), or None
        (linear, or not computed).
    track : ValidityNumbers or None
        The loop's track flow at each point (first-harmonic chamber velocity and the minimum
        chamber pressure of the orbit in the loop, not the passive mount's): its
        ``validity`` is this result's; None when linear.
    """

    freq: np.ndarray
    amplitude: np.ndarray | None
    harmonics: int
    passive: np.ndarray
    off: np.ndarray
    closed: np.ndarray
    drive: np.ndarray
    over_limit: dict | None = None
    floquet_multipliers: np.ndarray | None = None
    track: ValidityNumbers | None = None

    @property
    def _points(self) -> tuple:
        return self.closed.shape


def _linear(sys, w, drive):
    g = lambda o, i: ct.frequency_response(sys[o, i], w).complex.ravel()  # noqa: E731
    k = g("f_base", "x_top") + 1j * w * g("f_base", "v_top")
    u = g(drive, "x_top") + 1j * w * g(drive, "v_top")
    return k, u


def _balanced(mount, actuator, controller, f, x, h, options, stability=True):
    track = nonlinear_channels(mount)[0]
    drive = controller.output_labels[0]

    def build(f_ref):
        return active_mount_loop(
            mount, actuator, controller, track="open", rubber="viscous", reference_frequency=f_ref
        )

    coil = ["i_act"] if drive != "i_act" else []
    plant = LurePlant(
        build, excitation={"x_top": 0, "v_top": 1}, channels=[track],
        outputs=["f_base", drive, "x_act", *coil, "p_chamber"],
    )  # fmt: skip
    forcing = np.zeros((x.size, f.size, 2), complex)
    forcing[..., 1] = x[:, None]
    opts = hb_options(options) if stability else dataclasses.replace(
        hb_options(options), stability=False)  # fmt: skip
    where = lambda i, j: f"X = {1e3 * x[i]:g} mm, {f[j]:g} Hz"  # noqa: E731
    sol = solve_periodic(plant, f, forcing, h, opts, describe=where)
    z = sol.z[..., 1, :]
    amps = {("current" if drive == "i_act" else "voltage"): z[..., 1], "stroke": z[..., 2]}
    if coil:
        amps["current"] = z[..., 3]
    flow = ValidityNumbers(
        mount, f[None, :], sol.y[..., 1, 0], np.broadcast_to(x[:, None], z[..., 0].shape),
        z[..., 0], min_pressure=min_linear_pressure(mount, sol.z[..., -1]),
    )  # fmt: skip
    return z[..., 0] / x[:, None], z[..., 1], amps, sol.floquet_multipliers, flow


def closed_loop_stiffness(
    mount: HydraulicMount,
    actuator: VoiceCoil,
    controller: ct.StateSpace,
    freq,
    *,
    amplitude=None,
    harmonics: int = 1,
    options: HBOptions | None = None,
) -> ClosedLoopStiffness:
    """Closed-loop dynamic stiffness f_base / x_top (base fixed) against the passive mount.

    Parameters
    ----------
    mount : HydraulicMount
        The passive mount (a track channel only: no decoupler, no cavitation model).
    actuator : VoiceCoil
    controller : control.StateSpace
        From a mount output to the drive (see :func:`active_mount_loop`).
    freq : array_like
        Hz (> 0).
    amplitude : array_like, optional
        Top displacement amplitudes, m: the harmonic balance with the nonlinear track in the
        loop. None: the linear loop with the small-amplitude track damping.
    harmonics : int
        Harmonics of the balance.
    options : HBOptions, optional

    Returns
    -------
    ClosedLoopStiffness

    Examples
    --------
    >>> import control as ct
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> k = ct.ss(ct.tf([-0.05 * 2 * 3.14159 * 30], [1, 2 * 3.14159 * 30]),
    ...           inputs=["f_base"], outputs=["u_act"])
    >>> res = closed_loop_stiffness(yim2002_mount(), assumed_voice_coil(), k, [20.0, 100.0])
    >>> res.closed.shape, bool(abs(res.closed[0, 1]) < abs(res.off[0, 1]))
    ((1, 2), True)
    """
    if (
        not isinstance(mount, HydraulicMount)
        or mount.decoupler is not None
        or (mount.cavitation == "model")
    ):
        raise ValueError(
            "closed_loop_stiffness needs a HydraulicMount with the track channel "
            "only (no decoupler, no cavitation model)"
        )
    if not isinstance(controller, ct.StateSpace):
        raise ValueError(
            "controller must be a control.StateSpace from the error signal to the drive (e.g. "
            f"zero_controller() for the passive loop), got {controller!r}"
        )
    f = frequency_grid(freq)
    if np.any(f <= 0):
        raise ValueError(f"freq must be > 0 Hz, got {f[f <= 0][0]!r}")
    w = 2 * math.pi * f
    drive = controller.output_labels[0]
    off = zero_controller(controller.input_labels[0], drive)
    if amplitude is None:
        active_mount_loop(mount, actuator, controller, track="small_amplitude")  # stability
        ks = [
            _linear(
                active_mount_loop(mount, actuator, c, track="small_amplitude", rubber="prony"),
                w,
                drive,
            )
            for c in (controller, off)
        ]
        passive = dynamic_stiffness(mount, f, rubber="prony").stiffness[0]
        return ClosedLoopStiffness(
            f, None, 0, passive[None], ks[1][0][None], ks[0][0][None], ks[0][1][None]
        )
    x = np.atleast_1d(np.asarray(amplitude, dtype=float))
    if np.any(~np.isfinite(x)) or np.any(x <= 0):
        raise ValueError(f"amplitude must be finite and > 0 m, got {amplitude!r}")
    h = harmonics_count(harmonics)
    active_mount_loop(mount, actuator, controller, track="small_amplitude")  # stability
    k_cl, u_cl, amps, mu, flow = _balanced(mount, actuator, controller, f, x, h, options)
    k_off = _balanced(mount, actuator, off, f, x, h, options, stability=False)[0]
    with warnings.catch_warnings():  # the comparison: its limits are the passive mount's own
        warnings.simplefilter("ignore", ModelValidityWarning)
        warnings.simplefilter("ignore", UnstableOrbitWarning)
        passive = dynamic_stiffness(mount, f, amplitude=x, harmonics=h, options=options)
    over = amplitude_limits(
        amps, actuator, lambda i: f"X = {1e3 * x[i[0]]:g} mm, {f[i[1]]:g} Hz",
        "closed_loop_stiffness",
    )  # fmt: skip
    res = ClosedLoopStiffness(f, x, h, passive.stiffness, k_off, k_cl, u_cl, over, mu, flow)
    names = [f"X = {1e3 * a:g} mm, {fj:g} Hz (in the loop)" for a in x for fj in f]
    _warn_orbits(res, names, "closed_loop_stiffness")
    return res


def _warn_orbits(res: _OrbitJudgement, names, where: str) -> None:
    """One warning per kind of model limit the orbits pass and one for the unstable orbits,
    naming the points (``names``, flat in the grid's order)."""
    names = np.asarray(names, dtype=object).reshape(res._points)
    for kind, mask in res.validity.items():
        warn_validity(kind, list(names[np.asarray(mask, bool)]), where, stacklevel=4)
    kind, top = res.instability, res.max_multiplier
    at = [tuple(i) for i in np.argwhere(~res.stable)]
    cold = [f"{names[i]} ({kind[i]}, |multiplier| {top[i]:.3g})" for i in at]
    warn_unstable(cold, where, stacklevel=4)


@dataclass(frozen=True, eq=False, repr=False)
class FeedforwardResponse(_OrbitJudgement):
    """The engine on the active mount at one order with a converged feedforward filter.

    Attributes
    ----------
    freq : ndarray (n,)
        Order frequencies, Hz.
    force : ndarray (n,), complex
        Engine-force phasors F, N.
    filter : ndarray (n,), complex
        The filter's drive per unit engine force W (V/N).
    transmitted : ndarray (n,), complex
        First-harmonic phasor of f_mount, N.
    displacement : ndarray (n,), complex
        First-harmonic phasor of the engine's displacement, m.
    drive_current : ndarray (n,), complex
        First-harmonic coil current, A.
    harmonics : int
    stroke : ndarray (n,), complex
        First-harmonic piston stroke, m.
    over_limit : dict
        ``{"voltage", "current", "stroke": bool (n,)}``: True where the drive W F, the coil
        current or the stroke exceeds the actuator's limit (an
        :class:`~mountctl.active.results.ActuatorLimitWarning` names them).
    floquet_multipliers : ndarray, complex (n, n_x) or None
        Floquet multipliers of each order's periodic orbit (largest modulus first); None
        when not computed (``HBOptions(stability=False)``).
    track : ValidityNumbers or None
        The track flow of each orbit (chamber velocity, minimum chamber pressure): its
        ``validity`` is this result's.
    """

    freq: np.ndarray
    force: np.ndarray
    filter: np.ndarray
    transmitted: np.ndarray
    displacement: np.ndarray
    drive_current: np.ndarray
    harmonics: int
    stroke: np.ndarray | None = None
    over_limit: dict | None = None
    floquet_multipliers: np.ndarray | None = None
    track: ValidityNumbers | None = None

    @property
    def _points(self) -> tuple:
        return self.freq.shape


def feedforward_response(
    engine_mass: float,
    mount: HydraulicMount,
    actuator: VoiceCoil,
    freq,
    force,
    filter,
    *,
    harmonics: int = 5,
    rubber: str = "hysteretic",
    options: HBOptions | None = None,
) -> FeedforwardResponse:
    r"""Steady state of the engine on the active mount with the nonlinear track and a fixed
    feedforward drive u = Re(W F e^{i omega t}): a converged single-order filter.

    .. math::

        u_{act}(t) = \operatorname{Re}(W F e^{i \omega t}),\qquad
        f_{engine}(t) = \operatorname{Re}(F e^{i \omega t})

    Parameters
    ----------
    engine_mass : float
        kg.
    mount : HydraulicMount
        Track channel only (no decoupler, no cavitation model).
    actuator : VoiceCoil
        Voltage-driven.
    freq : array_like
        Order frequencies, Hz (> 0).
    force : array_like, complex
        Engine-force phasors, N (one per frequency).
    filter : array_like, complex
        W, V per N of engine force (one per frequency).
    harmonics : int
        Harmonics of the balance.
    rubber : {"hysteretic", "prony"}
        The exact K (1 + i eta) at every harmonic, or the blocks' causal ladder (as the time
        simulation uses).
    options : HBOptions, optional

    Returns
    -------
    FeedforwardResponse
    """
    f = frequency_grid(freq)
    fo = np.broadcast_to(np.asarray(force, dtype=complex), f.shape)
    w = np.broadcast_to(np.asarray(filter, dtype=complex), f.shape)
    for label, v in (("force", fo), ("filter", w)):
        if not np.all(np.isfinite(v)):
            raise ValueError(f"{label} must be finite phasors, got {v[~np.isfinite(v)][0]!r}")
    if actuator.current_driven:
        raise ValueError("feedforward_response drives the coil's voltage (u_act)")
    track = nonlinear_channels(mount)[0].renamed("mount")
    outs = ["f_mount", "z_engine", "i_act", "x_act", "p_chamber"]
    if rubber not in ("hysteretic", "prony"):
        raise ValueError(f"rubber must be 'hysteretic' or 'prony', got {rubber!r}")
    out = np.zeros((4, f.size), complex)
    v_c, p_min, mus = np.zeros(f.size, complex), np.zeros(f.size), []
    for k in range(f.size):  # the drive's ratio to the force is a property of each plant
        excitation = {"f_engine": 0, "u_act": (0, complex(w[k]))}
        if rubber == "prony":
            build = engine_on_active_mount(
                engine_mass, mount, actuator, track="open", rubber="prony"
            )
        else:

            def build(f_ref):
                return engine_on_active_mount(
                    engine_mass,
                    mount,
                    actuator,
                    track="open",
                    rubber="viscous",
                    reference_frequency=f_ref,
                )

        plant = LurePlant(build, excitation=excitation, channels=[track], outputs=outs)
        forcing = np.zeros((1, 1, 2), complex)
        forcing[0, 0, 1] = fo[k]
        sol = solve_periodic(plant, [f[k]], forcing, harmonics_count(harmonics), options)
        out[:, k] = sol.z[0, 0, 1, :4]
        v_c[k] = sol.y[0, 0, 1, 0]  # the track channel's input: the chamber velocity
        p_min[k] = min_linear_pressure(mount, sol.z[0, 0, :, 4])
        mus.append(sol.floquet_multipliers)
    over = amplitude_limits(
        {"voltage": w * fo, "current": out[2], "stroke": out[3]}, actuator,
        lambda i: f"{f[i[0]]:g} Hz", "feedforward_response",
    )  # fmt: skip
    mu = None if any(m is None for m in mus) else np.concatenate([m[0] for m in mus])
    flow = ValidityNumbers(mount, f, v_c, out[1], out[0], min_pressure=p_min)
    res = FeedforwardResponse(
        f, np.array(fo), np.array(w), out[0], out[1], out[2], harmonics_count(harmonics),
        out[3], over, mu, flow,
    )  # fmt: skip
    _warn_orbits(res, [f"{x:g} Hz" for x in f], "feedforward_response")
    return res
