"""Benchmark: the active mount's run-up and closed-loop stiffness map, against baselines.

1. A 10 s run-up (800 -> 6000 rpm) of the engine on the active mount with the filtered-x LMS
   at a 4 kHz controller rate and the track's nonlinear loss law in the loop
   (:func:`mountctl.active.run_up`), against the same sampled-data loop written as a
   discrete-time ``control.nlsys`` (the plant's substeps and the filter's update in its
   update function) and run by ``control.input_output_response``. Target: at most 2 s.
2. The closed-loop dynamic stiffness map, 4 amplitudes x 200 frequencies at H = 7, with the
   nonlinear track in the loop (:func:`mountctl.active.closed_loop_stiffness`'s balance),
   against the passive map of :func:`mountctl.dynamic_stiffness` at the same settings.
   Target: within 2x of the passive map.

Run ``python benchmarks/active_mount.py [--duration 10]``; prints the wall times (best of
``--repeat``), the speed-ups and the largest difference of the transmitted force between the
two run-up paths.
"""

from __future__ import annotations

import argparse
import math
import time
import warnings

import control as ct
import numpy as np

from mountctl import dynamic_stiffness
from mountctl.active import FxLMSOptions, RunUpOptions, assumed_voice_coil, run_up
from mountctl.active.closed_loop import _balanced
from mountctl.active.run_up import _estimate_table, run_up_loop
from mountctl.mount.presets import yim2002_mount
from mountctl.nonlinear.harmonic_balance import HBOptions
from mountctl.presets import yim2002_engine
from mountctl.warnings import CavitationWarning


def _best(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def baseline_run_up(mount, act, engine, fx, opts):
    """The same loop as a discrete-time nlsys run by control.input_output_response."""
    loop = run_up_loop(mount, act, engine, opts)
    ad, bd, c, d, law = loop["ad"], loop["bd"], loop["c"], loop["d"], loop["law"]
    grid, s_tab = _estimate_table(mount, act, engine, fx, opts)
    m, fs, nx = opts.substeps, opts.sample_rate, ad.shape[0]
    k_f = 4.0 * engine.reciprocating_mass * engine.crank_radius**2 / engine.rod_length
    v_max = act.max_voltage

    def force(t):
        om = 2 * math.pi * opts.rpm(t) / 60.0
        return opts.force_share * k_f * om * om * math.cos(2 * opts.crank_angle(t))

    def drive(t, xs):
        z = np.exp(2j * opts.crank_angle(t))
        w = xs[nx] + 1j * xs[nx + 1]
        return min(max(float((w * z).real), -v_max), v_max), z

    def update(t, xs, u, params):
        x = xs[:nx]
        volt, z = drive(t, xs)
        ft = float(law(c[3] @ x))
        e = c[0] @ x + d[0, 0] * force(t) + d[0, 1] * volt + d[0, 2] * ft
        for j in range(m):
            tj = t + j / (fs * m)
            if j:
                ft = float(law(c[3] @ x))
            x = ad @ x + bd[:, 0] * force(tj) + bd[:, 1] * volt + bd[:, 2] * ft
        fo = 2 * opts.rpm(t) / 60.0
        s_hat = np.interp(fo, grid, s_tab.real) + 1j * np.interp(fo, grid, s_tab.imag)
        w = (xs[nx] + 1j * xs[nx + 1]) - fx.step_size / abs(s_hat) ** 2 * e * np.conj(s_hat * z)
        return np.concatenate([x, [w.real, w.imag]])

    def output(t, xs, u, params):
        x = xs[:nx]
        volt, _ = drive(t, xs)
        ft = float(law(c[3] @ x))
        return [c[0] @ x + d[0, 0] * force(t) + d[0, 1] * volt + d[0, 2] * ft]

    sys = ct.nlsys(update, output, inputs=0, outputs=["f_mount"], states=nx + 2, dt=1 / fs)
    t = np.arange(round(opts.duration * fs)) / fs
    return ct.input_output_response(sys, t).outputs.ravel()


def main(argv=None):
    """Run both benchmarks and print the table; returns the numbers."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=10.0, help="run-up length, s")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    mount, act, engine = yim2002_mount(), assumed_voice_coil(), yim2002_engine()
    fx = FxLMSOptions(step_size=0.01, normalised=True, regularisation=0.0)
    opts = RunUpOptions(duration=args.duration)
    run_up(mount, act, engine, fx, RunUpOptions(duration=0.05), warn=False)  # warm caches
    t_ours, res = _best(lambda: run_up(mount, act, engine, fx, opts, warn=False), args.repeat)
    t_base, ref = _best(lambda: baseline_run_up(mount, act, engine, fx, opts), 1)
    diff = float(np.abs(res.force - ref).max() / np.abs(ref).max())
    print(f"run-up {args.duration:g} s at 4 kHz: mountctl {t_ours:.3f} s, "
          f"input_output_response {t_base:.3f} s ({t_base / t_ours:.1f}x); "
          f"max |f| difference {diff:.1e} of the peak")  # fmt: skip
    freq = np.linspace(1.0, 50.0, 200)
    amps = np.array([1e-4, 5e-4, 1e-3, 2e-3])
    hb = HBOptions(samples=128)
    wc = 2 * math.pi * 30.0
    ctrl = ct.ss(ct.tf([-0.05 * wc], [1, wc]), inputs=["f_base"], outputs=["u_act"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        dynamic_stiffness(mount, freq[:4], amps, 7, options=hb)
        _balanced(mount, act, ctrl, freq[:4], amps, 7, hb)
        t_pass, _ = _best(lambda: dynamic_stiffness(mount, freq, amps, 7, options=hb),
                          args.repeat)  # fmt: skip
        t_cl, _ = _best(lambda: _balanced(mount, act, ctrl, freq, amps, 7, hb), args.repeat)
    print(f"4 x 200 map at H = 7 (128 samples): passive {t_pass:.3f} s, closed loop "
          f"{t_cl:.3f} s ({t_cl / t_pass:.2f}x the passive map)")  # fmt: skip
    return {"run_up_s": t_ours, "baseline_s": t_base, "difference": diff,
            "passive_map_s": t_pass, "closed_map_s": t_cl}  # fmt: skip


if __name__ == "__main__":
    main()
