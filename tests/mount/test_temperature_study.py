"""The beyond-paper temperature study at coarse settings: its keys, its figure and its physics
(colder: a stiffer rubber and a more viscous fill; the hot mount's fill is the least damped)."""

import matplotlib

from mountctl.studies.beyond_paper import temperature as study

matplotlib.use("Agg")


def test_temperature_study_quick():
    res = study.compute(quick=True)
    s = study.summary(res)
    assert all(k.startswith("beyond_paper.temperature.") for k in s)
    visc = [s[f"beyond_paper.temperature.{t:g}C.viscosity_m2_s"] for t in study.TEMPERATURES]
    assert visc[0] > visc[1] > visc[2]
    assert res.stiffness_10hz[0] > res.stiffness_10hz[1] > res.stiffness_10hz[2]
    assert res.peak_loss_angle[2] > res.peak_loss_angle[1]  # less viscous: a sharper resonance
    assert set(study.plot(res)) == set(study.FIGURES)
    assert "## Temperature" in study.report(res)[0]
