"""The state-space assembly of the mount blocks (eqs. 4-7, 10-11): ``control.StateSpace``.

:func:`hydraulic_matrices` and :func:`rubber_matrices` assemble the blocks of
:func:`mountctl.mount.blocks.hydraulic_mount` and :func:`mountctl.mount.blocks.rubber_mount`
from the elements' forces written as linear forms of the states and inputs (the conventions
are those of :mod:`mountctl.mount.blocks`); the track arrives here already resolved to
``"open"`` or a linear damping (:func:`mountctl.mount.stiffness.linear_track`). The blocks'
frequency response is that of the mount's one linear model (:mod:`mountctl.mount.two_port`),
which the tests check against these matrices' poles, static and high-frequency gains.
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from .cavitation import CAVITATION_OUTPUT, open_chamber
from .laws import cage_small_signal_stiffness
from .params import HydraulicMount, RubberMount
from .rubber import DEFAULT_RUBBER, CausalRubber, causal_rubber
from .track_flow import add_fit_states

__all__ = ["hydraulic_matrices", "rubber_matrices"]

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


def _reference(reference_frequency) -> float:
    """The rubber's reference frequency, Hz: as given, else 10."""
    return 10.0 if reference_frequency is None else reference_frequency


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


def rubber_matrices(
    params: RubberMount | HydraulicMount,
    *,
    name: str = "mount",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float | None = None,
    base: str = "free",
    rename: Mapping[str, str] | None = None,
) -> ct.StateSpace:
    """The matrices and signals of :func:`mountctl.mount.blocks.rubber_mount`.

    Parameters
    ----------
    params : RubberMount or HydraulicMount
        Only ``k_rubber`` and ``eta_rubber`` are used.
    name : str
        System name.
    rubber : {"prony", "viscous", "elastic"}
        Causal model of the rubber loss (:mod:`mountctl.mount.rubber`).
    reference_frequency : float, optional
        Hz, where the causal model equals K_m (1 + i eta_m); default 10 Hz.
    base : {"free", "fixed"}
        ``"fixed"``: the base does not move and is no input.
    rename : mapping, optional
        New names for any of the signals.

    Returns
    -------
    control.StateSpace
        The signals of :func:`~mountctl.mount.blocks.rubber_mount` (m, m/s in; N out).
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


def hydraulic_matrices(
    params: HydraulicMount,
    *,
    name: str = "mount",
    track="open",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float | None = None,
    base: str = "free",
    rename: Mapping[str, str] | None = None,
) -> ct.StateSpace:
    """The matrices and signals of :func:`mountctl.mount.blocks.hydraulic_mount` (eqs. 4-7).

    Parameters
    ----------
    params : HydraulicMount
    name : str
        System name.
    track : "open" or float
        ``"open"`` leaves the nonlinear channel open (input ``f_track``, N); a number is the
        linear track damping (N s/m, chamber coordinates) that closes it.
    rubber : {"prony", "viscous", "elastic"}
        Causal model of the rubber and bulge losses (:mod:`mountctl.mount.rubber`).
    reference_frequency : float, optional
        Hz, where the causal rubber equals K (1 + i eta); default 10 Hz.
    base : {"free", "fixed"}
        ``"fixed"``: the base does not move and is no input.
    rename : mapping, optional
        New names for any of the signals.

    Returns
    -------
    control.StateSpace
        The signals and states of :func:`~mountctl.mount.blocks.hydraulic_mount`.

    Examples
    --------
    The open block of the Table 3 mount:

    >>> from mountctl.mount.presets import yim2002_mount
    >>> sys = hydraulic_matrices(yim2002_mount(), track="open", rubber="elastic", base="fixed")
    >>> sys.input_labels, sys.state_labels
    (['x_top', 'v_top', 'f_track'], ['x_chamber', 'v_chamber'])
    """
    if not isinstance(params, HydraulicMount):
        raise ValueError(f"params must be a HydraulicMount, got {params!r}")
    open_channel = isinstance(track, str) and track == "open"
    c_track = 0.0 if open_channel else float(track)
    base = _check_base(base)
    f_ref = _reference(reference_frequency)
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
