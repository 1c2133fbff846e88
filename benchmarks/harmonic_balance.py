"""Benchmark: amplitude-frequency maps of the hydraulic mount by harmonic balance.

Run ``python benchmarks/harmonic_balance.py`` (``--quick`` drops the 100 000-point row of the
scaling table). The map is the paper's Figs. 7-8: the Table 3 mount with its default
(Reynolds-dependent, Churchill) friction, 4 amplitudes (0.1, 0.5, 1, 2 mm) x 200 frequencies
(1-50 Hz), at H = 1 (eq. 7), 7 and 11; cold (first call, solvers built) and warm; H = 7 also
with the law's compiled kernel instead of its table (the solver's path on small maps) and with
512 samples. The cold start is a fresh process: ``import mountctl`` and the first H = 7 map,
with the compiled kernels already on disk. The hydraulic preset's H = 7 map is also timed with
and without the orbits' Floquet multipliers (``HBOptions(stability=...)``), and the maps of the
same design again and of a new design each time at H = 1 and 7, with and without them (the
new-design targets with them, the default). The last line says which targets are met.

The baseline, measured in the same run, is the fastest time integration a user would write
without mountctl: CasADi CVODES on a right-hand side generated to C and compiled with -O3, one
integrator for every frequency (phase time tau = omega t, omega and the amplitude are
parameters), the same loss law, run over 60 periods to a periodic steady state (rtol 1e-10),
the first harmonic of the base force taken over the last period. A time integration cannot
represent the rubber's frequency-independent hysteresis, so both sides run on the mount with
eta = 0 for the ratio (the harmonic balance's cost does not depend on eta).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import subprocess
import sys
import tempfile
import time
import warnings

import casadi as ca
import numpy as np

import mountctl
from mountctl.mount.channels import mount_plant
from mountctl.mount.laws import loss_force
from mountctl.nonlinear import batched, kernels, law_table
from mountctl.nonlinear.aft import _build_aft_solver
from mountctl.nonlinear.describing import _describing_table_cached, _pieces_cached
from mountctl.nonlinear.harmonic_balance import HBOptions, solve_periodic

FREQ = np.linspace(1.0, 50.0, 200)
AMPS = np.array([0.1e-3, 0.5e-3, 1e-3, 2e-3])


def _time(fn, repeat=1):
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def cvodes_integrator(mount, periods=60, n_out=64, rtol=1e-10):
    """CVODES in phase time with a compiled right-hand side; returns (integrator, output phases).

    States x_c and dx_c/dtau; parameters omega (rad/s) and the amplitude X (m);
    M_e omega^2 x_c'' = K_b (X sin tau - x_c) - f_track(omega x_c').
    """
    x = ca.SX.sym("x", 2)
    p = ca.SX.sym("p", 2)
    tau = ca.SX.sym("t")
    w, amp = p[0], p[1]
    acc = (mount.k_bulge * (amp * ca.sin(tau) - x[0]) - loss_force(mount, w * x[1])) / (
        mount.equivalent_fluid_mass * w * w
    )
    rhs = ca.Function("rhs", [x, p, tau], [ca.vertcat(x[1], acc)], ["x", "p", "t"], ["ode"])
    folder = tempfile.mkdtemp(prefix="mountctl-bench-")
    src = os.path.join(folder, "rhs.c")
    lib = os.path.join(folder, "rhs.so")
    cwd = os.getcwd()
    try:
        os.chdir(folder)
        gen = ca.CodeGenerator("rhs.c")
        gen.add(rhs)
        gen.add(rhs.jacobian())  # "jac_rhs": CVODES's Newton matrix, also compiled
        gen.generate()
    finally:
        os.chdir(cwd)
    subprocess.run(["gcc", "-O3", "-shared", "-fPIC", src, "-o", lib], check=True)
    compiled = ca.external("rhs", lib)
    xm, pm, tm = ca.MX.sym("x", 2), ca.MX.sym("p", 2), ca.MX.sym("t")
    dae = {"x": xm, "p": pm, "t": tm, "ode": compiled(xm, pm, tm)}
    grid = 2 * math.pi * (periods - 1) + 2 * math.pi * np.arange(1, n_out + 1) / n_out
    opts = {"reltol": rtol, "abstol": 1e-14, "max_num_steps": 500000}
    return ca.integrator("F", "cvodes", dae, 0.0, list(grid), opts), grid


def cvodes_stiffness(mount, integrator, grid, amp, freq):
    """First-harmonic K* = F_1 / X (N/m) of the base force over the last period."""
    xc = integrator(x0=[0.0, 0.0], p=[2 * math.pi * freq, amp])["xf"].full()[0]
    xr = amp * np.sin(grid)
    f = mount.k_rubber * xr + mount.k_bulge * (xr - xc)
    return 2 * np.mean(f * np.exp(-1j * grid)) / (-1j * amp)


def _clear_caches():
    """Forget the solvers built in this process (the compiled kernels stay on disk)."""
    _build_aft_solver.cache_clear()
    _describing_table_cached.cache_clear()
    _pieces_cached.cache_clear()
    kernels.clear_kernels()
    law_table.clear_tables()


_DESIGNS = iter(range(1, 10**9))


def new_design(mount):
    """A design this process has not seen: K_b, L_t and D_h moved by a fresh small factor."""
    e = 1.0 + 1e-4 * next(_DESIGNS)
    return dataclasses.replace(
        mount, k_bulge=mount.k_bulge * e, track_length=mount.track_length * e,
        track_diameter=mount.track_diameter / e,
    )  # fmt: skip


def _grid_solve(mount, amps, freq, h):
    """The periodic solve of a grid (the solver alone, without the result's post-processing)."""
    forcing = np.zeros((amps.size, freq.size, 2), complex)
    forcing[..., 1] = -1j * amps[:, None]
    return solve_periodic(mount_plant(mount), freq, forcing, h)


COLD = """
import time, warnings
t0 = time.perf_counter()
import numpy as np
import mountctl
t1 = time.perf_counter()
warnings.simplefilter("ignore")
mountctl.dynamic_stiffness(mountctl.presets.yim2002_mount(), np.linspace(1.0, 50.0, 200),
                           [0.1e-3, 0.5e-3, 1e-3, 2e-3], 7)
print(t1 - t0, time.perf_counter() - t0)
"""


def cold_start():
    """(import mountctl, import + first 4 x 200 H = 7 map) in a fresh process, s."""
    out = subprocess.run([sys.executable, "-c", COLD], capture_output=True, text=True, check=True)
    t_import, t_total = map(float, out.stdout.split())
    return t_import, t_total


def main(argv=None):
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--quick", action="store_true", help="drop the 100 000-point scaling row")
    opts = args.parse_args(argv)
    warnings.simplefilter("ignore", mountctl.warnings.ModelValidityWarning)  # past the limits
    mount = mountctl.presets.yim2002_mount()
    m0 = dataclasses.replace(mount, eta_rubber=0.0, eta_bulge=0.0)
    npts = FREQ.size * AMPS.size
    print(f"uptime: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
    print(f"map: {AMPS.size} amplitudes x {FREQ.size} frequencies = {npts} points, "
          f"friction={mount.friction!r}")  # fmt: skip

    # the baseline: 8 points spread over the map
    t_build, (integ, grid) = _time(lambda: cvodes_integrator(m0))
    pts = [(a, f) for a in AMPS for f in (2.0, 11.0, 25.0, 45.0)][::2]
    t_int, k_int = _time(lambda: [cvodes_stiffness(m0, integ, grid, a, f) for a, f in pts])
    per_int = t_int / len(pts)

    rows = []
    for h, samples, table in ((1, None, True), (7, None, True), (7, None, False), (7, 512, True),
                              (11, None, True)):  # fmt: skip
        hb = HBOptions(samples=samples)
        _clear_caches()
        limit, batched.TABLE_MIN_SAMPLES = (
            batched.TABLE_MIN_SAMPLES,
            (batched.TABLE_MIN_SAMPLES if table else math.inf),
        )
        try:
            cold, _ = _time(
                lambda h=h, o=hb: mountctl.dynamic_stiffness(m0, FREQ, AMPS, h, options=o)
            )
            warm, _ = _time(
                lambda h=h, o=hb: mountctl.dynamic_stiffness(m0, FREQ, AMPS, h, options=o),
                repeat=5,
            )
        finally:
            batched.TABLE_MIN_SAMPLES = limit
        rows.append((h, cold, warm, samples, table))
    fresh = []  # (H, stability, same design again, a new design each repeat), s
    for h in (1, 7):
        best = {}  # (stability, same/new) -> s, best of 9 rounds interleaving the four
        for o in (HBOptions(stability=False), HBOptions(stability=True)):
            mountctl.dynamic_stiffness(m0, FREQ, AMPS, h, options=o)  # the solvers built
        for _ in range(9):
            for on in (False, True):
                o = HBOptions(stability=on)
                for key, mk in (("same", lambda: m0), ("new", lambda: new_design(m0))):
                    mm = mk()
                    dt, _ = _time(lambda h=h, o=o, mm=mm: mountctl.dynamic_stiffness(
                        mm, FREQ, AMPS, h, options=o))  # fmt: skip
                    best[on, key] = min(best.get((on, key), math.inf), dt)
        fresh += [(h, on, best[on, "same"], best[on, "new"]) for on in (False, True)]
    stability = []  # the Floquet multipliers' cost on the hydraulic preset's H = 7 map
    for on in (False, True) * 3:
        o = HBOptions(stability=on)
        stability.append(
            _time(lambda o=o: mountctl.dynamic_stiffness(mount, FREQ, AMPS, 7, options=o), 5)[0]
        )
    t_off, t_on = min(stability[0::2]), min(stability[1::2])
    k_hb = [mountctl.dynamic_stiffness(m0, [f], a, 11).stiffness[0, 0] for a, f in pts]
    err = max(abs(kh / ki - 1) for kh, ki in zip(k_hb, k_int, strict=True))

    print(f"{'method':46s} {'cold (s)':>9s} {'warm (s)':>9s} {'per point (us)':>15s} "
          f"{'x CVODES':>9s}")  # fmt: skip
    for h, cold, warm, samples, table in rows:
        name = "one-term (eq. 7), H = 1" if h == 1 else f"AFT harmonic balance, H = {h}"
        name += f", {samples} samples" if samples else ""
        name += "" if table or h == 1 else ", law kernels only"
        per = warm / npts
        print(f"{name:46s} {cold:9.3f} {warm:9.3f} {per * 1e6:15.1f} {per_int / per:9.0f}")
    print(f"{'CVODES, compiled RHS (baseline)':46s} {t_build:9.3f} {'':9s} "
          f"{per_int * 1e6:15.0f} {1.0:9.0f}")  # fmt: skip
    print(f"H = 11 against CVODES on {len(pts)} points: max relative difference {err:.2e}")
    print(f"\n{AMPS.size} x {FREQ.size} map, warm, best of 9 interleaved: {'H':>3s} "
          f"{'stability':>9s} {'same design (ms)':>17s} {'new design (ms)':>16s}")  # fmt: skip
    for h, on, same, new in fresh:
        print(f"{'':43s} {h:3d} {'on' if on else 'off':>9s} {same * 1e3:17.2f} "
              f"{new * 1e3:16.2f}")  # fmt: skip
    print(f"hydraulic preset, 4 x 200 map, H = 7, warm, best of 15: Floquet multipliers off "
          f"{t_off * 1e3:.2f} ms, on {t_on * 1e3:.2f} ms "
          f"(+{100 * (t_on / t_off - 1):.0f} %)")  # fmt: skip
    runs = sorted((cold_start() for _ in range(3)), key=lambda r: r[1])
    t_imp, t_cold = runs[1]  # the median of 3 fresh processes
    print(f"cold start, fresh process (kernels on disk), median of 3: import mountctl "
          f"{t_imp:.2f} s, import + first 4 x 200 H = 7 map {t_cold:.2f} s "
          f"(best {runs[0][1]:.2f} s)")  # fmt: skip
    h7 = next(r for r in rows if r[0] == 7 and r[3] is None and r[4])[2]
    targets = {"H = 7 map <= 0.25 s": h7 <= 0.25, "H = 7 >= 300x CVODES": per_int * npts / h7
               >= 300, "cold start <= 3 s": t_cold <= 3.0,
               "new design H = 1 <= 3 ms": fresh[1][3] <= 3e-3,
               "new design H = 7 <= 35 ms": fresh[3][3] <= 35e-3,
               "Floquet multipliers <= +30 %": t_on <= 1.3 * t_off}  # fmt: skip

    print("\nscaling, warm, H = 7, against grid size (points = amplitudes x frequencies):")
    print(f"{'points':>8s} {'time (s)':>9s} {'per point (us)':>15s} {'x CVODES':>9s}")
    sizes = [(1, 100), (4, 250), (10, 1000), *([] if opts.quick else [(100, 1000)])]
    for na, nf in sizes:
        amps = np.linspace(0.1e-3, 2e-3, na)
        freq = np.linspace(1.0, 50.0, nf)
        dt, _ = _time(lambda a=amps, f=freq: _grid_solve(m0, a, f, 7))
        per = dt / (na * nf)
        print(f"{na * nf:8d} {dt:9.3f} {per * 1e6:15.1f} {per_int / per:9.0f}")
        if na * nf == 100_000:
            targets["10^5 points <= 30 s"] = dt <= 30.0
    print("\nscaling, warm, 4 x 200 map, against H:")
    print(f"{'H':>3s} {'time (s)':>9s} {'per point (us)':>15s} {'x CVODES':>9s}")
    for h in (1, 3, 5, 7, 11, 15):
        mountctl.dynamic_stiffness(m0, FREQ[:2], AMPS[:1], h)  # build
        dt, _ = _time(lambda h=h: mountctl.dynamic_stiffness(m0, FREQ, AMPS, h), repeat=3)
        per = dt / npts
        print(f"{h:3d} {dt:9.3f} {per * 1e6:15.1f} {per_int / per:9.0f}")
    print(f"compiled kernels: {kernels.cache_dir()}")
    print("targets: " + "; ".join(f"{k}: {'met' if v else 'MISSED'}" for k, v in targets.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
