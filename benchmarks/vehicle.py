"""Benchmark: the nonlinear full vehicle over 20 s of rough road, against python-control.

The model: :func:`mountctl.vehicle.full_vehicle` (body heave/roll/pitch, four wheels, the
225 kg powertrain of Table 4 as a 6-DOF body on three hydraulic mounts with the nonlinear
track loss, 80 states), the paper's rough road at 18 mph on independent tracks, the engine at
1500 rpm, output at 1 kHz. The same model and excitation run through

* :func:`mountctl.vehicle.simulate_nonlinear` with its default integrator: the compiled
  Dormand–Prince 5(4) pair on the output grid, each output interval refined until every
  substep passes the local error test (:mod:`mountctl.vehicle.explicit`);
* the same function with ``integrator="cvodes"`` (the default before: CVODES BDF, compiled
  right-hand side and exact Jacobian, one call over the grid), also with a LAPACK LU Newton
  matrix;
* ``control.input_output_response`` of :func:`mountctl.vehicle.nonlinear_iosys` (a Python
  right-hand side per evaluation, scipy ``solve_ivp``) at the same tolerances, and at
  python-control's defaults.

Accuracy: the RMS of every acceleration against CVODES at rtol 1e-10 (the converged answer),
and against the solver before at its default tolerances.

Run ``python benchmarks/vehicle.py [--duration 20]``. Prints a table with the wall times and
the speed-ups over the python-control path and over CVODES measured in the same run.
Targets: under 0.5 s, and at least 30 times faster than python-control.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import subprocess
import time

import control as ct
import numpy as np

import mountctl
from mountctl import road, vehicle
from mountctl.powertrain import yim2002_powertrain
from mountctl.vehicle import implicit


def setup(duration: float, dt: float = 1e-3):
    """The open full vehicle, its mounts, the time grid, the road inputs and the engine."""
    params = vehicle.default_full_vehicle()
    pt = yim2002_powertrain("hydraulic")
    sys = vehicle.full_vehicle(params, pt, track="open")
    mounts = {m.name: m.stiffness for m in pt.mounts}
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    length = max(200.0, road.PAPER_SPEED * duration + 20.0)
    z = road.road_inputs(
        road.paper_rough_road(length),
        t,
        road.PAPER_SPEED,
        wheelbase=params.wheelbase,
        right=road.paper_rough_road(length, seed=2003),
    )
    drive = vehicle.EngineDrive(mountctl.presets.yim2002_engine(), 1500.0)
    return sys, mounts, t, z, drive


def _timed(fn, repeat=1):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, times


def main(argv=None):
    """Run the benchmark and print the table; returns the measured rows."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--duration", type=float, default=20.0, help="simulated time, s")
    p.add_argument("--repeat", type=int, default=5, help="repetitions of the default run")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    sys, mounts, t, z, drive = setup(args.duration)
    t_setup = time.perf_counter() - t0
    opts = vehicle.SimulationOptions()
    kw = {"mounts": mounts, "road": z, "engine": drive}

    def run(**o):
        return vehicle.simulate_nonlinear(sys, t, **kw, options=dataclasses.replace(opts, **o))

    res, times = _timed(run, args.repeat)
    cv, cv_times = _timed(lambda: run(integrator="cvodes"), 2)
    solver, implicit.LINEAR_SOLVER = implicit.LINEAR_SOLVER, "lapacklu"
    try:
        lu, lu_times = _timed(lambda: run(integrator="cvodes"), 2)
    finally:
        implicit.LINEAR_SOLVER = solver
    tight = run(integrator="cvodes", reltol=1e-10, abstol=1e-13)
    nl = vehicle.nonlinear_iosys(sys, t, **kw)
    tol = {"rtol": opts.reltol, "atol": opts.abstol}
    ref, (t_ref,) = _timed(
        lambda: ct.input_output_response(nl, t, 0, solve_ivp_kwargs={"method": "RK45", **tol})
    )
    _, (t_def,) = _timed(lambda: ct.input_output_response(nl, t, 0))
    names = [n for n in sys.output_labels if n.startswith("a_")]

    def rms_err(r, against):
        return max(abs(r.rms(n) / against.rms(n) - 1) for n in names)

    i = sys.output_labels.index("a_engine")
    rk_err = max(abs(np.sqrt(np.mean(ref.outputs[i] ** 2)) / tight.rms("a_engine") - 1), 0.0)
    warm = statistics.median(times[1:]) if len(times) > 1 else times[0]
    cv_warm = min(cv_times)
    rows = [
        ("dopri5 compiled (default), first call", times[0], res),
        (f"dopri5 compiled (default), median of {max(1, len(times) - 1)} more", warm, res),
        ("casadi cvodes compiled (the solver before)", cv_warm, cv),
        ("casadi cvodes compiled, LAPACK LU", min(lu_times), lu),
        (f"control.input_output_response RK45, rtol {opts.reltol:g}", t_ref, None),
        ("control.input_output_response, defaults", t_def, None),
    ]
    print(f"uptime: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
    print(
        f"nonlinear full vehicle ({sys.nstates} states, 3 hydraulic mounts), "
        f"{args.duration:g} s at 1 kHz output ({t.size} points), road + engine at 1500 rpm"
    )
    print(
        f"setup (model, road): {t_setup:.2f} s; dopri5 substeps {res.options['steps']} "
        f"(at most {res.options['max_substeps']} per output interval), RHS evaluations "
        f"{res.options['rhs_evaluations']}; cvodes steps {cv.options['steps']}, RHS evaluations "
        f"{cv.options['rhs_evaluations']}"
    )
    print(f"{'path':<54s} {'wall (s)':>9s} {'x RK45':>8s} {'x cvodes':>9s} "
          f"{'RMS err vs rtol 1e-10':>22s} {'vs cvodes before':>17s}")  # fmt: skip
    for name, wall, r in rows:
        e1 = f"{rms_err(r, tight):.1e}" if r is not None else "-"
        e2 = f"{rms_err(r, cv):.1e}" if r is not None else "-"
        print(f"{name:<54s} {wall:9.3f} {t_ref / wall:8.1f} {cv_warm / wall:9.1f} {e1:>22s} "
              f"{e2:>17s}")  # fmt: skip
    print(f"RK45 (rtol {opts.reltol:g}) a_engine RMS error against rtol 1e-10: {rk_err:.1e}")
    ok_time, ok_ratio = warm < 0.5, t_ref / warm >= 30.0
    print(f"targets: < 0.5 s: {'met' if ok_time else 'MISSED'}; >= 30x: "
          f"{'met' if ok_ratio else 'MISSED'}")  # fmt: skip
    return rows


if __name__ == "__main__":
    main()
