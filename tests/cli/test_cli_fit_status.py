"""``mountctl fit`` exits 1 when the fit fails to describe the data (its files written all the
same), 0 when it does: a script or CI job can tell a failed fit."""

import dataclasses

import numpy as np
import pandas as pd

from mountctl import cli, dynamic_stiffness
from mountctl.presets import yim2002_mount

MOUNT = "analyses/data/yim2002_mount.toml"


def _table(path, track_scale=1.0):
    f = np.linspace(2.0, 30.0, 15)
    m = yim2002_mount()
    k = dynamic_stiffness(dataclasses.replace(m, track_length=track_scale * m.track_length), f)
    pd.DataFrame(
        {
            "freq_hz": f,
            "amplitude_mm": 0.0,
            "stiffness_n_per_mm": k.magnitude[0] / 1e3,
            "loss_angle_deg": k.loss_angle[0],
        }
    ).to_csv(path, index=False)


def test_a_fit_that_describes_the_data_exits_0(tmp_path, monkeypatch):
    monkeypatch.chdir(cli.__file__.rsplit("/mountctl/", 1)[0])
    _table(tmp_path / "good.csv")
    argv = ["fit", str(tmp_path / "good.csv"), "--initial", MOUNT, "--free", "k_rubber"]
    assert cli.main([*argv, "--out", str(tmp_path / "a"), "--quiet", "--harmonics", "1"]) == 0


def test_a_fit_that_misses_the_data_exits_1_and_writes_its_files(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(cli.__file__.rsplit("/mountctl/", 1)[0])
    _table(tmp_path / "other.csv", track_scale=1.5)  # a track k_rubber alone cannot mimic
    argv = ["fit", str(tmp_path / "other.csv"), "--initial", MOUNT, "--free", "k_rubber"]
    status = cli.main([*argv, "--out", str(tmp_path / "b"), "--quiet", "--harmonics", "1"])
    assert status == 1
    assert "misses the data" in capsys.readouterr().err
    assert {p.name for p in (tmp_path / "b").iterdir()} >= {"mount.toml", "report.md", "fit.png"}
