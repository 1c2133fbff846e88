"""Reading parameter files: every malformed file is a ValueError naming the file."""

import dataclasses
import warnings

import pytest

import mountctl
from mountctl.io import MAX_TOML_BYTES, load_toml


def _mount_toml(mount):
    lines = ["[hydraulic_mount]"]
    for f in dataclasses.fields(mount):
        v = getattr(mount, f.name)
        if v is None:
            continue
        lines.append(f"{f.name} = {v!r}" if not isinstance(v, str) else f'{f.name} = "{v}"')
    return "\n".join(lines) + "\n"


def test_round_trip_of_the_paper_mount(tmp_path):
    mount = mountctl.presets.yim2002_mount()
    p = tmp_path / "m.toml"
    p.write_text(_mount_toml(mount))
    assert load_toml(p) == mount


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ("[[hydraulic_mount]]\nk_rubber = 1.0\n", "array of tables"),
        ("hydraulic_mount = 5\n", "must be a table"),
        ("engine = 'x'\n", "must be a table"),
        ("[hydraulic_mount\n", "not valid TOML"),
        ("a = " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply|unknown table|not valid"),
        ("[gearbox]\nratio = 3\n", "unknown table 'gearbox'"),
    ],
)
def test_malformed_structure_names_the_file(tmp_path, content, match):
    p = tmp_path / "bad.toml"
    p.write_text(content)
    with pytest.raises(ValueError, match=match) as info:
        load_toml(p)
    assert "bad.toml" in str(info.value)


def test_decoupler_that_is_not_a_table(tmp_path):
    body = _mount_toml(mountctl.presets.yim2002_mount()) + "decoupler = 3\n"
    p = tmp_path / "dec.toml"
    p.write_text(body)
    with pytest.raises(ValueError, match=r"dec.toml \[hydraulic_mount\].decoupler: must be"):
        load_toml(p)


def test_non_utf8_and_oversized_and_missing_files(tmp_path):
    p = tmp_path / "latin.toml"
    p.write_bytes(b"[engine]\nmass = 75 # \xe9\n")
    with pytest.raises(ValueError, match=r"latin\.toml: not UTF-8"):
        load_toml(p)
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (MAX_TOML_BYTES + 10))
    with pytest.raises(ValueError, match=r"big\.toml: larger than"):
        load_toml(big)
    with pytest.raises(ValueError, match=r"nothere\.toml: cannot be read"):
        load_toml(tmp_path / "nothere.toml")


def test_an_endless_file_is_not_read_to_the_end():
    with pytest.raises(ValueError, match="/dev/zero: larger than"):
        load_toml("/dev/zero")


def test_save_toml_round_trips_every_kind(tmp_path):
    from mountctl.io import save_toml

    mount = dataclasses.replace(
        mountctl.presets.yim2002_mount(friction=0.03),
        decoupler=mountctl.presets.assumed_decoupler(),
    )
    for obj in (mount, mountctl.presets.yim2002_engine(), mountctl.presets.yim2002_rubber_mount()):
        p = save_toml(obj, tmp_path / "p.toml", comment="a\nb")
        assert load_toml(p) == obj
    with pytest.raises(ValueError, match="save_toml writes"):
        save_toml({"k_rubber": 1.0}, tmp_path / "x.toml")


@pytest.mark.parametrize(
    ("field", "value", "likely"),
    [
        ("track_area", 9.0, "mm^2"),
        ("chamber_area", 1e-9, ""),
        ("track_length", 125.0, "mm"),
        ("track_diameter", 1e-5, ""),
        ("k_rubber", 393.0, "N/mm"),
        ("k_bulge", 1e9, ""),
    ],
)
def test_implausible_units_warn_naming_field_value_and_unit(tmp_path, field, value, likely):
    from mountctl.io import save_toml

    mount = mountctl.presets.yim2002_mount()
    p = save_toml(mount, tmp_path / "m.toml")
    text = p.read_text().replace(f"{field} = {getattr(mount, field)!r}", f"{field} = {value!r}")
    p.write_text(text)
    # a valid set warns; one that also fails validation (area ordering) carries the hint in
    # its error
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        try:
            load_toml(p)
            msg = str(record[0].message) if record else ""
        except ValueError as exc:
            msg = str(exc)
    assert field in msg and repr(value) in msg and likely in msg and "plausible" in msg


def test_plausible_file_does_not_warn(tmp_path):
    from mountctl.io import save_toml

    p = save_toml(mountctl.presets.yim2002_mount(), tmp_path / "m.toml")
    load_toml(p)  # warnings are errors under pytest
