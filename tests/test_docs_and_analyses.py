import doctest
import importlib.util
import pathlib

import pytest

import mountctl

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analyses" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_package_doctest():
    res = doctest.testmod(mountctl)
    assert res.attempted > 0 and res.failed == 0


def test_linear_mount_script(tmp_path):
    data = _load("linear_mount").main(["--out", str(tmp_path), "--n-freq", "20"])
    assert data["fluid_resonance_hz"] == pytest.approx(11.11, abs=0.01)
    assert (tmp_path / "linear_mount.png").exists()
