"""A sweep tells its user what went wrong once, not once per design: unit hints of the ranges
and the amplitude warned once, the loss peak's side when it is outside the band, flags as 0/1
and input columns named with their units."""

from __future__ import annotations

import functools
import json
import warnings

import numpy as np
import pandas as pd

from mountctl.mount.presets import yim2002_mount
from mountctl.sweeps import grid, loss_peak, sweep
from mountctl.sweeps.designs import PEAK_ABOVE_BAND, PEAK_BELOW_BAND, PEAK_IN_BAND

BASE = yim2002_mount()


def _user_warnings(caught):
    return [str(w.message) for w in caught if issubclass(w.category, UserWarning)]


def test_a_range_in_mm_warns_once_not_per_design():
    """A grid whose track-length range is in mm (80-200 mm read as m): 9 designs, one hint
    naming the field and mm; the same grid in m: none."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        designs = grid(BASE, {"track_length": (80.0, 200.0), "k_bulge": (9e4, 1.3e5)}, 3)
    hints = _user_warnings(caught)
    assert len(designs) == 9 and len(hints) == 1, hints
    assert "track_length = 80.0 m" in hints[0] and "looks like mm" in hints[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        grid(BASE, {"track_length": (0.08, 0.2)}, 3)
    assert _user_warnings(caught) == []


def test_an_amplitude_in_mm_does_not_warn_per_design_of_a_sweep():
    """Each design of a sweep runs with its hints silenced: loss_peak at 1.0 "m" warns once
    when called by hand, never from the 4 designs of the sweep."""
    designs = grid(BASE, {"track_length": (0.1, 0.15)}, 4)
    peak = functools.partial(loss_peak, amplitude=1.0, freq=(4.0, 20.0), points=11)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        peak(designs[0])
    assert len([m for m in _user_warnings(caught) if "looks like mm" in m]) == 1
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        table = sweep(peak, designs, progress=False)
    assert [m for m in _user_warnings(caught) if "looks like mm" in m] == []
    assert (table["error"] == "").all()


def test_loss_peak_names_the_side_of_the_band_the_peak_lies_on():
    """Oracle: the track resonance f_r = sqrt(k_eff / m_track) / 2 pi (11.1 Hz, the preset's
    fluid_resonance_hz, a closed form) lies near the loss peak: a band well below it has the
    peak above, a band well above it has the peak below, a band around it holds the peak."""
    fr = BASE.fluid_resonance_hz
    below = loss_peak(BASE, freq=(0.2 * fr, 0.5 * fr), points=21)
    above = loss_peak(BASE, freq=(2.0 * fr, 4.0 * fr), points=21)
    inside = loss_peak(BASE, freq=(0.5 * fr, 2.0 * fr), points=61)
    assert below["peak"] == PEAK_ABOVE_BAND and np.isnan(below["peak_freq_hz"])
    assert above["peak"] == PEAK_BELOW_BAND and np.isnan(above["peak_freq_hz"])
    assert inside["peak"] == PEAK_IN_BAND and abs(inside["peak_freq_hz"] - fr) < 0.1 * fr


def test_table_columns_units_and_flags(tmp_path):
    """Inputs named with their field's unit, cavitation 0/1 (ints, <NA> where a design
    failed), the peak's side as text; an old journal of float flags resumes."""
    designs = grid(BASE, {"track_length": (0.1, 0.15), "k_bulge": (9e4, 1.3e5)}, 2)
    peak = functools.partial(loss_peak, amplitude=1e-3, freq=(4.0, 20.0), points=21)
    journal = tmp_path / "j.jsonl"
    table = sweep(peak, designs, path=journal, progress=False)
    assert {"track_length_m", "k_bulge_n_per_m"} <= set(table.columns)
    assert "track_length" not in table.columns
    assert table["track_length_m"].tolist() == [0.1, 0.1, 0.15, 0.15]
    assert str(table["cavitation"].dtype) == "Int64"
    assert set(table["cavitation"].tolist()) <= {0, 1}
    assert set(table["peak"]) == {PEAK_IN_BAND}
    csv = tmp_path / "t.csv"
    table.to_csv(csv, index=False)
    assert set(pd.read_csv(csv)["cavitation"].astype(str)) <= {"0", "1"}
    # a journal written before flags were ints (0.0/1.0) and before the peak's side
    lines = journal.read_text(encoding="utf-8").splitlines()
    old = [lines[0]]
    for line in lines[1:3]:
        row = json.loads(line)
        row["cavitation"] = float(row["cavitation"])
        del row["peak"]
        old.append(json.dumps(row))
    journal.write_text("\n".join(old) + "\n", encoding="utf-8")
    again = sweep(peak, designs, path=journal, progress=False)
    assert again["cavitation"].tolist() == table["cavitation"].tolist()
    assert again["peak"].tolist() == ["", "", PEAK_IN_BAND, PEAK_IN_BAND]
