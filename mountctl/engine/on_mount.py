"""The engine on the mount (eq. 9) and its periodic response.

The crank train's inertia loads (the exact crank-slider series and the paper's force) are in
:mod:`mountctl.engine.crank_train`; the engine is a rigid mass on the mount, excited by them.
"""

from __future__ import annotations

from functools import lru_cache, partial

import control as ct
import numpy as np

from .._results import runs
from .._validate import harmonics_count, speed_grid
from ..bodies import point_mass
from ..mount.blocks import mount_block
from ..mount.cavitation import solve_chamber
from ..mount.channels import block_channels, mount_plant, nonlinear_channels
from ..mount.params import HydraulicMount, RubberMount
from ..mount.rubber import DEFAULT_RUBBER
from ..mount.stiffness import causal_plant
from ..mount.track_flow import plug_flow_block, track_elements
from ..nonlinear.fourier import sampled_minimum
from ..nonlinear.harmonic_balance import HBOptions, hb_options, solve_periodic
from ..nonlinear.lure import LurePlant
from ..warnings import warn_unstable, warn_validity
from .crank_train import shaking_force_harmonics
from .params import Engine
from .results import EngineResponseResult

__all__ = [
    "EnginePlant",
    "causal_engine_plant",
    "engine_mass",
    "engine_on_mount",
    "engine_plant",
    "engine_response",
    "shaking_force_harmonics",
]


def engine_on_mount(
    engine,
    mount,
    *,
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    name: str = "engine_on_mount",
) -> ct.StateSpace:
    """The paper's eq. (9) system: the engine on one mount on a rigid base.

    .. math::

        M_{en} \\ddot x_{en} = F_{en}(t) + f_{top} - M_{en} g

    Parameters
    ----------
    engine : Engine or float
        The engine, or its mass on the mount, kg.
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    track : str or float
        The track's linear damping (see :func:`~mountctl.mount.laws.track_damping`), or
        ``"open"`` to leave its nonlinear channel open.
    rubber : {"viscous", "prony", "elastic"}
        Causal model of the rubber losses.
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``f_engine`` (N), ``gravity`` (m/s^2) and, when open, the channel inputs
        ``f_track_mount`` (and ``f_cage_mount``); outputs ``z_engine, v_engine, a_engine``
        (m, m/s, m/s^2), ``f_mount`` (the force transmitted to the base, N), ``p_chamber``
        (Pa) for a hydraulic mount and, when open, ``v_chamber_mount`` (and ``x_plate_mount``).

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.mount.presets import yim2002_mount
    >>> sys = engine_on_mount(yim2002_engine(), yim2002_mount(), track="open")
    >>> sys.input_labels
    ['f_engine', 'gravity', 'f_track_mount']
    """
    if not isinstance(mount, HydraulicMount | RubberMount):
        raise ValueError(f"mount must be a HydraulicMount or RubberMount, got {mount!r}")
    eng = point_mass(engine_mass(engine), name="engine")
    mnt = mount_block(
        mount, name="mount", track=track, rubber=rubber, reference_frequency=reference_frequency
    )
    inplist = [["engine.f"], ["engine.g"]]
    inputs = ["f_engine", "gravity"]
    outlist = ["engine.z", "engine.v", "engine.a", "mount.f_base"]
    outputs = ["z_engine", "v_engine", "a_engine", "f_mount"]
    if "p_chamber" in mnt.output_labels:
        outlist.append("mount.p_chamber")
        outputs.append("p_chamber")
    is_open = isinstance(mount, HydraulicMount) and isinstance(track, str) and track == "open"
    chans = nonlinear_channels(mount) if is_open else []
    named = [c.renamed("mount") for c in chans]
    return _engine_on_block(
        eng, mnt, name=name,
        inplist=inplist + [[f"mount.{c.input}"] for c in chans],
        inputs=inputs + [c.input for c in named],
        outlist=outlist + [f"mount.{c.output}" for c in chans],
        outputs=outputs + [c.output for c in named],
        mount=mount,
    )  # fmt: skip


def _engine_on_block(
    engine, block, *, name, inplist, inputs, outlist, outputs, mount=None
) -> ct.StateSpace:
    """The engine (a :func:`~mountctl.bodies.point_mass` named ``engine``) on the top of the
    mount ``block`` (named ``mount``, base fixed); the external signals as for
    ``ct.interconnect``. The mount's parameter set, given, is recorded in the system's
    ``params`` (``{"mounts": {"mount": mount}}``), as the vehicle builders record theirs, so
    that a time simulation finds it."""
    return ct.interconnect(
        [engine, block],
        connections=[
            ["mount.x_top", "engine.z"],
            ["mount.v_top", "engine.v"],
            ["engine.f", "mount.f_top"],
        ],
        inplist=inplist, inputs=inputs, outlist=outlist, outputs=outputs, name=name,
        check_unused=False, params={} if mount is None else {"mounts": {"mount": mount}},
    )  # fmt: skip


def engine_mass(engine) -> float:
    """The mass on the mount of an engine, kg.

    Parameters
    ----------
    engine : Engine or float
        An :class:`~mountctl.engine.params.Engine`, or the mass itself (kg, > 0).
    """
    if isinstance(engine, Engine):
        if engine.mass is None:
            raise ValueError("the Engine has no mass on the mount (a crank train): give mass=")
        return engine.mass
    if isinstance(engine, int | float) and not isinstance(engine, bool) and engine > 0:
        return float(engine)
    raise ValueError(f"engine must be an Engine or a positive mass (kg), got {engine!r}")


class EnginePlant:
    r"""Lur'e plant of the engine on the mount on a rigid base (eq. 9): the mount's one model.

    At each harmonic the mount's gains (:class:`~mountctl.mount.channels.MountPlant`: exact
    hysteretic rubber, an unsteady track's exact Womersley impedance) are closed by the
    engine mass M_en at the top, M_en (i omega)^2 X = F - f_base(X, U):

    .. math::

        X = \frac{F - G_{fu} U}{D},\qquad D = G_{fx} - \omega^2 M_{en},

    and every mount output follows from X and U. The orbits' Floquet multipliers use the
    causal block (its ``channel_matrices``): the mount's causal plant
    (:func:`~mountctl.mount.stiffness.causal_plant`, viscous rubber matched at the
    fundamental, an unsteady track through its rational fit) with the mass on its top.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    engine : Engine or float
        The engine, or its mass on the mount, kg.

    Attributes
    ----------
    channels : list of Channel
        The mount's channels named ``<channel>_mount`` (as in :func:`engine_on_mount`).
    outputs : list of str
        ``z_engine`` (m), ``f_mount`` (N) and, for a hydraulic mount, ``p_chamber`` (Pa).

    Examples
    --------
    Statically the base carries the whole force:

    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.mount.presets import yim2002_mount
    >>> g_yw, g_yu, g_zw, g_zu = EnginePlant(yim2002_mount(), yim2002_engine()).gains([0.0])
    >>> round(float(g_zw[0, 1].real), 12)
    1.0
    """

    def __init__(self, mount, engine):
        self.mount, self.mass = mount, engine_mass(engine)
        self._plant = mount_plant(mount)
        self.channels = block_channels(mount, "mount")
        hyd = isinstance(mount, HydraulicMount)
        self.outputs = ["z_engine", "f_mount", *(["p_chamber"] if hyd else [])]
        self.excitation = {"f_engine": 0}

    @property
    def n_channels(self) -> int:
        """The mount's nonlinear channels, counted."""
        return len(self.channels)

    def gains(self, omega):
        """The closed gains per unit engine force (per N) and per unit channel input.

        Parameters
        ----------
        omega : array_like
            rad/s (>= 0; 0 is the mean).

        Returns
        -------
        g_yw, g_yu, g_zw, g_zu : ndarray, complex
            As :meth:`mountctl.mount.channels.MountPlant.gains`, for the performance outputs
            ``outputs``.
        """
        w = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
        g_yw, g_yu, g_zw, g_zu = self._plant.gains(w)  # per x_top; z: f_base, p_chamber, ...
        d = g_zw[:, 0] - self.mass * w * w
        x_f, x_u = 1.0 / d, -g_zu[:, 0, :] / d[:, None]
        rows_w = np.concatenate([np.ones((w.size, 1)), g_zw[:, : len(self.outputs) - 1]], 1)
        rows_u = np.concatenate([np.zeros((w.size, 1, self.n_channels)),
                                 g_zu[:, : len(self.outputs) - 1]], 1)  # fmt: skip
        z_w, z_u = rows_w * x_f[:, None], rows_u + rows_w[:, :, None] * x_u[:, None, :]
        return g_yw * x_f[:, None], g_yu + g_yw[:, :, None] * x_u[:, None, :], z_w, z_u

    def channel_matrices(self, reference_frequency) -> tuple:
        """A, B_u, C_y, D_yu of the causal engine on the mount (states: the mount block's,
        then x_en, v_en), rubber matched at ``reference_frequency``.

        Parameters
        ----------
        reference_frequency : float or array_like (n,)
            Hz (> 0).

        Returns
        -------
        tuple of ndarray
            Stacked along a first axis (n, ...) for an array of frequencies, SI units.

        Raises
        ------
        ValueError
            For a rubber mount (no channel, nothing to linearise).
        """
        f = np.asarray(reference_frequency, dtype=float)
        if f.ndim == 0:
            return tuple(m[0] for m in self.channel_matrices(f[None]))
        cp = causal_plant(self.mount)
        nc = self.n_channels
        if cp is None:
            raise ValueError("a rubber mount has no nonlinear channel: its orbit is linear")
        a, b, c, d = cp.state_matrices(f)
        ins, outs = list(cp.system.input_labels), list(cp.system.output_labels)
        ix, iv, ft = ins.index("x_top"), ins.index("v_top"), outs.index("f_top")
        iu, iy = cp._iu, cp._iy
        n = a.shape[-1]
        big = np.zeros((f.size, n + 2, n + 2))
        big[:, :n, :n], big[:, :n, n], big[:, :n, n + 1] = a, b[:, :, ix], b[:, :, iv]
        big[:, n, n + 1] = 1.0  # x_en' = v_en
        # M_en v_en' = F + f_top (gravity is the static load, not in the periodic balance)
        big[:, n + 1, :n] = c[:, ft, :] / self.mass
        big[:, n + 1, n], big[:, n + 1, n + 1] = d[:, ft, ix] / self.mass, d[:, ft, iv] / self.mass
        bu = np.zeros((f.size, n + 2, nc))
        bu[:, :n], bu[:, n + 1] = b[:, :, iu], d[:, ft, iu] / self.mass
        cy = np.concatenate([c[:, iy, :], d[:, iy, ix][..., None], d[:, iy, iv][..., None]], -1)
        return big, bu, cy, d[:, iy][..., iu]


@lru_cache(maxsize=64)
def _cached_engine_plant(mount, engine) -> EnginePlant:
    return EnginePlant(mount, engine)


def engine_plant(mount, engine: Engine, *, build=engine_on_mount):
    """Lur'e plant of the engine on the mount (:func:`engine_on_mount`, eq. 9).

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    engine : Engine
        The engine on it.
    build : callable
        ``build(*, engine, mount, track, reference_frequency)`` returns the system the engine
        and its mount sit in: :func:`engine_on_mount` (a rigid base), or any system with the
        same signal names (input ``f_engine``, outputs ``z_engine``, ``f_mount``,
        ``p_chamber``, the mount block named ``"mount"``), e.g.
        ``functools.partial(mountctl.vehicle.quarter_car, **asdict(quarter_car_params))``.

    Returns
    -------
    EnginePlant or LurePlant
        Excited by ``f_engine`` (N); outputs ``z_engine`` (m), ``f_mount`` (N) and, for a
        hydraulic mount, ``p_chamber`` (Pa); its open channels are named ``<channel>_mount``.
        On a rigid base (the default ``build``) the :class:`EnginePlant` of the mount's one
        model, cached per mount and engine (the last 64); another ``build`` gives the
        :class:`~mountctl.nonlinear.lure.LurePlant` of its system, an unsteady track
        (``track_flow="unsteady"``) entering with its exact impedance at every harmonic
        (:func:`mountctl.mount.track_flow.track_elements`), not the blocks' fit.
    """
    if build is engine_on_mount:
        try:
            return _cached_engine_plant(mount, engine)
        except TypeError:  # an unhashable parameter set
            return EnginePlant(mount, engine)
    hyd = isinstance(mount, HydraulicMount)
    kw = {"track": "open" if hyd else "small_amplitude", "rubber": "viscous"}  # matched rubber
    # an unsteady track: the plug-flow block and the exact Womersley impedance per harmonic
    block = plug_flow_block(mount)
    return LurePlant(
        lambda f_ref: build(engine=engine, mount=block, reference_frequency=f_ref, **kw),
        excitation={"f_engine": 0},
        channels=block_channels(mount, "mount"),
        outputs=["z_engine", "f_mount", *(["p_chamber"] if hyd else [])],
        elements=track_elements(mount, "mount") if hyd else (),
    )


def causal_engine_plant(mount, engine: Engine, *, build=engine_on_mount):
    """The causal state space of :func:`engine_plant` for the orbits' Floquet multipliers.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
    engine : Engine
    build : callable
        As :func:`engine_plant`.

    Returns
    -------
    EnginePlant or LurePlant
        :func:`engine_plant` itself, except for another ``build`` with an unsteady track: the
        LurePlant of that system on the blocks' rational fit of the track (viscous rubber
        matched at the fundamental), as the mount's own multipliers
        (:func:`~mountctl.mount.stiffness.causal_plant`).
    """
    if build is engine_on_mount or getattr(mount, "track_flow", None) != "unsteady":
        return engine_plant(mount, engine, build=build)
    return LurePlant(
        lambda f_ref: build(engine=engine, mount=mount, reference_frequency=f_ref,
                            track="open", rubber="viscous"),
        excitation={"f_engine": 0},
        channels=block_channels(mount, "mount"),
        outputs=["z_engine", "f_mount", "p_chamber"],
    )  # fmt: skip


def engine_response(
    mount,
    engine: Engine,
    rpm,
    harmonics: int | str = 1,
    *,
    force: str = "paper",
    options: HBOptions | None = None,
    build=engine_on_mount,
) -> EngineResponseResult:
    """Engine displacement and transmitted force against engine speed (eq. 9, Figs. 5-6).

    Parameters
    ----------
    mount : HydraulicMount or RubberMount
    engine : Engine
    rpm : array_like
        Crankshaft speeds, rev/min (> 0).
    harmonics : int or "auto"
        Harmonics of the excitation frequency 2 omega balanced (1: the paper's method, with
        C_e evaluated at 2 omega). ``"auto"``: H per speed, raised in odd steps until the
        first-harmonic engine displacement changes from H - 2 to H by less than
        ``options.harmonic_tolerance`` (relative; up to ``options.max_harmonics``, see
        :func:`~mountctl.nonlinear.harmonic_balance.solve_periodic`); the result's
        ``point_harmonics`` and ``truncation`` hold each speed's H and change. Not with
        ``cavitation="model"`` (its floor is solved at one H).
    force : {"paper", "exact"}
        The paper's second-order force, or the exact crank-slider series (all even orders).
    options : HBOptions, optional
        Options of the harmonic-balance solver.
    build : callable
        The system around the engine and its mount (default a rigid base), see
        :func:`engine_plant`.

    Returns
    -------
    EngineResponseResult
        A :class:`~mountctl.warnings.CavitationWarning` names the runs of neighbouring speeds
        that cavitate under ``cavitation="flag"`` (``"197-296 rpm"``), each other kind of
        ``.validity`` passed its own warning; under ``"model"`` ``.cavitation`` marks where the
        floor acts.
        An :class:`~mountctl.warnings.UnstableOrbitWarning` names the speeds whose periodic
        orbit is unstable (``.stable``, ``.floquet_multipliers``).

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.mount.presets import yim2002_mount
    >>> res = engine_response(yim2002_mount(), yim2002_engine(), [400.0, 3000.0])
    >>> [round(1e3 * float(x), 3) for x in res.displacement]  # mm: near, above resonance
    [1.419, 0.289]
    """
    if not isinstance(engine, Engine):
        raise ValueError(f"engine must be an Engine, got {engine!r}")
    if not isinstance(mount, HydraulicMount | RubberMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    r = speed_grid(rpm)
    auto = isinstance(harmonics, str) and harmonics == "auto"
    hyd = isinstance(mount, HydraulicMount)
    if auto and hyd and mount.cavitation == "model":
        raise ValueError(
            "harmonics='auto' balances each speed at its own H; the chamber's vapour-pressure "
            "floor (cavitation='model') is solved at one H: give harmonics as an integer"
        )
    h = hb_options(options).max_harmonics if auto else harmonics_count(harmonics)
    forcing = shaking_force_harmonics(engine, r, h, force)[None]
    plants = partial(engine_plant, engine=engine, build=build)  # a plant per chamber law
    where = lambda ia, jf: f"{r[jf]:g} rpm (excitation {2 * r[jf] / 60:g} Hz)"  # noqa: E731
    causal = partial(causal_engine_plant, engine=engine, build=build)
    if auto:  # cavitation flagged (or none): one balance, H per speed
        sol = solve_periodic(plants(mount), 2 * r / 60, forcing, "auto", options,
                             describe=where, linear=causal(mount))  # fmt: skip
        p_min = mount.static_pressure + sampled_minimum(sol.z[..., 2]) if hyd else None
        p_lin, h_used, trunc = None, sol.point_harmonics[0], sol.truncation[0]
        h = sol.harmonics
        v_c = sol.y[0, :, 1, 0] if hyd else None
    else:
        sol = solve_chamber(plants, mount, 2 * r / 60, forcing, h, options, pressure=2,
                            describe=where, linear_of=causal)  # fmt: skip
        p_min, p_lin, h_used, trunc = sol.min_pressure, sol.min_linear_pressure, None, None
        v_c = sol.track_velocity[0] if hyd else None
    z, cav = sol.z[0], p_lin is not None
    res = EngineResponseResult(
        mount=mount,
        engine=engine,
        rpm=r,
        harmonics=h,
        force_model=force,
        displacement=np.abs(z[:, 1, 0]),
        transmitted_force=np.abs(z[:, 1, 1]),
        displacement_harmonics=z[:, :, 0],
        force_harmonics=z[:, :, 1],
        excitation=forcing[0, :, : h + 1],
        chamber_pressure=np.abs(z[:, 1, 2]) if hyd else np.zeros(r.size),
        min_pressure=p_min[0] if hyd else None,
        options=sol.options,
        min_linear_pressure=p_lin[0] if cav else None,
        floquet_multipliers=None
        if sol.floquet_multipliers is None
        else sol.floquet_multipliers[0],
        point_harmonics=np.full(r.size, h) if h_used is None else h_used,
        truncation=trunc,
        chamber_velocity=v_c,
    )
    for kind, mask in res.validity.items():
        if kind != "cavitation" or not cav:  # under "model" the floor models cavitation
            warn_validity(kind, runs(r, mask, "rpm"), "engine_response",
                          count=int(np.count_nonzero(mask)), runs=True)  # fmt: skip
    bad = np.flatnonzero(~res.stable)
    kind = res.instability
    warn_unstable(
        [f"{r[j]:g} rpm ({kind[j]}, |multiplier| {res.max_multiplier[j]:.3g})" for j in bad],
        "engine_response",
    )
    return res
