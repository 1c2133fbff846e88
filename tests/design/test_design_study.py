"""The design-study analysis at quick settings: the tuned 1 mm loss peak at 9 Hz."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "analyses" / "design_study.py"


@pytest.mark.slow
def test_design_study_quick(tmp_path):
    pytest.importorskip("distributed")
    spec = importlib.util.spec_from_file_location("design_study", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    res = mod.main(["--quick", "--out", str(tmp_path)])
    assert abs(res["fit"].mount.k_rubber / 393e3 - 1) < 0.03
    assert res["tune"].feasible and abs(res["tune"].checks[0].value - 9.0) < 0.1
    f = res["table"]["peak_freq_hz"]
    assert len(f) == 40 and not (res["table"]["error"] != "").any()
    assert 8.3 < np.median(f) < 9.7 and np.ptp(f) > 0.05
    assert sorted(p.name for p in tmp_path.glob("*.png")) == [
        "design_fit.png",
        "design_spread.png",
        "design_tune.png",
    ]
