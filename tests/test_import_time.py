"""``mountctl --version`` answers without importing the package, and the package's public names
are plain attributes of the modules that import them."""

from __future__ import annotations

import pathlib
import shutil
import subprocess
import sys
import time
import tomllib

import pytest

import mountctl
import mountctl_cli

HEAVY = ("mountctl", "numpy", "control", "scipy", "casadi", "skfem", "matplotlib")


def test_version_loads_neither_the_package_nor_its_numerics():
    code = (
        "import sys, mountctl_cli\n"
        "mountctl_cli.main(['--version'])\n"
        f"print(*[m for m in {HEAVY!r} if m in sys.modules])\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    version_line, loaded = [*out.stdout.splitlines(), ""][:2]
    assert version_line == f"mountctl {mountctl.__version__}"
    assert not loaded.split(), f"mountctl --version loaded {loaded}"


def test_the_console_command_answers_the_version_fast():
    exe = shutil.which("mountctl")
    if exe is None:
        pytest.skip("the console command is not installed")
    best = float("inf")
    for _ in range(3):  # the best of three, on a shared machine
        t = time.perf_counter()
        out = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60)
        best = min(best, time.perf_counter() - t)
    assert out.returncode == 0 and out.stdout.strip() == f"mountctl {mountctl.__version__}"
    assert best < 1.0  # s; importing the package and its numerics takes about as long


def test_the_package_and_its_distribution_carry_one_version():
    pyproject = pathlib.Path(__file__).parents[1] / "pyproject.toml"
    assert tomllib.loads(pyproject.read_text())["project"]["version"] == mountctl.__version__
    assert mountctl.__version__ == "0.2.0"


def test_the_launcher_hands_other_commands_to_the_command_line(capsys):
    assert mountctl_cli.main(["list"]) == 0
    assert "rubber_fe" in capsys.readouterr().out


@pytest.mark.parametrize("name", mountctl.__all__)
def test_every_public_name_is_an_attribute(name):
    assert getattr(mountctl, name) is not None


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no_such_name"):
        mountctl.no_such_name  # noqa: B018
