"""Lur'e form of a system with mounts: a linear part with named nonlinear channels.

A :class:`LurePlant` wraps a python-control system built from the foundation's blocks: one scalar
excitation (a force, or a displacement fed to a displacement input and its derivative to a
velocity input), the nonlinear channels (block input driven by a static law of a block output,
see :class:`Channel`) and the performance outputs. It evaluates the linear part's gains
at any set of harmonics k omega.

Exact hysteresis. The rubber's K (1 + i eta) is exact in the frequency domain. A viscous rubber
matched at the reference frequency f_ref, K + i omega K eta / (2 pi f_ref), equals it exactly at
omega = 2 pi f_ref. So the plant is built with ``rubber="viscous"`` and, at each harmonic, its
gains are evaluated with f_ref equal to that harmonic's own frequency (and with no rubber damping
at the mean, k = 0, where a hysteretic element is purely elastic). The system matrices of such
interconnections are affine in 1/f_ref; the plant checks that from three builds and then
evaluates any frequency without rebuilding. If the check fails (an algebraic loop through a
damper) it rebuilds per frequency.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import control as ct
import numpy as np

__all__ = ["Channel", "LurePlant"]

_REF = (10.0, 20.0, 40.0)  # reference frequencies (Hz) of the affine check


@dataclass(frozen=True)
class Channel:
    """One nonlinear feedback channel: ``block.<input> = law(block.<output>)``.

    Attributes
    ----------
    input : str
        Block input driven by the law (``"f_track"``, ``"f_cage"``), N.
    output : str
        Block output the law reads (``"v_chamber"`` in m/s, ``"x_plate"`` in m).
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

        Returns
        -------
        Channel

        Examples
        --------
        >>> Channel("f_track", "v_chamber", abs, 0.0, True).renamed("front").input
        'f_track_front'
        """
        return Channel(
            f"{self.input}_{suffix}", f"{self.output}_{suffix}", self.law,
            self.small_signal_gain, self.odd,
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
    """

    def __init__(
        self,
        build: Callable[[float], ct.StateSpace] | ct.StateSpace,
        *,
        excitation: Mapping[str, int],
        channels: Sequence[Channel],
        outputs: Sequence[str],
    ):
        self.excitation = dict(excitation)
        self.channels = list(channels)
        self.outputs = list(outputs)
        if isinstance(build, ct.StateSpace):
            sys0 = build
            self._build = None
        else:
            sys0 = build(_REF[0])
            self._build = build
        self.system = sys0
        ins, outs = list(sys0.input_labels), list(sys0.output_labels)
        for name in [*self.excitation, *(c.input for c in self.channels)]:
            if name not in ins:
                raise ValueError(f"input {name!r} not in the system's inputs {ins}")
        for name in [*(c.output for c in self.channels), *self.outputs]:
            if name not in outs:
                raise ValueError(f"output {name!r} not in the system's outputs {outs}")
        self._iw = [ins.index(n) for n in self.excitation]
        spec = [v if isinstance(v, tuple) else (v, 1.0) for v in self.excitation.values()]
        self._order = np.array([int(o) for o, _ in spec])
        self._gain = np.array([complex(g) for _, g in spec])
        self._iu = [ins.index(c.input) for c in self.channels]
        self._iy = [outs.index(c.output) for c in self.channels]
        self._iz = [outs.index(n) for n in self.outputs]
        self._affine = None
        if self._build is not None:
            mats = [self._matrices(self._build(f)) for f in _REF]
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

    @staticmethod
    def _matrices(sys):
        return tuple(np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))

    def _stacked(self, omega):
        """System matrices stacked over omega, the rubber matched at each omega (none at 0)."""
        n = omega.size
        if self._build is None:
            return tuple(np.broadcast_to(m, (n, *m.shape)) for m in self._fixed)
        rho = np.where(omega > 0, 2 * math.pi / np.where(omega > 0, omega, 1.0), 0.0)
        if self._affine is not None:
            m0, slope, rho0 = self._affine
            return tuple(
                m[None] + (rho - rho0)[:, None, None] * sl[None]
                for m, sl in zip(m0, slope, strict=True)
            )
        # not affine: rebuild at every frequency (a very large f_ref stands for no damping)
        mats = [self._matrices(self._build(1.0 / r if r > 0 else 1e12)) for r in rho]
        return tuple(np.stack(ms) for ms in zip(*mats, strict=True))

    def gains(self, omega):
        """Gains at angular frequencies ``omega`` (rad/s, >= 0).

        Returns
        -------
        g_yw, g_yu, g_zw, g_zu : ndarray, complex
            Shapes (n, n_c), (n, n_c, n_c), (n, n_z), (n, n_z, n_c): channel outputs and
            performance outputs per unit excitation phasor and per unit channel-input phasor.
        """
        omega = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
        g = self._evaluate(*self._stacked(omega), omega)
        s = 1j * omega
        wcol = np.einsum(
            "nyk,nk->ny",
            g[:, :, self._iw],
            self._gain[None, :] * s[:, None] ** self._order[None, :],
        )
        return (
            wcol[:, self._iy],
            g[:, self._iy][:, :, self._iu],
            wcol[:, self._iz],
            g[:, self._iz][:, :, self._iu],
        )

    @staticmethod
    def _evaluate(a, b, c, d, omega):
        """C (i omega I - A)^-1 B + D for stacked matrices, shape (n, ny, nu)."""
        nx = a.shape[-1]
        if nx == 0:
            return np.array(d, dtype=complex)
        m = 1j * omega[:, None, None] * np.eye(nx)[None] - a
        try:
            x = np.linalg.solve(m, b.astype(complex))
        except np.linalg.LinAlgError:
            raise ValueError(
                "the linear part is singular at one of the harmonic frequencies "
                f"{omega / (2 * math.pi)} Hz (a pole on the imaginary axis?)"
            ) from None
        return c @ x + d
