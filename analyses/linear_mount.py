"""Study: the paper's mount in the linear (small-amplitude) limit.

Run ``python analyses/linear_mount.py --out DIR``. Computes the derived quantities of Table 3,
the exact linear dynamic stiffness of the hydraulic and rubber mounts and the transmissibility
of the 75 kg engine mass (:mod:`mountctl.studies.linear_mount`), prints the report and writes
its two PNG figures.
"""

import argparse

from mountctl.studies import linear_mount as study
from mountctl.studies.registry import save_figures


def main(argv=None):
    """Command line: compute, print the report, save the figures; returns the result."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=".", help="output folder")
    parser.add_argument("--n-freq", type=int, default=400, help="frequencies, 0.5-50 Hz")
    args = parser.parse_args(argv)
    result = study.compute(n_freq=args.n_freq)
    print("\n".join(study.report(result)))
    save_figures(study.plot(result), args.out)
    return result


if __name__ == "__main__":
    main()
