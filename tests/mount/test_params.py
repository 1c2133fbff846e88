import dataclasses
import math

import pytest

import mountctl
from mountctl import Engine, HydraulicMount, RubberMount, load_toml


def test_table3_derived_quantities(mount):
    # M_e = rho L_t A_c^2 / A_t = 1040 * 0.125 * (1250e-6)^2 / 9e-6
    assert mount.equivalent_fluid_mass == pytest.approx(22.57, abs=5e-3)
    assert mount.fluid_resonance_hz == pytest.approx(11.11, abs=5e-3)
    assert mount.static_stiffness == 393e3
    assert mount.high_frequency_stiffness == 503e3
    assert mount.track_fluid_mass == pytest.approx(1040 * 0.125 * 9e-6)


def test_quadratic_loss_coefficient_constant_friction():
    m = mountctl.presets.yim2002_mount(friction=0.03)
    expected = (0.03 * 125 / 3 + 1.5) * 1040 / 2 * 9e-6 * (1250 / 9) ** 3
    assert m.quadratic_loss_coefficient == pytest.approx(expected, rel=1e-12)
    with pytest.raises(ValueError, match="friction"):
        mountctl.presets.yim2002_mount().quadratic_loss_coefficient  # noqa: B018


def test_engine_force_formula(engine):
    w = 2 * math.pi * 3000 / 60
    assert engine.shaking_force_amplitude(3000) == pytest.approx(
        4 * 1.67 * w**2 * 0.0445**2 / 0.155
    )
    with pytest.raises(ValueError, match="rpm"):
        engine.shaking_force_amplitude(-1)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("k_rubber", -1.0),
        ("k_bulge", float("nan")),
        ("eta_rubber", 1.0),
        ("eta_bulge", -0.1),
        ("chamber_area", 0.0),
        ("track_length", float("inf")),
        ("density", "heavy"),
        ("friction", "moody"),
        ("friction", -0.02),
        ("minor_loss", -1.0),
    ],
)
def test_hydraulic_mount_rejects_bad_values(mount, field, value):
    with pytest.raises(ValueError, match=field):
        dataclasses.replace(mount, **{field: value})


def test_other_parameter_sets_reject_bad_values(rubber, engine):
    with pytest.raises(ValueError, match="k_horizontal"):
        dataclasses.replace(rubber, k_horizontal=0)
    with pytest.raises(ValueError, match="crank_radius"):
        dataclasses.replace(engine, crank_radius=0.2)
    with pytest.raises(ValueError, match="mass"):
        dataclasses.replace(engine, mass=-75)
    with pytest.raises(ValueError, match="cylinders"):
        dataclasses.replace(engine, cylinders=6)
    with pytest.raises(ValueError, match="decoupler"):
        dataclasses.replace(mountctl.presets.yim2002_mount(), decoupler="yes")


def test_presets_are_frozen(mount):
    with pytest.raises(dataclasses.FrozenInstanceError):
        mount.k_rubber = 1.0


def test_rubber_preset_shares_main_rubber(mount, rubber):
    assert isinstance(rubber, RubberMount)
    assert (rubber.k_rubber, rubber.eta_rubber) == (mount.k_rubber, mount.eta_rubber)
    assert rubber.k_horizontal == 116e3


def _write(tmp_path, text):
    p = tmp_path / "set.toml"
    p.write_text(text)
    return p


def _mount_toml(mount, drop=(), extra=""):
    lines = ["[hydraulic_mount]"]
    for f in dataclasses.fields(HydraulicMount):
        v = getattr(mount, f.name)
        if f.name in drop or v is None:
            continue
        lines.append(f"{f.name} = {v!r}".replace("'", '"'))
    return "\n".join(lines) + "\n" + extra


def test_toml_roundtrip(tmp_path, mount):
    assert load_toml(_write(tmp_path, _mount_toml(mount))) == mount


def test_toml_unknown_and_missing_keys(tmp_path, mount):
    with pytest.raises(ValueError, match="unknown key 'stiffnes'"):
        load_toml(_write(tmp_path, _mount_toml(mount, extra="stiffnes = 1.0\n")))
    with pytest.raises(ValueError, match="missing key 'k_bulge'"):
        load_toml(_write(tmp_path, _mount_toml(mount, drop=("k_bulge",))))
    with pytest.raises(ValueError, match="k_rubber"):
        load_toml(
            _write(
                tmp_path,
                _mount_toml(dataclasses.replace(mount)).replace(
                    "k_rubber = 393000.0", "k_rubber = -393000.0"
                ),
            )
        )


def test_toml_engine(tmp_path):
    p = _write(
        tmp_path,
        "[engine]\nmass = 75.0\nreciprocating_mass = 1.67\ncrank_radius = 0.0445\n"
        "rod_length = 0.155\n",
    )
    assert load_toml(p) == Engine(75.0, 1.67, 0.0445, 0.155)
    with pytest.raises(ValueError, match="unknown table"):
        load_toml(_write(tmp_path, "[gearbox]\nratio = 3\n"))


@pytest.mark.parametrize(
    ("fields", "match"),
    [
        ({"cavitation": "x"}, "cavitation must be one of"),
        ({"track_flow": "womersley"}, "track_flow must be one of"),
        ({"cavitation_smoothing": -1.0}, "cavitation_smoothing"),
        ({"cavitation_smoothing": 1e9}, r"cavitation_smoothing \(1000000000.0 Pa\) must be below"),
    ],
)
def test_beyond_paper_fields_are_validated(mount, fields, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(mount, **fields)
