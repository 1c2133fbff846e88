"""Benchmark: amplitude-frequency maps of the hydraulic mount by harmonic balance.

Run ``python benchmarks/harmonic_balance.py``. A 4-amplitude by 200-frequency map of the Table 3
mount with its default (Reynolds-dependent, Churchill) friction at H = 1, 7 and 11; the first call
of each H includes building the CasADi functions (cold), the second is warm. The baseline, measured
in the same run, is a brute-force time integration (scipy DOP853, same loss law, run to a periodic
steady state) of a few points of the same map: its per-point time against the H = 11 per-point
time is the speed-up.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

import mountctl
from mountctl.mount.laws import loss_force
from mountctl.nonlinear.aft import _aft_solver
from mountctl.nonlinear.describing import _describing_table


def _time(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def time_integration_point(mount, amp, freq, periods=60):
    """First-harmonic stiffness by brute-force integration (eta = 0 for a time-domain form)."""
    w = 2 * math.pi * freq
    km, kb, me = mount.k_rubber, mount.k_bulge, mount.equivalent_fluid_mass

    def rhs(t, y):
        xr = amp * math.sin(w * t)
        return [y[1], (kb * (xr - y[0]) - float(loss_force(mount, np.float64(y[1])))) / me]

    period = 2 * math.pi / w
    sol = solve_ivp(
        rhs,
        (0, periods * period),
        [0.0, 0.0],
        method="DOP853",
        rtol=1e-10,
        atol=1e-13,
        dense_output=True,
    )
    t = (periods - 1) * period + period * np.arange(1024) / 1024
    xr = amp * np.sin(w * t)
    f = km * xr + kb * (xr - sol.sol(t)[0])
    return 2 * np.mean(f * np.exp(-1j * w * t)) / (-1j * amp)


def main():
    mount = mountctl.presets.yim2002_mount()
    freq = np.linspace(1.0, 50.0, 200)
    amps = np.array([0.1e-3, 0.5e-3, 1e-3, 2e-3])
    npts = freq.size * amps.size
    rows = []
    for h in (1, 7, 11):
        _aft_solver.cache_clear()
        _describing_table.cache_clear()
        cold, _ = _time(lambda h=h: mountctl.dynamic_stiffness(mount, freq, amps, h))
        warm, res = _time(lambda h=h: mountctl.dynamic_stiffness(mount, freq, amps, h))
        rows.append((h, cold, warm, res))
    flat = mountctl.presets.yim2002_mount()
    import dataclasses

    m0 = dataclasses.replace(flat, eta_rubber=0.0, eta_bulge=0.0)
    pts = [(1e-3, 10.0), (2e-3, 5.0), (0.5e-3, 20.0)]
    t_int, k_int = _time(lambda: [time_integration_point(m0, a, f) for a, f in pts])
    per_int = t_int / len(pts)
    k_hb = [mountctl.dynamic_stiffness(m0, [f], a, 11).stiffness[0, 0] for a, f in pts]
    err = max(abs(kh / ki - 1) for kh, ki in zip(k_hb, k_int, strict=True))
    print(
        f"map: {amps.size} amplitudes x {freq.size} frequencies = {npts} points, "
        f"friction={mount.friction!r}"
    )
    print(
        f"{'method':28s} {'cold (s)':>9s} {'warm (s)':>9s} {'per point (us)':>15s} "
        f"{'speed-up vs time int.':>22s}"
    )
    for h, cold, warm, _ in rows:
        name = "one-term (eq. 7), H = 1" if h == 1 else f"AFT harmonic balance, H = {h}"
        per = warm / npts
        print(f"{name:28s} {cold:9.3f} {warm:9.3f} {per * 1e6:15.1f} {per_int / per:22.0f}")
    print(f"{'time integration (baseline)':28s} {'':9s} {'':9s} {per_int * 1e6:15.0f} {1.0:22.0f}")
    print(
        f"H = 11 against the time integration on {len(pts)} points: max relative "
        f"difference {err:.2e}"
    )
    k1, k11 = rows[0][3].stiffness, rows[2][3].stiffness
    print(f"one-term error against H = 11 over the map: max {np.abs(k1 / k11 - 1).max():.2e}")


if __name__ == "__main__":
    main()
