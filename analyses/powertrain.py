"""Study: the paper's powertrain (Table 4) on three mounts: modes and engine response.

Run ``python analyses/powertrain.py --out DIR``. Builds the 225 kg powertrain of Table 4 on
the default transverse front-wheel-drive layout of three Table 2 mounts, prints its six modes
with the kinetic-energy distribution for rubber and for hydraulic mounts, the torque roll axis,
and the second-order mount forces against engine speed, and saves two figures.

Headline check: each mount carries a third of the powertrain, Table 3's 75 kg, so the heave
mode on rubber mounts is the paper's single-mount resonance sqrt(K_r / M_en) / 2 pi = 11.52 Hz,
and Table 4's crank train gives Table 3's reciprocating mass 1.67 kg.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

import mountctl
from mountctl import powertrain as ptm


def compute(n_rpm: int = 300):
    """Modes and the order-2 forced response, rubber and hydraulic mounts."""
    rpm = np.linspace(150.0, 3000.0, n_rpm)
    out = {"rpm": rpm}
    for kind in ("rubber", "hydraulic"):
        pt = ptm.yim2002_powertrain(kind)
        out[kind] = {
            "powertrain": pt,
            "modes": pt.modes(),
            "response": pt.forced_response(rpm, ptm.engine_excitation(pt, orders=(2,))),
        }
    pt = out["rubber"]["powertrain"]
    mount = mountctl.presets.yim2002_rubber_mount()
    engine = mountctl.presets.yim2002_engine()
    out["single_mount_hz"] = math.sqrt(mount.k_rubber / engine.mass) / (2 * math.pi)
    out["reciprocating_mass_kg"] = pt.crank_train.reciprocating_mass
    out["static_load_kg"] = pt.static_deflection(9.81)[1][:, 2] / 9.81
    modes = out["rubber"]["modes"]
    out["heave_hz"] = float(modes.frequencies[modes.dominant.index("z")])
    return out


def plot(data):
    """Energy distributions and order-2 axial mount forces; returns (fig1, fig2)."""
    import matplotlib.pyplot as plt

    fig1, axs = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    for ax, kind in zip(axs, ("rubber", "hydraulic"), strict=True):
        ptm.energy_plot(data[kind]["modes"], ax, title=f"{kind} mounts")
    fig2, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    for kind, style in (("rubber", "-"), ("hydraulic", "--")):
        ptm.forced_response_plot(data[kind]["response"], ax, label=kind, ls=style)
    return fig1, fig2


def main(argv=None):
    """Command line: compute, print the mode tables and headline numbers, save the figures."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default=".", help="output folder")
    p.add_argument("--n-rpm", type=int, default=300)
    args = p.parse_args(argv)
    data = compute(args.n_rpm)
    for kind in ("rubber", "hydraulic"):
        print(f"{kind} mounts:\n{data[kind]['modes'].table()}")
    tra = data["hydraulic"]["modes"].torque_roll_axis
    print(f"torque roll axis       = ({tra[0]:+.3f}, {tra[1]:+.3f}, {tra[2]:+.3f})")
    print(f"static load per mount  = {np.round(data['static_load_kg'], 2).tolist()} kg")
    print(f"heave, rubber mounts   = {data['heave_hz']:.2f} Hz "
          f"(single 75 kg mount: {data['single_mount_hz']:.2f} Hz)")  # fmt: skip
    print(f"reciprocating mass M_p = {data['reciprocating_mass_kg']:.3f} kg (Table 3: 1.67)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig1, fig2 = plot(data)
    fig1.savefig(out / "powertrain_energy.png", dpi=120)
    fig2.savefig(out / "powertrain_mount_force.png", dpi=120)
    return data


if __name__ == "__main__":
    import matplotlib

    matplotlib.use("Agg")
    main()
