"""Benchmark: the powertrain's order response and consistent modes against in-run baselines.

Run ``python benchmarks/powertrain.py``. Prints a table of wall times (best of N) with the
ratio to a baseline measured in the same run:

* the steady-state order response of the Table 4 powertrain on hydraulic mounts, 2000 engine
  speeds: the batched complex solve of :func:`mountctl.powertrain.order_response` against the same
  response from the LTI block (:func:`powertrain_block`, ``ct.frequency_response``; rubber
  "viscous", so the two differ away from the reference frequency: timing only);
* consistent hydraulic modes: the safeguarded secant of :func:`modes` against plain
  fixed-point iteration f <- g(f) (same tolerance);
* the amplitude-dependent response (harmonic balance of the open powertrain block), 200
  speeds, against the linear batched solve at the same speeds (the price of the nonlinear
  tracks).
"""

from __future__ import annotations

import math
import time

import control as ct
import numpy as np
from scipy.linalg import eigh

from mountctl.powertrain import (
    engine_excitation,
    modes,
    order_response,
    powertrain_block,
    stiffness_matrix,
    yim2002_powertrain,
)


def _best(fun, repeat=3):
    best = math.inf
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fun()
        best = min(best, time.perf_counter() - t)
    return best, out


def _fixed_point_modes(pt, tol=1e-9, max_iter=500):
    m = pt.mass_matrix()
    lam, vec = eigh(stiffness_matrix(pt), m)
    out, iters = [], []
    for k in range(6):
        f, ref = math.sqrt(lam[k]) / (2 * math.pi), vec[:, k]
        n_used = -1  # -1: did not converge
        for n in range(1, max_iter + 1):
            lam_f, v = eigh(stiffness_matrix(pt, f).real, m)
            j = int(np.argmax(np.abs(v.T @ m @ ref)))
            g, ref = math.sqrt(lam_f[j]) / (2 * math.pi), v[:, j]
            if abs(g - f) <= tol * f:
                n_used = n
                break
            f = g
        out.append(g)
        iters.append(n_used)
    return np.sort(out), iters


def main():
    pt = yim2002_powertrain()
    rpm = np.linspace(150, 6000, 2000)
    exc = engine_excitation(pt)
    rows = []
    t_fr, _ = _best(lambda: order_response(pt, rpm, exc))
    sys = powertrain_block(pt)
    omega = 2 * math.pi * exc.frequencies(rpm)[0]

    def lti():
        resp = ct.frequency_response(sys, omega)
        return resp.complex

    t_lti, _ = _best(lti)
    rows.append(("order response, 2000 speeds", "batched solve", t_fr, t_lti))
    t_modes, res = _best(lambda: modes(pt, scan=False))
    t_fp, (f_fp, iters) = _best(lambda: _fixed_point_modes(pt))
    rows.append(("consistent hydraulic modes", "secant", t_modes, t_fp))
    t_scan, _ = _best(lambda: modes(pt))
    rows.append(("  same, with the root scan", "secant + scan", t_scan, t_fp))
    r200 = np.linspace(150, 3000, 200)
    t_hb, _ = _best(lambda: order_response(pt, r200, exc, amplitude_dependent=True), repeat=1)
    t_lin, _ = _best(lambda: order_response(pt, r200, exc))
    rows.append(("amplitude-dependent response, 200", "harmonic bal.", t_hb, t_lin))
    print(f"{'case':38s} {'method':14s} {'time (s)':>10s} {'baseline (s)':>13s} {'ratio':>8s}")
    for case, meth, t, base in rows:
        print(f"{case:38s} {meth:14s} {t:10.4f} {base:13.4f} {base / t:8.1f}")
    print("secant iterations per mode:", res.iterations.tolist())
    print("fixed-point iterations per mode (-1: not converged):", iters)
    print("frequencies, secant     :", np.round(res.frequencies, 4).tolist())
    print("frequencies, fixed point:", np.round(f_fp, 4).tolist())


if __name__ == "__main__":
    main()
