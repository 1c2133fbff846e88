"""The default Jacobian method: exact where the sensitivities cover the model, else differences.

The exact sensitivities cover the paper's model (a quasi-steady track, flagged cavitation);
a mount with the vapour floor or the Womersley track is fitted and tuned by central
differences under ``jacobian="auto"``, and ``jacobian="exact"`` says why it cannot be used
before any solve.
"""

import dataclasses

import numpy as np
import pytest

from mountctl.design import LossPeakAt, tune_mount
from mountctl.identify import fit_mount
from mountctl.identify.residuals import resolve_jacobian
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness

MODELS = [{"cavitation": "model"}, {"track_flow": "unsteady"}]


@pytest.mark.parametrize("fields", MODELS)
def test_auto_takes_differences_where_the_exact_path_does_not_reach(fields):
    mount = dataclasses.replace(yim2002_mount(), **fields)
    assert resolve_jacobian("auto", mount, ["k_bulge"]) == "fd"
    assert resolve_jacobian("auto", yim2002_mount(), ["k_bulge"]) == "exact"
    field = next(iter(fields))
    with pytest.raises(ValueError, match=f"jacobian='exact' is not available: .*{field}"):
        resolve_jacobian("exact", mount, ["k_bulge"])
    with pytest.raises(ValueError, match="jacobian='exact' is not available"):
        tune_mount(
            mount, {"track_length": (0.08, 0.2)}, targets=[LossPeakAt(9.0, 1e-3)],
            jacobian="exact",
        )  # fmt: skip


def test_fit_of_a_cavitating_model_recovers_its_parameter_by_differences():
    truth = dataclasses.replace(yim2002_mount(friction=0.03), cavitation="model")
    f = np.linspace(6.0, 16.0, 6)
    res = dynamic_stiffness(truth, f, [2e-3], harmonics=1)
    assert res.cavitation.any()  # the floor acts on part of the data
    aa, ff = np.meshgrid(res.amplitude, res.freq, indexing="ij")
    data = StiffnessTable(ff.ravel(), aa.ravel(), res.magnitude.ravel(), res.loss_angle.ravel())
    start = dataclasses.replace(truth, k_bulge=1.3 * truth.k_bulge)
    fit = fit_mount(data, start, ["k_bulge"], harmonics=1)
    assert fit.jacobian_method == "fd" and fit.converged
    assert fit.mount.k_bulge == pytest.approx(truth.k_bulge, rel=1e-6)
