"""The explicit compiled Dormand–Prince scheme of the vehicle simulations, against CVODES (BDF)
at tight tolerances, python-control's linear simulation, and its own error test."""

import dataclasses
import math
import threading

import numpy as np
import pytest

import mountctl
from mountctl import road, vehicle
from mountctl.vehicle import explicit, nonlinear_sim

TIGHT = vehicle.SimulationOptions(integrator="cvodes", reltol=1e-11, abstol=1e-14)
DOPRI = vehicle.SimulationOptions(integrator="dopri5")


@pytest.fixture(scope="module")
def parts():
    mount, engine = mountctl.presets.yim2002_mount(), mountctl.presets.yim2002_engine()
    qc = dataclasses.asdict(vehicle.default_quarter_car())
    return qc, mount, engine


def _rough(t):
    return road.road_inputs(road.paper_rough_road(60.0), t, road.PAPER_SPEED)


def _rel_rms(a, b, names):
    return max(abs(a.rms(n) / b.rms(n) - 1.0) for n in names)


def test_quarter_car_on_the_rough_road_equals_tight_cvodes(parts):
    qc, mount, engine = parts
    sys = vehicle.quarter_car(**qc, engine=engine, mount=mount, track="open")
    t = np.arange(0.0, 1.0, 1e-3)
    kw = {"mounts": mount, "road": _rough(t + 0.5), "engine": vehicle.EngineDrive(engine, 1500.0)}
    fast = vehicle.simulate_nonlinear(sys, t, **kw)  # "auto": the explicit scheme
    ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
    assert fast.options["solver"].startswith("dopri5")
    assert fast.options["error_estimate"] <= 1.0
    names = ["a_engine", "a_body", "f_mount", "v_chamber_mount"]
    assert _rel_rms(fast, ref, names) < 1e-6
    for n in names:
        assert np.max(np.abs(fast.outputs[n] - ref.outputs[n])) < 1e-5 * np.max(
            np.abs(ref.outputs[n])
        ), n


def test_decoupler_cage_contacts_are_refined_and_match_cvodes(parts):
    qc, mount, engine = parts
    dec = dataclasses.replace(mount, decoupler=mountctl.presets.assumed_decoupler())
    sys = vehicle.quarter_car(**qc, engine=engine, mount=dec, track="open")
    t = np.arange(0.0, 0.4, 1e-3)
    kw = {"mounts": dec, "road": _rough(t + 0.8), "engine": vehicle.EngineDrive(engine, 1500.0)}
    fast = vehicle.simulate_nonlinear(sys, t, **kw, options=DOPRI)
    ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
    assert ref.peak("x_plate_mount") > dec.decoupler.gap  # the plate reaches the cage
    assert fast.options["max_substeps"] > 1  # the contacts were stepped finer
    assert fast.options["error_estimate"] <= 1.0
    names = ["a_engine", "x_plate_mount", "f_mount"]
    assert _rel_rms(fast, ref, names) < 2e-6
    for n in names:
        assert np.max(np.abs(fast.outputs[n] - ref.outputs[n])) < 2e-5 * np.max(
            np.abs(ref.outputs[n])
        ), n


def test_a_coarse_output_grid_is_subdivided(parts):
    # 100 Hz engine force on a 4 ms output grid: 2.5 points per period
    _, mount, engine = parts
    sys = vehicle.engine_on_mount(engine, mount, track="open")
    t = np.arange(0.0, 0.4, 4e-3)
    kw = {"mounts": mount, "engine": vehicle.EngineDrive(engine, 3000.0)}
    fast = vehicle.simulate_nonlinear(sys, t, **kw, options=DOPRI)
    ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
    assert fast.options["max_substeps"] >= 4
    for n in ("z_engine", "f_mount"):
        assert np.max(np.abs(fast.outputs[n] - ref.outputs[n])) < 1e-5 * np.max(
            np.abs(ref.outputs[n])
        ), n


def test_an_unstable_first_step_on_a_very_coarse_grid_is_refined_not_a_crash(parts):
    # 80 ms output interval: the first try diverges (its error estimate near the largest float);
    # the refinement grows by at most 16 per retry and finds the stable substep
    qc, mount, engine = parts
    sys = vehicle.quarter_car(**qc, engine=engine, mount=mount, track="open")
    t = np.arange(0.0, 3.0, 0.08)
    kw = {"mounts": mount, "engine": vehicle.EngineDrive(engine, 400.0)}
    fast = vehicle.simulate_nonlinear(sys, t, **kw, options=DOPRI)
    ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
    assert 64 < fast.options["max_substeps"] <= 1024
    assert _rel_rms(fast, ref, ["a_engine", "f_mount"]) < 1e-6
    # "auto" too: more than 64 substeps, but of more than 1/64 ms, are a coarse grid (not stiff)
    auto = vehicle.simulate_nonlinear(sys, t, **kw)
    np.testing.assert_array_equal(auto.outputs["a_engine"], fast.outputs["a_engine"])


def test_a_max_step_beyond_the_substep_limit(parts):
    _, mount, engine = parts
    sys = vehicle.engine_on_mount(engine, mount, track="open")
    t = np.arange(0.0, 0.005, 1e-3)
    kw = {"mounts": mount, "engine": vehicle.EngineDrive(engine, 1500.0)}
    tiny = vehicle.SimulationOptions(integrator="dopri5", max_step=1e-7)
    with pytest.raises(RuntimeError, match=r"max_step = 1e-07 s asks for 16384 substeps"):
        vehicle.simulate_nonlinear(sys, t, **kw, options=tiny)
    auto = vehicle.simulate_nonlinear(
        sys, t, **kw, options=dataclasses.replace(tiny, integrator="auto")
    )
    assert auto.options["solver"] == "casadi cvodes" and "max_step" in auto.options["explicit"]
    with pytest.raises(ValueError, match="max_num_steps must be a whole number"):
        vehicle.SimulationOptions(max_num_steps=2.5)
    # CVODES cannot cover an interval in max_num_steps steps of 1e-8 s either: both reasons
    tinier = vehicle.SimulationOptions(max_step=1e-8)
    both = r"(?s)failed .*\(before it, the explicit scheme: max_step"
    with pytest.raises(RuntimeError, match=both):
        vehicle.simulate_nonlinear(sys, t, **kw, options=tinier)


def test_a_system_without_channels(parts):
    # the rubber-mounted quarter car: no channel laws, the linear part alone
    qc, _, engine = parts
    rubber = mountctl.presets.yim2002_rubber_mount()
    sys = vehicle.quarter_car(**qc, engine=engine, mount=rubber, rubber="viscous")
    t = np.arange(0.0, 1.0, 1e-3)
    z = _rough(t + 0.2)
    fast = vehicle.simulate_nonlinear(sys, t, road=z, options=DOPRI)
    ref = vehicle.simulate_nonlinear(sys, t, road=z, options=TIGHT)
    # python-control interpolates the road linearly between samples, the splines cubically
    lin = vehicle.simulate_linear(sys, t, road=z)
    for n in ("a_engine", "a_body", "f_mount"):
        peak = np.max(np.abs(ref.outputs[n]))
        assert np.max(np.abs(fast.outputs[n] - ref.outputs[n])) < 1e-6 * peak, n
        assert np.max(np.abs(fast.outputs[n] - lin.outputs[n])) < 1e-4 * peak, n


def test_too_few_substeps_raise_or_change_to_cvodes(parts, monkeypatch):
    qc, mount, engine = parts
    dec = dataclasses.replace(mount, decoupler=mountctl.presets.assumed_decoupler())
    sys = vehicle.quarter_car(**qc, engine=engine, mount=dec, track="open")
    t = np.arange(0.0, 0.3, 1e-3)
    kw = {"mounts": dec, "road": _rough(t + 0.8), "engine": vehicle.EngineDrive(engine, 1500.0)}
    few = vehicle.SimulationOptions(integrator="dopri5", max_num_steps=1)
    with pytest.raises(RuntimeError, match=r"more than 1 substeps .* from t = "):
        vehicle.simulate_nonlinear(sys, t, **kw, options=few)
    monkeypatch.setattr(nonlinear_sim, "AUTO_SUBSTEPS", 1)
    monkeypatch.setattr(nonlinear_sim, "AUTO_MIN_STEP", math.inf)
    res = vehicle.simulate_nonlinear(sys, t, **kw)
    assert res.options["solver"] == "casadi cvodes"
    assert "substeps" in res.options["explicit"]


def test_the_error_test_follows_the_tolerance(parts):
    # tighter tolerances: more substeps, and a result closer to the tight reference
    _, mount, engine = parts
    sys = vehicle.engine_on_mount(engine, mount, track="open")
    t = np.arange(0.0, 0.3, 1e-3)
    kw = {"mounts": mount, "engine": vehicle.EngineDrive(engine, 2400.0)}
    ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
    errs, steps = [], []
    for rtol in (1e-5, 1e-9):
        opts = vehicle.SimulationOptions(integrator="dopri5", reltol=rtol, abstol=rtol * 1e-3)
        res = vehicle.simulate_nonlinear(sys, t, **kw, options=opts)
        errs.append(np.max(np.abs(res.outputs["f_mount"] - ref.outputs["f_mount"])))
        steps.append(res.options["steps"])
    assert steps[1] > steps[0]
    assert errs[1] < 0.1 * errs[0]
    assert errs[1] < 1e-7 * np.max(np.abs(ref.outputs["f_mount"]))


def test_threads_share_one_build(parts, monkeypatch):
    _, mount, engine = parts
    sys = vehicle.engine_on_mount(engine, mount, track="open")
    t = np.arange(0.0, 0.2, 1e-3)
    kw = {"mounts": mount, "engine": vehicle.EngineDrive(engine, 1800.0), "options": DOPRI}
    monkeypatch.setattr(explicit, "_BUILT", {})
    out = [None, None]

    def run(i):
        out[i] = vehicle.simulate_nonlinear(sys, t, **kw).outputs["f_mount"]

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(explicit._BUILT) == 1
    np.testing.assert_array_equal(out[0], out[1])


def test_designs_of_one_structure_share_one_compiled_block(parts, monkeypatch):
    # another body mass and another track: the same block, the new design's own answer
    qc, mount, engine = parts
    monkeypatch.setattr(explicit, "_BUILT", {})
    t = np.arange(0.0, 0.3, 1e-3)
    drive = vehicle.EngineDrive(engine, 2100.0)
    designs = [
        (qc, mount),
        ({**qc, "sprung_mass": 1.3 * qc["sprung_mass"]},
         dataclasses.replace(mount, track_length=1.2 * mount.track_length)),
    ]  # fmt: skip
    for q, m in designs:
        sys = vehicle.quarter_car(**q, engine=engine, mount=m, track="open")
        kw = {"mounts": m, "road": _rough(t + 0.3), "engine": drive}
        fast = vehicle.simulate_nonlinear(sys, t, **kw, options=DOPRI)
        ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
        assert _rel_rms(fast, ref, ["a_engine", "f_mount"]) < 1e-6
    assert len(explicit._BUILT) == 1


def test_full_vehicle_designs_share_one_factored_block_and_match_cvodes(monkeypatch):
    # the powertrain's accelerations are the factored dense rows of the right-hand side
    from mountctl.powertrain import yim2002_powertrain

    pt = yim2002_powertrain("hydraulic")
    heavy = dataclasses.replace(pt, mass=1.25 * pt.mass)
    params = vehicle.default_full_vehicle()
    t = np.arange(0.0, 0.25, 1e-3)
    z = road.road_inputs(
        road.paper_rough_road(60.0), t + 0.5, road.PAPER_SPEED, wheelbase=params.wheelbase,
        right=road.paper_rough_road(60.0, seed=2003),
    )  # fmt: skip
    drive = vehicle.EngineDrive(mountctl.presets.yim2002_engine(), 1500.0)
    monkeypatch.setattr(explicit, "_BUILT", {})
    names = ["a_engine", "a_body", "a_body_mount_engine", "a_body_mount_rear"]
    runs = []
    for p in (pt, heavy):
        sys = vehicle.full_vehicle(params, p, track="open")
        kw = {"mounts": {m.name: m.stiffness for m in p.mounts}, "road": z, "engine": drive}
        fast = vehicle.simulate_nonlinear(sys, t, **kw, options=DOPRI)
        ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
        assert _rel_rms(fast, ref, names) < 1e-6
        for n in names:
            assert np.max(np.abs(fast.outputs[n] - ref.outputs[n])) < 1e-5 * np.max(
                np.abs(ref.outputs[n])
            ), n
        runs.append(fast)
    assert len(explicit._BUILT) == 1
    assert abs(runs[1].rms("a_engine") / runs[0].rms("a_engine") - 1) > 1e-3  # its own answer


def test_the_least_recently_used_block_is_dropped(parts, monkeypatch):
    qc, mount, engine = parts
    sys = vehicle.quarter_car(**qc, engine=engine, mount=mount, track="open")
    t = np.arange(0.0, 0.1, 1e-3)
    kw = {"road": _rough(t + 0.3), "options": DOPRI}
    drive = vehicle.EngineDrive(engine, 2100.0)
    laminar = dataclasses.replace(mount, friction="laminar")  # another law: another structure
    monkeypatch.setattr(explicit, "_BUILT", {})
    monkeypatch.setattr(explicit, "MAX_BUILT", 2)
    first = vehicle.simulate_nonlinear(sys, t, **kw, mounts=mount, engine=drive).outputs[
        "a_engine"
    ]
    vehicle.simulate_nonlinear(sys, t, **kw, mounts=mount)  # no engine: another structure
    with_engine, without = list(explicit._BUILT)
    vehicle.simulate_nonlinear(sys, t, **kw, mounts=mount, engine=drive)  # now the newest
    assert list(explicit._BUILT) == [without, with_engine]
    vehicle.simulate_nonlinear(sys, t, **kw, mounts=laminar)
    assert len(explicit._BUILT) == 2 and without not in explicit._BUILT
    assert with_engine in explicit._BUILT
    again = vehicle.simulate_nonlinear(sys, t, **kw, mounts=mount, engine=drive).outputs[
        "a_engine"
    ]
    np.testing.assert_array_equal(again, first)


def test_implicit_runs_of_two_designs_in_threads_give_the_serial_numbers(parts):
    # each CVODES run generates its model's C code: the generation is private to the call
    qc, mount, engine = parts
    t = np.arange(0.0, 0.05, 1e-3)
    drive = vehicle.EngineDrive(engine, 1800.0)
    designs = [mount, dataclasses.replace(mount, track_length=1.3 * mount.track_length)]
    systems = [vehicle.quarter_car(**qc, engine=engine, mount=m, track="open") for m in designs]
    opts = vehicle.SimulationOptions(integrator="cvodes")

    def run(i):
        kw = {"mounts": designs[i], "engine": drive, "options": opts}
        return vehicle.simulate_nonlinear(systems[i], t, **kw).outputs["a_engine"]

    serial = [run(0), run(1)]
    assert not np.array_equal(serial[0], serial[1])
    for _ in range(3):
        out, errors = [None, None], []
        barrier = threading.Barrier(2)

        def work(i, out=out, errors=errors, barrier=barrier):
            barrier.wait()
            try:
                out[i] = run(i)
            except Exception as exc:  # any: the assertion names it
                errors.append(f"{type(exc).__name__}: {exc}")

        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        assert not errors, errors
        for i in range(2):
            np.testing.assert_array_equal(out[i], serial[i])


def test_a_small_max_step_runs_in_bounded_pieces(parts, monkeypatch):
    # memory follows the substeps of one run: at most 2048 (or one output interval)
    _, mount, engine = parts
    sys = vehicle.engine_on_mount(engine, mount, track="open")
    t = np.arange(0.0, 0.05, 1e-3)
    kw = {"mounts": mount, "engine": vehicle.EngineDrive(engine, 1500.0)}
    sizes = []
    run_block = explicit._run_block

    def spy(block, acc, times, *args):
        sizes.append(times.size)
        return run_block(block, acc, times, *args)

    monkeypatch.setattr(explicit, "_run_block", spy)
    fine = vehicle.SimulationOptions(integrator="dopri5", max_step=1e-3 / 256)
    res = vehicle.simulate_nonlinear(sys, t, **kw, options=fine)
    assert max(sizes) <= 2048 and sum(sizes) >= 49 * 256
    ref = vehicle.simulate_nonlinear(sys, t, **kw, options=TIGHT)
    assert np.max(np.abs(res.outputs["f_mount"] - ref.outputs["f_mount"])) < 1e-6 * np.max(
        np.abs(ref.outputs["f_mount"])
    )
