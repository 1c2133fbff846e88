"""A battery of bad inputs of the files, the command line, the sweeps, the engine drive and the
road: each kind is a clear ValueError (or, for a value that is valid but implausible, a
UserWarning) whose message names the parameter, file, row or point at fault.

One row per kind: (id, make, word, kind) with ``make(tmp_path)`` the call, ``word`` a text
the message must contain and ``kind`` "error" or "warning".
"""

import dataclasses
import functools
import os

import numpy as np
import pytest

import mountctl
from mountctl import cli, presets, road, vehicle
from mountctl.design.spec import load_spec
from mountctl.engine.drive import EngineDrive, EngineTorque, run_up_drive
from mountctl.engine.params import Engine
from mountctl.io import StiffnessTable, load_toml, read_stiffness_csv, save_toml
from mountctl.io.limits import MAX_TABLE_BYTES
from mountctl.nonlinear import kernels
from mountctl.studies import rundir
from mountctl.sweeps import grid, latin_hypercube, loss_peak, monte_carlo, sweep

M = presets.yim2002_mount()
E = presets.yim2002_engine()
NINES = "9" * 400
DATA = os.path.join(os.path.dirname(__file__), "..", "analyses", "data")
HEAD = "freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg"
MC = 'method = "monte_carlo"\ntolerances = { k_rubber = 0.05 }\n'


def _spec(body, initial=True):
    """A spec file with ``body`` (the initial mount given), loaded; its designs built."""

    def make(tmp):
        path = tmp / "spec.toml"
        head = f'initial = "{os.path.abspath(DATA)}/yim2002_mount.toml"\n' if initial else ""
        path.write_text(head + body, encoding="utf-8")
        spec = load_spec(path)
        return spec.designs()[:1], spec.function()

    return make


def _sweep_spec(lines):
    return _spec("[sweep]\n" + lines)


def _mount_file(edit):
    def make(tmp):
        with open(os.path.join(DATA, "yim2002_mount.toml"), encoding="utf-8") as fh:
            text = fh.read()
        path = tmp / "m.toml"
        path.write_text(edit(text), encoding="utf-8")
        return load_toml(path)

    return make


def _csv(text):
    def make(tmp):
        path = tmp / "rig.csv"
        path.write_text(text, encoding="utf-8")
        return read_stiffness_csv(path)

    return make


def _cli(*argv):
    def make(tmp):
        args = [a.replace("{tmp}", str(tmp)) for a in argv]
        try:
            status = cli.main(args)
        except SystemExit as exc:  # argparse: exit 2 with the message on stderr
            raise ValueError(_ERR.pop() if _ERR else f"exit {exc.code}") from None
        raise AssertionError(f"exit {status}, not an argument error")

    return make


_ERR: list = []
SPEC = os.path.join(DATA, "sweep_spec.toml")


def _call(f, *args, **kw):
    return lambda tmp: f(*args, **kw)


def _double(design):
    return {"y": 2 * design["x"]}


DESIGNS = [{"x": 1.0}, {"x": 2.0}]


def _big_file(tmp):
    path = tmp / "big.csv"
    with open(path, "wb") as fh:
        fh.truncate(MAX_TABLE_BYTES + 10)  # sparse: no disk used
    return read_stiffness_csv(path)


def _journal_garbage(tmp):
    path = tmp / "j.jsonl"
    sweep(_double, DESIGNS, path=path, progress=False)
    with open(path, "a", encoding="utf-8") as fh:
        fh.write("this is not json\n")
    return sweep(_double, DESIGNS, path=path, progress=False)


def _journal_other(tmp):
    path = tmp / "j.jsonl"
    sweep(_double, DESIGNS, path=path, progress=False)
    return sweep(functools.partial(_double), DESIGNS, path=path, progress=False)


def _unsafe_cache(tmp):
    folder = tmp / "cache"
    folder.mkdir()
    folder.chmod(0o777)
    os.environ["MOUNTCTL_CACHE_DIR"] = str(folder)
    try:
        kernels._PRIVATE.clear()
        return kernels._folder()
    finally:
        os.environ.pop("MOUNTCTL_CACHE_DIR")
        kernels._PRIVATE.clear()


CASES = [
    # ---- design-study specs: every key named with its file
    ("spec n fractional", _sweep_spec(MC + "n = 2.7\n"), "[sweep] n", "error"),
    ("spec n zero", _sweep_spec(MC + "n = 0\n"), "[sweep] n", "error"),
    ("spec n negative", _sweep_spec(MC + "n = -3\n"), "[sweep] n", "error"),
    ("spec n bool", _sweep_spec(MC + "n = true\n"), "[sweep] n", "error"),
    ("spec n text", _sweep_spec(MC + 'n = "10"\n'), "[sweep] n", "error"),
    ("spec n 400 digits", _sweep_spec(MC + f"n = {NINES}\n"), "[sweep] n", "error"),
    ("spec n over the limit", _sweep_spec(MC + "n = 100000000\n"), "[sweep] n", "error"),
    ("spec seed fractional", _sweep_spec(MC + "n = 2\nseed = 1.5\n"), "[sweep] seed", "error"),
    ("spec seed negative", _sweep_spec(MC + "n = 2\nseed = -1\n"), "[sweep] seed", "error"),
    ("spec points fractional", _sweep_spec(MC + "points = 2.5\n"), "[sweep] points", "error"),
    ("spec points too few", _sweep_spec(MC + "points = 1\n"), "[sweep] points", "error"),
    ("spec points too many", _sweep_spec(MC + "points = 1000000000\n"), "[sweep] points", "error"),
    ("spec harmonics fractional", _spec("harmonics = 1.5\n"), "harmonics", "error"),
    ("spec harmonics zero", _spec("harmonics = 0\n"), "harmonics", "error"),
    ("spec harmonics over 64", _spec("harmonics = 65\n"), "harmonics", "error"),
    ("spec harmonics text", _spec('harmonics = "3"\n'), "harmonics", "error"),
    (
        "spec sweep harmonics fractional",
        _sweep_spec(MC + "harmonics = 1.5\n"),
        "[sweep] harmonics",
        "error",
    ),
    (
        "spec amplitude text",
        _sweep_spec(MC + 'amplitude = "1e-3"\n'),
        "[sweep] amplitude",
        "error",
    ),
    ("spec amplitude zero", _sweep_spec(MC + "amplitude = 0.0\n"), "[sweep] amplitude", "error"),
    (
        "spec amplitude negative",
        _sweep_spec(MC + "amplitude = -1e-3\n"),
        "[sweep] amplitude",
        "error",
    ),
    ("spec amplitude nan", _sweep_spec(MC + "amplitude = nan\n"), "[sweep] amplitude", "error"),
    (
        "spec amplitude 400 digits",
        _sweep_spec(MC + f"amplitude = {NINES}\n"),
        "[sweep] amplitude",
        "error",
    ),
    (
        "spec amplitude in mm",
        _sweep_spec(MC + "amplitude = 1.0\n"),
        "[sweep] amplitude",
        "warning",
    ),
    (
        "spec freq three values",
        _sweep_spec(MC + "freq = [1.0, 2.0, 3.0]\n"),
        "[sweep] freq",
        "error",
    ),
    ("spec freq reversed", _sweep_spec(MC + "freq = [20.0, 2.0]\n"), "[sweep] freq", "error"),
    ("spec freq negative", _sweep_spec(MC + "freq = [-2.0, 20.0]\n"), "[sweep] freq[0]", "error"),
    ("spec freq text", _sweep_spec(MC + 'freq = ["2", 20.0]\n'), "[sweep] freq[0]", "error"),
    ("spec freq inf", _sweep_spec(MC + "freq = [2.0, inf]\n"), "[sweep] freq[1]", "error"),
    (
        "spec tolerance text",
        _sweep_spec('method = "monte_carlo"\ntolerances = { k_rubber = "x" }\n'),
        "tolerances.k_rubber",
        "error",
    ),
    (
        "spec tolerance unknown field",
        _sweep_spec('method = "monte_carlo"\ntolerances = { nosuch = 0.1 }\n'),
        "nosuch",
        "error",
    ),
    (
        "spec tolerance over one",
        _sweep_spec('method = "monte_carlo"\ntolerances = { k_rubber = 5.0 }\n'),
        "tolerances.k_rubber",
        "error",
    ),
    (
        "spec tolerance negative",
        _sweep_spec('method = "monte_carlo"\ntolerances = { k_rubber = -0.1 }\n'),
        "tolerances.k_rubber",
        "error",
    ),
    (
        "spec tolerances not a table",
        _sweep_spec('method = "monte_carlo"\ntolerances = 0.05\n'),
        "tolerances",
        "error",
    ),
    ("spec method unknown", _sweep_spec('method = "sobol"\n'), "method", "error"),
    ("spec sweep not a table", _spec("sweep = 3\n"), "[sweep]", "error"),
    ("spec sweep unknown key", _sweep_spec(MC + "nn = 3\n"), "'nn'", "error"),
    (
        "spec design text",
        _spec('[design]\ntrack_length = ["a", 0.2]\n'),
        "[design] track_length[0]",
        "error",
    ),
    (
        "spec design 400 digits",
        _spec(f"[design]\ntrack_length = [0.1, {NINES}]\n"),
        "[design] track_length[1]",
        "error",
    ),
    (
        "spec design reversed",
        _spec("[design]\ntrack_length = [0.2, 0.1]\n"),
        "[design] track_length",
        "error",
    ),
    ("spec design unknown field", _spec("[design]\nlength = [0.1, 0.2]\n"), "'length'", "error"),
    ("spec design not a pair", _spec("[design]\ntrack_length = 0.1\n"), "track_length", "error"),
    (
        "spec grid too large",
        _spec(
            "[design]\ntrack_length = [0.1, 0.2]\ntrack_area = [1e-5, "
            '2e-5]\n[sweep]\nmethod = "grid"\nn = 5000\n'
        ),
        "[sweep] n",
        "error",
    ),
    ("spec unknown top key", _spec("harmonic = 3\n"), "'harmonic'", "error"),
    ("spec no initial", _spec("harmonics = 1\n", initial=False), "initial", "error"),
    ("spec initial number", _spec("initial = 3\n", initial=False), "initial", "error"),
    (
        "spec initial missing file",
        _spec('initial = "nosuch.toml"\n', initial=False),
        "nosuch.toml",
        "error",
    ),
    (
        "spec initial inline bad",
        _spec("initial = { k_rubber = -1.0 }\n", initial=False),
        "initial",
        "error",
    ),
    ("spec invalid toml", _spec("harmonics = = 3\n"), "spec.toml", "error"),
    ("spec target unknown kind", _spec('[[target]]\nkind = "nosuch"\n'), "[[target]] 1", "error"),
    (
        "spec target freq text",
        _spec('[[target]]\nkind = "loss_peak_at"\nfreq = "9"\namplitude = 1e-3\n'),
        "[[target]] 1",
        "error",
    ),
    (
        "spec target unknown field",
        _spec('[[target]]\nkind = "loss_peak_at"\nfreq = 9.0\namp = 1e-3\n'),
        "[[target]] 1",
        "error",
    ),
    (
        "spec not UTF-8",
        lambda tmp: (
            (tmp / "s.toml").write_bytes(b'initial = "\xff"\n') and load_spec(tmp / "s.toml")
        ),
        "UTF-8",
        "error",
    ),
    ("spec /dev/zero", _call(load_spec, "/dev/zero"), "/dev/zero", "error"),
    ("spec missing", lambda tmp: load_spec(tmp / "none.toml"), "none.toml", "error"),
    ("spec a folder", lambda tmp: load_spec(tmp), "cannot be read", "error"),
    # ---- parameter files
    (
        "toml 400 digits",
        _mount_file(lambda t: t.replace("k_rubber = ", f"k_rubber = {NINES} #", 1)),
        "k_rubber",
        "error",
    ),
    ("toml /dev/zero", _call(load_toml, "/dev/zero"), "/dev/zero", "error"),
    (
        "save_toml comment NUL",
        lambda tmp: save_toml(M, tmp / "m.toml", comment="a\x00b"),
        "comment",
        "error",
    ),
    (
        "save_toml comment escape",
        lambda tmp: save_toml(M, tmp / "m.toml", comment="\x1b[31m"),
        "comment",
        "error",
    ),
    (
        "save_toml comment DEL",
        lambda tmp: save_toml(M, tmp / "m.toml", comment="a\x7f"),
        "comment",
        "error",
    ),
    (
        "save_toml comment bytes",
        lambda tmp: save_toml(M, tmp / "m.toml", comment=b"x"),
        "comment",
        "error",
    ),
    ("save_toml not a set", lambda tmp: save_toml({"k": 1}, tmp / "m.toml"), "dict", "error"),
    # ---- measured tables
    ("csv /dev/zero", _call(read_stiffness_csv, "/dev/zero"), "/dev/zero", "error"),
    ("csv over 64 MB", _big_file, "big.csv", "error"),
    ("csv quoted newline", _csv(f'{HEAD}\n10,"1\n",450,30\n'), "quoted", "error"),
    ("csv 400 digits", _csv(f"{HEAD}\n10,1,{NINES},30\n"), "row 2", "error"),
    (
        "csv amplitude 1 m",
        _csv("freq_hz,amplitude_m,stiffness_n_per_m,loss_angle_deg\n10,1.0,4.5e5,30\n"),
        "amplitude[0]",
        "warning",
    ),
    (
        "csv not UTF-8",
        lambda tmp: (
            (tmp / "r.csv").write_bytes(b"freq_hz\xff\n") and read_stiffness_csv(tmp / "r.csv")
        ),
        "UTF-8",
        "error",
    ),
    (
        "table amplitude 1 m",
        _call(StiffnessTable, [10.0], [1.0], [4e5], [30.0]),
        "amplitude[0]",
        "warning",
    ),
    (
        "table amplitude negative",
        _call(StiffnessTable, [10.0], [-1e-3], [4e5], [30.0]),
        "amplitude[0]",
        "error",
    ),
    (
        "table magnitude nan",
        _call(StiffnessTable, [10.0, 11.0], [1e-3] * 2, [4e5, np.nan], [30.0] * 2),
        "magnitude[1]",
        "error",
    ),
    (
        "table lengths differ",
        _call(StiffnessTable, [10.0, 11.0], [1e-3], [4e5], [30.0]),
        "amplitude",
        "error",
    ),
    # ---- the command line: counts and grids
    (
        "cli workers zero",
        _cli("sweep", SPEC, "--out", "{tmp}/o", "--workers", "0"),
        "--workers",
        "error",
    ),
    (
        "cli workers negative",
        _cli("sweep", SPEC, "--out", "{tmp}/o", "--workers", "-2"),
        "--workers",
        "error",
    ),
    (
        "cli workers text",
        _cli("sweep", SPEC, "--out", "{tmp}/o", "--workers", "two"),
        "--workers",
        "error",
    ),
    (
        "cli chunk size zero",
        _cli("sweep", SPEC, "--out", "{tmp}/o", "--chunk-size", "0"),
        "--chunk-size",
        "error",
    ),
    (
        "cli chunk size fractional",
        _cli("sweep", SPEC, "--out", "{tmp}/o", "--chunk-size", "1.5"),
        "--chunk-size",
        "error",
    ),
    ("cli n zero", _cli("sweep", SPEC, "--out", "{tmp}/o", "--n", "0"), "--n", "error"),
    ("cli n fractional", _cli("sweep", SPEC, "--out", "{tmp}/o", "--n", "2.7"), "--n", "error"),
    ("cli n exponent", _cli("sweep", SPEC, "--out", "{tmp}/o", "--n", "1e3"), "--n", "error"),
    (
        "cli freq huge count",
        _cli("stiffness", "--freq", "1:50:1000000000000"),
        "1:50:1000000000000",
        "error",
    ),
    ("cli freq count zero", _cli("stiffness", "--freq", "1:50:0"), "1:50:0", "error"),
    ("cli freq two parts", _cli("stiffness", "--freq", "1:50"), "1:50", "error"),
    ("cli freq nan", _cli("stiffness", "--freq", "nan:50:10"), "nan:50:10", "error"),
    ("reproduce out NUL", _call(rundir.out_path, "a\x00b"), "--out", "error"),
    ("reproduce out blank", _call(rundir.out_path, "  "), "--out", "error"),
    # ---- sweeps
    (
        "sweep chunk_size zero",
        _call(sweep, _double, DESIGNS, chunk_size=0, progress=False),
        "chunk_size",
        "error",
    ),
    (
        "sweep chunk_size fractional",
        _call(sweep, _double, DESIGNS, chunk_size=2.5, progress=False),
        "chunk_size",
        "error",
    ),
    (
        "sweep chunk_size bool",
        _call(sweep, _double, DESIGNS, chunk_size=True, progress=False),
        "chunk_size",
        "error",
    ),
    (
        "sweep study not text",
        _call(sweep, _double, DESIGNS, study=3, progress=False),
        "study",
        "error",
    ),
    ("sweep journal garbage line", _journal_garbage, "line", "error"),
    ("sweep journal of another study", _journal_other, "another study", "error"),
    ("grid n fractional", _call(grid, None, {"x": (0.0, 1.0)}, 2.7), "n", "error"),
    ("grid n zero", _call(grid, None, {"x": (0.0, 1.0)}, 0), "n", "error"),
    (
        "grid too many designs",
        _call(grid, None, {"x": (0, 1), "y": (0, 1), "z": (0, 1)}, 1000),
        "designs",
        "error",
    ),
    (
        "lhs seed fractional",
        _call(latin_hypercube, None, {"x": (0.0, 1.0)}, 4, seed=1.5),
        "seed",
        "error",
    ),
    ("lhs n text", _call(latin_hypercube, None, {"x": (0.0, 1.0)}, "4", seed=1), "n", "error"),
    (
        "monte_carlo n fractional",
        _call(monte_carlo, M, {"k_rubber": 0.05}, 2.5, seed=0),
        "n",
        "error",
    ),
    (
        "monte_carlo seed negative",
        _call(monte_carlo, M, {"k_rubber": 0.05}, 2, seed=-1),
        "seed",
        "error",
    ),
    ("loss_peak points fractional", _call(loss_peak, M, points=10.5), "points", "error"),
    ("range reversed", _call(grid, None, {"x": (1.0, 0.0)}, 3), "'x'", "error"),
    # ---- the engine drive: the speed limit wherever a speed enters
    ("EngineDrive rpm over 30000", _call(EngineDrive, E, 1e6), "rpm", "error"),
    ("EngineDrive rpm negative", _call(EngineDrive, E, -1.0), "rpm", "error"),
    ("EngineDrive rpm nan", _call(EngineDrive, E, np.nan), "rpm", "error"),
    ("EngineDrive rpm text", _call(EngineDrive, E, "1500"), "rpm", "error"),
    ("EngineDrive rpm_rate inf", _call(EngineDrive, E, 1500.0, np.inf), "rpm_rate", "error"),
    ("EngineDrive rpm_rate huge", _call(EngineDrive, E, 1500.0, 1e9), "rpm_rate", "error"),
    ("EngineDrive phase nan", _call(EngineDrive, E, 1500.0, 0.0, np.nan), "phase", "error"),
    ("EngineDrive not an engine", _call(EngineDrive, M, 1500.0), "engine", "error"),
    (
        "drive ramp beyond 30000",
        lambda tmp: EngineDrive(E, 29_000.0, 1000.0).force([0.0, 5.0]),
        "30000",
        "error",
    ),
    (
        "run_up_drive rpm_end over 30000",
        _call(run_up_drive, E, 300.0, 1e6, 10.0),
        "rpm_end",
        "error",
    ),
    (
        "run_up_drive rpm_start negative",
        _call(run_up_drive, E, -5.0, 500.0, 10.0),
        "rpm_start",
        "error",
    ),
    ("run_up_drive duration zero", _call(run_up_drive, E, 300.0, 500.0, 0.0), "duration", "error"),
    (
        "torque amplitude over 30000",
        lambda tmp: EngineTorque(presets.yim2002_crank_train()).amplitude([1e6]),
        "rpm",
        "error",
    ),
    (
        "run_up rpm_end over 30000",
        lambda tmp: vehicle.run_up(
            vehicle.engine_on_mount(E, presets.yim2002_rubber_mount()), E, 300.0, 1e6, 2.0
        ),
        "rpm_end",
        "error",
    ),
    (
        "run_up dt undersamples",
        lambda tmp: vehicle.run_up(
            vehicle.engine_on_mount(E, presets.yim2002_rubber_mount()),
            E,
            300.0,
            500.0,
            2.0,
            dt=0.01,
        ),
        "dt",
        "error",
    ),
    (
        "run_up cycles fractional",
        lambda tmp: vehicle.run_up(
            vehicle.engine_on_mount(E, presets.yim2002_rubber_mount()),
            E,
            300.0,
            500.0,
            2.0,
            cycles=1.5,
        ),
        "cycles",
        "error",
    ),
    (
        "linear_steady_state rpm over 30000",
        lambda tmp: vehicle.linear_steady_state(
            vehicle.engine_on_mount(E, presets.yim2002_rubber_mount()), E, [1e6], "z_engine"
        ),
        "rpm",
        "error",
    ),
    # ---- roads and the constructors' unit hints
    (
        "rough road range in mm",
        _call(road.paper_rough_road, 20.0, elevation_range=50),
        "elevation_range",
        "warning",
    ),
    (
        "rough road range in cm",
        _call(road.paper_rough_road, 20.0, elevation_range=5),
        "elevation_range",
        "warning",
    ),
    (
        "rough road range negative",
        _call(road.paper_rough_road, 20.0, elevation_range=-0.05),
        "elevation_range",
        "error",
    ),
    ("rough road too long", _call(road.paper_rough_road, 1e9), "length", "error"),
    ("Engine in mm", _call(Engine, 75, 1.67, 44.5, 155), "crank_radius", "warning"),
    (
        "stiffness_tf frequency without amplitude",
        _call(mountctl.stiffness_tf, M, frequency=10),
        "frequency",
        "error",
    ),
    (
        "mount k_bulge implausible",
        _call(dataclasses.replace, M, k_bulge=1e22),
        "k_bulge",
        "warning",
    ),
    ("kernel cache writable by others", _unsafe_cache, "other users can write", "warning"),
    # ---- units and types at the public entry points
    (
        "quarter car stiffness in N/mm",
        _call(vehicle.quarter_car, 400.0, 40.0, 22.0, 1500.0, 2.0e5),
        "k_suspension = 22.0 N/m",
        "warning",
    ),
    (
        "viscosity in cSt",
        _call(dataclasses.replace, M, viscosity=1.8),
        "it looks like cSt",
        "warning",
    ),
    (
        "engine mass in grams",
        _call(dataclasses.replace, E, mass=75000.0),
        "it looks like g",
        "warning",
    ),
    (
        "spec without a sweep table",
        _spec("[design]\ntrack_length = [0.05, 0.2]\n"),
        "no [sweep] table",
        "error",
    ),
    (
        "harmonic-balance options by name",
        _call(mountctl.dynamic_stiffness, M, [10.0], 1e-3, 3, options="fast"),
        "options must be an HBOptions",
        "error",
    ),
]


@pytest.fixture(autouse=True)
def _stderr(capsys):
    """Keep argparse's message (stderr) for the command-line cases."""
    yield
    _ERR.clear()


@pytest.mark.parametrize(("case", "make", "word", "kind"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_named(tmp_path, capsys, case, make, word, kind):
    if case.startswith("cli "):

        def wrapped(tmp):
            try:
                return make(tmp)
            except ValueError:
                raise ValueError(capsys.readouterr().err) from None

        call = wrapped
    else:
        call = make
    if kind == "warning":
        with pytest.warns(UserWarning) as seen:
            call(tmp_path)
        text = " ".join(str(w.message) for w in seen)
    else:
        with pytest.raises(ValueError) as info:
            call(tmp_path)
        text = str(info.value)
    assert word in text, f"{case}: {text}"
    assert "Traceback" not in text


def test_a_negative_stiffness_is_a_sign_error_not_a_unit():
    with pytest.raises(ValueError) as info:
        dataclasses.replace(M, k_rubber=-1.0)
    assert "k_rubber" in str(info.value) and "looks like" not in str(info.value)


def test_a_sweep_of_something_not_callable_fails_before_any_design():
    with pytest.raises(TypeError, match="function must be callable"):
        sweep(None, [1, 2])


def test_the_battery_holds_distinct_kinds():
    names = [c[0] for c in CASES]
    assert len(names) == len(set(names)) and len(names) >= 120
