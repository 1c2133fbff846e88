"""Benchmark: the nonlinear full vehicle over 20 s of rough road, CasADi/CVODES vs python-control.

The model: :func:`mountctl.vehicle.full_vehicle` (body heave/roll/pitch, four wheels, the
225 kg powertrain of Table 4 as a 6-DOF body on three hydraulic mounts with the nonlinear
track loss, 32 states), the paper's rough road at 18 mph on independent tracks, the engine at
1500 rpm, output at 1 kHz. The same model and excitation run through

* :func:`mountctl.vehicle.simulate_nonlinear`: CasADi right-hand side with its exact
  Jacobian, generated to C and compiled once per model (cached on disk), one CVODES (BDF)
  call over the whole grid;
* the same with the SX right-hand side in CasADi's virtual machine (the solver before
  compilation: the RMS values must agree to 1e-6), and with a LAPACK LU Newton matrix;
* ``control.input_output_response`` of :func:`mountctl.vehicle.nonlinear_iosys` (a Python
  right-hand side per evaluation, scipy ``solve_ivp``), at the same tolerances, and at
  python-control's default ones.

Run ``python benchmarks/vehicle.py [--duration 20]``. Prints a table with the wall times and
the speed-up of CasADi over the python-control path measured in the same run. Targets: under
0.5 s, and at least 30 times faster than python-control.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import time

import control as ct
import numpy as np

import mountctl
from mountctl import road, vehicle
from mountctl.powertrain import yim2002_powertrain
from mountctl.vehicle import nonlinear_sim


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
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--duration", type=float, default=20.0, help="simulated time, s")
    p.add_argument("--repeat", type=int, default=3, help="repetitions of the CasADi run")
    p.add_argument(
        "--accuracy",
        action="store_true",
        help="also integrate at rtol 1e-10 and give each path's RMS error against it",
    )
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    sys, mounts, t, z, drive = setup(args.duration)
    t_setup = time.perf_counter() - t0
    opts = vehicle.SimulationOptions()

    def casadi_run():
        return vehicle.simulate_nonlinear(
            sys, t, mounts=mounts, road=z, engine=drive, options=opts
        )

    casadi_run.args, casadi_run.kw = (sys, t), {"mounts": mounts, "road": z, "engine": drive}

    res, ca_times = _timed(casadi_run, args.repeat)
    os.environ["MOUNTCTL_NO_COMPILE"] = "1"
    try:
        vm, (t_vm,) = _timed(casadi_run)
    finally:
        del os.environ["MOUNTCTL_NO_COMPILE"]
    solver, nonlinear_sim.LINEAR_SOLVER = nonlinear_sim.LINEAR_SOLVER, "lapacklu"
    try:
        lu, lu_times = _timed(casadi_run, 2)
    finally:
        nonlinear_sim.LINEAR_SOLVER = solver
    lu_err = max(abs(lu.rms(n) / vm.rms(n) - 1) for n in sys.output_labels if n.startswith("a_"))
    rms_err = max(abs(res.rms(n) / vm.rms(n) - 1) for n in sys.output_labels if n.startswith("a_"))
    nl = vehicle.nonlinear_iosys(sys, t, mounts=mounts, road=z, engine=drive)
    tol = {"rtol": opts.reltol, "atol": opts.abstol}
    ref, (t_ref,) = _timed(
        lambda: ct.input_output_response(nl, t, 0, solve_ivp_kwargs={"method": "RK45", **tol})
    )
    _, (t_def,) = _timed(lambda: ct.input_output_response(nl, t, 0))
    i = sys.output_labels.index("a_engine")
    j = sys.output_labels.index("a_body")
    err_e = np.max(np.abs(ref.outputs[i] - res["a_engine"])) / np.max(np.abs(res["a_engine"]))
    err_b = np.max(np.abs(ref.outputs[j] - res["a_body"])) / np.max(np.abs(res["a_body"]))
    warm = statistics.median(ca_times[1:]) if len(ca_times) > 1 else ca_times[0]
    rows = [
        ("casadi cvodes, first call (incl. build)", ca_times[0], t_ref / ca_times[0]),
        (f"casadi cvodes, median of {max(1, len(ca_times) - 1)} more", warm, t_ref / warm),
        (f"control.input_output_response RK45, rtol {opts.reltol:g}", t_ref, 1.0),
        ("casadi cvodes, SX virtual machine (before)", t_vm, t_ref / t_vm),
        ("casadi cvodes, compiled, LAPACK LU", lu_times[-1], t_ref / lu_times[-1]),
        ("control.input_output_response, defaults", t_def, t_ref / t_def),
    ]
    print(f"uptime: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
    print(
        f"nonlinear full vehicle ({sys.nstates} states, 3 hydraulic mounts), "
        f"{args.duration:g} s at 1 kHz output ({t.size} points), road + engine at 1500 rpm"
    )
    print(f"setup (model, road): {t_setup:.2f} s; CVODES steps {res.options['steps']}, "
          f"RHS evaluations {res.options['rhs_evaluations']}")  # fmt: skip
    print(f"{'path':<52s} {'wall time (s)':>13s} {'speed-up vs RK45':>17s}")
    for name, wall, ratio in rows:
        print(f"{name:<52s} {wall:13.3f} {ratio:17.1f}")
    print(
        f"max |difference| casadi vs RK45 (relative to the peak): a_engine {err_e:.1e}, "
        f"a_body {err_b:.1e}"
    )
    print(f"RMS of the accelerations against the virtual machine: compiled {rms_err:.1e}, "
          f"LAPACK LU {lu_err:.1e} (max relative)")  # fmt: skip
    if args.accuracy:
        _accuracy(casadi_run, sys, res, lu, opts)
    ok_time, ok_ratio = warm < 0.5, t_ref / warm >= 30.0
    print(f"targets: < 0.5 s: {'met' if ok_time else 'MISSED'}; >= 30x: "
          f"{'met' if ok_ratio else 'MISSED'}")  # fmt: skip
    return rows


def _accuracy(run, sys, res, lu, opts):
    """RMS errors of the default and LAPACK LU paths against a tight integration (rtol 1e-10),
    and LAPACK LU at a tenth of the default tolerances (about the default's cost)."""
    names = [n for n in sys.output_labels if n.startswith("a_")]
    t0 = time.perf_counter()
    tight = vehicle.simulate_nonlinear(
        *run.args, options=vehicle.SimulationOptions(reltol=1e-10, abstol=1e-13), **run.kw
    )
    t_tight = time.perf_counter() - t0
    solver, nonlinear_sim.LINEAR_SOLVER = nonlinear_sim.LINEAR_SOLVER, "lapacklu"
    try:
        o7 = vehicle.SimulationOptions(reltol=0.1 * opts.reltol, abstol=0.1 * opts.abstol)
        t0 = time.perf_counter()
        lu7 = vehicle.simulate_nonlinear(*run.args, options=o7, **run.kw)
        t_lu7 = time.perf_counter() - t0
    finally:
        nonlinear_sim.LINEAR_SOLVER = solver

    def err(r):
        return max(abs(r.rms(n) / tight.rms(n) - 1) for n in names)

    print(
        f"RMS error against rtol 1e-10 ({t_tight:.1f} s, {tight.options['steps']} steps): "
        f"default {err(res):.1e}, LAPACK LU {err(lu):.1e}, LAPACK LU at rtol {o7.reltol:g} "
        f"{err(lu7):.1e} ({t_lu7:.2f} s, {lu7.options['steps']} steps)"
    )


if __name__ == "__main__":
    main()
