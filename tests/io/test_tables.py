"""Measured stiffness tables: units from the header, SI inside, every bad cell named."""

import contextlib

import numpy as np
import pytest

from mountctl.io import StiffnessTable, read_stiffness_csv, write_stiffness_csv
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness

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


ROWS = "10,1.0,450,30\n20,0,500,5\n"


def _same_as_plain(t):
    """The table of ``HEAD`` + ``ROWS``, by hand: mm -> m, N/mm -> N/m."""
    np.testing.assert_array_equal(t.freq, [10.0, 20.0])
    np.testing.assert_array_equal(t.amplitude, [1e-3, 0.0])
    np.testing.assert_array_equal(t.magnitude, [450e3, 500e3])
    np.testing.assert_array_equal(t.loss_angle, [30.0, 5.0])


def test_a_spreadsheet_byte_order_mark_is_dropped(tmp_path):
    p = tmp_path / "excel.csv"
    p.write_bytes(b"\xef\xbb\xbf" + f"{HEAD}\r\n{ROWS}".replace("\n", "\r\n").encode())
    _same_as_plain(read_stiffness_csv(p))
    p.write_bytes(b"\xef\xbb\xbf# exported\n" + f"{HEAD}\n{ROWS}".encode())  # before a comment
    _same_as_plain(read_stiffness_csv(p))


def test_a_comma_at_the_end_of_every_line_is_ignored(tmp_path):
    text = "".join(line + ",\n" for line in f"{HEAD}\n{ROWS}".splitlines())
    _same_as_plain(read_stiffness_csv(_write(tmp_path, text)))
    mixed = f"{HEAD},,\n10,1.0,450,30,,\n20,0,500,5\n,,,,,\n"  # padding and an empty row
    _same_as_plain(read_stiffness_csv(_write(tmp_path, mixed, "mixed.csv")))
    with pytest.raises(ValueError, match=r"bad.csv: row 3: a value '7' under an empty header"):
        read_stiffness_csv(_write(tmp_path, f"{HEAD},\n10,1.0,450,30,\n20,0,500,5,7\n", "bad.csv"))
    with pytest.raises(ValueError, match=r"column 2 has no name; accepted columns: freq_hz"):
        read_stiffness_csv(_write(tmp_path, "freq_hz,,amplitude_mm\n1,,1\n", "bad.csv"))


def test_an_unknown_column_is_rejected_listing_the_accepted_ones(tmp_path):
    p = _write(tmp_path, f"{HEAD},temperature_c\n1,1,1,1,20\n", "bad.csv")
    with pytest.raises(ValueError, match="unknown column 'temperature_c'") as info:
        read_stiffness_csv(p)
    msg = str(info.value)
    accepted = ["freq_hz", "amplitude_mm", "amplitude_m", "stiffness_n_per_mm"]
    accepted += ["stiffness_n_per_m", "loss_angle_deg", "pressure_kpa", "pressure_pa"]
    assert all(f"{name} (" in msg for name in accepted), msg
    assert "'freq [Hz]'" in msg and "cavitation" in msg
    semicolons = _write(tmp_path, HEAD.replace(",", ";") + "\n1;1;1;1\n", "semi.csv")
    with pytest.raises(ValueError, match="separated by commas, not ';'"):
        read_stiffness_csv(semicolons)


@pytest.mark.parametrize(
    ("head", "scale"),
    [
        ("freq [Hz],amplitude [mm],stiffness [N/mm],loss_angle [deg],pressure [kPa]", 1e3),
        ("Freq (Hz),Amplitude (mm),Stiffness (N/mm),Loss angle (deg),Pressure (kPa)", 1e3),
        ("freq [Hz], amplitude [m] ,stiffness [N/m],loss angle [°],pressure [Pa]", 1.0),
    ],
)
def test_units_in_brackets_read_as_the_named_columns(tmp_path, head, scale):
    # 2 m and 450 N/m in an SI table are beyond a mount's travel and stiffness: read, with a
    # warning naming each
    hint = contextlib.nullcontext()
    if scale == 1.0:
        hint = pytest.warns(UserWarning, match=r"amplitude\[0\] = 2.0 m|450 N/m, outside")
    with hint as record:
        t = read_stiffness_csv(_write(tmp_path, f"{head}\n10,2,450,30,12\n"))
    if scale == 1.0:
        assert len(record) == 2
    # by hand: 2 mm = 2e-3 m, 450 N/mm = 4.5e5 N/m, 12 kPa = 1.2e4 Pa; or all SI already
    np.testing.assert_array_equal(t.freq, [10.0])
    np.testing.assert_array_equal(t.amplitude, [2.0 / scale])
    np.testing.assert_array_equal(t.magnitude, [450.0 * scale])
    np.testing.assert_array_equal(t.loss_angle, [30.0])
    np.testing.assert_array_equal(t.pressure, [12.0 * scale])


def test_a_computed_results_model_columns_in_brackets_are_not_read(tmp_path):
    t = read_stiffness_csv(
        _write(tmp_path, f"{HEAD},min_pressure [kPa],cavitation\n10,1.0,450,30,-9,1\n")
    )
    assert len(t) == 1 and t.pressure is None


@pytest.mark.parametrize(
    ("head", "match"),
    [
        ("freq [kHz]", r"'freq \[kHz\]': 'kHz' is not a unit the reader converts: give freq_hz"),
        ("frequency [Hz]", r"'frequency \[Hz\]': the freq column is spelled freq_hz"),
        ("freq [mm]", r"'mm' is not a unit .*: give freq_hz \('freq \[Hz\]'\)"),
        ("freq", r"'freq' has no unit: give freq_hz \('freq \[Hz\]'\)"),
    ],
)
def test_a_frequency_column_in_another_spelling_names_the_expected_one(tmp_path, head, match):
    p = _write(tmp_path, f"{head},amplitude_mm,stiffness_n_per_mm,loss_angle_deg\n1,1,1,1\n")
    with pytest.raises(ValueError, match=match):
        read_stiffness_csv(p)


@pytest.mark.parametrize(
    ("head", "missing", "forms"),
    [
        ("freq_hz,amplitude_mm,stiffness_n_per_mm", "loss_angle", ["loss_angle_deg"]),
        ("amplitude_mm,stiffness_n_per_mm,loss_angle_deg", "freq", ["freq_hz"]),
        (
            "freq_hz,stiffness_n_per_mm,loss_angle_deg",
            "amplitude",
            ["amplitude_m ", "amplitude_mm"],
        ),
    ],
)
def test_a_missing_column_names_its_own_units(tmp_path, head, missing, forms):
    p = _write(tmp_path, f"{head}\n1,1,1\n", "bad.csv")
    with pytest.raises(ValueError, match=f"bad.csv: no {missing} column") as info:
        read_stiffness_csv(p)
    msg = str(info.value)
    assert all(f in msg for f in forms), msg
    others = {"loss_angle_deg", "freq_hz", "amplitude_mm", "stiffness_n_per_mm"} - set(forms)
    assert not any(o in msg for o in others), msg


@pytest.mark.parametrize("value", ["0", "0.0", "-5"])
def test_a_frequency_that_is_not_positive_is_named_by_file_row_and_value(tmp_path, value):
    p = _write(tmp_path, f"{HEAD}\n10,1,450,30\n{value},1,450,30\n", "bad.csv")
    with pytest.raises(ValueError, match=rf"bad.csv: row 3, column 'freq_hz': frequency "
                       rf"{float(value)!r} Hz, must be > 0"):  # fmt: skip
        read_stiffness_csv(p)


def test_a_table_with_a_frequency_that_is_not_positive_is_an_error():
    with pytest.raises(ValueError, match=r"freq\[1\] = 0.0 Hz, must be > 0"):
        StiffnessTable([5.0, 0.0], [0.0, 0.0], [1e5, 1e5], [5.0, 5.0])


def test_quoted_fields_read_as_their_text(tmp_path):
    text = '"freq [Hz]","amplitude [mm]","stiffness [N/mm]","loss angle [deg]"\n'
    text += '"10","1.0",450,"30"\n20,0,"500",5\n'
    _same_as_plain(read_stiffness_csv(_write(tmp_path, text)))


@pytest.mark.parametrize(
    ("rows", "match"),
    [
        ("10,1.0,450,30\n20,0,500,5,6\n", r"bad.csv: row 4: 5 fields, header has 4"),
        ("10,1.0,450,30\n20,0,1_000,5\n", r"bad.csv: row 4, column 'stiffness_n_per_mm': not a"),
        ("10,1.0,,30\n", r"bad.csv: row 3, column 'stiffness_n_per_mm': not a number: ''"),
        ('10,1.0,"450\n",30\n', r"bad.csv: a quoted field spans lines"),
    ],
)
def test_a_bad_row_is_named_by_file_and_line(tmp_path, rows, match):
    with pytest.raises(ValueError, match=match):
        read_stiffness_csv(_write(tmp_path, f"# rig\n{HEAD}\n{rows}", "bad.csv"))


@pytest.mark.parametrize(
    ("column", "value", "likely"),
    [
        ("stiffness_n_per_mm", "500000", "N/m"),  # 5e5 N/m written in an N/mm column
        ("stiffness [N/mm]", "250000", "N/m"),
        ("stiffness_n_per_m", "400", "N/mm"),  # 400 N/mm written in an N/m column
    ],
)
def test_a_stiffness_in_the_other_unit_warns_naming_column_and_unit(
    tmp_path, column, value, likely
):
    head = f"freq_hz,amplitude_mm,{column},loss_angle_deg"
    path = _write(tmp_path, f"{head}\n5,1,{value},10\n10,1,{value},12\n")
    with pytest.warns(UserWarning) as record:
        t = read_stiffness_csv(path)
    (w,) = record
    text = str(w.message)
    assert f"column {column!r}" in text and f"it looks like {likely}" in text, text
    assert str(path) in text and w.filename == __file__  # attributed to the caller
    # read as written all the same: the column's unit, by hand
    factor = 1e3 if "mm" in column else 1.0
    np.testing.assert_array_equal(t.magnitude, [float(value) * factor] * 2)


def test_a_stiffness_outside_the_range_in_either_unit_names_no_unit(tmp_path):
    path = _write(tmp_path, "freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg\n5,1,1e9,10\n")
    with pytest.warns(UserWarning, match="stiffness_n_per_mm") as record:
        read_stiffness_csv(path)
    assert "looks like" not in str(record[0].message)


@pytest.mark.parametrize("value", ["1", "393", "450", "20000"])  # N/mm: 1e3 to 2e7 N/m
def test_plausible_stiffness_columns_do_not_warn(tmp_path, value):
    head = "freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg"
    read_stiffness_csv(_write(tmp_path, f"{head}\n5,1,{value},10\n"))  # warnings are errors


def test_negative_loss_angles_of_a_passive_mount_warn_a_flipped_sign(tmp_path):
    """A passive mount dissipates: its loss angle is > 0 at every frequency (the model's own
    answer shows it). The same table with the sign flipped warns, naming the column; one
    negative angle among positive ones (noise near zero) does not."""
    f = np.linspace(2.0, 30.0, 8)
    res = dynamic_stiffness(yim2002_mount(), f)
    k, angle = res.magnitude[0] / 1e3, res.loss_angle[0]
    assert (angle > 0).all()
    head = "freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg"

    def table(angles):
        rows = "".join(f"{a},0,{b},{c}\n" for a, b, c in zip(f, k, angles, strict=True))
        return _write(tmp_path, f"{head}\n{rows}")

    with pytest.warns(UserWarning) as record:
        t = read_stiffness_csv(table(-angle))
    (w,) = record
    text = str(w.message)
    assert "column 'loss_angle_deg'" in text and "only negative loss angles" in text
    assert "sign convention is likely flipped" in text and w.filename == __file__
    np.testing.assert_allclose(t.loss_angle, -angle)  # read as written all the same
    read_stiffness_csv(table(angle))  # warnings are errors: none
    read_stiffness_csv(table(np.r_[-0.01, angle[1:]]))
