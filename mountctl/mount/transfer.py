"""The mount as a transfer function: K*(s) with the base fixed, and the transmissibility T(s).

The blocks of :mod:`mountctl.mount.blocks` take the top velocity ``v_top`` as an input of its
own (a viscous element k + c s is improper), so ``ct.tf(block["f_base", "x_top"])`` is *not*
the dynamic stiffness. With the base fixed the block's force is
f_base = G_x(s) x_top + G_v(s) v_top and v_top = s x_top, so

.. math::

    K^*(s) = G_x(s) + s\\,G_v(s) = C (sI - A)^{-1} (B_x + A B_v) + D_x + C B_v + s D_v,

a proper state-space system when D_v = 0 (the default constant-loss ladder, the elastic
rubber) and an improper transfer function when the rubber is viscous (D_v = c). The
transmissibility of a mass m on the mount (paper eq. 8's force transmissibility, equal to the
displacement transmissibility for base motion) closes a double integrator around it:

.. math::

    T(s) = \\frac{K^*(s)}{K^*(s) + m s^2} = \\frac{L}{1 + L},\\qquad L = \\frac{K^*(s)}{m s^2}.
"""

from __future__ import annotations

import control as ct
import numpy as np

from .._validate import positive
from .blocks import mount_block
from .params import HydraulicMount, RubberMount
from .rubber import DEFAULT_RUBBER, check_rubber

__all__ = ["stiffness_tf", "transmissibility_tf"]


def _operating_track(track, amplitude, frequency):
    if track is None:
        track = "small_amplitude" if amplitude is None else "harmonic_balance"
    if isinstance(track, str) and track == "open":
        raise ValueError("stiffness_tf needs a closed track: 'open' leaves the loss law out")
    if amplitude is not None and frequency is None:
        raise ValueError("an amplitude-dependent K*(s) needs the frequency (Hz) of its amplitude")
    return track


def stiffness_tf(
    mount,
    *,
    rubber: str = DEFAULT_RUBBER,
    track=None,
    amplitude: float | None = None,
    frequency: float | None = None,
    reference_frequency: float | None = None,
    name: str = "stiffness",
):
    """Dynamic stiffness K*(s) = F_base / X_top of a mount, base fixed, as a python-control system.

    .. math::

        K^*(s) = G_x(s) + s\\,G_v(s)

    (see the module docstring): the same K* as :func:`mountctl.mount.dynamic_stiffness` with
    ``rubber`` set to the same model, to 1e-6 relative.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters (SI units).
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model (:mod:`mountctl.mount.rubber`); the default four-state
        constant-loss ladder equals K (1 + i eta) at the reference frequency and has the static
        stiffness 0.82 K at eta = 0.077.
    track : str or float, optional
        Linear track damping (:func:`mountctl.mount.laws.track_damping`); default
        ``"small_amplitude"``, or ``"harmonic_balance"`` when ``amplitude`` is given.
    amplitude : float, optional
        Top displacement amplitude X, m: the amplitude-dependent linear mount at
        (``amplitude``, ``frequency``), equal there to the one-term harmonic balance of
        :func:`mountctl.mount.dynamic_stiffness` (hydraulic mount without a decoupler).
    frequency : float, optional
        Hz, the operating point's frequency (with ``amplitude``).
    reference_frequency : float, optional
        Hz, where the causal rubber equals K (1 + i eta); default ``frequency`` when given,
        else 10 Hz.
    name : str
        System name.

    Returns
    -------
    control.StateSpace or control.TransferFunction
        Input ``x_top`` (m), output ``f_base`` (N). A state-space system when proper; a
        transfer function for ``rubber="viscous"`` (K + c s is improper).

    Examples
    --------
    The Bode data of the paper's hydraulic mount (default causal rubber), in N/mm and degrees:

    >>> import numpy as np, control as ct
    >>> from mountctl.mount.presets import yim2002_mount
    >>> k = stiffness_tf(yim2002_mount())
    >>> k.input_labels, k.output_labels
    (['x_top'], ['f_base'])
    >>> resp = ct.frequency_response(k, 2 * np.pi * np.array([1.0, 10.0, 100.0]))
    >>> np.round(np.abs(resp.complex) / 1e3).astype(int).tolist()  # |K*|, N/mm
    [350, 296, 566]
    >>> round(float(ct.dcgain(k)) / 1e3)  # static stiffness: the ladder's k_0, N/mm
    323
    """
    if frequency is not None and amplitude is None:
        raise ValueError(
            f"stiffness_tf: frequency = {frequency!r} Hz is the operating point of an "
            "amplitude-dependent mount and needs amplitude (m); for where the causal rubber "
            "equals K (1 + i eta) give reference_frequency"
        )
    proper, d_v = _stiffness_parts(mount, rubber, track, amplitude, frequency, reference_frequency)
    labels = {"inputs": ["x_top"], "outputs": ["f_base"], "name": name}
    if d_v == 0.0:
        return ct.ss(proper.A, proper.B, proper.C, proper.D, **labels)
    total = ct.ss2tf(proper) + ct.tf([d_v, 0.0], [1.0])
    return ct.tf(total.num, total.den, **labels)


def _stiffness_parts(mount, rubber, track, amplitude, frequency, reference_frequency):
    """K*(s) as a proper state-space part plus d_v s (N/m and N s/m)."""
    if not isinstance(mount, RubberMount | HydraulicMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    check_rubber(rubber)
    track = _operating_track(track, amplitude, frequency)
    block = mount_block(
        mount,
        base="fixed",
        track=track,
        amplitude=amplitude,
        frequency=frequency,
        rubber=rubber,
        reference_frequency=reference_frequency,
    )
    o = block.output_labels.index("f_base")
    a, b, c, d = (np.asarray(m, dtype=float) for m in (block.A, block.B, block.C, block.D))
    c_f, d_x, d_v = c[o : o + 1], d[o, 0], d[o, 1]
    b_x, b_v = b[:, :1], b[:, 1:2]
    proper = ct.ss(a, b_x + a @ b_v, c_f, [[d_x + (c_f @ b_v).item()]])
    return proper, float(d_v)


def transmissibility_tf(
    mount,
    mass: float,
    *,
    rubber: str = DEFAULT_RUBBER,
    track=None,
    amplitude: float | None = None,
    frequency: float | None = None,
    reference_frequency: float | None = None,
    name: str = "transmissibility",
) -> ct.StateSpace:
    """Transmissibility T(s) = K*(s) / (K*(s) + m s^2) of a mass on a mount.

    .. math::

        T = \\frac{K^*}{K^* - \\omega^2 m}

    the same T as :func:`mountctl.mount.transmissibility` with ``rubber`` set to the same
    model (1e-6 relative): the top displacement per base displacement, and the force on a fixed
    base per force applied to the mass.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters (SI units).
    mass : float
        The mass on the mount, kg (> 0).
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model, as :func:`stiffness_tf`.
    track : str or float, optional
        Linear track damping, as :func:`stiffness_tf`.
    amplitude : float, optional
        Top displacement amplitude, m, as :func:`stiffness_tf`.
    frequency : float, optional
        Hz, the operating point's frequency (with ``amplitude``).
    reference_frequency : float, optional
        Hz, where the causal rubber equals K (1 + i eta).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Input ``x_base`` (m), output ``x_top`` (m).

    Examples
    --------
    >>> import numpy as np, control as ct
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.mount.presets import yim2002_mount
    >>> t = transmissibility_tf(yim2002_mount(), yim2002_engine().mass)
    >>> t.input_labels, t.output_labels
    (['x_base'], ['x_top'])
    >>> round(float(ct.dcgain(t)), 9)  # a static load passes unchanged
    1.0
    >>> peak = np.abs(ct.frequency_response(t, 2 * np.pi * np.linspace(5, 20, 301)).complex)
    >>> round(float(peak.max()), 1)
    6.8
    """
    m = positive("mass", mass)
    proper, d_v = _stiffness_parts(mount, rubber, track, amplitude, frequency, reference_frequency)
    # L = K*/(m s^2) = P(s)/(m s^2) + d_v/(m s): state space throughout, no polynomials
    inertia = ct.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0 / m]], [[1.0, 0.0]], [[0.0]])
    loop = ct.series(proper, inertia)
    if d_v != 0.0:
        loop = ct.parallel(loop, ct.ss([[0.0]], [[1.0]], [[d_v / m]], [[0.0]]))
    t = ct.feedback(loop, 1.0)
    return ct.ss(t.A, t.B, t.C, t.D, inputs=["x_base"], outputs=["x_top"], name=name)
