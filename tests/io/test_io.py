"""Reading parameter files: every malformed file is a ValueError naming the file."""

import dataclasses
import pathlib
import warnings

import pytest

import mountctl
from mountctl import HydraulicMount
from mountctl.io import MAX_TOML_BYTES, load_toml

DATA = pathlib.Path(__file__).parents[2] / "analyses" / "data"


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


@pytest.mark.parametrize("path", [123, 1.5, None, b"mount.toml", ["mount.toml"]])
def test_a_path_that_is_not_a_path_is_a_type_error_naming_it(path):
    with pytest.raises(TypeError, match=r"load_toml: path must be a str or a path-like") as info:
        load_toml(path)
    assert repr(path) in str(info.value) and type(path).__name__ in str(info.value)


def test_a_kind_that_is_not_a_str_or_unknown_is_named(tmp_path):
    p = tmp_path / "engine.toml"
    p.write_text(_ENGINE)
    with pytest.raises(TypeError, match="kind must be a str or None, got int"):
        load_toml(p, 3)
    with pytest.raises(ValueError, match=r"unknown kind 'engin'; did you mean 'engine'\?"):
        load_toml(p, "engin")


_ENGINE = "[engine]\nmass = 75.0\nreciprocating_mass = 1.67\ncrank_radius = 0.0445\n"
_ENGINE += "rod_length = 0.155\n"


@pytest.mark.parametrize("content", ["", "\n\n", "# SI units\n"])
def test_an_empty_file_says_that_a_table_is_missing_and_which(tmp_path, content):
    p = tmp_path / "empty.toml"
    p.write_text(content)
    with pytest.raises(ValueError) as info:
        load_toml(p)
    text = str(info.value)
    assert text.startswith(f"{p}: holds no parameter table")
    assert all(f"[{k}]" in text for k in ("engine", "hydraulic_mount", "rubber_mount"))


def test_an_empty_table_names_every_missing_key(tmp_path):
    p = tmp_path / "engine.toml"
    p.write_text("[engine]\n")
    with pytest.raises(ValueError) as info:
        load_toml(p)
    for key in ("reciprocating_mass", "crank_radius", "rod_length"):
        assert repr(key) in str(info.value)
    assert "missing keys" in str(info.value)


@pytest.mark.parametrize(
    ("typo", "meant"),
    [("k_rubbr", "k_rubber"), ("trackarea", "track_area"), ("vapor_pressure", "vapour_pressure")],
)
def test_an_unknown_key_suggests_the_closest_and_lists_the_table(tmp_path, typo, meant):
    text = (DATA / "yim2002_mount.toml").read_text(encoding="utf-8")
    p = tmp_path / "typo.toml"
    p.write_text(f"{text}{typo} = 1.0\n")
    with pytest.raises(ValueError) as info:
        load_toml(p)
    msg = str(info.value)
    assert f"[hydraulic_mount]: unknown key {typo!r}; did you mean {meant!r}" in msg
    valid = msg.split("(valid keys of HydraulicMount: ")[1].rstrip(")").split(", ")
    assert valid == sorted(f.name for f in dataclasses.fields(HydraulicMount))


def test_an_unknown_key_far_from_every_field_only_lists_them(tmp_path):
    p = tmp_path / "typo.toml"
    p.write_text(_ENGINE + "zzz = 1\n")
    with pytest.raises(ValueError, match=r"unknown key 'zzz' \(valid keys of Engine: ") as info:
        load_toml(p)
    assert "did you mean" not in str(info.value)


def test_an_unknown_table_suggests_the_closest(tmp_path):
    p = tmp_path / "typo.toml"
    p.write_text(_ENGINE.replace("[engine]", "[engines]"))
    with pytest.raises(ValueError, match=r"unknown table 'engines'; did you mean 'engine'\?"):
        load_toml(p)
