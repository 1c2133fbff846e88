"""The quick reproduction against the summary it gave before the layout change.

``tests/data/reference_summary_quick.json`` is ``mountctl reproduce --quick``'s
``summary.json`` from before the move of the mount into ``mountctl/mount`` and of the solvers
into ``mountctl/nonlinear``. Every numeric value of today's quick summary must equal it to
1e-9 relative (1e-15 absolute for zeros), with the same keys, and every study must write the
same figures. The exceptions, each with its tolerance and its reason, are in :data:`CHANGED`.

Regenerated in the change of the causal rubber: the four-state constant-loss ladder
(``"prony"``, now the default of the blocks and of ``full_vehicle``) replaced the 11-branch
ladder and the viscous default. These keys were replaced by the new run's values:

* ``vehicle.class_c.body_wk_rms_m_s2.hydraulic`` 0.372122 -> 0.378521 (+1.72 %) and ``.rubber``
  0.400188 -> 0.424610 (+6.10 %): the class C spectra use ``full_vehicle``'s default rubber,
  which was ``"viscous"`` (a loss factor growing with frequency, 0.77 at 100 Hz, over-damping
  the mounts above 10 Hz) and is now the constant-loss ladder;
* ``vehicle.run_up.{quarter_car,rigid}.{hydraulic,rubber}_peak_displacement_m``
  +0.50 %, +0.79 %, +0.49 %, +0.51 %: the run-up asks for ``"prony"``, now the four-branch
  fit (loss angle within 0.12 deg of atan(eta) instead of within 10 % in the loss factor).

The headline rough-road runs pass ``rubber="viscous"`` explicitly and did not move.

Regenerated again when ``quarter_car``, ``half_car``, ``powertrain_block`` and
``mount_block_3d`` took the same causal default (:data:`mountctl.mount.rubber.DEFAULT_RUBBER`)
and the powertrain study's speed grid got ``2 n_rpm`` points between 150 and 650 rpm (before:
``n_rpm / 2`` between 250 and 650 rpm, so 48 rpm steps over the three lowest modes'
resonances at 170-215 rpm, which drew as spikes). The new default moved no key (the
amplitude-dependent powertrain plant is solved at each harmonic's own reference frequency,
where the ladder and the viscous model agree: 4e-10). The grid moved, each a sharper
sampling of the same peak:

* ``powertrain.peak_axial_mount_force_order2_n.rubber`` 571.945325 -> 572.628445 (+0.12 %,
  still at 347 rpm);
* ``powertrain.peak_axial_mount_force_order2_n.hydraulic`` 550.248928 -> 549.045774
  (-0.22 %, 443 -> 444 rpm);
* ``powertrain.peak_axial_mount_force_order2_n.hydraulic_hb`` 294.307291 -> 297.597026
  (+1.12 %, 429 -> 423 rpm).

Added when the vehicle study began to report the engine's roll and the mount forces (the
full vehicle's new outputs ``relative_crank_roll_engine`` and ``f_mount_<n>``; the runs
themselves did not move: every other vehicle key stayed within 1e-9):

* ``vehicle.engine_roll_rms_rad.{hydraulic,rubber}``: RMS of the powertrain's rotation about
  its crank axis relative to the body, 0.000329 and 0.000824 rad;
* ``vehicle.peak_mount_force_n.{hydraulic,rubber}``: the largest vertical force of one mount
  on the body, 487.85 and 713.04 N.

Added when every study began to report the model limits its results pass and the stability
of their periodic orbits (the same runs; no existing key moved). These keys are in
``tests/studies/reference_limits_quick.json`` (:data:`ADDED`, merged into the reference, each
compared like the others), one group per result under its study's section:

* ``<result>.model_limits.<kind>_points`` and ``_hz`` / ``_rpm`` (and ``_amplitude_m`` for a
  dynamic stiffness): how many points pass each limit of ``.validity`` and their span, e.g.
  ``engine_response.hydraulic.model_limits.stroke_rpm`` [267.8, 485.6];
* ``<result>.stability.all_stable``, ``.unstable_points``, ``.max_multiplier``: every orbit
  stable, the largest Floquet multiplier (0.980 for the engine on the hydraulic mount; None
  for the linear results);
* ``engine_response.at_300rpm.hydraulic.{stroke_ratio, quasi_steady_error, model_limits}``:
  the headline point's stroke (1.17 track lengths) and quasi-steady error (0.072), past the
  ``stroke`` and ``womersley`` limits.

The default run covers the studies that take seconds (FE rubber, linear and nonlinear mount,
powertrain: about 12 s); the whole reproduction with the vehicle (about 20 s more) is marked
slow. The paper's headline results are asserted on the same runs.
"""

import json
import math
import pathlib

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mountctl import cli
from mountctl.engine.on_mount import engine_response
from mountctl.powertrain import modes, yim2002_powertrain
from mountctl.presets import yim2002_engine, yim2002_mount
from mountctl.studies import active_mount, beyond_paper
from mountctl.studies.registry import run_all
from mountctl.warnings import limits_expected

ADDED = json.loads((pathlib.Path(__file__).with_name("reference_limits_quick.json")).read_text())
"""The keys added with the studies' model limits and orbit stability (see the module's text)."""
ADDED_REASON = (
    "new key: the study reports which model limits each result passes (count and span of the "
    "points of each kind of .validity) and the stability of its periodic orbits (largest "
    "Floquet multiplier); the same runs, no existing key moved"
)


def _merge(base: dict, extra: dict) -> dict:
    """``base`` with the keys of ``extra`` added, nested objects merged; a key of both raises."""
    out = dict(base)
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        elif key in out:
            raise ValueError(f"added reference key {key!r} is already in the reference")
        else:
            out[key] = value
    return out


REFERENCE = _merge(
    json.loads(
        (pathlib.Path(__file__).parents[1] / "data" / "reference_summary_quick.json").read_text()
    ),
    ADDED,
)
RTOL, ATOL = 1e-9, 1e-15

_UNIT_TABLE = (
    "the one-term describing function of the track now comes from one table of the friction "
    "model's unit law (D_h = nu = 1) at half the node spacing, with the minor loss's |u| u "
    "term exact: its largest error against an 8192-sample quadrature of the Table 3 law on "
    "1e-5..10 m/s fell from 1.6e-6 to 4.5e-8, which moves the one-term stiffness by about 1e-9"
)
CHANGED: dict[str, tuple[float, str]] = {
    "dynamic_stiffness.peak_loss_angle_deg[0]": (3e-8, _UNIT_TABLE),
    "powertrain.peak_axial_mount_force_order2_n.hydraulic_hb": (
        1e-8,
        "the amplitude-dependent powertrain response is now solve_periodic on the powertrain "
        "plant instead of the powertrain's own fixed-point iteration, which stopped at a "
        "relative change of 1e-8 (tol=1e-8); the two converged answers differ by 4e-10",
    ),
    "dynamic_stiffness.one_term_max_error[1]": (
        1e-8,
        "the batched Newton of the AFT balance replaced the per-point rootfinder, both "
        "converged to tol 1e-10 (stiffnesses agree to 2e-10); this key is a difference of two "
        "stiffnesses (H = 1 against H = 11), which amplifies that by about 100",
    ),
    **{
        f"vehicle.{key}.{mount}": (
            RTOL,
            "new key: the vehicle study reports the engine roll about the crank axis and the "
            "largest mount force (the same runs; the other vehicle keys did not move)",
        )
        for key in ("engine_roll_rms_rad", "peak_mount_force_n")
        for mount in ("hydraulic", "rubber")
    },
    **{
        f"vehicle.{key}": (
            tol,
            "the nonlinear vehicle runs are now the explicit Dormand-Prince scheme with a local "
            "error test instead of CVODES at rtol 1e-6; against CVODES at rtol 1e-10 the old "
            f"value was {old} off and the new one is {new} off",
        )
        for key, tol, old, new in (
            ("body_acceleration_rms_m_s2.hydraulic", 5e-6, "2.2e-6", "1.9e-9"),
            ("body_wk_rms_m_s2.hydraulic", 5e-6, "2.1e-6", "2.0e-10"),
            ("engine_acceleration_rms_m_s2.hydraulic", 3e-6, "1.2e-6", "1.5e-10"),
            ("engine_roll_rms_rad.hydraulic", 3e-6, "8.4e-7", "5.4e-8"),
            ("peak_mount_force_n.hydraulic", 3e-5, "1.5e-5", "6.3e-7"),
            ("road_only.engine_acceleration_rms_m_s2.hydraulic", 3e-6, "1.3e-6", "4.9e-9"),
            ("run_up.quarter_car.hydraulic_peak_displacement_m", 3e-6, "5.8e-7", "5.3e-7"),
            ("run_up.rigid.hydraulic_peak_displacement_m", 7e-6, "3.9e-6", "3.6e-7"),
        )
    },
    **{
        f"vehicle.{key}": (
            3e-8,
            "the rubber-mount vehicle runs through the explicit Dormand-Prince scheme at rtol "
            "1e-6; on another CPU the same commit (6bd1955) gives these keys 2e-9 to 8e-9 "
            "(relative) away from the stored values, a floating-point difference of the "
            "compiled integrator far below its own error, not a change of the model",
        )
        for key in (
            "class_c.body_wk_rms_m_s2.rubber",
            "run_up.quarter_car.rubber_peak_displacement_m",
            "run_up.rigid.rubber_peak_displacement_m",
        )
    },
    "dynamic_stiffness.one_term_max_error[0]": (
        2e-7,
        "the same difference of two stiffnesses at the first amplitude (2e-9): the batched "
        "Newton's fine stage became chord steps with the coarse Jacobian and the Churchill law "
        "a checked table (1e-13); each solve stops at residual 1e-10, and both the old and the "
        "new solver are within 2e-9 of the same balance solved to 1e-14 (5.9e-13 apart there). "
        "Then " + _UNIT_TABLE + " (7.9e-8 here, the difference amplifying it by about 100)",
    ),
}
"""Keys allowed to differ from the reference: key -> (relative tolerance, reason)."""

# the top-level summary sections and the figures of each study, as before the change
STUDIES = {
    "rubber_fe": (
        ["rubber_fe"],
        ["rubber_fe_mesh.png", "rubber_fe_deformed.png", "rubber_fe_mount_stiffness.png"],
    ),
    "linear_mount": (["mount"], ["linear_dynamic_stiffness.png", "linear_transmissibility.png"]),
    "nonlinear_mount": (
        ["engine_response", "dynamic_stiffness", "cavitation", "decoupler"],
        [
            "fig5_6_engine_response.png",
            "fig7_8_dynamic_stiffness.png",
            "one_term_error.png",
            "cavitation_map.png",
            "decoupler.png",
        ],
    ),
    "powertrain": (
        ["powertrain"],
        ["powertrain_energy.png", "powertrain_mount_force.png", "powertrain_cg_response.png"],
    ),
    "vehicle": (
        ["vehicle"],
        [
            "vehicle_fig9_engine_acceleration.png",
            "vehicle_fig10_body_acceleration.png",
            "vehicle_spectra.png",
            "vehicle_class_c.png",
            "vehicle_transmissibility.png",
            "vehicle_run_up.png",
        ],
    ),
}
FAST = ("rubber_fe", "linear_mount", "nonlinear_mount", "powertrain")


def _flatten(tree, prefix=""):
    """Leaves of a summary by dotted key, list items as ``key[i]``."""
    out = {}
    items = tree.items() if isinstance(tree, dict) else enumerate(tree)
    for k, v in items:
        key = f"{prefix}[{k}]" if isinstance(k, int) else (f"{prefix}.{k}" if prefix else k)
        if isinstance(v, dict | list):
            out.update(_flatten(v, key))
        else:
            out[key] = v
    return out


CHANGED.update(dict.fromkeys(_flatten(ADDED), (RTOL, ADDED_REASON)))


def _differences(summary, studies):
    """Keys that differ from the reference beyond their tolerance, as readable lines."""
    sections = [s for name in studies for s in STUDIES[name][0]]
    ref = _flatten({s: REFERENCE[s] for s in sections})
    got = _flatten({s: summary[s] for s in sections if s in summary})
    bad = [f"{k}: missing" for k in sorted(set(ref) - set(got))]
    bad += [f"{k}: not in the reference" for k in sorted(set(got) - set(ref))]
    for key in sorted(set(ref) & set(got)):
        want, have = ref[key], got[key]
        if want is None or have is None or isinstance(want, bool | str):
            if have != want:
                bad.append(f"{key}: {have!r} != {want!r}")
            continue
        rtol = CHANGED.get(key, (RTOL, ""))[0]
        if not math.isclose(have, want, rel_tol=rtol, abs_tol=ATOL):
            bad.append(f"{key}: {have!r} != {want!r} (relative {abs(have / want - 1):.2e})")
    return bad


def test_changed_keys_are_in_the_reference():
    flat = _flatten(REFERENCE)
    assert all(key in flat and reason for key, (_, reason) in CHANGED.items())


@pytest.fixture(scope="module")
def fast_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("quick")
    run_all(out, quick=True, only=list(FAST), progress=False)
    plt.close("all")
    return out, json.loads((out / "summary.json").read_text())


def test_fast_studies_match_the_reference(fast_run):
    _, summary = fast_run
    assert set(summary) - {"meta"} == {s for name in FAST for s in STUDIES[name][0]}
    bad = _differences(summary, FAST)
    assert not bad, "\n".join(bad)


def test_fast_studies_write_the_same_figures(fast_run):
    out, _ = fast_run
    want = {f for name in FAST for f in STUDIES[name][1]}
    assert {p.name for p in out.glob("*.png")} == want
    assert all((out / f).stat().st_size > 1000 for f in want)
    report = (out / "report.md").read_text()
    assert all(f"]({f})" in report for f in want)


def test_quick_run_shows_the_papers_headlines(fast_run):
    out, s = fast_run
    # Figs. 5-6: near 300 rpm the hydraulic mount transmits less; it resonates above rubber
    er = s["engine_response"]
    assert er["at_300rpm"]["hydraulic"]["force_n"] < er["at_300rpm"]["rubber"]["force_n"]
    assert er["crossover_rpm"] > 300
    assert er["rubber_peak_rpm"] < er["hydraulic_peak_rpm"]
    # Figs. 7-8: the loss peak falls and flattens with amplitude (C_e grows with X_c omega)
    ds = s["dynamic_stiffness"]
    assert ds["amplitudes_m"] == [0.0001, 0.0005, 0.001, 0.002]
    assert ds["peak_loss_angle_deg"] == sorted(ds["peak_loss_angle_deg"], reverse=True)
    assert 5 <= min(ds["peak_loss_frequency_hz"]) and max(ds["peak_loss_frequency_hz"]) <= 15
    # Table 2 from Table 1's material by FE (loss factors: the homogeneous rubber's 0.08)
    fe = s["rubber_fe"]
    for case, k in (("vertical", 393e3), ("bulge", 110e3), ("horizontal", 116e3)):
        assert fe[case]["stiffness_n_per_m"] == pytest.approx(k, rel=5e-3)
        assert fe[case]["loss_factor"] == pytest.approx(0.08, abs=1e-12)
    assert fe["chamber_area_m2"] == pytest.approx(1250e-6, rel=5e-3)
    # Table 4 powertrain: six sorted modes, a third of the mass (Table 3's 75 kg) per mount
    pt = s["powertrain"]
    f, e = pt["frequencies_hz"], pt["energy_fraction_max"]
    assert len(f) == 6 and f == sorted(f)
    assert all(1 / 6 <= v <= 1 + 1e-12 for v in e)
    np.testing.assert_allclose(f, modes(yim2002_powertrain()).frequencies)
    assert pt["static_load_per_mount_kg"] == pytest.approx([75.0] * 3)
    report = (out / "report.md").read_text()
    assert "0.077" in report and "torque roll axis" in report


def test_quick_run_states_the_limits_of_its_headline(fast_run):
    out, s = fast_run
    # the 300 rpm headline, solved again on its own: past the stroke and quasi-steady limits
    with limits_expected():
        alone = engine_response(yim2002_mount(), yim2002_engine(), [300.0])
    at = s["engine_response"]["at_300rpm"]["hydraulic"]
    assert sorted(at["model_limits"]) == sorted(k for k, m in alone.validity.items() if m[0])
    assert sorted(at["model_limits"]) == ["stroke", "womersley"]
    assert at["stroke_ratio"] == pytest.approx(alone.stroke_ratio[0], rel=1e-9)
    assert at["quasi_steady_error"] == pytest.approx(alone.quasi_steady_error[0], rel=1e-9)
    lim = s["engine_response"]["hydraulic"]["model_limits"]
    assert lim["stroke_rpm"][0] <= 300 <= lim["stroke_rpm"][1]
    stab = s["engine_response"]["hydraulic"]["stability"]
    assert stab["all_stable"] and 0 < stab["max_multiplier"] < 1
    report = (out / "report.md").read_text()
    assert f"fluid stroke is {alone.stroke_ratio[0]:.2f} track lengths" in report
    assert f"off by {100 * alone.quasi_steady_error[0]:.1f} %" in report
    assert f"every periodic orbit is stable (largest multiplier {stab['max_multiplier']:.3f})" in (
        report
    )


@pytest.mark.slow
def test_full_quick_reproduction_matches_the_reference(tmp_path):
    assert cli.main(["reproduce", "--out", str(tmp_path), "--quick"]) == 0
    plt.close("all")
    summary = json.loads((tmp_path / "summary.json").read_text())
    # meta: versions, date, wall time; beyond_paper, active_mount: beyond the paper (no reference)
    assert set(summary) - {"meta", "beyond_paper", "active_mount"} == set(REFERENCE)
    bad = _differences(summary, STUDIES)
    assert not bad, "\n".join(bad)
    assert set(summary["beyond_paper"]) == {
        "cavitation", "track_flow", "engine_torque", "temperature",
    }  # fmt: skip
    want = {f for _, figures in STUDIES.values() for f in figures}
    want |= set(beyond_paper.FIGURES) | set(active_mount.FIGURES)
    assert {p.name for p in tmp_path.glob("*.png")} == want
    # the paper's conclusion (Figs. 9-10): lower engine and body accelerations
    v = summary["vehicle"]
    for key in ("engine_acceleration_rms_m_s2", "body_acceleration_rms_m_s2", "body_wk_rms_m_s2"):
        assert v[key]["hydraulic"] < v[key]["rubber"]
