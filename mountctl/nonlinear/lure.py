r"""Lur'e form of a system with mounts: a linear part with named nonlinear channels.

A system in Lur'e form is a linear part with three kinds of inputs and two kinds of outputs,

.. math::

    \dot x = A x + B_w w + B_u u,\quad
    y = C_y x + D_{yw} w + D_{yu} u,\quad
    z = C_z x + D_{zw} w + D_{zu} u,\quad
    u_j = \varphi_j(y_j),

with the excitation w, the channel inputs u driven by the static laws phi of the channel
outputs y (one :class:`Channel` per pair), and the performance outputs z.
:func:`lure_partition` splits a state-space system (a ``control.StateSpace`` with named
signals) into these index sets and matrices by signal name; it is the one partition used by
the frequency domain (:class:`LurePlant`, the harmonic balance) and by the time simulation
(:func:`mountctl.vehicle.simulate_nonlinear`).

A :class:`LurePlant` wraps such a system with one scalar excitation (a force, or a displacement
and its derivative), the nonlinear channels (:class:`Channel`) and the performance outputs, and
evaluates the linear part's gains at any set of harmonics k omega.

Exact hysteresis. The rubber's K (1 + i eta) is exact in the frequency domain. A viscous rubber
matched at the reference frequency f_ref, K + i omega K eta / (2 pi f_ref), equals it exactly at
omega = 2 pi f_ref. So the plant is built with ``rubber="viscous"`` and, at each harmonic, its
gains are evaluated with f_ref equal to that harmonic's own frequency (and with no rubber damping
at the mean, k = 0, where a hysteretic element is purely elastic). The system matrices of such
interconnections are affine in 1/f_ref; the plant checks that from three builds and then
evaluates any frequency without rebuilding. If the check fails (an algebraic loop through a
damper) it rebuilds per frequency.

Frequency elements. A :class:`FrequencyElement` adds G(omega) y_e to a block input at each
harmonic, e.g. an exact impedance that no finite state space represents: with the open gains g
and the elements' input and output columns E and O, g_cl = g + g_E D (I - g_OE D)^-1 g_O,
D = diag(G_j(omega)). They act in the frequency domain only (``LurePlant.partition`` is
the state-space part without them; a time simulation needs a rational realization of G).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .modal import affine_family, family_gains, stacked_gains

__all__ = ["Channel", "FrequencyElement", "LurePartition", "LurePlant", "lure_partition"]

_REF = (10.0, 20.0, 40.0)  # reference frequencies (Hz) of the affine check


def _abcd(sys) -> tuple:
    """The system's A, B, C, D as float arrays."""
    return tuple(np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))


@dataclass(frozen=True)
class Channel:
    """One nonlinear feedback channel: ``block.<input> = law(block.<output>)``.

    Attributes
    ----------
    input, output : str
        Block input driven by the law (``"f_track"``, ``"f_cage"``, N) and the block output it
        reads (``"v_chamber"`` in m/s, ``"x_plate"`` in m).
    law : callable
        The static law, NumPy or CasADi.
    small_signal_gain : float
        d law / d output at zero (the linear closure of the closed blocks).
    odd : bool
        The law is odd, law(-y) = -law(y) (enables the half-wave symmetric solver).
    """

    input: str
    output: str
    law: Callable
    small_signal_gain: float
    odd: bool = False

    def renamed(self, suffix: str) -> Channel:
        """The same channel on signals ``<input>_<suffix>`` and ``<output>_<suffix>``.

        Parameters
        ----------
        suffix : str
            Name of the block the channel belongs to in an interconnection (its signals are
            prefixed per block, e.g. ``f_track_front`` and ``v_chamber_front``).

        Examples
        --------
        >>> Channel("f_track", "v_chamber", abs, 0.0, True).renamed("front").input
        'f_track_front'
        """
        return Channel(
            f"{self.input}_{suffix}", f"{self.output}_{suffix}", self.law,
            self.small_signal_gain, self.odd,
        )  # fmt: skip


@dataclass(frozen=True)
class FrequencyElement:
    """A linear element of the frequency domain: ``block.<input> += gain(omega) block.<output>``.

    Attributes
    ----------
    input, output : str
        Block input it drives (``"f_track"``, N) and block output it reads (``"v_chamber"``).
    gain : callable
        ``gain(omega) -> complex ndarray`` at omega (rad/s, >= 0, 1-D; 0 is the mean), input
        units per output unit (N s/m).
    """

    input: str
    output: str
    gain: Callable


@dataclass(frozen=True, eq=False)
class LurePartition:
    """A state-space system split into its Lur'e signals (see the module's equations).

    Built by :func:`lure_partition`. The matrices are slices of the system's A, B, C, D, in
    the order of the names; units are the system's (SI: state units per input unit).

    Attributes
    ----------
    excitation : tuple of str
        Input names of the excitation w.
    channels : tuple of Channel
        The nonlinear channels, in order: channel j drives input ``channels[j].input`` (u_j)
        by its law of output ``channels[j].output`` (y_j).
    outputs : tuple of str
        Performance output names z.
    excitation_index, channel_input_index, channel_output_index, output_index : tuple of int
        Positions of w and u in the system's inputs and of y and z in its outputs.
    a, b_w, b_u : ndarray
        State matrix A (n_x, n_x); input matrices of w (n_x, n_w) and of u (n_x, n_u).
    c_y, d_yw, d_yu, c_z, d_zw, d_zu : ndarray
        Channel outputs (n_u, n_x), (n_u, n_w), (n_u, n_u); performance outputs (n_z, ...).
    """

    excitation: tuple
    channels: tuple
    outputs: tuple
    excitation_index: tuple
    channel_input_index: tuple
    channel_output_index: tuple
    output_index: tuple
    a: np.ndarray
    b_w: np.ndarray
    b_u: np.ndarray
    c_y: np.ndarray
    d_yw: np.ndarray
    d_yu: np.ndarray
    c_z: np.ndarray
    d_zw: np.ndarray
    d_zu: np.ndarray

    @property
    def laws(self) -> list:
        """The channels' static laws phi_j, in channel order."""
        return [c.law for c in self.channels]

    @property
    def algebraic_loop(self) -> bool:
        """True if a channel input feeds through directly to a channel output (D_yu != 0).

        A time integration of ``x' = A x + B_u phi(C_y x + ...)`` needs ``False``; the
        frequency-domain solvers do not.
        """
        return bool(np.any(self.d_yu != 0))


def lure_partition(
    system,
    *,
    excitation: Sequence[str] = (),
    channels: Sequence[Channel] = (),
    outputs: Sequence[str] = (),
) -> LurePartition:
    """Split a state-space system into its Lur'e index sets and matrices by signal name.

    Parameters
    ----------
    system : control.StateSpace
        The linear part with named inputs and outputs (SI units; see the module's text).
    excitation : sequence of str
        Input names of the excitation w (forces in N, displacements in m, ...).
    channels : sequence of Channel
        Nonlinear channels; their ``input``/``output`` are signal names of ``system``.
    outputs : sequence of str
        Performance output names z.

    Returns
    -------
    LurePartition

    Examples
    --------
    A mass on a spring and a damper whose force is left open as a channel:

    >>> import control as ct
    >>> sys = ct.ss([[0, 1], [-4, 0]], [[0, 0], [1, 1]], [[1, 0], [0, 1]], 0,
    ...             inputs=["f", "f_damper"], outputs=["x", "v"])
    >>> damper = Channel("f_damper", "v", lambda v: -0.1 * v, -0.1)
    >>> part = lure_partition(sys, excitation=["f"], channels=[damper], outputs=["x"])
    >>> part.b_u.ravel().tolist(), part.c_y.tolist(), part.algebraic_loop
    ([0.0, 1.0], [[0.0, 1.0]], False)
    """
    ins, outs = list(system.input_labels), list(system.output_labels)
    excitation, channels, outputs = tuple(excitation), tuple(channels), tuple(outputs)
    for name in [*excitation, *(c.input for c in channels)]:
        if name not in ins:
            raise ValueError(f"input {name!r} not in the system's inputs {ins}")
    for name in [*(c.output for c in channels), *outputs]:
        if name not in outs:
            raise ValueError(f"output {name!r} not in the system's outputs {outs}")
    i_w = tuple(ins.index(n) for n in excitation)
    i_u = tuple(ins.index(c.input) for c in channels)
    i_y = tuple(outs.index(c.output) for c in channels)
    i_z = tuple(outs.index(n) for n in outputs)
    a, b, c, d = _abcd(system)
    return LurePartition(
        excitation, channels, outputs, i_w, i_u, i_y, i_z, a, b[:, list(i_w)], b[:, list(i_u)],
        c[list(i_y)], d[np.ix_(i_y, i_w)], d[np.ix_(i_y, i_u)],
        c[list(i_z)], d[np.ix_(i_z, i_w)], d[np.ix_(i_z, i_u)],
    )  # fmt: skip


class LurePlant:
    """Linear part of a Lur'e system, evaluated exactly at harmonics of the excitation.

    Parameters
    ----------
    build : callable or control.StateSpace
        ``build(reference_frequency)`` returns the linear system (every rubber with
        ``rubber="viscous", reference_frequency=reference_frequency``), or a fixed system
        (no hysteresis).
    excitation : mapping of str to int or (int, complex)
        Input names driven by the scalar excitation and the time derivative each receives,
        e.g. ``{"x_top": 0, "v_top": 1}`` for a displacement, ``{"f_ext": 0}`` for a force;
        a pair ``(order, gain)`` also scales the input by a fixed complex ratio, e.g.
        ``{"f_z": 0, "m_y": (0, 0.12)}`` for a force with a proportional torque.
    channels : sequence of Channel
        Nonlinear channels; their ``input``/``output`` are signal names of the system.
    outputs : sequence of str
        Performance outputs to report.
    elements : sequence of FrequencyElement
        Linear elements closed at each harmonic by their complex gains (default none).

    Attributes
    ----------
    system : control.StateSpace
        The linear part (built at the first reference frequency), as the builder returned it.
    partition : LurePartition
        Its split into excitation, channel and performance signals (:func:`lure_partition`).

    Examples
    --------
    A mass (1 kg) on a spring (4 N/m) under a force, with an open damper channel:

    >>> import control as ct
    >>> sys = ct.ss([[0, 1], [-4, 0]], [[0, 0], [1, 1]], [[1, 0], [0, 1]], 0,
    ...             inputs=["f", "f_damper"], outputs=["x", "v"])
    >>> plant = LurePlant(sys, excitation={"f": 0}, outputs=["x"],
    ...                   channels=[Channel("f_damper", "v", lambda v: -0.1 * v, -0.1)])
    >>> g_yw, g_yu, g_zw, g_zu = plant.gains([0.0])
    >>> float(g_zw[0, 0].real)  # static compliance, m/N
    0.25
    """

    def __init__(
        self,
        build: Callable | object,
        *,
        excitation: Mapping[str, int],
        channels: Sequence[Channel],
        outputs: Sequence[str],
        elements: Sequence[FrequencyElement] = (),
    ):
        self.excitation = dict(excitation)
        self.elements = tuple(elements)
        self.channels = list(channels)
        self.outputs = list(outputs)
        if all(hasattr(build, m) for m in ("A", "B", "C", "D", "input_labels")):
            sys0 = build
            self._build = None
        else:
            sys0 = build(_REF[0])
            self._build = build
        self.system = sys0
        self.partition = lure_partition(
            sys0, excitation=list(self.excitation), channels=self.channels, outputs=self.outputs
        )
        self._iw = list(self.partition.excitation_index)
        spec = [v if isinstance(v, tuple) else (v, 1.0) for v in self.excitation.values()]
        self._order = np.array([int(o) for o, _ in spec])
        self._gain = np.array([complex(g) for _, g in spec])
        self._iu = list(self.partition.channel_input_index)
        self._iy = list(self.partition.channel_output_index)
        self._iz = list(self.partition.output_index)
        ins, outs = list(sys0.input_labels), list(sys0.output_labels)
        try:
            self._ie = [ins.index(e.input) for e in self.elements]
            self._io = [outs.index(e.output) for e in self.elements]
        except (AttributeError, ValueError):
            raise ValueError(f"elements must be FrequencyElement on {ins}, {outs}") from None
        self._affine = None
        if self._build is not None:
            mats = [self._matrices(sys0)] + [self._matrices(self._build(f)) for f in _REF[1:]]
            rho = [1.0 / f for f in _REF]
            slope = [
                (m1 - m0) / (rho[1] - rho[0]) for m0, m1 in zip(mats[0], mats[1], strict=True)
            ]
            pred = [m0 + (rho[2] - rho[0]) * s for m0, s in zip(mats[0], slope, strict=True)]
            if all(
                np.allclose(p, m, rtol=1e-9, atol=1e-12 * (1 + np.abs(m).max(initial=0.0)))
                for p, m in zip(pred, mats[2], strict=True)
            ):
                self._affine = (mats[0], slope, rho[0])
        else:
            self._fixed = self._matrices(sys0)

    @property
    def n_channels(self) -> int:
        """Number of nonlinear channels."""
        return len(self.channels)

    _matrices = staticmethod(_abcd)

    def state_matrices(self, reference_frequency) -> tuple:
        """The linear part's A, B, C, D with its rubber matched at ``reference_frequency``.

        Parameters
        ----------
        reference_frequency : float or array_like (n,)
            Hz (> 0): the causal (viscous) rubber equals K (1 + i eta) there.

        Returns
        -------
        tuple of ndarray
            A, B, C, D of the whole system (all its inputs and outputs, SI); stacked along a
            first axis (n, ...) for an array of frequencies.
        """
        f = np.asarray(reference_frequency, dtype=float)
        if f.ndim == 0:
            return tuple(m[0] for m in self.state_matrices(f[None]))
        if self._build is None:
            return tuple(np.broadcast_to(m, (f.size, *m.shape)) for m in self._fixed)
        if self._affine is not None:
            mats, slope, rho0 = self._affine
            d = (1.0 / f - rho0)[:, None, None]
            return tuple(m[None] + d * s[None] for m, s in zip(mats, slope, strict=True))
        mats = [self._matrices(self._build(float(x))) for x in f]
        return tuple(np.stack(ms) for ms in zip(*mats, strict=True))

    def channel_matrices(self, reference_frequency) -> tuple:
        """A, B_u, C_y, D_yu of the channels (the Lur'e partition) at ``reference_frequency``.

        Parameters
        ----------
        reference_frequency : float or array_like (n,)
            Hz (> 0), see :meth:`state_matrices`.

        Returns
        -------
        tuple of ndarray
            A (n_x, n_x), B_u (n_x, n_c), C_y (n_c, n_x), D_yu (n_c, n_c), channels in order
            (stacked along a first axis for an array of frequencies).
        """
        a, b, c, d = self.state_matrices(reference_frequency)
        iu, iy = self._iu, self._iy
        return a, b[..., iu], c[..., iy, :], d[..., iy, :][..., iu]

    def _reduced(self):
        """The outputs and inputs the gains need (rows, cols), each set's positions in them
        and, for a fixed or affine plant, their :func:`~mountctl.nonlinear.modal.affine_family`."""
        red = self.__dict__.get("_red")
        if red is None:
            rows = list(dict.fromkeys([*self._iy, *self._iz, *self._io]))
            cols = list(dict.fromkeys([*self._iw, *self._iu, *self._ie]))
            red = {k: [ax.index(i) for i in idx] for k, ax, idx in (
                ("y", rows, self._iy), ("z", rows, self._iz), ("o", rows, self._io),
                ("w", cols, self._iw), ("u", cols, self._iu), ("e", cols, self._ie),
            )}  # fmt: skip
            red.update(rows=rows, cols=cols, family=None, rho0=0.0)
            if self._build is None:
                red["family"] = affine_family(self._fixed, None, rows, cols)
            elif self._affine is not None:
                red["family"] = affine_family(self._affine[0], self._affine[1], rows, cols)
                red["rho0"] = self._affine[2]
            self._red = red
        return red

    def _open_gains(self, omega, red):
        """Open gains of the reduced rows and columns, the rubber matched at each omega
        (none at 0): C (i omega I - A)^-1 B + D, shape (n, rows, cols)."""
        rho = np.where(omega > 0, 2 * math.pi / np.where(omega > 0, omega, 1.0), 0.0)
        if red["family"] is not None:
            return family_gains(red["family"], omega, rho - red["rho0"])
        # not affine: rebuild at every frequency (a very large f_ref stands for no damping)
        mats = [self._matrices(self._build(1.0 / r if r > 0 else 1e12)) for r in rho]
        a, b, c, d = (np.stack(ms) for ms in zip(*mats, strict=True))
        rows, cols = red["rows"], red["cols"]
        return stacked_gains(a, b[:, :, cols], c[:, rows], d[:, rows][:, :, cols], omega)

    def gains(self, omega):
        """Gains at angular frequencies ``omega`` (rad/s, >= 0).

        Parameters
        ----------
        omega : array_like
            Angular frequencies, rad/s (>= 0; 0 is the mean).

        Returns
        -------
        g_yw, g_yu, g_zw, g_zu : ndarray, complex
            Shapes (n, n_c), (n, n_c, n_c), (n, n_z), (n, n_z, n_c): channel outputs and
            performance outputs per unit excitation phasor and per unit channel-input phasor.
        """
        omega = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
        red = self._reduced()
        g = self._open_gains(omega, red)
        if self.elements:
            g = self._close_elements(g, omega, red)
        wcol = np.zeros(g.shape[:2], complex)  # excitation inputs: gain (i omega)^order each
        for j, k, o in zip(red["w"], self._gain, self._order, strict=True):
            wcol += g[:, :, j] * (k * (1j * omega) ** int(o))[:, None]
        gu = g[:, :, red["u"]]
        return wcol[:, red["y"]], gu[:, red["y"]], wcol[:, red["z"]], gu[:, red["z"]]

    def _close_elements(self, g, omega, red):
        """The gains with the frequency elements closed (see the module's equation)."""
        ge = np.stack([np.broadcast_to(e.gain(omega), omega.shape) for e in self.elements], -1)
        gd = g[:, :, red["e"]] * ge[:, None, :]  # g_E D
        loop = np.eye(len(self.elements))[None] - gd[:, red["o"], :]
        if np.any(bad := ~np.all(np.isfinite(ge), axis=-1) | (np.linalg.det(loop) == 0)):
            raise ValueError(
                "a frequency element is not finite or its loop singular at "
                f"{float(omega[np.flatnonzero(bad)[0]]) / (2 * math.pi):g} Hz"
            )
        return g + gd @ np.linalg.solve(loop, g[:, red["o"], :])
