"""Study: the paper's powertrain (Table 4) on three mounts: modes and engine response.

Run ``python analyses/powertrain.py --out DIR``. Builds the 225 kg powertrain of Table 4 on
the default transverse front-wheel-drive layout of three Table 2 mounts, computes its six modes
with the kinetic-energy distribution for rubber and for hydraulic mounts, the torque roll axis
and the engine-order mount forces against engine speed (:mod:`mountctl.studies.powertrain`);
prints the report and writes three PNG figures.

Headline check: each mount carries a third of the powertrain, Table 3's 75 kg, so the heave
mode on rubber mounts is the paper's single-mount resonance sqrt(K_r / M_en) / 2 pi = 11.52 Hz,
and Table 4's crank train gives Table 3's reciprocating mass 1.67 kg.
"""

import argparse

from mountctl.studies import powertrain as study
from mountctl.studies.registry import save_figures


def main(argv=None):
    """Command line: compute, print the report, save the figures; returns the result."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=".", help="output folder")
    parser.add_argument("--n-rpm", type=int, default=300, help="engine speeds, 150-3000 rpm")
    parser.add_argument(
        "--amplitude-mm", type=float, default=1.0, help="modal amplitude, mm (0: linear only)"
    )
    args = parser.parse_args(argv)
    result = study.compute(args.n_rpm, amplitude=args.amplitude_mm * 1e-3 or None)
    print("\n".join(study.report(result)))
    save_figures(study.plot(result), args.out)
    return result


if __name__ == "__main__":
    main()
