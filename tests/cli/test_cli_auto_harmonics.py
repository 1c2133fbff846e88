"""``--harmonics auto`` on the command line: each point (speed, table row) balanced at its own
H, the same numbers as the library's ``harmonics="auto"``; anything else than a count or auto
is refused naming the option."""

import pathlib
import types
import warnings

import numpy as np
import pandas as pd
import pytest

import mountctl
from mountctl import cli
from mountctl.cli._options import harmonics_label
from mountctl.warnings import ModelValidityWarning

DATA = pathlib.Path(__file__).parents[2] / "analyses" / "data"
MOUNT, ENGINE = (str(DATA / f"yim2002_{n}.toml") for n in ("mount", "engine"))


def test_stiffness_auto_matches_the_library(tmp_path):
    out = tmp_path / "k.csv"
    argv = ["stiffness", MOUNT, "--amplitude", "0.1", "2", "--freq", "2:30:8"]
    assert cli.main([*argv, "--harmonics", "auto", "--csv", str(out), "--quiet"]) == 0
    table = pd.read_csv(out)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        ref = mountctl.dynamic_stiffness(
            mountctl.presets.yim2002_mount(), np.linspace(2, 30, 8), [1e-4, 2e-3], "auto"
        )
    assert len(np.unique(ref.point_harmonics)) > 1
    got = table["stiffness_n_per_mm"].to_numpy().reshape(2, 8)
    assert np.allclose(got, ref.magnitude / 1e3, rtol=1e-5)


def test_engine_auto_runs_each_speed_at_its_own_h(tmp_path):
    out = tmp_path / "e.csv"
    argv = ["engine", MOUNT, ENGINE, "--rpm", "300:3000:12", "--harmonics", "auto"]
    assert cli.main([*argv, "--csv", str(out), "--quiet"]) == 0
    assert len(pd.read_csv(out)) == 12


@pytest.mark.parametrize("value", ["1.5", "0", "automatic", "65"])
def test_a_harmonics_value_that_is_neither_a_count_nor_auto_is_refused(value, capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["stiffness", MOUNT, "--amplitude", "1", "--harmonics", value])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "--harmonics" in err and "or auto" in err and repr(value) in err


def test_the_title_says_auto_only_when_the_points_chose_their_h():
    fixed = types.SimpleNamespace(harmonics=3, point_harmonics=np.full(4, 3), truncation=None)
    auto = types.SimpleNamespace(
        harmonics=7, point_harmonics=np.array([3, 5, 7]), truncation=np.zeros(3)
    )
    assert harmonics_label(fixed) == "H = 3"
    assert harmonics_label(auto) == "H = 3-7 (auto)"
