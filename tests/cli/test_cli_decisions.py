"""What ``mountctl tune`` and ``mountctl fit`` tell a user who must decide: an unreachable
target's best achievable value and active bounds, the misfit in % and degrees, the
cavitation of the result, and nothing on stderr under ``--quiet``."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from mountctl._plotting import _cross
from mountctl.cli import main
from mountctl.io import load_toml
from mountctl.mount.stiffness import dynamic_stiffness

DATA = Path(__file__).resolve().parents[2] / "analyses" / "data"
MOUNT = DATA / "yim2002_mount.toml"

SPEC = """harmonics = 1
[design]
track_length = [0.08, 0.20]
track_area = [6e-6, 1.4e-5]
[[target]]
kind = "loss_peak_at"
freq = 25.0
"""


def test_tune_unreachable_target_report(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(f'initial = "{MOUNT.as_posix()}"\n' + SPEC, encoding="utf-8")
    out = tmp_path / "tuned"
    assert main(["tune", str(spec), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "best achievable within the bounds: loss peak" in err and "active bound" in err
    assert "least-violating design found" in err and "best feasible" not in err
    text = (out / "report.md").read_text(encoding="utf-8")
    assert "No design meets the targets within the bounds: 1 of 1 targets missed" in text
    assert "best feasible" not in text and "targets met" not in text
    best = re.search(r"- loss peak ([\d.]+) Hz \(target 25 Hz\)", text)
    assert best is not None, text
    assert "track_length at its lower bound 0.08" in text
    assert "track_area at its upper bound 1.4e-05" in text
    assert "Best value achievable within the bounds" in text
    tuned = load_toml(out / "mount.toml")  # the best corner, not the last iterate
    assert np.isclose(tuned.track_length, 0.08) and np.isclose(tuned.track_area, 1.4e-5)
    # the best value reported is the tuned corner's peak: argmax on a 0.01 Hz grid
    f = np.arange(1.0, 60.0, 0.01)
    brute = f[np.argmax(dynamic_stiffness(tuned, f).loss_angle[0])]
    assert abs(float(best.group(1)) - brute) < 0.02


def test_tune_and_fit_quiet_print_nothing_and_report_cavitation(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    body = SPEC.replace("freq = 25.0", "freq = 9.0\namplitude = 1e-3")
    spec.write_text(f'initial = "{MOUNT.as_posix()}"\n' + body, encoding="utf-8")
    assert main(["tune", str(spec), "--out", str(tmp_path / "t"), "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    text = (tmp_path / "t" / "report.md").read_text(encoding="utf-8")
    assert "Cavitation: the tuned design cavitates" in text and "X = 1 mm" in text
    args = ["fit", str(DATA / "yim2002_measured.csv"), "--initial", str(MOUNT)]
    out = tmp_path / "f"
    rc = main([*args, "--free", "k_rubber,k_bulge", "--out", str(out), "--quiet"])
    assert rc == 0 and capsys.readouterr().err == ""
    text = (out / "report.md").read_text(encoding="utf-8")
    assert "% of |K*|" in text and "deg of loss angle" in text
    assert "truncation" in text and "H = 15" in text


def test_crosses_sit_behind_the_curve():
    fig, ax = plt.subplots()
    x = np.linspace(1, 50, 200)
    (line,) = ax.plot(x, np.sin(x))
    mask = x > 10
    assert _cross(ax, x, np.sin(x), mask, "C0")
    crosses = [a for a in ax.get_lines() if a is not line]
    assert len(crosses) == 1 and isinstance(crosses[0], Line2D)
    xs = crosses[0].get_xdata()
    np.testing.assert_array_equal(xs, x[mask])  # every cavitating point, once
    assert crosses[0].get_zorder() < line.get_zorder()  # behind the curve
    assert crosses[0].get_alpha() < 1  # the curve shows through
    plt.close(fig)
