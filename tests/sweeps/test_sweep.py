"""Sweeps: designs, order, errors as rows, resumable journals, chunking by measured overhead,
and the same sweep on a process pool and on a dask LocalCluster of two workers."""

import functools
import json
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pandas as pd
import pytest

from mountctl._atomic import write_csv
from mountctl.mount.presets import yim2002_mount
from mountctl.sweeps import grid, latin_hypercube, loss_peak, monte_carlo, sweep

BASE = yim2002_mount()
PEAK = functools.partial(loss_peak, points=41)  # linear response: fast
CALLS = []


def _counting(design):
    CALLS.append(design["x"])
    if design["x"] == 2.0:
        raise ValueError("x = 2 is not allowed")
    return {"y": design["x"] ** 2}


def test_design_helpers():
    g = grid(BASE, {"k_rubber": (3e5, 5e5), "track_length": (0.1, 0.15)}, 3)
    assert len(g) == 9 and g[1].track_length == 0.125 and g[3].k_rubber == 4e5
    lhs = latin_hypercube(BASE, {"k_rubber": (3e5, 5e5)}, 10, seed=1)
    strata = np.sort(np.floor((np.array([d.k_rubber for d in lhs]) - 3e5) / 2e4))
    assert strata.tolist() == list(range(10))  # one design in each tenth
    mc = monte_carlo(BASE, {"k_rubber": 0.05}, 50, seed=3)
    k = np.array([d.k_rubber for d in mc])
    assert np.all(abs(k / BASE.k_rubber - 1) <= 0.05) and k.std() > 0
    assert monte_carlo(BASE, {"k_rubber": 0.05}, 5, seed=3) == mc[:5]
    with pytest.raises(ValueError, match="no field 'k_rubbr'"):
        grid(BASE, {"k_rubbr": (1, 2)}, 2)


def test_serial_sweep_keeps_order_and_turns_errors_into_rows(tmp_path):
    designs = grid(None, {"x": (0.0, 4.0)}, 5)
    table = sweep(_counting, designs, progress=False)
    assert isinstance(table, pd.DataFrame) and len(table) == 5
    np.testing.assert_array_equal(table["x"], [0, 1, 2, 3, 4])
    assert np.isnan(table["y"][2]) and table["y"][3] == 9.0
    assert (
        table["error"][2] == "ValueError: x = 2 is not allowed"
        and (table["error"] != "").sum() == 1
    )
    text = write_csv(tmp_path / "t.csv", table).read_text().splitlines()  # atomic
    assert text[0] == "index,key,x,y,error" and text[3].endswith(
        "nan,ValueError: x = 2 is not allowed"
    )
    with pytest.raises(KeyError, match="'z'"):
        table["z"]


def test_resume_runs_only_the_missing_designs(tmp_path):
    journal = tmp_path / "sweep.jsonl"
    designs = grid(None, {"x": (0.0, 7.0)}, 8)
    CALLS.clear()
    sweep(_counting, designs[:5], path=journal, chunk_size=2, progress=False)  # "interrupted"
    assert len(journal.read_text().splitlines()) == 1 + 5  # the study's header, the rows
    CALLS.clear()
    logged = []
    table = sweep(
        _counting, designs, path=journal, chunk_size=2, progress=lambda *a: logged.append(a)
    )
    assert sorted(CALLS) == [5.0, 6.0, 7.0] and logged[-1][:2] == (3, 3)
    np.testing.assert_array_equal(table["y"][[0, 1, 3, 7]], [0.0, 1.0, 9.0, 49.0])
    rows = [json.loads(r) for r in journal.read_text().splitlines()[1:]]
    assert [r["index"] for r in rows].count(2) == 1
    assert next(r for r in rows if r["index"] == 2)["error"].startswith("ValueError")
    # a changed design at the same index is run again (its hash differs)
    CALLS.clear()
    sweep(_counting, [{"x": 10.0}, *designs[1:]], path=journal, progress=False)
    assert CALLS == [10.0]


def test_process_pool_matches_serial_and_keeps_overhead_small():
    designs = monte_carlo(BASE, {"k_rubber": 0.05, "track_length": 0.05}, 160, seed=0)
    designs.append("not a mount")
    serial = sweep(PEAK, designs, progress=False)
    with ProcessPoolExecutor(2) as pool:
        table = sweep(PEAK, designs, pool, progress=False)
    np.testing.assert_allclose(table["peak_freq_hz"][:-1], serial["peak_freq_hz"][:-1])
    assert "ValueError" in table["error"].iloc[-1] and "not a mount" in table["error"].iloc[-1]
    assert table.attrs["chunk_size"] > 1 and table.attrs["overhead_share"] < 0.1 + 1e-9
    assert 9 < np.nanmean(table["peak_freq_hz"]) < 13


def _dask_sweep(processes):
    distributed = pytest.importorskip("distributed")
    designs = monte_carlo(BASE, {"k_bulge": 0.05}, 16, seed=1)
    with (
        distributed.LocalCluster(
            n_workers=2, processes=processes, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        table = sweep(PEAK, designs, client.get_executor(), progress=False)
    serial = sweep(PEAK, designs, progress=False)
    np.testing.assert_allclose(table["peak_loss_angle_deg"], serial["peak_loss_angle_deg"])
    assert not (table["error"] != "").any() and len(table) == 16


@pytest.mark.slow
def test_dask_local_cluster_of_two_worker_processes():
    _dask_sweep(processes=True)


def test_dask_local_cluster_of_two_worker_threads():
    _dask_sweep(processes=False)
