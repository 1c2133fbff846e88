"""The FE analysis script and the registered study, at coarse settings."""

import importlib.util
import json
import pathlib

import pytest

from mountctl import cli

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analyses" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_rubber_fe_script(tmp_path, capsys):
    import matplotlib.pyplot as plt

    data = _load("rubber_fe").main(
        ["--out", str(tmp_path), "--mesh-size", "0.004", "--n-freq", "20"]
    )
    res = data["rubber"]
    # headline: Table 1's material on the default shape gives Table 2 (coarse mesh: 1 %)
    assert res.vertical.storage_stiffness == pytest.approx(393e3, rel=0.01)
    assert res.bulge.storage_stiffness == pytest.approx(110e3, rel=0.01)
    assert res.horizontal.storage_stiffness == pytest.approx(116e3, rel=0.01)
    assert res.chamber_area == pytest.approx(1250e-6, rel=0.01)
    assert data["fe_mount"].fluid_resonance_hz == pytest.approx(11.11, abs=0.1)
    assert "vertical" in capsys.readouterr().out
    for name in ("mesh", "deformed", "mount_stiffness"):
        assert (tmp_path / f"rubber_fe_{name}.png").stat().st_size > 1000
    plt.close("all")


def test_rubber_fe_study_quick(tmp_path):
    assert cli.main(["reproduce", "--out", str(tmp_path), "--quick", "--only", "rubber_fe"]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())["rubber_fe"]
    for case, k in (("vertical", 393e3), ("bulge", 110e3), ("horizontal", 116e3)):
        assert s[case]["stiffness_n_per_m"] == pytest.approx(k, rel=5e-3)
        assert s[case]["loss_factor"] == pytest.approx(0.08, abs=1e-12)
    assert s["chamber_area_m2"] == pytest.approx(1250e-6, rel=5e-3)
    report = (tmp_path / "report.md").read_text()
    assert "0.077" in report and "rubber_fe_deformed.png" in report
