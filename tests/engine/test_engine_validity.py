"""The engine on its mount reports the model's validity numbers and warns per kind, naming the
speeds; at H = 1 (the engine's displacement a pure sinusoid) they equal those of the mount
driven by that sinusoid (the dynamic stiffness at the same amplitude and frequency)."""

import warnings

import numpy as np
import pytest

import mountctl
from mountctl.presets import yim2002_engine, yim2002_mount
from mountctl.warnings import VALIDITY_WARNINGS, FluidStrokeWarning, ModelValidityWarning

RPM = np.array([300.0, 405.0, 600.0, 1500.0])


def _quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        return fn(*args, **kw)


def test_validity_numbers_equal_the_mount_driven_by_the_engines_displacement():
    m = yim2002_mount()
    run = _quiet(mountctl.engine_response, m, yim2002_engine(), RPM, 1)
    for j, (x, f) in enumerate(zip(run.displacement, run.frequency, strict=True)):
        k = _quiet(mountctl.dynamic_stiffness, m, [f], [x], 1)
        assert run.stroke_ratio[j] == pytest.approx(k.stroke_ratio[0, 0], rel=1e-6)
        assert run.reynolds[j] == pytest.approx(k.reynolds[0, 0], rel=1e-6)
        assert run.stokes_reynolds[j] == pytest.approx(k.stokes_reynolds[0, 0], rel=1e-6)
        assert run.quasi_steady_error[j] == pytest.approx(k.quasi_steady_error[0, 0], rel=1e-6)
        for kind, mask in run.validity.items():
            assert mask[j] == k.validity[kind][0, 0], kind


def test_a_kind_past_its_limit_warns_once_naming_the_speeds():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = mountctl.engine_response(yim2002_mount(), yim2002_engine(), RPM, 1)
    stroke = run.validity["stroke"]
    assert stroke.any()
    mine = [w for w in caught if w.category is FluidStrokeWarning]
    assert len(mine) == 1 and str(mine[0].message).startswith("engine_response")
    assert stroke.tolist() == [True, True, False, False]  # near the resonance, one run
    assert str(mine[0].message).endswith(" at 2 point(s): 300-405 rpm")


def test_the_warnings_name_runs_of_neighbouring_speeds():
    """A fine grid through the resonance: each kind's warning counts its speeds and names
    each run of neighbouring ones by its ends, as dynamic_stiffness names runs of
    frequencies."""
    rpm = np.linspace(150.0, 600.0, 31)  # 15 rpm apart: 196.99 would read 197
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = mountctl.engine_response(yim2002_mount(), yim2002_engine(), rpm, 1)
    text = {w.category: str(w.message) for w in caught}
    for kind, (category, _) in VALIDITY_WARNINGS.items():
        mask = run.validity[kind]
        if not mask.any():
            assert category not in text
            continue
        idx = np.flatnonzero(mask)
        groups = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        named = ", ".join(
            f"{rpm[g[0]]:g}-{rpm[g[-1]]:g} rpm" if g.size > 1 else f"{rpm[g[0]]:g} rpm"
            for g in groups
        )
        assert text[category].endswith(f" at {idx.size} point(s): {named}"), kind
    # the resonance's band, read off the mask: one run each, 255-480 rpm of the stroke
    assert text[FluidStrokeWarning].endswith("at 16 point(s): 255-480 rpm")


def test_a_rubber_mount_passes_no_limit():
    run = mountctl.engine_response(mountctl.presets.yim2002_rubber_mount(), yim2002_engine(), RPM)
    assert not any(mask.any() for mask in run.validity.values())


def test_the_figure_marks_the_speeds_past_a_limit():
    run = _quiet(mountctl.engine_response, yim2002_mount(), yim2002_engine(), RPM, 1)
    axs = mountctl.engine_response_plot(run, validity=True)
    marked = [ln for ln in axs[0].lines if ln.get_marker() == "D" and len(ln.get_xdata())]
    assert len(marked) == 1
    np.testing.assert_array_equal(marked[0].get_xdata(), RPM[run.validity["stroke"]])
    labels = axs[0].get_legend_handles_labels()[1]
    assert "fluid stroke longer than the track" in labels
