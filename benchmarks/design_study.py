"""Benchmark: the design-study steps on the Table 3 mount.

Run ``python benchmarks/design_study.py [--designs 10000] [--harmonics 3]``. Rows:

- fit: k_rubber and k_bulge from a 4 amplitudes x 50 frequencies synthetic table (the model
  at H = 7 plus 1 % noise), started 25 % off, fitted at ``--harmonics``, with the exact
  Jacobian through the harmonic balance and with central differences (``jacobian="fd"``);
- tune: track length and area so that the 1 mm loss peak sits at 9 Hz (IPOPT, H = 3), exact
  gradients and central differences;
- sweep: the 1 mm loss peak (H = 1, 49 frequencies) of ``--designs`` tolerance designs
  (+-5 % on k_rubber and k_bulge: the track is fixed, so the solvers built for it are reused
  and the cost per design is the solve, not a rebuild) on a process pool of 1 and 2 workers.
  Per-design cost, the measured per-task overhead over the work of a chunk, speed-up.

The machine's load (``uptime``) is printed with the table: the numbers mean little without it.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import dataclasses
import functools
import subprocess
import time

import numpy as np

from mountctl.design import LossPeakAt, tune_mount
from mountctl.identify import fit_mount
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.sweeps import loss_peak, monte_carlo, sweep


def _table(mount):
    f = np.linspace(2.0, 30.0, 50)
    amps = [0.1e-3, 0.5e-3, 1e-3, 2e-3]
    res = dynamic_stiffness(mount, f, amps, harmonics=7)
    rng = np.random.default_rng(1)
    ff, aa = np.meshgrid(f, amps)
    mag = res.magnitude * (1 + 0.01 * rng.standard_normal(res.magnitude.shape))
    ang = res.loss_angle + 0.2 * rng.standard_normal(res.loss_angle.shape)
    return StiffnessTable(ff.ravel(), aa.ravel(), mag.ravel(), ang.ravel())


def main(argv=None):
    """Run the benchmark and print the table; returns the rows."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--designs", type=int, default=10_000)
    p.add_argument("--harmonics", type=int, default=3, help="harmonics of the fit")
    args = p.parse_args(argv)
    m = yim2002_mount()
    rows = []
    data = _table(m)
    start = dataclasses.replace(m, k_rubber=0.75 * m.k_rubber, k_bulge=1.25 * m.k_bulge)
    for method in ("exact", "fd"):
        t = time.perf_counter()
        fit = fit_mount(
            data, start, ["k_rubber", "k_bulge"], harmonics=args.harmonics, jacobian=method
        )
        rows.append(
            (
                f"fit 4 x 50, H = {args.harmonics}, jacobian {method}",
                time.perf_counter() - t,
                f"{fit.nfev} evals",
            )
        )
    for method in ("exact", "fd"):
        t = time.perf_counter()
        tuned = tune_mount(
            m,
            ["track_length", "track_area"],
            targets=[LossPeakAt(9.0, 1e-3)],
            harmonics=3,
            jacobian=method,
        )
        rows.append(
            (
                f"tune 1 mm peak -> 9 Hz, H = 3, {method}",
                time.perf_counter() - t,
                f"{tuned.evaluations} evals, {tuned.iterations} iterations",
            )
        )
    fun = functools.partial(loss_peak, amplitude=1e-3, freq=(4.0, 16.0), points=49)
    designs = monte_carlo(m, {"k_rubber": 0.05, "k_bulge": 0.05}, args.designs, seed=3)
    base = None
    for workers in (1, 2):
        with cf.ProcessPoolExecutor(workers) as pool:
            t = time.perf_counter()
            table = sweep(fun, designs, pool, progress=False)
            wall = time.perf_counter() - t
        base = base or wall
        rows.append(
            (
                f"sweep {args.designs} designs, {workers} worker(s)",
                wall,
                f"{1e3 * wall * workers / args.designs:.2f} ms/design/worker, chunk "
                f"{table.attrs['chunk_size']}, overhead "
                f"{100 * table.attrs['overhead_share']:.1f} %, "
                f"speed-up {base / wall:.2f}",
            )
        )
    print(subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    print(f"{'step':44s} {'wall (s)':>9s}  notes")
    for name, wall, note in rows:
        print(f"{name:44s} {wall:9.2f}  {note}")
    return rows


if __name__ == "__main__":
    main()
