"""Implicit integration of the vehicle models: CasADi/SUNDIALS CVODES or IDAS (BDF).

For stiff models (a decoupler's cage, a coarse output grid) and as the reference of the
explicit scheme: the right-hand side and its exact Jacobian generated to C and compiled once per
model (cached on disk; the SX virtual machine without a C compiler), one integrator call over
the whole output grid.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..nonlinear.kernels import compile_function
from ..nonlinear.lure import LurePartition

__all__ = ["implicit_states"]

_IMPLICIT = {"cvodes": "cvodes", "idas": "idas"}

LINEAR_SOLVER = None
"""CVODES's linear solver for its Newton matrix: ``None`` is CasADi's default (QR);
``"lapacklu"`` is about 1.6 times faster on the full vehicle but moves the results at the
integration tolerance (RMS by about 3e-6 relative at rtol 1e-6)."""


def _excitation_blocks(part: LurePartition, n_sampled: int):
    """(B_s, B_e, D_ns, D_ne): the excitation columns of the sampled inputs and the engine."""
    return (
        part.b_w[:, :n_sampled],
        part.b_w[:, n_sampled:],
        part.d_yw[:, :n_sampled],
        part.d_yw[:, n_sampled:],
    )


def _casadi_integrator(part: LurePartition, t, given, engine, plugin: str, options):
    """CVODES over the grid ``t - t[0]``: states x (and crank angle, speed with an engine).

    The right-hand side f(x, t, s) (linear part, channel laws, engine force) and its Jacobian
    are generated to C and compiled once per model (cached on disk by a hash of the source,
    :func:`mountctl.nonlinear.kernels.compile_function`); the sampled inputs s(t) stay one
    CasADi B-spline outside it, so that a new road reuses the compiled model. Without a C
    compiler the same SX right-hand side runs in CasADi's virtual machine.
    """

    def sparse(m):
        return ca.sparsify(ca.DM(m))

    b_s, b_e, d_ns, d_ne = _excitation_blocks(part, len(given))
    nx = part.a.shape[0]
    x = ca.SX.sym("x", nx)
    time = ca.SX.sym("t")
    s = ca.SX.sym("s", len(given))
    tg = list(t - t[0])
    rhs = ca.mtimes(sparse(part.a), x) + ca.mtimes(sparse(b_s), s)
    y = ca.mtimes(sparse(part.c_y), x) + ca.mtimes(sparse(d_ns), s)
    states, derivs = [x], [None]
    if engine is not None:
        # crank angle theta and speed omega: theta' = omega, omega' = alpha
        theta, omega = ca.SX.sym("theta"), ca.SX.sym("omega")
        force = engine.force_coefficient * omega**2 * ca.cos(2 * theta + engine.phase)
        rhs = rhs + ca.mtimes(sparse(b_e), force)
        y = y + ca.mtimes(sparse(d_ne), force)
        states += [theta, omega]
        derivs += [omega, ca.SX(engine.alpha)]
    if part.channels:
        phi = ca.vertcat(*[law(y[k]) for k, law in enumerate(part.laws)])
        rhs = rhs + ca.mtimes(sparse(part.b_u), phi)
    derivs[0] = rhs
    xs, ode = ca.vertcat(*states), ca.vertcat(*derivs)
    f = ca.Function("vehicle_rhs", [xs, time, s], [ode])
    compiled = compile_function(f, "vehicle_rhs", [f.jacobian()])
    if given:
        # one multi-output spline (output index fastest): a single call per evaluation
        data = np.array(list(given.values()))
        spline = ca.interpolant("inputs", "bspline", [tg], data.T.ravel())
    if compiled is None:
        s_t = spline(time) if given else ca.SX(0, 1)
        dae = {"x": xs, "t": time, "ode": f(xs, time, s_t)}
    else:
        xm, tm = ca.MX.sym("x", xs.numel()), ca.MX.sym("t")
        s_t = spline(tm) if given else ca.MX(0, 1)
        dae = {"x": xm, "t": tm, "ode": compiled(xm, tm, s_t)}
    opts = {
        "abstol": options.abstol,
        "reltol": options.reltol,
        "max_num_steps": int(options.max_num_steps),
        "max_step_size": options.max_step or float(t[1] - t[0]),
        "show_eval_warnings": False,  # a failure is raised, named, by simulate_nonlinear
    }
    opts["disable_internal_warnings"] = True  # SUNDIALS would print to stderr first
    if LINEAR_SOLVER:
        try:
            return ca.integrator(
                "vehicle", plugin, dae, 0.0, tg[1:],
                {**opts, "linear_solver": LINEAR_SOLVER},
            )  # fmt: skip
        except RuntimeError:  # a CasADi build without that plugin
            pass
    return ca.integrator("vehicle", plugin, dae, 0.0, tg[1:], opts)


def implicit_states(system, part, t, given, engine, options):
    """The states at the output times by CVODES or IDAS (BDF), and the solver's counts.

    Parameters
    ----------
    system : control.StateSpace
        The simulated system (its name goes into the error message).
    part : LurePartition
        Its Lur'e partition, excitation ``(*given, engine input)``.
    t : ndarray
        Uniform output times, s.
    given : dict of str to ndarray
        The sampled inputs at ``t`` (SI units of each input).
    engine : EngineDrive or None
        The engine's shaking force, generated from the crank angle inside the integrator.
    options : SimulationOptions
        Tolerances, step limits; ``"idas"`` selects IDAS, any other integrator CVODES.

    Returns
    -------
    x : ndarray (n_states, n_time)
        The states at ``t``.
    details : dict
        ``solver``, ``steps`` and ``rhs_evaluations``.

    Raises
    ------
    ValueError
        With sampled inputs on fewer than 4 time points.
    RuntimeError
        When SUNDIALS fails, naming the system and the options.
    """
    plugin = _IMPLICIT.get(options.integrator, "cvodes")
    if given and t.size < 4:
        raise ValueError(
            f"the sampled inputs {sorted(given)} need at least 4 time points for the implicit "
            f"integrator {plugin!r} (its cubic B-spline), got {t.size}; integrator='dopri5' "
            f"takes 2 or more"
        )
    integ = _casadi_integrator(part, t, given, engine, plugin, options)
    nx = part.a.shape[0]
    x0 = np.zeros(nx) if engine is None else np.concatenate([np.zeros(nx), [0.0, engine.omega0]])
    try:
        out = integ(x0=x0)
    except RuntimeError as exc:
        raise RuntimeError(
            f"the nonlinear simulation of {system.name!r} failed ({options}): {exc}"
        ) from exc
    stats = integ.stats()
    x = np.hstack([np.zeros((nx, 1)), np.asarray(out["xf"])[:nx]])
    return x, {
        "solver": f"casadi {plugin}",
        "steps": stats.get("nsteps"),
        "rhs_evaluations": stats.get("nfevals"),
    }
