"""Study: the paper's Figs. 5-8 by harmonic balance, with cavitation and a decoupler.

Run ``python analyses/nonlinear_mount.py --out DIR [--quick]``. Computes the engine
displacement and the transmitted force against engine speed on the hydraulic and the rubber
mount (eq. 9, Figs. 5-6), the amplitude-dependent dynamic stiffness and loss factor with the
error of the paper's one-term method (Figs. 7-8), the cavitation map and a mount with a
decoupler (:mod:`mountctl.studies.nonlinear_mount`); prints the report and writes five PNG
figures.
"""

import argparse

from mountctl.studies import nonlinear_mount as study
from mountctl.studies.registry import save_figures


def main(argv=None):
    """Command line: compute, print the report, save the figures; returns the result."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=".", help="output folder")
    parser.add_argument("--quick", action="store_true", help="coarse grids, fewer harmonics")
    parser.add_argument("--n-rpm", type=int, help="engine speeds, 50-3000 rpm")
    parser.add_argument("--n-freq", type=int, help="frequencies of Figs. 7-8, 1-50 Hz")
    args = parser.parse_args(argv)
    options = study.settings(args.quick)
    if args.n_rpm:
        options["engine"] = {**options["engine"], "n_rpm": args.n_rpm, "n_rpm_multi": args.n_rpm}
    if args.n_freq:
        options["stiffness"] = {**options["stiffness"], "n_freq": args.n_freq}
    result = study.compute(**options, log=print)
    print("\n".join(study.report(result)))
    save_figures(study.plot(result), args.out)
    return result


if __name__ == "__main__":
    main()
