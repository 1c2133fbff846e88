"""The field specs of the parameter sets: every field has one, and it drives validation, the
unit hints (constructor and files), the parameter files and the rendered Parameters section."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import pkgutil
import re
import threading
import warnings

import numpy as np
import pytest

import mountctl
from mountctl import presets
from mountctl._fields import (
    checked,
    field_spec,
    hints_are_silenced,
    hints_silenced,
    parameters_section,
    range_hints,
    specs,
    unit_hints,
    unit_suffix,
)
from mountctl.engine.params import Engine
from mountctl.engine.torque import FiringTorque
from mountctl.fe.geometry import AnnularBush, MainRubber, ThickTube
from mountctl.fe.material import RubberMaterial
from mountctl.io import load_toml, save_toml
from mountctl.mount.decoupler import Decoupler
from mountctl.mount.params import HydraulicMount, RubberMount
from mountctl.powertrain.model import Powertrain
from mountctl.powertrain.mounts import Mount
from mountctl.road.profiles import Bump, HarmonicRoad
from mountctl.vehicle.params import (
    Corner,
    FullVehicleParams,
    HalfCarParams,
    PitchPlaneEngine,
    QuarterCarParams,
    default_full_vehicle,
    default_half_car,
    default_half_car_engine,
    default_quarter_car,
)

SETS = (
    HydraulicMount,
    RubberMount,
    Decoupler,
    Engine,
    FiringTorque,
    Mount,
    Powertrain,
    RubberMaterial,
    MainRubber,
    AnnularBush,
    ThickTube,
    QuarterCarParams,
    Corner,
    HalfCarParams,
    PitchPlaneEngine,
    FullVehicleParams,
    Bump,
    HarmonicRoad,
)

# A valid instance of each set in SI units (published where the paper gives one).
SI = {
    HydraulicMount: presets.yim2002_mount(),
    RubberMount: presets.yim2002_rubber_mount(),
    Decoupler: presets.assumed_decoupler(),
    Engine: presets.yim2002_engine(),
    "crank train": presets.yim2002_crank_train(),
    FiringTorque: FiringTorque(),
    Mount: presets.yim2002_powertrain().mounts[0],
    Powertrain: presets.yim2002_powertrain(),
    RubberMaterial: presets.yim2002_rubber_material(),
    MainRubber: MainRubber(),
    AnnularBush: AnnularBush(0.01, 0.03, 0.05),
    ThickTube: ThickTube(0.01, 0.03, 0.05),
    QuarterCarParams: default_quarter_car(),
    Corner: default_full_vehicle().front,
    HalfCarParams: default_half_car(),
    PitchPlaneEngine: default_half_car_engine(),
    FullVehicleParams: default_full_vehicle(),
    Bump: Bump(0.05, 0.5),
}

# The units the literature gives each field in (Yim et al. Tables 1-4: mm, mm^2, N/mm; the
# workshop's bar, litres and degrees), and one SI value per unit, written out here rather than
# taken from the specs.
MM, MM2, N_PER_MM = 1e-3, 1e-6, 1e3
PAPER = {
    (HydraulicMount, "k_rubber"): ("N/mm", N_PER_MM),
    (HydraulicMount, "k_bulge"): ("N/mm", N_PER_MM),
    (HydraulicMount, "k_horizontal"): ("N/mm", N_PER_MM),
    (HydraulicMount, "chamber_area"): ("mm^2", MM2),
    (HydraulicMount, "track_area"): ("mm^2", MM2),
    (HydraulicMount, "track_length"): ("mm", MM),
    (HydraulicMount, "track_diameter"): ("mm", MM),
    (HydraulicMount, "static_pressure"): ("kPa", 1e3),
    (HydraulicMount, "viscosity"): ("cSt", 1e-6),
    (RubberMount, "k_rubber"): ("N/mm", N_PER_MM),
    (RubberMount, "k_horizontal"): ("N/mm", N_PER_MM),
    (Decoupler, "area"): ("mm^2", MM2),
    (Decoupler, "gap"): ("mm", MM),
    (Decoupler, "smoothing"): ("mm", MM),
    (Decoupler, "stiffness"): ("N/mm", N_PER_MM),
    (Decoupler, "cage_stiffness"): ("N/mm", N_PER_MM),
    (Engine, "mass"): ("g", 1e-3),
    (Powertrain, "mass"): ("g", 1e-3),
    (RubberMaterial, "shear_modulus"): ("MPa", 1e6),  # Table 1's N/m^2 read as N/mm^2
    (RubberMaterial, "density"): ("g/cm^3", 1e3),
    (Engine, "crank_radius"): ("mm", MM),
    (Engine, "rod_length"): ("mm", MM),
    ("crank train", "rod_cg_big_end"): ("mm", MM),
    (FiringTorque, "imep"): ("bar", 1e5),
    (FiringTorque, "displacement"): ("litres", 1e-3),
    (FiringTorque, "phase"): ("degrees", math.pi / 180),
    **{(MainRubber, f.name): ("mm", MM) for f in dataclasses.fields(MainRubber)},
    **{
        (c, f): ("mm", MM)
        for c in (AnnularBush, ThickTube)
        for f in ("inner_radius", "outer_radius", "length")
    },
    (QuarterCarParams, "k_suspension"): ("N/mm", N_PER_MM),
    (QuarterCarParams, "k_tyre"): ("N/mm", N_PER_MM),
    (Corner, "k_suspension"): ("N/mm", N_PER_MM),
    (Corner, "k_tyre"): ("N/mm", N_PER_MM),
    (HalfCarParams, "cg_to_front"): ("mm", MM),
    (HalfCarParams, "cg_to_rear"): ("mm", MM),
    (PitchPlaneEngine, "position"): ("mm", MM),
    **{
        (FullVehicleParams, f): ("mm", MM)
        for f in ("cg_to_front", "cg_to_rear", "track_front", "track_rear")
    },
    (Bump, "height"): ("mm", MM),
    (Bump, "length"): ("mm", MM),
}


@pytest.mark.parametrize("cls", SETS, ids=lambda c: c.__name__)
def test_every_field_of_every_set_has_a_unit_and_a_doc(cls):
    got = specs(cls)
    assert list(got) == [f.name for f in dataclasses.fields(cls)]
    for name, spec in got.items():
        assert spec.unit.strip(), f"{cls.__name__}.{name} has no unit"
        assert len(spec.doc) > 10 and spec.doc.endswith("."), f"{cls.__name__}.{name}: doc"
        assert spec.domain.strip(), f"{cls.__name__}.{name} has no valid values"


@pytest.mark.parametrize("cls", SETS, ids=lambda c: c.__name__)
def test_the_rendered_parameters_section_lists_every_field_with_its_unit(cls):
    text = parameters_section(cls)
    heads = [line.split(" : ")[0] for line in text.splitlines()[2:] if not line.startswith(" ")]
    assert heads == [f.name for f in dataclasses.fields(cls)]
    body = " ".join(text.split())
    for spec in specs(cls).values():
        assert spec.doc in body
        assert spec.unit == "-" or f"Unit: {spec.unit}." in body


@pytest.mark.parametrize(
    "cls", [c for c in SETS if c is not HarmonicRoad], ids=lambda c: c.__name__
)
def test_the_class_docstring_carries_the_rendered_section(cls):
    doc = inspect.cleandoc(cls.__doc__)
    assert parameters_section(cls) in doc + "\n"
    assert doc.count("Parameters\n----------") == 1


def test_the_parameters_section_of_the_mount_reads_as_numpydoc():
    text = parameters_section(HydraulicMount)
    assert text.startswith("Parameters\n----------\nk_rubber : float\n")
    body = " ".join(text.split())
    assert (
        "Main-rubber vertical stiffness K_m (Table 3: 393 N/mm). Unit: N/m. Valid: > 0 "
        "(plausibly 1000 to 1e+08 in magnitude)." in body
    )
    assert (
        "eta_rubber : float Main-rubber vertical loss factor (Table 2: 0.077). Unit: 1. "
        "Valid: [0, 1)." in body
    )
    assert "cavitation : str" in text and "Valid: one of 'flag', 'model'." in body


def test_a_field_without_a_spec_is_named():
    @dataclasses.dataclass(frozen=True)
    class Half:
        a: float = field_spec("m", "A length.")
        b: float = 1.0

    with pytest.raises(ValueError, match=r"Half\.b has no field spec"):
        specs(Half)


@pytest.mark.parametrize("key", list(SI), ids=lambda k: getattr(k, "__name__", k))
def test_si_values_of_every_set_do_not_warn(key):
    obj = SI[key]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert dataclasses.replace(obj) == obj
    values = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}
    assert unit_hints(type(obj), values, "here") == []


@pytest.mark.parametrize(
    "key", list(PAPER), ids=lambda k: f"{getattr(k[0], '__name__', k[0])}.{k[1]}"
)
def test_a_value_in_the_papers_unit_warns_naming_the_field_and_the_unit(key):
    base, name = key
    unit, factor = PAPER[key]
    obj = SI[base]
    si = getattr(obj, name)
    given = si / factor  # the number as the paper prints it, typed into an SI field
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        try:
            dataclasses.replace(obj, **{name: given})
            messages = [str(w.message) for w in record]
        except ValueError as exc:  # also breaks an ordering rule: the hint is in the error
            messages = [str(exc)]
    hits = [m for m in messages if f"{name} = {given!r}" in m]
    assert len(hits) == 1, messages
    assert f"looks like {unit}" in hits[0] and type(obj).__name__ in hits[0]
    assert f"= {si:g} " in hits[0]  # and the value it most likely means


# Vector fields, hinted per component: (set, field, a value in mm, the components hinted).
VECTORS = [
    (Mount, "position", (120.0, 0.0, -300.0), ("x", "z")),
    (FullVehicleParams, "powertrain_position", (1000.0, 0.0, 0.25), ("x",)),
]


# Tensor fields, hinted per moment (the diagonal): (set, field, unit, SI per unit).
TENSORS = [
    (Powertrain, "inertia", "kg mm^2", 1e-6),
    (Powertrain, "inertia", "g mm^2", 1e-9),
]


def test_every_field_with_a_paper_unit_is_tested_above():
    tested = {(getattr(k, "__name__", "Engine"), f) for k, f in PAPER}
    tested |= {(c.__name__, f) for c, f, _, _ in VECTORS}
    tested |= {(c.__name__, f) for c, f, _, _ in TENSORS}
    declared = {(c.__name__, n) for c in SETS for n, s in specs(c).items() if s.paper_units}
    assert declared == tested


@pytest.mark.parametrize(("cls", "name", "value", "hinted"), VECTORS)
def test_a_vector_in_mm_warns_per_component(cls, name, value, hinted):
    with pytest.warns(UserWarning) as got:
        dataclasses.replace(SI[cls], **{name: value})
    messages = [str(w.message) for w in got]
    assert [m.split(" = ")[0].split(": ")[-1] for m in messages] == [f"{name} {c}" for c in hinted]
    assert all("looks like mm" in m for m in messages)


@pytest.mark.parametrize(("cls", "name", "unit", "factor"), TENSORS)
def test_a_tensor_in_another_unit_warns_per_moment(cls, name, unit, factor):
    si = SI[cls]
    given = [[x / factor for x in row] for row in getattr(si, name)]
    with pytest.warns(UserWarning) as got:
        dataclasses.replace(si, **{name: given})
    messages = [str(w.message) for w in got]
    assert [m.split(" = ")[0] for m in messages] == [
        f"Powertrain: {name} {c}" for c in TENSOR_AXES
    ]
    for m, moment in zip(messages, TENSOR_MOMENTS, strict=True):
        assert f"looks like {unit}" in m and f"= {moment:g} kg m^2" in m
    assert all(w.filename == dataclasses.__file__ for w in got)  # who built the set


TENSOR_AXES = ("xx", "yy", "zz")
TENSOR_MOMENTS = [SI[Powertrain].inertia[i][i] for i in range(3)]  # kg m^2, the preset's


def test_a_hint_is_attributed_to_who_built_the_set():
    with pytest.warns(UserWarning, match="shear_modulus") as got:
        dataclasses.replace(SI[RubberMaterial], shear_modulus=0.98)
    assert got[0].filename == dataclasses.__file__  # dataclasses.replace built it
    with pytest.warns(UserWarning, match="density") as got:
        RubberMaterial(shear_modulus=9.8e5, poisson_ratio=0.5, density=0.92, loss_factor=0.08)
    assert got[0].filename == __file__


def test_the_constructor_hints_with_no_file_involved():
    si = dataclasses.asdict(presets.yim2002_mount())
    with pytest.warns(UserWarning, match=r"^HydraulicMount: k_rubber = 393 N/m .*looks like N/mm"):
        HydraulicMount(**(si | {"k_rubber": 393}))


@pytest.mark.parametrize(
    ("cls", "name", "value", "words"),
    [
        (HydraulicMount, "k_rubber", -1.0, "must be finite and positive"),
        (HydraulicMount, "eta_bulge", 1.5, "must lie in [0, 1)"),
        (HydraulicMount, "minor_loss", math.nan, "non-negative"),
        (HydraulicMount, "cavitation", "vapour", "must be one of"),
        (Decoupler, "damping", -2.0, "non-negative"),
        (Engine, "reciprocating_mass", None, "is required"),
        (Engine, "cylinders", 6, "in-line four"),
        (FiringTorque, "phase", math.inf, "finite"),
        (RubberMaterial, "poisson_ratio", 0.6, "[0, 0.5]"),
        (Corner, "k_tyre", 0.0, "positive"),
        (FullVehicleParams, "front", "soft", "must be a Corner"),
        (Bump, "height", 0.0, "non-zero"),
    ],
)
def test_a_field_error_names_the_field_and_the_value(cls, name, value, words):
    with pytest.raises(ValueError) as info:
        dataclasses.replace(SI[cls], **{name: value})
    msg = str(info.value)
    assert name in msg and repr(value) in msg and words in msg


def test_cross_field_rules_stay_and_carry_the_hints():
    m = presets.yim2002_mount()
    with pytest.raises(ValueError, match=r"(?s)track_area .* must be smaller.*looks like mm\^2"):
        dataclasses.replace(m, track_area=9.0 * 1e3)  # 9000 mm^2 read as m^2


def test_hints_do_not_leak_out_of_a_failed_build():
    @dataclasses.dataclass(frozen=True)
    class Rod:
        length: float = field_spec("m", "A rod.", plausible=(1e-3, 1.0), paper_unit="mm")

        def __post_init__(self):
            with checked(self):
                if self.length > 100:
                    raise ValueError("too long")

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"too long\n  Rod: length = 150.0 m .*mm"):
            Rod(150.0)
    with pytest.warns(UserWarning, match="looks like mm"):
        Rod(50.0)


# --- parameter files ----------------------------------------------------------------------

_FILE_SETS = {
    "hydraulic_mount": dataclasses.replace(
        presets.yim2002_mount(friction=0.03), decoupler=presets.assumed_decoupler()
    ),
    "paper mount": presets.yim2002_mount(),
    "rubber_mount": presets.yim2002_rubber_mount(),
    "engine": presets.yim2002_engine(),
    "crank train": presets.yim2002_crank_train(),
    "decoupler": presets.assumed_decoupler(),
}


@pytest.mark.parametrize("key", list(_FILE_SETS))
def test_every_preset_round_trips_through_a_file(tmp_path, key):
    obj = _FILE_SETS[key]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert load_toml(save_toml(obj, tmp_path / "p.toml")) == obj


def test_the_file_carries_each_unit_as_a_comment(tmp_path):
    text = save_toml(_FILE_SETS["hydraulic_mount"], tmp_path / "m.toml").read_text()
    units = dict(re.findall(r"^(\w+) = \S+  # ([^:\n]+): ", text, re.M))
    assert units["k_rubber"] == "N/m" and units["track_area"] == "m^2"
    assert units["density"] == "kg/m^3" and units["viscosity"] == "m^2/s"
    assert units["cage_stiffness"] == "N/m" and units["gap"] == "m"  # the decoupler's table
    assert re.search(r"^eta_rubber = 0\.077  # Main-rubber vertical loss factor", text, re.M)
    assert "[hydraulic_mount.decoupler]" in text


def test_a_file_in_mm_warns_once_naming_the_file(tmp_path):
    p = save_toml(presets.yim2002_mount(), tmp_path / "m.toml")
    p.write_text(p.read_text().replace("track_length = 0.125", "track_length = 125.0"))
    with pytest.warns(UserWarning) as got:
        load_toml(p)
    assert len(got) == 1
    msg = str(got[0].message)
    assert msg.startswith(f"{p} [hydraulic_mount]: track_length = 125.0 m ")
    assert "the file is in SI units" in msg and "looks like mm" in msg


def test_save_refuses_what_load_refuses(tmp_path):
    bad = presets.yim2002_mount()
    object.__setattr__(bad, "k_rubber", -393e3)  # past the constructor
    with pytest.raises(ValueError, match=r"k_rubber must be finite and positive, got -393000"):
        save_toml(bad, tmp_path / "bad.toml")
    assert not (tmp_path / "bad.toml").exists()
    inf = presets.yim2002_engine()
    object.__setattr__(inf, "mass", math.inf)
    with pytest.raises(ValueError, match="cannot be written"):
        save_toml(inf, tmp_path / "inf.toml")
    crossed = presets.yim2002_mount()
    object.__setattr__(crossed, "track_area", 0.5)
    with pytest.raises(ValueError, match=r"track_area .* must be smaller than chamber_area"):
        save_toml(crossed, tmp_path / "crossed.toml")
    assert not (tmp_path / "crossed.toml").exists()


def test_text_fields_are_written_as_valid_toml(tmp_path):
    m = presets.yim2002_mount()
    object.__setattr__(m, "friction", 'churchill"\n[engine]')  # past the constructor
    with pytest.raises(ValueError, match="friction"):
        save_toml(m, tmp_path / "m.toml")


# Every preset of the package that builds a parameter set without arguments, by module.
PRESET_MODULES = (
    "mountctl.presets",
    "mountctl.mount.presets",
    "mountctl.engine.presets",
    "mountctl.powertrain.presets",
    "mountctl.active.presets",
    "mountctl.vehicle.params",
)


def _presets():
    out = []
    for name in PRESET_MODULES:
        module = importlib.import_module(name)
        for attr in module.__all__:
            f = getattr(module, attr)
            if not inspect.isfunction(f):
                continue
            params = inspect.signature(f).parameters.values()
            if any(p.default is p.empty for p in params):
                continue
            if attr not in ("table4_inertia", "yim2002_inertia"):  # a matrix, not a set
                out.append(pytest.param(f, id=f"{name}.{attr}"))
    return out


def _namespace() -> dict:
    """Every dataclass of the package by its name (the names a repr writes)."""
    ns = {}
    for info in pkgutil.walk_packages(mountctl.__path__, "mountctl."):
        if info.name.endswith("__main__") or ".cli" in info.name or ".studies" in info.name:
            continue
        for name, value in vars(importlib.import_module(info.name)).items():
            if inspect.isclass(value) and dataclasses.is_dataclass(value):
                ns.setdefault(name, value)
    return ns


@pytest.mark.parametrize("preset", _presets())
def test_a_presets_repr_is_plain_numbers_that_build_it_again(preset):
    obj = preset()
    items = obj if isinstance(obj, tuple) else (obj,)
    assert items and all(dataclasses.is_dataclass(x) for x in items)
    text = repr(obj)
    assert "np." not in text and "array(" not in text, text
    assert eval(text, _namespace()) == obj  # copy-pasteable Python


@pytest.mark.parametrize("key", list(SI), ids=lambda k: getattr(k, "__name__", k))
def test_numpy_inputs_are_stored_as_plain_numbers(key):
    obj = SI[key]

    def numpy(v):
        if isinstance(v, float):
            return np.float64(v)
        if isinstance(v, tuple) and v and all(isinstance(x, float | tuple) for x in v):
            return np.asarray(v, dtype=float)
        return v

    fields = [f.name for f in dataclasses.fields(obj) if f.init]
    again = dataclasses.replace(obj, **{n: numpy(getattr(obj, n)) for n in fields})
    assert again == obj and repr(again) == repr(obj)
    assert "np." not in repr(again) and "array(" not in repr(again)


def test_a_powertrain_mount_built_from_arrays_reprs_plain_numbers():
    m = Mount(np.array([0.1, 0.2, -0.3]), np.array([1e5, 2e5, 3e5]), orientation=np.eye(3))
    assert repr(m) == (
        "Mount(position=(0.1, 0.2, -0.3), stiffness=(100000.0, 200000.0, 300000.0), "
        "orientation=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), "
        "loss_factor=(0.0, 0.0, 0.0), name=None)"
    )


def test_hints_silenced_stops_the_hints_of_computed_sets_and_nothing_else():
    """Inside hints_silenced a set built with a value in mm does not warn (an optimizer's
    trial point); outside it, and in another thread started inside it, the same value warns;
    an invalid set still carries the hint in its error."""
    base = presets.yim2002_mount()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with hints_silenced():
            assert hints_are_silenced()
            dataclasses.replace(base, track_length=125.0)  # mm: no warning here
            seen = []
            thread = threading.Thread(
                target=lambda: (
                    seen.append(hints_are_silenced())
                    or dataclasses.replace(base, track_length=125.0)
                )
            )
            thread.start()
            thread.join()
            with pytest.raises(ValueError, match="looks like mm"):
                dataclasses.replace(base, track_length=125.0, track_diameter=-1.0)
        assert not hints_are_silenced()
        dataclasses.replace(base, track_length=125.0)
    hints = [str(w.message) for w in caught if "track_length = 125.0" in str(w.message)]
    assert seen == [False]  # a thread has its own context
    assert len(hints) == 2 and all("looks like mm" in h for h in hints)


def test_range_hints_give_one_hint_per_field():
    ranges = {"track_length": (80.0, 200.0), "k_bulge": (90e3, 130e3)}
    hints = range_hints(HydraulicMount, ranges, "spec.toml: [design]")
    assert len(hints) == 1 and hints[0].startswith("spec.toml: [design]: track_length = 80.0")


@pytest.mark.parametrize(
    ("unit", "suffix"),
    [("N/m", "n_per_m"), ("m", "m"), ("m^2", "m2"), ("kg m^2", "kg_m2"), ("1", ""), ("-", "")],
)
def test_unit_suffix_of_a_column(unit, suffix):
    assert unit_suffix(unit) == suffix
