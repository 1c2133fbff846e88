"""The active-mount study and its script at quick settings: the headline results."""

from __future__ import annotations

import importlib.util
import pathlib

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mountctl.studies import active_mount

ROOT = pathlib.Path(__file__).parents[2]


def test_script_writes_the_figures_and_the_headlines_hold(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location(
        "active_mount_script", ROOT / "analyses" / "active_mount.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    res = mod.main(["--out", str(tmp_path), "--quick"])
    plt.close("all")
    assert all((tmp_path / f).stat().st_size > 1000 for f in active_mount.FIGURES)
    text = capsys.readouterr().out
    assert "Assumed parameters" in text and "700 mm^2" in text and "20 N/A" in text
    s = active_mount.summary(res)
    # the bypass softens the mount at idle; the active mount cancels the order
    assert (
        s["active_mount.force_900rpm_n.switchable"]
        < 0.5 * s["active_mount.force_900rpm_n.passive"]
    )
    assert (
        s["active_mount.force_3000rpm_n.active"] < 1e-6 * s["active_mount.force_3000rpm_n.passive"]
    )
    assert s["active_mount.run_up.reduction_db_median"] > 20
    # past 90 deg no step converges; each run's verdict (from its error) agrees with the
    # exact loop's bound, and a diverged run ends far above the uncontrolled error
    assert np.all(res.step_bound[:, res.estimate_phase > 90] == 0)
    assert [v == "converged" for _, ph, v, _ in res.trials] == [
        ph < 90 for _, ph, _, _ in res.trials
    ]
    assert all(r > 1 for _, ph, v, r in res.trials if ph > 90)
    # the nonlinear track changes the closed-loop stiffness the linear design promised
    lin, amp = res.stiffness
    assert np.abs(amp.closed[1]).max() < 0.8 * np.abs(lin.closed[0]).max()
    # in the quarter car the body no longer sees the order
    body = s["active_mount.body_wk_3000rpm_m_s2.active"]
    assert body < 1e-9 * s["active_mount.body_wk_3000rpm_m_s2.passive"]
    # the full vehicle: the filter cancels the order at the mounts below the rail; the road
    # dominates the comfort figure; the switch's transient is reported at 1000 rpm
    veh = res.vehicle
    m = f"a_body_mount_{veh.mounts[0]}"
    assert veh.orders["FxLMS"].amplitude(m)[0] < 1e-9 * veh.orders["passive"].amplitude(m)[0]
    assert s["active_mount.vehicle.fxlms_rail_from_rpm"] > 800.0
    assert veh.roads["passive"].body_wk > 0.9 * veh.comfort["passive"].max()
    assert s["active_mount.switch.rpm"] == [pytest.approx(1000.0, abs=1.0)]
    assert "Full vehicle over the rough road" in text and "Switching in the time domain" in text
