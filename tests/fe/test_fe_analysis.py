"""The FE analysis script (paper Tables 1-2, Figs. 2-3), at coarse settings."""

import dataclasses
import importlib.util
import pathlib

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mountctl.studies import rubber_fe

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_rubber_fe_script(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("rubber_fe", ROOT / "analyses" / "rubber_fe.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    res = script.main(["--out", str(tmp_path), "--mesh-size", "0.004", "--n-freq", "20"])
    plt.close("all")
    assert isinstance(res, rubber_fe.RubberFEResult) and res.convergence is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.fe = None
    fe = res.fe
    # headline: Table 1's material on the default shape gives Table 2 (coarse mesh: 1 %)
    assert fe.vertical.storage_stiffness == pytest.approx(393e3, rel=0.01)
    assert fe.bulge.storage_stiffness == pytest.approx(110e3, rel=0.01)
    assert fe.horizontal.storage_stiffness == pytest.approx(116e3, rel=0.01)
    assert fe.chamber_area == pytest.approx(1250e-6, rel=0.01)
    assert res.fe_mount.fluid_resonance_hz == pytest.approx(11.11, abs=0.1)
    assert "vertical stiffness" in capsys.readouterr().out
    for name in rubber_fe.FIGURES:
        assert (tmp_path / name).stat().st_size > 1000


def test_convergence_extrapolates_a_known_rate(monkeypatch):
    # Richardson on the exact sequence v(h) = v0 + c h^2 returns v0 and the rate 2
    class Fake:
        def __init__(self, h):
            self.vertical = self.bulge = self.horizontal = self
            self.storage_stiffness = 4e5 + 1e9 * h**2
            self.chamber_area = 1.25e-3 - 0.1 * h**2
            self.n_dofs = int(1 / h)

    monkeypatch.setattr(
        rubber_fe, "main_rubber_stiffness", lambda *a, mesh_size, **k: Fake(mesh_size)
    )
    conv = rubber_fe.convergence((0.004, 0.002, 0.001))
    np.testing.assert_allclose(conv.rate, 2.0)
    np.testing.assert_allclose(conv.extrapolated, [4e5, 4e5, 4e5, 1.25e-3])
    assert "Richardson" in rubber_fe._convergence_table(conv)
