"""The mount blocks as ``control.StateSpace`` (eqs. 4-7, 10-11), from the one linear model.

:func:`hydraulic_matrices` evaluates :func:`mountctl.mount.two_port.mount_equations` with an
assembler whose linear forms run over the block's states and inputs: the chamber and plate
coordinates become position and velocity states, each causal rubber element its branch states
(:mod:`mountctl.mount.rubber`) and an unsteady track the states of its rational fit
(:func:`mountctl.mount.track_flow.fit_force`). :func:`rubber_mount` assembles the rubber
mount's single element. The conventions are those of :mod:`mountctl.mount.blocks`; the track
arrives here already resolved to ``"open"`` or a linear damping
(:func:`mountctl.mount.stiffness.linear_track`).
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from .cavitation import CAVITATION_INPUT, CAVITATION_OUTPUT
from .laws import cage_small_signal_stiffness
from .params import HydraulicMount, RubberMount
from .rubber import DEFAULT_RUBBER, CausalRubber, causal_rubber
from .track_flow import fit_force
from .two_port import Form, MountNumbers, mount_equations

__all__ = ["hydraulic_matrices", "rubber_mount"]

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
    """Collects states, and rows of A/B/C/D for a small mechanical block; as the evaluator of
    :func:`~mountctl.mount.two_port.mount_equations` its forms are over ``("x", state)`` and
    ``("u", input)``."""

    def __init__(self, inputs: list[str], base: str = "fixed", model=None, f_ref=10.0,
                 static=None):  # fmt: skip
        self.inputs = list(inputs)
        self.static = static  # the main rubber's static stiffness k_0, N/m (None: the model's)
        self.states: list[str] = []
        self.rows_a: list[Form] = []  # state derivative rows: {("x"|"u", name): coef}
        self.outputs: dict[str, Form] = {}
        self.base, self.model, self.f_ref = base, model, f_ref
        self.track_damping, self.cage, self.fit = 0.0, False, None

    def add_state(self, name: str) -> Form:
        self.states.append(name)
        self.rows_a.append(Form())
        return Form({("x", name): 1.0})

    def deriv(self, state: str) -> Form:
        return self.rows_a[self.states.index(state)]

    def add_element(self, el: CausalRubber, disp: Form, vel: Form, prefix: str) -> Form:
        """Add a causal rubber element on a deformation; return its force as a linear form."""
        force = disp * el.k0 + vel * el.c
        for i, (k, tau) in enumerate(zip(el.k_branch, el.tau_branch, strict=True)):
            y = self.add_state(f"{prefix}_branch{i}")
            # tau dy/dt = disp - y ; branch force k (disp - y)
            self.rows_a[-1] = (disp - y) * (1.0 / tau)
            force = force + (disp - y) * k
        return force

    # the evaluator of mount_equations
    def top(self):
        return Form(_X_REL[self.base]), Form(_V_REL[self.base])

    def coordinate(self, name):
        x = self.add_state(f"x_{name}")
        v = self.add_state(f"v_{name}")
        self.rows_a[-2] = v
        return x, v

    def current(self, name):
        return self.add_state(name)

    def rubber(self, k, eta, x, v, prefix):
        static = self.static if prefix == "rubber" else None
        el = causal_rubber(k, eta, self.model, self.f_ref, static_stiffness=static)
        return self.add_element(el, x, v, prefix)

    def input(self, name):
        return Form({("u", name): 1.0}) if name in self.inputs else Form()

    def fluid(self, x_c, v_c):
        return Form() if self.fit is None else fit_force(self, self.fit, v_c)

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


def rubber_mount(
    params: RubberMount | HydraulicMount,
    *,
    name: str = "mount",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float | None = None,
    base: str = "free",
    rename: Mapping[str, str] | None = None,
    static_stiffness: float | None = None,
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
        block's DC gain gives its static sag; ``static_stiffness`` sets it). ``"viscous"``
        matches at the reference frequency only.
    reference_frequency : float, optional
        Hz, where the causal model equals K_m (1 + i eta_m); default 10 Hz.
    base : {"free", "fixed"}
        ``"fixed"``: the base does not move and is no input (inputs ``x_top, v_top`` only).
    rename : mapping, optional
        New names for any of the signals, e.g. ``{"x_top": "z_engine"}``.
    static_stiffness : float, optional
        N/m, the main rubber's stiffness at 0 Hz (e.g. from a static sag test; the block's DC
        gain f_base / x_top then equals it, the static sag under a load F is F / k_0); only
        for ``rubber="prony"``, whose ladder otherwise has 0.82 K_m at eta = 0.077
        (:func:`mountctl.mount.rubber.causal_rubber`). Default: the ladder's own.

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
    el = causal_rubber(
        params.k_rubber, params.eta_rubber, rubber, f_ref, static_stiffness=static_stiffness
    )
    asm = _Assembler(_PORT_INPUTS[base])
    force = asm.add_element(el, Form(_X_REL[base]), Form(_V_REL[base]), "rubber")
    asm.outputs["f_top"] = -force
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
    actuator=None,
    static_stiffness: float | None = None,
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
    actuator : record, optional
        An actuator piston on the upper chamber (fields of
        :meth:`~mountctl.mount.two_port.MountNumbers.of`): states ``x_act, v_act`` (m, m/s)
        and, voltage-driven, ``i_act`` (A); input ``u_act`` (V) or, current-driven,
        ``i_act`` (A); outputs ``i_act`` (voltage-driven), ``x_act``, ``v_act``.
    static_stiffness : float, optional
        N/m, the main rubber's stiffness at 0 Hz (``rubber="prony"`` only; see
        :func:`~mountctl.mount.blocks.rubber_mount`).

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
    base = _check_base(base)
    dec = params.decoupler
    inputs = list(_PORT_INPUTS[base])
    if open_channel:
        inputs += ["f_track", *(["f_cage"] if dec is not None else [])]
        inputs += [CAVITATION_INPUT] if params.cavitation == "model" else []
    voltage = actuator is not None and actuator.inductance is not None
    if actuator is not None:
        inputs.append("u_act" if voltage else "i_act")
    asm = _Assembler(inputs, base, rubber, _reference(reference_frequency), static_stiffness)
    if isinstance(track, str) and not open_channel:
        raise ValueError(
            f"track must be 'open' or a damping in N s/m here, got {track!r}; a method name is "
            "resolved by mountctl.mount.stiffness.linear_track (as hydraulic_mount does)"
        )
    asm.track_damping = 0.0 if open_channel else float(track)
    asm.cage = not open_channel  # closed, the cage acts with its small-signal stiffness
    asm.fit = params if params.track_flow == "unsteady" else None  # the Womersley fit
    k_cage = None if dec is None else cage_small_signal_stiffness(dec)
    eq = mount_equations(MountNumbers.of(params, k_cage, actuator), asm)
    asm.deriv("v_chamber").update(eq["chamber"])
    if dec is not None:
        asm.deriv("v_plate").update(eq["plate"])
    if actuator is not None:
        asm.deriv("v_act").update(eq["act"])
    if voltage:
        asm.deriv("i_act").update(eq["coil"])
    asm.outputs["f_top"] = -eq["f_base"]
    for key in ("f_base", "p_chamber", "x_chamber", "v_chamber", "x_plate"):
        if key in eq:
            asm.outputs[key] = eq[key]
    if CAVITATION_INPUT in inputs:  # the floor's channel output after the ports'
        asm.outputs[CAVITATION_OUTPUT] = eq["p_linear"]
    for key in ("i_act", "x_act", "v_act") if voltage else ("x_act", "v_act"):
        if actuator is not None:
            asm.outputs[key] = eq[key]
    return asm.build(name, rename)
