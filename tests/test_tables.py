"""Measured stiffness tables: units from the header, SI inside, every bad cell named."""

import numpy as np
import pytest

from mountctl.io import StiffnessTable, read_stiffness_csv, write_stiffness_csv

HEAD = "freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg"


def _write(tmp_path, text, name="rig.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_units_are_converted_to_si(tmp_path):
    p = _write(tmp_path, f"# rig export\n{HEAD},pressure_kpa\n10,1.0,450,30,12\n\n20,0,500,5,3\n")
    t = read_stiffness_csv(p)
    np.testing.assert_allclose(t.amplitude, [1e-3, 0.0])
    np.testing.assert_allclose(t.magnitude, [450e3, 500e3])
    np.testing.assert_allclose(t.pressure, [12e3, 3e3])
    assert len(t) == 2 and t.source == "rig.csv"
    t2 = read_stiffness_csv(
        _write(
            tmp_path,
            "freq_hz,amplitude_m,stiffness_n_per_m,loss_angle_deg\n10,0.001,450000,30\n",
            "si.csv",
        )
    )
    np.testing.assert_allclose(t2.magnitude, [450e3])


def test_write_then_read_is_the_same_table(tmp_path):
    t = StiffnessTable([1.0, 2.0], [1e-4, 1e-3], [4e5, 5e5], [10.0, 20.0], pressure=[1e3, 2e3])
    back = read_stiffness_csv(write_stiffness_csv(t, tmp_path / "t.csv"))
    for name in ("freq", "amplitude", "magnitude", "loss_angle", "pressure"):
        np.testing.assert_allclose(getattr(back, name), getattr(t, name), rtol=1e-15)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (f"{HEAD},temperature_c\n1,1,1,1,20\n", "unknown column 'temperature_c'"),
        ("freq,amplitude_mm,stiffness_n_per_mm,loss_angle_deg\n1,1,1,1\n", "'freq' has no unit"),
        ("freq_hz,amplitude_mm,loss_angle_deg\n1,1,1\n", "no magnitude column"),
        (f"{HEAD},amplitude_m\n1,1,1,1,1\n", "repeats the amplitude"),
        (f"{HEAD}\n1,1,1,1\n2,-1,1,1\n", r"row 3, column 'amplitude_mm': negative"),
        (f"{HEAD}\n1,1,nan,1\n", r"row 2, column 'stiffness_n_per_mm': not finite"),
        (f"{HEAD}\n1,1,inf,1\n", r"row 2, column 'stiffness_n_per_mm': not finite"),
        (f"{HEAD}\n1,1,abc,1\n", r"row 2, column 'stiffness_n_per_mm': not a number"),
        (f"{HEAD}\n1,1,1\n", r"row 2: 3 fields"),
        (f"{HEAD}\n", "no data rows"),
        ("", "empty file"),
    ],
)
def test_bad_tables_name_row_and_column(tmp_path, text, match):
    p = _write(tmp_path, text, "bad.csv")
    with pytest.raises(ValueError, match=match) as info:
        read_stiffness_csv(p)
    assert "bad.csv" in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="cannot be read"):
        read_stiffness_csv(tmp_path / "none.csv")


def test_a_computed_result_reads_back(tmp_path):
    import mountctl
    from mountctl.io import read_stiffness_csv

    res = mountctl.dynamic_stiffness(mountctl.presets.yim2002_mount(), [5.0, 10.0], 1e-3)
    path = res.to_csv(tmp_path / "k.csv")
    table = read_stiffness_csv(path)
    np.testing.assert_allclose(table.magnitude, res.magnitude.ravel(), rtol=1e-6)
    np.testing.assert_allclose(table.loss_angle, res.loss_angle.ravel(), rtol=1e-6)
