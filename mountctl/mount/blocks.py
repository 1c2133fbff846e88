"""Linear mount blocks: python-control ``StateSpace`` two-ports with named signals (eqs. 10-11).

Conventions used everywhere in mountctl:

* +z up; ``x_top``/``v_top`` and ``x_base``/``v_base`` are the absolute displacements (m) and
  velocities (m/s) of the two bodies the mount connects, along the mount axis. Velocities are
  inputs because a viscous element k + c s is improper and cannot be a state-space block
  otherwise.
* ``f_top``/``f_base`` are the forces (N, +z up) the mount applies to those bodies;
  ``f_base = -f_top`` (paper eq. 11).
* the dynamic stiffness is K* = f_base / x_top with the base fixed, phasors e^{+i omega t};
  a dissipative mount has a positive loss angle.

The hydraulic block's fluid states are the chamber displacement ``x_chamber`` and velocity
``v_chamber`` (chamber coordinates, relative to the base, see :mod:`mountctl.mount.laws`). Its
nonlinear channel is the input ``f_track`` (the track's loss force in chamber coordinates) and the
output ``v_chamber``; the solvers close the loss law around it. With a linear damping
(``track=...``, see :func:`mountctl.mount.laws.track_damping`) the builder closes it internally.
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from .cavitation import CAVITATION_OUTPUT, open_chamber
from .laws import TRACK_ARGUMENTS, cage_small_signal_stiffness, track_damping
from .params import HydraulicMount, RubberMount
from .rubber import DEFAULT_RUBBER, CausalRubber, causal_rubber
from .track_flow import add_fit_states

__all__ = ["hydraulic_mount", "mount_block", "rubber_mount"]

_PORT_INPUTS = {"free": ["x_top", "v_top", "x_base", "v_base"], "fixed": ["x_top", "v_top"]}
_X_REL = {
    "free": {("u", "x_top"): 1.0, ("u", "x_base"): -1.0},
    "fixed": {("u", "x_top"): 1.0},
}
_V_REL = {
    "free": {("u", "v_top"): 1.0, ("u", "v_base"): -1.0},
    "fixed": {("u", "v_top"): 1.0},
}


def _check_base(base) -> str:
    if base not in _PORT_INPUTS:
        raise ValueError(f"base must be 'free' or 'fixed', got {base!r}")
    return base


def _reference(reference_frequency, frequency=None) -> float:
    """The rubber's reference frequency, Hz: as given, else the operating point's, else 10."""
    if reference_frequency is not None:
        return reference_frequency
    return 10.0 if frequency is None else frequency


class _Assembler:
    """Collects states, and rows of A/B/C/D for a small mechanical block."""

    def __init__(self, inputs: list[str]):
        self.inputs = list(inputs)
        self.states: list[str] = []
        self.rows_a: list[dict] = []  # state derivative rows: {("x"|"u", name): coef}
        self.outputs: dict[str, dict] = {}

    def add_state(self, name: str) -> None:
        self.states.append(name)
        self.rows_a.append({})

    def deriv(self, state: str) -> dict:
        return self.rows_a[self.states.index(state)]

    def add_element(self, el: CausalRubber, disp: dict, vel: dict, prefix: str) -> dict:
        """Add a causal rubber element on a deformation; return its force as a linear form."""
        force: dict = {}
        _axpy(force, el.k0, disp)
        _axpy(force, el.c, vel)
        for i, (k, tau) in enumerate(zip(el.k_branch, el.tau_branch, strict=True)):
            y = f"{prefix}_branch{i}"
            self.add_state(y)
            # tau dy/dt = disp - y ; branch force k (disp - y)
            row = self.deriv(y)
            _axpy(row, 1.0 / tau, disp)
            _axpy(row, -1.0 / tau, {("x", y): 1.0})
            _axpy(force, k, disp)
            _axpy(force, -k, {("x", y): 1.0})
        return force

    def build(self, name: str, rename: Mapping[str, str] | None) -> ct.StateSpace:
        nx, nu, ny = len(self.states), len(self.inputs), len(self.outputs)
        a, b = np.zeros((nx, nx)), np.zeros((nx, nu))
        c, d = np.zeros((ny, nx)), np.zeros((ny, nu))
        for i, row in enumerate(self.rows_a):
            self._fill(row, a[i], b[i])
        for i, form in enumerate(self.outputs.values()):
            self._fill(form, c[i], d[i])
        rename = dict(rename or {})
        unknown = set(rename) - set(self.inputs) - set(self.outputs) - set(self.states)
        if unknown:
            raise ValueError(f"rename: unknown signal(s) {sorted(unknown)}")
        return ct.ss(
            a,
            b,
            c,
            d,
            name=name,
            inputs=[rename.get(s, s) for s in self.inputs],
            outputs=[rename.get(s, s) for s in self.outputs],
            states=[rename.get(s, s) for s in self.states],
        )

    def _fill(self, form, row_x, row_u):
        for (kind, sig), coef in form.items():
            if kind == "x":
                row_x[self.states.index(sig)] += coef
            else:
                row_u[self.inputs.index(sig)] += coef


def _axpy(target: dict, alpha: float, form: dict) -> None:
    if alpha == 0.0:
        return
    for key, coef in form.items():
        target[key] = target.get(key, 0.0) + alpha * coef


def _scaled(alpha: float, form: dict) -> dict:
    out: dict = {}
    _axpy(out, alpha, form)
    return out


def rubber_mount(
    params: RubberMount | HydraulicMount,
    *,
    name: str = "mount",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float | None = None,
    base: str = "free",
    rename: Mapping[str, str] | None = None,
) -> ct.StateSpace:
    """Rubber mount (the main rubber's vertical stiffness K_m (1 + i eta_m)) as an LTI two-port.

    Parameters
    ----------
    params : RubberMount or HydraulicMount
        Only ``k_rubber`` and ``eta_rubber`` are used (a hydraulic mount gives its main rubber).
    name : str
        System name for ``ct.interconnect``.
    rubber : {"prony", "viscous", "elastic"}
        Causal model of the rubber loss, see :mod:`mountctl.mount.rubber`. The default
        ``"prony"`` is the four-state constant-loss ladder: K_m (1 + i eta_m) at the reference
        frequency, the causal constant-loss model elsewhere (about -11 % at 1 Hz and +16 % at
        200 Hz against K_m (1 + i eta_m)), static stiffness 0.82 K_m at eta = 0.077 (the
        block's DC gain gives its static sag). ``"viscous"`` matches at the reference frequency
        only.
    reference_frequency : float, optional
        Hz, where the causal model equals K_m (1 + i eta_m); default 10 Hz.
    base : {"free", "fixed"}
        ``"fixed"``: the base does not move and is no input (inputs ``x_top, v_top`` only).
    rename : mapping, optional
        New names for any of the signals, e.g. ``{"x_top": "z_engine"}``.

    Returns
    -------
    control.StateSpace
        Inputs ``x_top, v_top, x_base, v_base`` (m, m/s; ``x_top, v_top`` with the base
        fixed); outputs ``f_top, f_base`` (N); states: the Prony branches, if any.
    """
    if not isinstance(params, RubberMount | HydraulicMount):
        raise ValueError(f"params must be a RubberMount or HydraulicMount, got {params!r}")
    base = _check_base(base)
    f_ref = _reference(reference_frequency)
    el = causal_rubber(params.k_rubber, params.eta_rubber, rubber, f_ref)
    asm = _Assembler(_PORT_INPUTS[base])
    force = asm.add_element(el, _X_REL[base], _V_REL[base], "rubber")
    asm.outputs["f_top"] = _scaled(-1.0, force)
    asm.outputs["f_base"] = force
    return asm.build(name, rename)


def hydraulic_mount(
    params: HydraulicMount,
    *,
    name: str = "mount",
    track="small_amplitude",
    chamber_amplitude: float | None = None,
    frequency: float | None = None,
    amplitude: float | None = None,
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float | None = None,
    base: str = "free",
    rename: Mapping[str, str] | None = None,
) -> ct.StateSpace:
    """Hydraulic mount (paper Fig. 4, eqs. 4-7 and 10-11) as an LTI two-port.

    .. math::

        M_e \\ddot x_c = F_b - f_{track},\\quad F_b = K_b^*(x_r - x_c),\\quad
        f_{base} = -f_{top} = K_m^* x_r + F_b,\\quad p = -F_b / A_c

    with x_r = x_top - x_base and the rubber K^* replaced by its causal model (``rubber``).
    With ``rubber="elastic"`` and ``track="paper"`` this is exactly the paper's eqs. (10)-(11)
    in chamber coordinates (x_c = (A_t/A_c) x_i).

    Parameters
    ----------
    params : HydraulicMount
    name : str
        System name for ``ct.interconnect``.
    track : "open", "small_amplitude", "paper", "equivalent", "harmonic_balance" or float
        ``"open"`` keeps the nonlinear channel open: input ``f_track`` (N, loss force on the
        fluid in chamber coordinates). Otherwise the channel is closed with the linear damping
        of :func:`mountctl.mount.laws.track_damping` (N s/m, chamber coordinates); the default is
        the small-amplitude (laminar) limit of the loss law.
    chamber_amplitude, frequency : float, optional
        m and Hz, for ``track="equivalent"``.
    amplitude : float, optional
        Top displacement amplitude (m) for ``track="harmonic_balance"`` (with ``frequency``):
        the damping of the one-term harmonic balance at that operating point.
    rubber : {"prony", "viscous", "elastic"}
        Causal model of the rubber and bulge losses, see :mod:`mountctl.mount.rubber` (the
        default four-state ladder's static stiffness is below K_m, see :func:`rubber_mount`).
    reference_frequency : float, optional
        Hz, where the causal rubber equals K (1 + i eta): default ``frequency`` when given
        (so an operating-point block matches :func:`mountctl.mount.dynamic_stiffness` there),
        else 10 Hz.
    base : {"free", "fixed"}
        ``"fixed"``: the base does not move and is no input (inputs ``x_top, v_top`` only).
    rename : mapping, optional
        New names for any of the signals.

    Returns
    -------
    control.StateSpace
        Inputs ``x_top, v_top, x_base, v_base`` (``x_top, v_top`` with the base fixed; and
        ``f_track`` when open, and ``dp_cavitation`` (Pa) open under ``cavitation="model"``,
        see :mod:`mountctl.mount.cavitation`); outputs
        ``f_top, f_base`` (N), ``p_chamber`` (Pa, gauge, eq. 6; compression raises it),
        ``x_chamber`` (m), ``v_chamber`` (m/s) (open under ``cavitation="model"``, first
        ``p_linear``, Pa, the bulge law's gauge pressure); states ``x_chamber, v_chamber``, Prony
        branches. With a decoupler (:class:`mountctl.mount.params.Decoupler`) also the plate states
        ``x_plate, v_plate`` (m, m/s), the output ``x_plate`` and, when open, the input
        ``f_cage`` (N, the cage's contact force on the plate, see
        :func:`mountctl.mount.laws.cage_force`); closed, the plate floats on its membrane with
        the cage's small-signal stiffness (the small-amplitude limit inside the gap).

    Notes
    -----
    The decoupler plate (area A_d, mass m_d) sweeps a volume A_d x_d that bypasses the track:
    the bulge deformation becomes x_r - x_c - (A_d/A_c) x_d and the plate obeys
    m_d a_d = (A_d/A_c) F_b - k_d x_d - c_d v_d - f_cage (the chamber pressure -F_b/A_c
    pushes on it).

    Examples
    --------
    The block's static stiffness is the main rubber's, K_m (the fluid carries no static load):

    >>> import control as ct
    >>> from mountctl.mount.presets import yim2002_mount
    >>> block = hydraulic_mount(yim2002_mount(), rubber="elastic", base="fixed")
    >>> block.input_labels
    ['x_top', 'v_top']
    >>> block.output_labels[:3]
    ['f_top', 'f_base', 'p_chamber']
    >>> k_static = ct.dcgain(block)[1, 0]  # f_base per x_top, N/m
    >>> round(float(k_static) / 1e3)  # N/mm
    393
    """
    if not isinstance(params, HydraulicMount):
        raise ValueError(f"params must be a HydraulicMount, got {params!r}")
    open_channel = isinstance(track, str) and track == "open"
    c_track = (
        0.0
        if open_channel
        else track_damping(
            params,
            track,
            chamber_amplitude=chamber_amplitude,
            frequency=frequency if "frequency" in TRACK_ARGUMENTS.get(track, ()) else None,
            amplitude=amplitude,
        )
    )
    base = _check_base(base)
    f_ref = _reference(reference_frequency, frequency)
    x_rel, v_rel = _X_REL[base], _V_REL[base]
    dec = params.decoupler
    inputs = list(_PORT_INPUTS[base])
    if open_channel:
        inputs.append("f_track")
        if dec is not None:
            inputs.append("f_cage")
    asm = _Assembler(inputs)
    asm.add_state("x_chamber")
    asm.add_state("v_chamber")
    xc, vc = {("x", "x_chamber"): 1.0}, {("x", "v_chamber"): 1.0}
    el_m = causal_rubber(params.k_rubber, params.eta_rubber, rubber, f_ref)
    el_b = causal_rubber(params.k_bulge, params.eta_bulge, rubber, f_ref)
    f_m = asm.add_element(el_m, x_rel, v_rel, "rubber")
    # bulge deformation in chamber coordinates: x_r - x_c - (A_d/A_c) x_d
    bulge_x = dict(x_rel)
    _axpy(bulge_x, -1.0, xc)
    bulge_v = dict(v_rel)
    _axpy(bulge_v, -1.0, vc)
    if dec is not None:
        asm.add_state("x_plate")
        asm.add_state("v_plate")
        xd, vd = {("x", "x_plate"): 1.0}, {("x", "v_plate"): 1.0}
        lever = dec.area / params.chamber_area
        _axpy(bulge_x, -lever, xd)
        _axpy(bulge_v, -lever, vd)
    f_b = asm.add_element(el_b, bulge_x, bulge_v, "bulge")
    if open_channel:  # the chamber's vapour-pressure floor (cavitation="model")
        f_b = open_chamber(asm, params, f_b)
    asm.deriv("x_chamber")[("x", "v_chamber")] = 1.0
    acc = asm.deriv("v_chamber")
    me = params.equivalent_fluid_mass
    _axpy(acc, 1.0 / me, f_b)
    _axpy(acc, -c_track / me, vc)
    if params.track_flow == "unsteady":  # the rational fit of the Womersley impedance
        add_fit_states(asm, params)
    if open_channel:
        _axpy(acc, -1.0 / me, {("u", "f_track"): 1.0})
    if dec is not None:
        # plate: m_d a_d = (A_d/A_c) F_b - k_d x_d - c_d v_d - f_cage; closed, the cage acts
        # with its small-signal stiffness at the centre of the gap
        k_plate = dec.stiffness + (0.0 if open_channel else cage_small_signal_stiffness(dec))
        asm.deriv("x_plate")[("x", "v_plate")] = 1.0
        acc_d = asm.deriv("v_plate")
        _axpy(acc_d, lever / dec.mass, f_b)
        _axpy(acc_d, -k_plate / dec.mass, xd)
        _axpy(acc_d, -dec.damping / dec.mass, vd)
        if open_channel:
            _axpy(acc_d, -1.0 / dec.mass, {("u", "f_cage"): 1.0})
    f_base = dict(f_m)
    _axpy(f_base, 1.0, f_b)
    asm.outputs["f_top"] = _scaled(-1.0, f_base)
    asm.outputs["f_base"] = f_base
    asm.outputs["p_chamber"] = _scaled(-1.0 / params.chamber_area, f_b)
    asm.outputs["x_chamber"] = xc
    asm.outputs["v_chamber"] = vc
    if dec is not None:
        asm.outputs["x_plate"] = xd
    if CAVITATION_OUTPUT in asm.outputs:  # the floor's channel output after the ports'
        asm.outputs[CAVITATION_OUTPUT] = asm.outputs.pop(CAVITATION_OUTPUT)
    return asm.build(name, rename)


def mount_block(params, **kwargs) -> ct.StateSpace:
    """The LTI two-port of either mount type (dispatch to the two builders).

    Parameters
    ----------
    params : RubberMount or HydraulicMount
        The mount's parameters.
    **kwargs
        Options of :func:`hydraulic_mount` or :func:`rubber_mount` (the track options are
        dropped for a rubber mount).

    Returns
    -------
    control.StateSpace
    """
    if isinstance(params, HydraulicMount):
        return hydraulic_mount(params, **kwargs)
    if isinstance(params, RubberMount):
        for key in ("track", "chamber_amplitude", "frequency", "amplitude"):
            kwargs.pop(key, None)
        return rubber_mount(params, **kwargs)
    raise ValueError(f"not a mount parameter set: {params!r}")
