"""Benchmark: FE main rubber - unknowns, time and stiffness on a mesh sequence.

Run ``python benchmarks/rubber_fe.py``. For the default :class:`mountctl.fe.MainRubber` with
Table 1's material, all three load cases (vertical + bulge share one axisymmetric
factorization, horizontal is the Fourier n = 1 harmonic) on graded meshes h = 8 ... 0.5 mm:

* unknowns, wall time, stiffnesses and their error against the Richardson extrapolation
  of the three finest meshes;
* the time to reach 0.5 % of the extrapolated value in all three stiffnesses (target:
  under 10 s);
* the scaling exponent of time against unknowns (least squares over the finest meshes);
* the baseline, measured in the same run on the same meshes: the plain displacement
  formulation at nu = 0.4999 (P2, the Taylor-Hood displacement space without the pressure,
  and P1), its stiffness error (locking) and time. The reference for the baseline is the
  mixed formulation at nu = 0.4999 extrapolated the same way.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from mountctl.fe import MainRubber, main_rubber_stiffness
from mountctl.presets import yim2002_rubber_material

CASES = ("vertical", "bulge", "horizontal")


def _run(h, material, formulation="taylor-hood", order=2, repeat=1):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = main_rubber_stiffness(
            MainRubber(), material, mesh_size=h, formulation=formulation, order=order
        )
        best = min(best, time.perf_counter() - t0)
    k = np.array([getattr(r, c).storage_stiffness for c in CASES])
    return {"time": best, "k": k, "dofs": (r.vertical.n_dofs, r.horizontal.n_dofs)}


def _extrapolate(k):
    d1, d2 = k[-2] - k[-3], k[-1] - k[-2]
    rate = np.log2(d1 / d2)
    return k[-1] + d2 / (2**rate - 1), rate


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--sizes", default="8,4,2,1,0.5", help="mesh sizes, mm")
    p.add_argument("--repeat", type=int, default=2, help="best of N timings")
    args = p.parse_args(argv)
    sizes = [float(s) * 1e-3 for s in args.sizes.split(",")]
    mat = yim2002_rubber_material()
    near = dataclasses.replace(mat, poisson_ratio=0.4999)
    main_rubber_stiffness(MainRubber(), mat, mesh_size=sizes[0])  # warm up imports
    mixed = [_run(h, mat, repeat=args.repeat) for h in sizes]
    k = np.array([m["k"] for m in mixed])
    ext, rate = _extrapolate(k)
    print("Mixed Taylor-Hood P2/P1, nu = 0.5 (Table 1), graded meshes, all three cases")
    print(
        f"{'h mm':>5} {'dofs n=0':>9} {'dofs n=1':>9} {'time s':>7} "
        + " ".join(f"{c + ' N/mm':>15}" for c in CASES)
        + f" {'max err':>8}"
    )
    reached = None
    for h, m in zip(sizes, mixed, strict=True):
        err = np.max(np.abs(m["k"] / ext - 1))
        if reached is None and err <= 5e-3:
            reached = (h, m["time"])
        print(
            f"{h * 1e3:>5.2g} {m['dofs'][0]:>9d} {m['dofs'][1]:>9d} {m['time']:>7.3f} "
            + " ".join(f"{v / 1e3:>15.2f}" for v in m["k"])
            + f" {err:>8.2%}"
        )
    print(f"{'extrapolated':>33} " + " ".join(f"{v / 1e3:>15.2f}" for v in ext))
    print(f"{'observed rate':>33} " + " ".join(f"{v:>15.2f}" for v in rate))
    if reached is None:
        print("0.5 % of the extrapolated stiffness not reached on these meshes")
    else:
        print(
            f"time to 0.5 % of the extrapolated stiffness (all three cases): "
            f"{reached[1]:.3f} s at h = {reached[0] * 1e3:g} mm (target < 10 s)"
        )
    n = np.array([sum(m["dofs"]) for m in mixed], dtype=float)
    t = np.array([m["time"] for m in mixed])
    fine = slice(max(0, len(sizes) - 3), None)
    slope = np.polyfit(np.log(n[fine]), np.log(t[fine]), 1)[0]
    print(f"time ~ unknowns^{slope:.2f} (three finest meshes)")

    print("\nBaseline: plain displacement formulation at nu = 0.4999, same meshes")
    ref_runs = [_run(h, near) for h in sizes[-3:]]
    ref, _ = _extrapolate(np.array([r["k"] for r in ref_runs]))
    print(
        "reference (mixed, nu = 0.4999, extrapolated): "
        + ", ".join(f"{c} {v / 1e3:.2f} N/mm" for c, v in zip(CASES, ref, strict=True))
        + f"  [nu = 0.5: {', '.join(f'{v / 1e3:.2f}' for v in ext)}]"
    )
    print(
        f"{'elem':>4} {'h mm':>5} {'time s':>7} {'t/t_mixed':>9} "
        + " ".join(f"{c + ' err':>14}" for c in CASES)
        + f" {'mixed err':>9}"
    )
    for order in (2, 1):
        for h, m in zip(sizes, mixed, strict=True):
            d = _run(h, near, "displacement", order, repeat=args.repeat)
            err = d["k"] / ref - 1
            merr = np.max(np.abs(m["k"] / ext - 1))
            print(
                f"{'P' + str(order):>4} {h * 1e3:>5.2g} {d['time']:>7.3f} "
                f"{d['time'] / m['time']:>9.2f} "
                + " ".join(f"{e:>+14.2%}" for e in err)
                + f" {merr:>9.2%}"
            )


if __name__ == "__main__":
    main()
