"""Study: the vehicle over the paper's rough road, hydraulic against rubber mounts (Figs. 9-10).

Run ``python analyses/vehicle.py --out DIR``. Drives the full vehicle (default sedan, the
225 kg powertrain of Table 4 on three mounts) at 18 mph over the 5 cm rough road with the
engine at 1500 rpm, the hydraulic mounts with their nonlinear track loss (CasADi/CVODES), the
rubber mounts linearly (python-control), and the paper's own variant of both
(:func:`mountctl.studies.vehicle.compute_rough_road`); prints RMS, peak and ISO 2631
Wk-weighted accelerations and saves Figs. 9-10 and the spectra (rubber solid, hydraulic
dotted). The whole study (class C road, transfer functions, run-up) is
``mountctl reproduce --only vehicle``.
"""

import argparse
from dataclasses import asdict

from mountctl.studies import vehicle as study
from mountctl.studies.registry import save_figures


def main(argv=None):
    """Command line: simulate, print the statistics, save the figures; returns the result."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=".", help="output folder")
    parser.add_argument("--duration", type=float, default=20.0, help="simulated time, s")
    parser.add_argument("--rpm", type=float, default=study.ENGINE_RPM, help="engine, rev/min")
    args = parser.parse_args(argv)
    result = study.compute_rough_road(args.duration, rpm=args.rpm, log=print)
    print(f"{'after 2 s':>24s} " + " ".join(f"{case:>15s}" for case in result.stats))
    for name in asdict(result.stats["rubber"]):
        print(
            f"{name:>24s} " + " ".join(f"{asdict(s)[name]:15.3f}" for s in result.stats.values())
        )
    save_figures(study.rough_road_plots(result), args.out)
    return result


if __name__ == "__main__":
    main()
