"""to_csv of the engine, powertrain and FE results (read back with csv), and to_frd."""

import csv
import math

import control as ct
import numpy as np
import pytest

from mountctl import fe
from mountctl.engine.on_mount import engine_response
from mountctl.fe import MainRubber, RubberMaterial
from mountctl.powertrain import order_response, yim2002_powertrain
from mountctl.presets import yim2002_engine, yim2002_mount, yim2002_rubber_mount
from mountctl.warnings import limits_expected


def _read(path):
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    text = "model_limits"  # the kinds of model limit a point passes (per mount), as text
    return {
        h: np.array([r[k] if h.startswith(text) else float(r[k]) for r in body])
        for k, h in enumerate(header)
    }


def test_engine_response_csv(tmp_path):
    with limits_expected():
        res = engine_response(yim2002_mount(), yim2002_engine(), [300.0, 400.0, 3000.0])
    cols = _read(res.to_csv(tmp_path / "engine.csv"))
    assert list(cols) == [
        "rpm", "freq_hz", "displacement_mm", "force_n", "chamber_pressure_kpa",
        "min_pressure_kpa", "cavitation", "model_limits", "stable", "max_multiplier",
        "harmonics",
    ]  # fmt: skip
    np.testing.assert_array_equal(cols["stable"], res.stable.astype(float))
    np.testing.assert_array_equal(cols["max_multiplier"], np.abs(res.floquet_multipliers[:, 0]))
    np.testing.assert_array_equal(cols["harmonics"], [1, 1, 1])
    passed = [";".join(k for k, m in res.validity.items() if k != "cavitation" and m[i])
              for i in range(res.rpm.size)]  # fmt: skip
    assert list(cols["model_limits"]) == passed and any(passed)
    np.testing.assert_array_equal(cols["rpm"], res.rpm)
    np.testing.assert_array_equal(cols["freq_hz"], res.frequency)
    np.testing.assert_array_equal(cols["displacement_mm"], 1e3 * res.displacement)
    np.testing.assert_array_equal(cols["force_n"], res.transmitted_force)
    np.testing.assert_array_equal(cols["chamber_pressure_kpa"], 1e-3 * res.chamber_pressure)
    np.testing.assert_array_equal(cols["min_pressure_kpa"], 1e-3 * res.min_pressure)
    np.testing.assert_array_equal(cols["cavitation"], res.cavitation.astype(float))


def test_engine_response_csv_with_harmonics_auto_and_on_a_rubber_mount(tmp_path):
    """Each speed's own H and its truncation under harmonics="auto"; a rubber mount's linear
    response has no multiplier, so no stable or max_multiplier column (not a column of NaN)."""
    with limits_expected():
        res = engine_response(yim2002_mount(), yim2002_engine(), [300.0, 3000.0], "auto")
    cols = _read(res.to_csv(tmp_path / "auto.csv"))
    assert list(cols)[-4:] == ["stable", "max_multiplier", "harmonics", "truncation"]
    np.testing.assert_array_equal(cols["harmonics"], res.point_harmonics)
    assert np.unique(res.point_harmonics).size == 2  # the speeds took their own H
    np.testing.assert_array_equal(cols["truncation"], res.truncation)
    np.testing.assert_array_equal(cols["max_multiplier"], np.abs(res.floquet_multipliers[:, 0]))
    lo, hi = res.point_harmonics.min(), res.point_harmonics.max()
    assert f"harmonics auto ({lo}-{hi})" in repr(res)
    assert f"(largest multiplier {np.abs(res.floquet_multipliers[:, 0]).max():.3g})" in repr(res)
    rubber = engine_response(yim2002_rubber_mount(), yim2002_engine(), [300.0, 3000.0], 3)
    cols = _read(rubber.to_csv(tmp_path / "rubber.csv"))
    assert "stable" not in cols and "max_multiplier" not in cols and "truncation" not in cols
    np.testing.assert_array_equal(cols["harmonics"], [3, 3])
    assert rubber.stable.all() and np.isnan(rubber.max_multiplier).all()
    assert "harmonics=3," in repr(rubber) and "multiplier" not in repr(rubber)


@pytest.fixture(scope="module")
def forced():
    return order_response(yim2002_powertrain(), np.linspace(600.0, 3000.0, 7))


def test_forced_response_csv(tmp_path, forced):
    res = forced
    cols = _read(res.to_csv(tmp_path / "forced.csv"))
    n_o, n_r = res.freq.shape
    assert len(cols["rpm"]) == n_o * n_r
    np.testing.assert_array_equal(cols["order"], np.repeat(res.orders, n_r))
    np.testing.assert_array_equal(cols["rpm"], np.tile(res.rpm, n_o))
    np.testing.assert_array_equal(cols["freq_hz"], res.freq.ravel())
    for j, (c, unit) in enumerate(
        zip(["x", "y", "z", "rx", "ry", "rz"], "mmm" + "r" * 3, strict=True)
    ):
        name = f"{c}_{'m' if unit == 'm' else 'rad'}"
        np.testing.assert_array_equal(cols[name], np.abs(res.displacement[..., j]).ravel())
    for m, name in enumerate(res.mount_names):
        for a, axis in enumerate("uvw"):
            np.testing.assert_array_equal(
                cols[f"f{axis}_{name}_n"], res.mount_force_magnitude[:, :, m, a].ravel()
            )


def test_forced_response_to_frd(forced):
    res = forced
    sys = res.to_frd()
    sys = sys if isinstance(sys, ct.FrequencyResponseData) else sys[0]
    assert isinstance(sys, ct.FrequencyResponseData)
    np.testing.assert_allclose(sys.omega, 2 * math.pi * res.freq[0])
    assert sys.output_labels[:6] == ["x", "y", "z", "rx", "ry", "rz"]
    assert sys.noutputs == 6 + 3 * len(res.mount_names) and sys.ninputs == 1
    np.testing.assert_array_equal(sys.frdata[2, 0], res.displacement[0, :, 2])
    np.testing.assert_array_equal(sys.frdata[6:9, 0].T, res.mount_force[0, :, 0])
    with pytest.raises(ValueError, match="order"):
        res.to_frd(order=99.0)


def test_fe_result_csv(tmp_path):
    mat = RubberMaterial(shear_modulus=1e6, poisson_ratio=0.5, density=1000.0, loss_factor=0.1)
    res = fe.main_rubber_stiffness(MainRubber(), mat, mesh_size=0.005).vertical
    cols = _read(res.to_csv(tmp_path / "fe.csv"))
    r, z = np.asarray(res.mesh.p)
    np.testing.assert_array_equal(cols["r_m"], r)
    np.testing.assert_array_equal(cols["z_m"], z)
    for name, u in zip(res.components, res.displacement, strict=True):
        np.testing.assert_array_equal(cols[f"{name}_real_m"], u.real)
        np.testing.assert_array_equal(cols[f"{name}_imag_m"], u.imag)
    if res.pressure is not None:
        np.testing.assert_array_equal(cols["pressure_real_pa"], res.pressure.real)
        np.testing.assert_array_equal(cols["pressure_imag_pa"], res.pressure.imag)
    assert all(k.endswith(("_m", "_pa")) for k in cols)


def test_one_csv_writer_is_atomic_and_names_unequal_columns(tmp_path, monkeypatch, capsys):
    from mountctl import _atomic

    path = tmp_path / "t.csv"
    _atomic.write_csv(path, {"freq_hz": [1.0, 0.1 + 0.2], "cavitation": [True, False]})
    assert path.read_text() == "freq_hz,cavitation\n1.0,1\n0.30000000000000004,0\n"
    _atomic.write_csv(None, {"x": [1 / 3]}, float_format="%.6g")
    assert capsys.readouterr().out == "x\n0.333333\n"
    with pytest.raises(ValueError, match="columns of different lengths"):
        _atomic.write_csv(path, {"a": [1.0], "b": [1.0, 2.0]})

    def broken(self, target, **kw):  # a write cut short: the old content stays
        with open(target, "w") as fh:
            fh.write("freq_hz\n1")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("pandas.DataFrame.to_csv", broken)
    with pytest.raises(OSError, match=f"cannot write {path}: No space left"):
        _atomic.write_csv(path, {"freq_hz": [2.0]})
    assert path.read_text().startswith("freq_hz,cavitation\n1.0,1")
    assert not list(tmp_path.glob(".*.tmp"))
