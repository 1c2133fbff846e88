"""Study: the main rubber's complex stiffness by finite elements (paper Tables 1-2, Figs. 2-3).

Run ``python analyses/rubber_fe.py --out DIR``. Solves the default main rubber with Table 1's
material for the vertical, bulge and horizontal load cases (scikit-fem, Taylor-Hood P2/P1),
builds the hydraulic mount from the FE rubber and compares its linear dynamic stiffness with
the Table 2 mount (:mod:`mountctl.studies.rubber_fe`); prints Table 2 beside the FE values and
writes three PNG figures.
"""

import argparse

from mountctl.studies import rubber_fe as study
from mountctl.studies.registry import save_figures


def main(argv=None):
    """Command line: compute, print the report, save the figures; returns the result."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=".", help="output folder")
    parser.add_argument("--mesh-size", type=float, default=None, help="element size, m")
    parser.add_argument("--n-freq", type=int, default=300, help="frequencies, 0.5-50 Hz")
    parser.add_argument("--convergence", action="store_true", help="add the mesh study (slow)")
    args = parser.parse_args(argv)
    result = study.compute(
        args.mesh_size,
        args.n_freq,
        convergence_mesh_sizes=study.CONVERGENCE_MESH_SIZES if args.convergence else None,
    )
    print("\n".join(study.report(result)))
    save_figures(study.plot(result), args.out)
    return result


if __name__ == "__main__":
    main()
