"""Study: passive, switchable and active mounts side by side (assumed actuator and bypass).

Run ``python analyses/active_mount.py --out DIR [--quick]``. Computes the second-order force
transmitted by the Table 3 mount, by the same mount with an idle bypass switched at 1000 rpm
and with a voice-coil actuator driven by a filtered-x LMS controller; a run-up with the filter
against the nonlinear track; the filter under a wrong secondary-path estimate; an LQG design;
and the closed-loop stiffness at amplitude (:mod:`mountctl.studies.active_mount`). Prints the
report (with every assumed parameter) and writes five PNG figures.
"""

import argparse

from mountctl.studies import active_mount as study
from mountctl.studies.registry import save_figures


def main(argv=None):
    """Command line: compute, print the report, save the figures; returns the result."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=".", help="output folder")
    parser.add_argument("--quick", action="store_true", help="coarse grids, a 4 s run-up")
    args = parser.parse_args(argv)
    result = study.compute(**study.settings(args.quick))
    print("\n".join(study.report(result)))
    save_figures(study.plot(result), args.out)
    return result


if __name__ == "__main__":
    main()
