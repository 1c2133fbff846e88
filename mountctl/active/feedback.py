r"""Feedback control of an active mount: LQR, LQG, H-infinity mixed sensitivity, margins.

The design model is the engine on the active mount
(:func:`~mountctl.active.paths.engine_on_active_mount`) with the track's linear damping,
x' = A x + B_u u + B_w f_engine, y = C x (the measured error, ``f_mount`` by default).

* :func:`lqr_design`: u = -K x minimising the integral of q y^2 + r u^2 (+ a small weight on
  every state), K = R^-1 B_u^T X with X the stabilising solution of the Riccati equation
  A^T X + X A - X B_u R^-1 B_u^T X + Q = 0 (``ct.lqr``).
* :func:`lqg_controller`: the same gain behind a Kalman estimator (``ct.lqe``, the engine force
  as process noise): x_hat' = A x_hat + B_u u + L (y - C x_hat), u = -K x_hat, a system from
  ``y`` to ``u_act`` that ``ct.interconnect`` closes with the plant. Its closed-loop poles are
  those of A - B_u K and A - L C (separation).
* :func:`mixsyn_design`: H-infinity mixed sensitivity (``ct.mixsyn``; needs slycot, the
  ``mountctl[robust]`` extra).
* :func:`loop_analysis`: margins, S and T of the loop broken at the actuator's input.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import control as ct
import numpy as np

from .results import DesignSpecWarning, UnstableLoopError, UnstableLoopWarning

__all__ = [
    "LQGDesign",
    "LoopAnalysis",
    "check_stable",
    "closed_loop",
    "loop_analysis",
    "lqg_controller",
    "lqr_design",
    "mixsyn_design",
]


def _plant_parts(plant: ct.StateSpace, measurement: str, drive: str, disturbance: str):
    for name, labels in ((measurement, plant.output_labels), (drive, plant.input_labels),
                         (disturbance, plant.input_labels)):  # fmt: skip
        if name not in labels:
            raise ValueError(f"signal {name!r} not in the plant's signals {list(labels)}")
    a = np.asarray(plant.A, dtype=float)
    b_u = np.asarray(plant[measurement, drive].B, dtype=float)
    b_w = np.asarray(plant[measurement, disturbance].B, dtype=float)
    c = np.asarray(plant[measurement, drive].C, dtype=float)
    d = float(np.asarray(plant[measurement, drive].D, dtype=float).item())
    return a, b_u, b_w, c, d


@dataclass(frozen=True, eq=False)
class LQGDesign:
    """An LQR gain, a Kalman gain and the LQG controller built from them.

    Attributes
    ----------
    gain : ndarray (1, n)
        State-feedback K, V per state unit.
    riccati : ndarray (n, n)
        X, the stabilising solution of the control Riccati equation.
    regulator_poles : ndarray, complex
        Eigenvalues of A - B_u K, rad/s.
    kalman_gain : ndarray (n, 1) or None
        L (state units per N of measurement).
    estimator_poles : ndarray, complex or None
        Eigenvalues of A - L C, rad/s.
    controller : control.StateSpace or None
        From ``measurement`` to ``drive``.
    weights : dict
        q, r, state weight, process and measurement noise intensities.
    """

    gain: np.ndarray
    riccati: np.ndarray
    regulator_poles: np.ndarray
    kalman_gain: np.ndarray | None
    estimator_poles: np.ndarray | None
    controller: ct.StateSpace | None
    weights: dict


def lqr_design(
    plant: ct.StateSpace,
    *,
    measurement: str = "f_mount",
    drive: str = "u_act",
    disturbance: str = "f_engine",
    q: float = 1.0,
    r: float = 1.0,
    state_weight: float = 1e-6,
) -> LQGDesign:
    """The LQR gain minimising the integral of ``q y^2 + r u^2 + state_weight |x|^2``.

    Parameters
    ----------
    plant : control.StateSpace
        The design model (e.g. :func:`~mountctl.active.paths.engine_on_active_mount`).
    measurement, drive, disturbance : str
        Signal names of the error y (N), the drive u (V) and the disturbance (N).
    q, r : float
        Weights, 1/N^2 and 1/V^2 (> 0).
    state_weight : float
        A small weight on every state (>= 0), for a well-posed Riccati equation.

    Returns
    -------
    LQGDesign
        Without the estimator (``kalman_gain``, ``controller`` None).

    Examples
    --------
    >>> import numpy as np
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.paths import engine_on_active_mount
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> plant = engine_on_active_mount(75.0, yim2002_mount(), assumed_voice_coil())
    >>> d = lqr_design(plant, q=1.0, r=0.01)
    >>> bool(np.all(d.regulator_poles.real < 0))
    True
    """
    if not (q > 0 and r > 0 and state_weight >= 0):
        raise ValueError(f"weights must be q > 0, r > 0, state_weight >= 0; got {q}, {r}, "
                         f"{state_weight}")  # fmt: skip
    a, b_u, _, c, _ = _plant_parts(plant, measurement, drive, disturbance)
    qm = q * c.T @ c + state_weight * np.eye(a.shape[0])
    k, x, poles = ct.lqr(a, b_u, qm, np.array([[r]]), method="scipy")
    return LQGDesign(
        np.asarray(k), np.asarray(x), np.asarray(poles), None, None, None,
        {"q": q, "r": r, "state_weight": state_weight},
    )  # fmt: skip


def lqg_controller(
    plant: ct.StateSpace,
    *,
    measurement: str = "f_mount",
    drive: str = "u_act",
    disturbance: str = "f_engine",
    q: float = 1.0,
    r: float = 1.0,
    state_weight: float = 1e-6,
    process_noise: float = 1e4,
    measurement_noise: float = 1.0,
    name: str = "lqg",
) -> LQGDesign:
    """LQG: the LQR gain of :func:`lqr_design` behind a Kalman estimator (``ct.lqe``).

    Parameters
    ----------
    plant : control.StateSpace
    measurement, drive, disturbance : str
        Signal names.
    q, r, state_weight : float
        As for :func:`lqr_design`.
    process_noise : float
        Intensity of the disturbance as white noise, N^2 s.
    measurement_noise : float
        Intensity of the measurement noise, N^2 s.
    name : str
        The controller's system name.

    Returns
    -------
    LQGDesign
        ``controller``: input ``measurement``, output ``drive``, states ``xhat[i]``.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.paths import engine_on_active_mount
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> plant = engine_on_active_mount(75.0, yim2002_mount(), assumed_voice_coil())
    >>> d = lqg_controller(plant, r=0.01)
    >>> d.controller.input_labels, d.controller.output_labels
    (['f_mount'], ['u_act'])
    """
    base = lqr_design(
        plant, measurement=measurement, drive=drive, disturbance=disturbance, q=q, r=r,
        state_weight=state_weight,
    )  # fmt: skip
    if not (process_noise > 0 and measurement_noise > 0):
        raise ValueError("process_noise and measurement_noise must be > 0")
    a, b_u, b_w, c, d = _plant_parts(plant, measurement, drive, disturbance)
    lk, _, epoles = ct.lqe(a, b_w, c, np.array([[process_noise]]),
                           np.array([[measurement_noise]]), method="scipy")  # fmt: skip
    lk, k = np.asarray(lk), base.gain
    ac = a - b_u @ k - lk @ c + lk * d @ k
    ctrl = ct.ss(ac, lk, -k, 0.0, inputs=[measurement], outputs=[drive], name=name,
                 states=[f"xhat{i}" for i in range(a.shape[0])])  # fmt: skip
    weights = dict(base.weights, process_noise=process_noise, measurement_noise=measurement_noise)
    return LQGDesign(k, base.riccati, base.regulator_poles, lk, np.asarray(epoles), ctrl, weights)


def closed_loop(plant: ct.StateSpace, controller: ct.StateSpace, *, inputs, outputs,
                name: str = "closed_loop") -> ct.StateSpace:  # fmt: skip
    """The plant with a controller (input: a plant output, output: a plant input), closed.

    Parameters
    ----------
    plant, controller : control.StateSpace
        Signals are joined by name.
    inputs, outputs : sequence of str
        External inputs and outputs of the closed loop (plant signals).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
    """
    p_in, c_out = controller.output_labels[0], controller.input_labels[0]
    return ct.interconnect(
        [plant, controller], inputs=list(inputs), outputs=list(outputs), name=name,
        connections=[[f"{plant.name}.{p_in}", f"{controller.name}.{p_in}"],
                     [f"{controller.name}.{c_out}", f"{plant.name}.{c_out}"]],
        inplist=[f"{plant.name}.{u}" for u in inputs],
        outlist=[f"{plant.name}.{y}" for y in outputs], check_unused=False,
    )  # fmt: skip


def check_stable(system: ct.StateSpace, what: str = "closed loop") -> np.ndarray:
    """The poles of a continuous system; raise if any is in the closed right half-plane.

    Parameters
    ----------
    system : control.StateSpace
    what : str
        Named in the error.

    Returns
    -------
    ndarray, complex
        The poles, rad/s.

    Raises
    ------
    UnstableLoopError
        Naming the most unstable pole (real part 1/s, frequency Hz).
    """
    poles = np.linalg.eigvals(np.asarray(system.A, dtype=float))
    if poles.size and poles.real.max() >= 0:
        p = poles[np.argmax(poles.real)]
        raise UnstableLoopError(
            f"the {what} is unstable: pole {p.real:.4g} {p.imag:+.4g}j rad/s "
            f"({abs(p.imag) / (2 * math.pi):.4g} Hz, real part {p.real:.3g} 1/s >= 0)"
        )
    return poles


@dataclass(frozen=True, eq=False)
class LoopAnalysis:
    """Margins and sensitivities of a loop broken at the actuator's input.

    Attributes
    ----------
    freq : ndarray
        Hz.
    loop, sensitivity, complementary : ndarray, complex
        L = -K G, S = 1 / (1 + L), T = L / (1 + L) on ``freq``.
    gain_margin, phase_margin : float
        Gain margin (ratio) and phase margin (deg) of ``ct.stability_margins`` (NaN when the
        closed loop is unstable: no margins then).
    sensitivity_peak, complementary_peak : float
        max |S|, max |T| on ``freq``.
    stable : bool
        The closed loop's poles (plant and controller joined) all in the left half-plane.
    max_real_pole : float
        Largest real part of the closed-loop poles, 1/s.
    open_loop_unstable : int
        Open-loop poles of L = -K G in the right half-plane (plant and controller): the
        counter-clockwise encirclements of -1 the Nyquist criterion needs for stability.
    """

    freq: np.ndarray
    loop: np.ndarray
    sensitivity: np.ndarray
    complementary: np.ndarray
    gain_margin: float
    phase_margin: float
    sensitivity_peak: float
    complementary_peak: float
    stable: bool = True
    max_real_pole: float = float("nan")
    open_loop_unstable: int = 0


def loop_analysis(plant_yu: ct.StateSpace, controller: ct.StateSpace, freq) -> LoopAnalysis:
    """Margins, S and T of the loop u = K y around y = G u (positive-feedback convention of K).

    Parameters
    ----------
    plant_yu : control.StateSpace
        G: drive -> measurement (SISO).
    controller : control.StateSpace
        K: measurement -> drive (SISO), u = K y.
    freq : array_like
        Hz; the margins are read off this grid (``ct.stability_margins`` of its FRD), so
        make it dense around the crossovers.

    Returns
    -------
    LoopAnalysis

    Notes
    -----
    The closed loop's stability comes from its poles (``stable``, ``max_real_pole``); an
    unstable closed loop gets NaN margins and an
    :class:`~mountctl.active.results.UnstableLoopWarning`. Classical margins are distances
    of the Nyquist curve from -1; with an open-loop unstable or non-minimum-phase controller
    (an LQG's often is) the curve must encircle -1 ``open_loop_unstable`` times
    counter-clockwise (Nyquist), so a stable loop can show a negative phase margin: the phase
    change at the crossover that would remove an encirclement and destabilise it.
    """
    f = np.asarray(freq, dtype=float)
    loop = -controller * plant_yu  # L = -K G: the loop gain of negative feedback
    closed = ct.feedback(loop, 1)
    poles = np.linalg.eigvals(np.asarray(closed.A, dtype=float))
    top = float(poles.real.max()) if poles.size else -math.inf
    ol = np.linalg.eigvals(np.asarray(loop.A, dtype=float))
    n_unst = int(np.sum(ol.real > 0))
    lw = ct.frequency_response(loop, 2 * np.pi * f).complex.ravel()
    s = 1.0 / (1.0 + lw)
    t = lw / (1.0 + lw)
    if top < 0:
        gm, pm = ct.stability_margins(ct.frd(lw, 2 * np.pi * f))[:2]  # on the grid: dense it
    else:
        gm = pm = math.nan
        warnings.warn(
            f"loop_analysis: the closed loop is unstable (largest pole real part {top:.3g} "
            f"1/s; {n_unst} open-loop unstable poles): no margins",
            UnstableLoopWarning,
            stacklevel=2,
        )
    return LoopAnalysis(f, lw, s, t, float(gm), float(pm), float(np.abs(s).max()),
                        float(np.abs(t).max()), top < 0, top, n_unst)  # fmt: skip


def mixsyn_design(g: ct.StateSpace, w1, w2=None, w3=None):
    """H-infinity mixed-sensitivity controller of ``ct.mixsyn`` (needs slycot).

    Minimises the H-infinity norm of (W1 S, W2 K S, W3 T) for the loop y = G u, u = K y
    (python-control's negative-feedback convention: u = -K_ct y is returned as K = -K_ct so
    that u = K y).

    Parameters
    ----------
    g : control.StateSpace
        The plant, drive -> measurement (SISO).
    w1, w2, w3 : control.StateSpace or None
        Weights on S, K S and T.

    Returns
    -------
    controller : control.StateSpace
        K with u = K y, from the plant's output (its measurement name) to its input (the
        drive's name).
    closed : control.StateSpace
        The weighted closed loop (W1 S, W2 K S, W3 T) stacked.
    gamma : float
        The H-infinity norm the synthesis reports; >= 1: the weighted specification is not
        met (a :class:`~mountctl.active.results.DesignSpecWarning` names it).
    """
    with warnings.catch_warnings():  # python-control's mixsyn calls its own deprecated connect
        warnings.simplefilter("ignore", FutureWarning)
        k, cl, info = ct.mixsyn(g, w1, w2, w3)
    gamma = float(info[0])
    if not gamma < 1.0:
        warnings.warn(
            f"mixsyn_design: gamma = {gamma:.4g} >= 1, the weighted specification (W1 S, W2 K S, "
            "W3 T below 1) is not met",
            DesignSpecWarning,
            stacklevel=2,
        )
    ctrl = ct.ss(-k, inputs=list(g.output_labels), outputs=list(g.input_labels),
                 name="mixsyn")  # fmt: skip
    return ctrl, cl, gamma
