"""The semi-active mounts: the switched response is the engine's response in the chosen
state, and the orifice schedule picks the least force among independent runs."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mountctl.active.presets import assumed_switchable_mount
from mountctl.active.semi_active import (
    SwitchableMount,
    orifice_schedule,
    switchable_response,
)
from mountctl.engine import engine_response
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.presets import yim2002_mount

ENGINE = yim2002_engine()
RPM = np.array([700.0, 900.0, 1100.0, 1500.0, 3000.0])


def test_switched_mount_follows_its_state():
    sw = assumed_switchable_mount()
    res = switchable_response(sw, ENGINE, RPM)
    assert res.idle_state.tolist() == [True, True, False, False, False]
    ref_idle = engine_response(sw.idle, ENGINE, RPM).transmitted_force
    ref_drive = engine_response(sw.drive, ENGINE, RPM).transmitted_force
    np.testing.assert_allclose(res.transmitted_force[:2], ref_idle[:2], rtol=1e-12)
    np.testing.assert_allclose(res.transmitted_force[2:], ref_drive[2:], rtol=1e-12)
    # the bypass is the softer path near the idle order (700-900 rpm: 23-30 Hz), the track
    # the better one above the switching speed
    assert np.all(res.idle_force[:2] < res.drive_force[:2])
    assert np.all(res.idle_force[2:] > res.drive_force[2:])
    # a user schedule: always closed is the passive mount
    closed = switchable_response(sw, ENGINE, RPM, schedule=lambda r: np.zeros(r.shape, bool))
    np.testing.assert_allclose(closed.transmitted_force, ref_drive, rtol=1e-12)


def test_idle_bypass_resonance_in_closed_form():
    sw = assumed_switchable_mount()
    m = sw.idle
    me = m.density * m.track_length * m.chamber_area**2 / m.track_area
    assert np.isclose(m.fluid_resonance_hz, np.sqrt(m.k_bulge / me) / (2 * np.pi), rtol=1e-12)
    with pytest.raises(ValueError, match="switch_rpm"):
        dataclasses.replace(sw, switch_rpm=-1.0)
    with pytest.raises(ValueError, match="idle"):
        SwitchableMount(idle=1.0, drive=sw.drive, switch_rpm=1000.0)


def test_orifice_schedule_picks_the_least_force():
    mount = yim2002_mount()
    losses = [0.0, 1.5, 100.0]
    s = orifice_schedule(mount, ENGINE, RPM[:3], losses)
    for j, k in enumerate(losses):
        ref = engine_response(dataclasses.replace(mount, minor_loss=k), ENGINE, RPM[:3])
        np.testing.assert_allclose(s.force[j], ref.transmitted_force, rtol=1e-12)
    np.testing.assert_allclose(s.best_force, s.force.min(axis=0))
    assert np.all(s.best_force <= s.force[1])  # never worse than the fixed Table 3 orifice
