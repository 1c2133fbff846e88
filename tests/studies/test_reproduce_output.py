"""How ``reproduce`` writes its output: atomically, strict JSON, nothing lost on a re-run.

The in-process tests run two tiny stand-in studies (registered for the test only); the kill and
full-disk tests run ``--only linear_mount`` in a fresh interpreter (``_kill_scenarios.py``) that
forks one child per moment of death.
"""

import json
import math
import pathlib
import subprocess
import sys

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mountctl import cli
from mountctl.studies import registry
from mountctl.studies.rundir import DEPENDENCIES, MANIFEST

HERE = pathlib.Path(__file__).parent


def _study(name, value, *, fail=False):
    def run(ctx):
        fig = plt.figure(figsize=(1, 1))
        if fail:
            plt.close(fig)
            raise RuntimeError(f"{name} broke")
        ctx.publish({f"{name}.value": value}, {f"{name}.png": fig}, [f"![{name}]({name}.png)"])

    return registry.Analysis(name=name, title=f"Study {name}", run=run, order=1000)


@pytest.fixture
def fake(monkeypatch):
    """Register stand-in studies: ``fake(name, value, fail=False)``."""

    def add(name, value, fail=False):
        monkeypatch.setitem(registry._REGISTRY, name, _study(name, value, fail=fail))

    return add


def _read(out):
    return json.loads((out / "summary.json").read_text())


def test_only_carries_the_other_studies_over(tmp_path, fake):
    fake("fa", 1.0)
    fake("fb", 2.0)
    out = tmp_path / "out"
    registry.run_all(out, only=["fa", "fb"], progress=False)
    fake("fb", 3.0)
    registry.run_all(out, only=["fb"], progress=False)
    s = _read(out)
    assert s["fa"] == {"value": 1.0} and s["fb"] == {"value": 3.0}
    assert s["meta"]["studies"]["fa"]["carried_over"] is True
    assert s["meta"]["studies"]["fb"]["carried_over"] is False
    report = (out / "report.md").read_text()
    assert "## Study fa" in report and "](fa.png)" in report and "](fb.png)" in report
    assert (out / "fa.png").stat().st_size > 100
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no build folder left


def test_summary_records_the_run(tmp_path, fake):
    fake("fa", np.float64(1.5))
    out = tmp_path / "out"
    registry.run_all(out, quick=True, only=["fa"], progress=False)
    meta = _read(out)["meta"]
    assert set(meta["versions"]) == set(DEPENDENCIES) and meta["versions"]["numpy"]
    assert meta["quick"] is True and meta["wall_time_s"] >= 0 and meta["date"].startswith("20")
    assert meta["studies"]["fa"]["seconds"] >= 0


def test_non_finite_values_are_refused_at_record_time(tmp_path):
    ctx = registry.Context(out=tmp_path)
    with pytest.raises(ValueError, match=r"'a\.b'\[1\].*not a finite"):
        ctx.record("a.b", [1.0, math.nan])
    with pytest.raises(ValueError, match=r"'a\.c'.*inf"):
        ctx.record("a.c", np.float32("inf"))
    with pytest.raises(ValueError, match=r"'a\.d'.*complex"):
        ctx.record("a.d", 1j)
    with pytest.raises(ValueError, match=r"'a\.e'\['x'\]"):
        ctx.record("a.e", {"x": -math.inf})
    with pytest.raises(ValueError, match="summary key"):
        ctx.record("a..b", 1.0)
    assert ctx.summary == {}


def test_a_folder_that_is_not_a_mountctl_output_is_refused(tmp_path, fake):
    fake("fa", 1.0)
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match=r"not a mountctl output.*--force"):
        registry.run_all(tmp_path, only=["fa"], progress=False)
    assert (tmp_path / "notes.txt").read_text() == "mine"
    registry.run_all(tmp_path, only=["fa"], progress=False, force=True)
    assert not (tmp_path / "notes.txt").exists() and _read(tmp_path)["fa"]["value"] == 1.0


@pytest.mark.parametrize("out", ["", "   "])
def test_an_empty_out_is_an_error_before_any_study(out, fake, capsys):
    fake("fa", 1.0, fail=True)  # it would fail if it ran
    assert cli.main(["reproduce", "--out", out, "--only", "fa"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out" in err and "fa" not in err


def test_an_unwritable_out_is_an_error_before_any_study(tmp_path, fake, capsys):
    fake("fa", 1.0, fail=True)
    (tmp_path / "file").write_text("x")
    for out in (tmp_path / "file", tmp_path / "file" / "sub", tmp_path / "no" / "such"):
        assert cli.main(["reproduce", "--out", str(out), "--only", "fa"]) == 1
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and str(out) in err and "broke" not in err


def test_a_failing_study_keeps_the_previous_results_and_names_itself(tmp_path, fake, capsys):
    fake("fa", 1.0)
    fake("fb", 2.0)
    out = tmp_path / "out"
    registry.run_all(out, only=["fa", "fb"], progress=False)
    fake("fa", 5.0)
    fake("fb", 0.0, fail=True)
    assert cli.main(["reproduce", "--out", str(out), "--only", "fa", "fb", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err.strip().count("\n") == 0 and "'fb'" in err and "fb broke" in err
    s = _read(out)
    assert s["fa"]["value"] == 5.0 and s["fb"]["value"] == 2.0 and s["meta"]["failed"] == "fb"
    with pytest.raises(RuntimeError, match="fb broke"):
        cli.main(["reproduce", "--out", str(out), "--only", "fb", "--debug", "--quiet"])


def test_log_lines_and_quiet(tmp_path, fake, capsys):
    fake("fa", 1.0)
    assert cli.main(["reproduce", "--out", str(tmp_path / "o"), "--only", "fa"]) == 0
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2 and "fa done in" in lines[0] and str(tmp_path / "o") in lines[1]
    assert cli.main(["reproduce", "--out", str(tmp_path / "o"), "--only", "fa", "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_ctrl_c_is_one_line_and_exit_130(tmp_path, monkeypatch, capsys):
    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(registry, "run_all", interrupt)
    assert cli.main(["reproduce", "--out", str(tmp_path), "--quiet"]) == 130
    assert capsys.readouterr().err.strip() == "mountctl: interrupted"


@pytest.fixture(scope="module")
def killed(tmp_path_factory):
    base = tmp_path_factory.mktemp("kill")
    r = subprocess.run(
        [sys.executable, str(HERE / "_kill_scenarios.py"), str(base)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_sigkill_at_any_moment_leaves_the_old_or_the_new_run(killed):
    assert killed.pop("rerun_leftovers") == []
    bad = {k: v for k, v in killed.items() if v["state"] not in ("old", "new")}
    assert not bad, bad
    for step in ("in_savefig", "write1", "write2", "write3", "before_commit"):
        assert killed[step]["state"] == "old" and killed[step]["status"] == -9
    assert killed["after_exchange"]["state"] == "new"
    assert killed["completes"]["state"] == "new" and killed["completes"]["leftovers"] == []


@pytest.mark.parametrize("moment", ["sigint_savefig", "sigint_before_commit"])
def test_a_real_ctrl_c_is_one_line_exit_130_and_keeps_the_old_run(killed, moment):
    case = killed[moment]
    assert case["status"] == 130 and case["error"].strip() == "mountctl: interrupted"
    assert case["state"] == "old" and case["leftovers"] == []


def test_a_full_disk_keeps_the_old_summary_and_names_the_file(killed):
    fsize = killed["fsize"]
    assert fsize["state"] == "old" and fsize["status"] == 3
    assert "File too large" in fsize["error"] and "linear_dynamic_stiffness.png" in fsize["error"]
    assert fsize["error"].startswith("study 'linear_mount' failed: OSError: cannot write ")
    assert fsize["leftovers"] == []


def test_the_manifest_is_hidden_and_strict(tmp_path, fake):
    fake("fa", 1.0)
    registry.run_all(tmp_path, only=["fa"], progress=False)
    manifest = json.loads((tmp_path / MANIFEST).read_text())
    assert manifest["studies"]["fa"]["summary"] == {"fa.value": 1.0}
