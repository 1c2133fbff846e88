"""``mountctl fit``, ``tune`` and ``sweep`` in-process, on the example data and tiny settings."""

from __future__ import annotations

import argparse
import csv
import dataclasses
from pathlib import Path
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pandas as pd
import pytest

from mountctl.cli import main
from mountctl.cli.fit import _report
from mountctl.cli.sweep import _report as sweep_report
from mountctl.identify import BoundWarning, fit_mount
from mountctl.io import StiffnessTable, load_toml
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness

DATA = Path(__file__).resolve().parents[2] / "analyses" / "data"
MOUNT = DATA / "yim2002_mount.toml"


def _rows(path: Path) -> list:
    with path.open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _spec(tmp_path, body: str) -> Path:
    p = tmp_path / "spec.toml"
    p.write_text(f'initial = "{MOUNT.as_posix()}"\n' + body, encoding="utf-8")
    return p


def test_fit_writes_mount_residuals_plot_report(tmp_path, capsys):
    out = tmp_path / "fit"
    args = ["fit", str(DATA / "yim2002_measured.csv"), "--initial", str(MOUNT)]
    rc = main([*args, "--free", "k_rubber,k_bulge", "--out", str(out), "--harmonics", "1"])
    assert rc == 0
    assert sorted(p.name for p in out.iterdir()) == [
        "fit.png",
        "mount.toml",
        "report.md",
        "residuals.csv",
    ]
    fitted = load_toml(out / "mount.toml")
    assert abs(fitted.k_rubber / 393e3 - 1) < 0.02 and abs(fitted.k_bulge / 110e3 - 1) < 0.05
    rows = _rows(out / "residuals.csv")
    assert len(rows) == 60 and "residual_loss_angle_deg" in rows[0]
    assert "k_bulge" in (out / "report.md").read_text()
    err = capsys.readouterr().err
    assert "mountctl fit: fitted k_rubber, k_bulge" in err
    # the points where the fitted mount cavitates: one note, a column, no raw warning
    cav = [r["cavitation"] == "1" for r in rows]
    assert any(cav) and f"cavitates at {sum(cav)} of 60 points" in err
    assert "CavitationWarning" not in err and ".py:" not in err
    # the plain mount's orbits are stable at every row (largest multiplier below 1)
    assert all(r["stable"] == "1" for r in rows) and "unstable" not in err
    assert all(0.0 < float(r["max_multiplier"]) < 1.0 for r in rows if r["amplitude_mm"] != "0")


def test_sweep_report_counts_unstable_designs_and_model_limits():
    table = pd.DataFrame({
        "peak_freq_hz": [10.0, 11.0, np.nan], "error": ["", "", "boom"],
        "cavitation": [False, True, None], "stable": [1, 0, None],
        "model_limits": ["stroke", "womersley;stroke", None],
    })  # fmt: skip
    table.attrs["chunk_size"] = 1
    spec = SimpleNamespace(source="spec.toml", sweep={"method": "grid"})
    text = sweep_report(table, spec, 1.0)
    assert "unstable periodic orbit on the band: 1 of 3" in text
    assert (
        "stroke limit on the band: 2 of 3" in text
        and "womersley limit on the band: 1 of 3" in text
    )


@pytest.mark.filterwarnings("default")  # shown, as outside the test suite
def test_a_warning_is_one_line_without_its_source(tmp_path, capsys):
    text = MOUNT.read_text(encoding="utf-8").replace("track_length = 0.125", "track_length = 125")
    assert "track_length = 125" in text
    mm = tmp_path / "mm.toml"
    mm.write_text(text, encoding="utf-8")
    main(["stiffness", str(mm), "--freq", "5:10:2", "--quiet"])
    lines = [ln for ln in capsys.readouterr().err.splitlines() if "warning" in ln]
    assert lines and all(ln.startswith("mountctl: warning: ") for ln in lines)
    assert "track_length" in lines[0] and ".py" not in lines[0]


def test_fit_quiet_and_bad_free(tmp_path, capsys):
    args = ["fit", str(DATA / "yim2002_measured.csv"), "--initial", str(MOUNT), "--quiet"]
    assert main([*args, "--free", "k_nothing", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "k_nothing" in err


def test_tune_spec_meets_target(tmp_path, capsys):
    spec = _spec(
        tmp_path,
        '[design]\ntrack_length = [0.08, 0.2]\n[[target]]\nkind = "loss_peak_at"\nfreq = 10.0\n',
    )
    out = tmp_path / "tuned"
    assert main(["tune", str(spec), "--out", str(out)]) == 0
    tuned = load_toml(out / "mount.toml")
    assert tuned.track_length > yim2002_mount().track_length  # longer track, lower peak
    assert (out / "tune.png").stat().st_size > 0
    assert "met" in (out / "report.md").read_text()
    assert "loss peak at 10.0" in capsys.readouterr().err


def test_tune_infeasible_names_target(tmp_path, capsys):
    body = (
        "[design]\ntrack_length = [0.1, 0.16]\n"
        '[[target]]\nkind = "loss_peak_at"\nfreq = 10.0\n'
        '[[target]]\nkind = "stiffness_below"\nfreq = 10.0\namplitude = 0.0\nbound = 2e5\n'
    )
    rc = main(["tune", str(_spec(tmp_path, body)), "--out", str(tmp_path / "t"), "--quiet"])
    assert rc == 1
    err = capsys.readouterr().err
    assert "no design meets the targets: 2 of 2 targets missed" in err and "StiffnessBelow" in err


def test_example_tune_spec_reads():
    from mountctl.design.spec import load_spec

    spec = load_spec(DATA / "tune_spec.toml")
    assert spec.targets[0].amplitude == 1e-3 and spec.harmonics == 3
    sweep = load_spec(DATA / "sweep_spec.toml")
    assert sweep.sweep["method"] == "monte_carlo" and len(sweep.designs()) == sweep.sweep["n"]


def test_sweep_serial_and_pool(tmp_path, capsys):
    spec = DATA / "sweep_spec.toml"
    out = tmp_path / "s"
    assert main(["sweep", str(spec), "--out", str(out), "--n", "4", "--chunk-size", "2"]) == 0
    err = capsys.readouterr().err
    assert err.count("designs,") == 2  # one line per finished chunk
    rows = _rows(out / "sweep.csv")
    assert len(rows) == 4 and all(7.5 < float(r["peak_freq_hz"]) < 9.5 for r in rows)
    # each design's cavitation is a column (0/1) and the report counts the designs
    assert {float(r["cavitation"]) for r in rows} <= {0.0, 1.0} and "cavitation_from_hz" in rows[0]
    assert "cavitates on the band" in (out / "report.md").read_text()
    pool = tmp_path / "p"
    assert (
        main(["sweep", str(spec), "--out", str(pool), "--n", "4", "--workers", "2", "--quiet"])
        == 0
    )
    assert capsys.readouterr().err == ""
    again = _rows(pool / "sweep.csv")
    assert [r["peak_freq_hz"] for r in again] == [r["peak_freq_hz"] for r in rows]


def _dask_cli(tmp_path, processes):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, processes=processes, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        spec = DATA / "sweep_spec.toml"
        out = tmp_path / "d"
        args = ["sweep", str(spec), "--out", str(out), "--n", "4", "--quiet"]
        assert main([*args, "--scheduler", cluster.scheduler_address]) == 0
    rows = _rows(out / "sweep.csv")
    assert len(rows) == 4 and not any(r["error"] for r in rows)


# distributed may leave a socket of its in-process scheduler to the garbage collector
_DASK_SOCKETS = (
    pytest.mark.filterwarnings("ignore::ResourceWarning"),
    pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning"),
)


@_DASK_SOCKETS[0]
@_DASK_SOCKETS[1]
def test_sweep_on_dask_scheduler_threads(tmp_path):
    _dask_cli(tmp_path, processes=False)


@pytest.mark.slow
@_DASK_SOCKETS[0]
@_DASK_SOCKETS[1]
def test_sweep_on_dask_scheduler_processes(tmp_path):
    _dask_cli(tmp_path, processes=True)


def test_sweep_refuses_the_journal_of_another_spec_and_resumes_its_own(tmp_path, capsys):
    text = (DATA / "sweep_spec.toml").read_text(encoding="utf-8")
    text = text.replace('initial = "yim2002_mount.toml"', f'initial = "{MOUNT.as_posix()}"')
    first = tmp_path / "a.toml"
    first.write_text(text, encoding="utf-8")
    out = tmp_path / "s"
    args = ["--out", str(out), "--chunk-size", "2", "--quiet"]
    assert main(["sweep", str(first), *args, "--n", "4"]) == 0
    journal = out / "journal.jsonl"
    before = journal.read_text(encoding="utf-8")
    table = (out / "sweep.csv").read_text(encoding="utf-8")
    old_rows = _rows(out / "sweep.csv")
    assert len(before.splitlines()) == 1 + 4  # the study's header, one row per design
    # the same study at 2 mm instead of 1 mm: the 1 mm rows must not be reported for it
    other = tmp_path / "b.toml"
    other.write_text(text.replace("amplitude = 1e-3", "amplitude = 2e-3"), encoding="utf-8")
    assert "amplitude = 2e-3" in other.read_text(encoding="utf-8")
    capsys.readouterr()
    assert main(["sweep", str(other), *args, "--n", "4"]) == 1
    err = capsys.readouterr().err
    assert "another study" in err and str(journal) in err and "amplitude=0.002" in err
    assert journal.read_text(encoding="utf-8") == before
    assert (out / "sweep.csv").read_text(encoding="utf-8") == table
    # the same spec (another file, other comments, another n) resumes: 2 new rows only
    same = tmp_path / "c.toml"
    same.write_text(text.replace("# designs", "# more designs"), encoding="utf-8")
    assert main(["sweep", str(same), *args, "--n", "6"]) == 0
    lines = journal.read_text(encoding="utf-8").splitlines()
    assert lines[: len(before.splitlines())] == before.splitlines() and len(lines) == 1 + 6
    assert _rows(out / "sweep.csv")[:4] == old_rows


def test_fit_report_names_a_parameter_on_its_bound():
    m = yim2002_mount()
    f = np.linspace(2.0, 30.0, 8)
    k = dynamic_stiffness(m, f)
    data = StiffnessTable(f, 0 * f, k.magnitude[0], k.loss_angle[0])
    start = dataclasses.replace(m, k_rubber=3e5)
    with pytest.warns(BoundWarning, match="k_rubber"):
        fit = fit_mount(data, start, ["k_rubber", "k_bulge"], bounds={"k_rubber": (2e5, 3.5e5)})
    text = _report(fit, argparse.Namespace(data="d.csv", initial="m.toml"))
    assert "| k_rubber | N/m | 300000 | 350000 | none: on a bound |" in text
    assert "On a bound" in text and "k_rubber." in text
