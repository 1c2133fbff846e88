"""The fit's figure crosses out the measured points where the fitted mount cavitates."""

import matplotlib
import numpy as np

matplotlib.use("Agg")

import matplotlib.pyplot as plt

from mountctl.identify import fit_mount, fit_plot
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness


def test_fit_plot_crosses_out_the_cavitating_points():
    truth = yim2002_mount()
    freq, amps = np.linspace(4.0, 16.0, 7), [0.2e-3, 2e-3]
    res = dynamic_stiffness(truth, freq, amps, harmonics=3)
    a, f = np.meshgrid(res.amplitude, res.freq, indexing="ij")
    data = StiffnessTable(f.ravel(), a.ravel(), res.magnitude.ravel(), res.loss_angle.ravel())
    fit = fit_mount(data, truth, ["k_rubber"], harmonics=3)
    # the 2 mm row cavitates near the track resonance (p_min below the vapour pressure), 0.2 mm not
    assert res.cavitation[1].any() and not res.cavitation[0].any()
    axes = fit_plot(fit, points=20)
    for ax, y in zip(axes, (res.magnitude[1] / 1e3, res.loss_angle[1]), strict=True):
        crosses = [ln for ln in ax.lines if ln.get_marker() == "x" and len(ln.get_xdata())]
        assert len(crosses) == 1
        np.testing.assert_allclose(crosses[0].get_xdata(), freq[res.cavitation[1]])
        np.testing.assert_allclose(crosses[0].get_ydata(), y[res.cavitation[1]], rtol=1e-9)
    labels = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert "fitted mount cavitates" in labels
    plt.close("all")
