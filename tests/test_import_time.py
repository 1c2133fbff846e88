"""``import mountctl`` is light: the heavy dependencies load when first
needed, through the package's module ``__getattr__`` (PEP 562), and every public name still
resolves."""

from __future__ import annotations

import subprocess
import sys

import pytest

import mountctl

HEAVY = ("control", "scipy.signal", "casadi", "skfem", "matplotlib")


def _python(code: str) -> str:
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    return out.stdout.strip()


def test_import_loads_none_of_the_heavy_dependencies_and_takes_under_a_second():
    code = (
        "import sys, time\n"
        "t = time.perf_counter()\n"
        "import mountctl\n"
        "t = time.perf_counter() - t\n"
        f"print(t, *[m for m in {HEAVY!r} if m in sys.modules])\n"
    )
    seconds, *loaded = _python(code).split()
    assert not loaded, f"import mountctl loaded {loaded}"
    assert float(seconds) < 1.0


def test_a_public_name_loads_its_dependencies_on_first_use():
    code = (
        "import sys, mountctl\n"
        "before = 'control' in sys.modules\n"
        "mountctl.hydraulic_mount\n"
        "print(before, 'control' in sys.modules)\n"
    )
    assert _python(code) == "False True"


@pytest.mark.parametrize("name", mountctl.__all__)
def test_every_public_name_resolves(name):
    assert getattr(mountctl, name) is not None
    assert name in dir(mountctl)


def test_subpackages_and_old_paths_resolve_lazily():
    code = (
        "import mountctl\n"
        "import mountctl.friction, mountctl.channels\n"
        "from mountctl.harmonic_balance import solve_periodic\n"
        "print(mountctl.friction is mountctl.mount.friction,\n"
        "      solve_periodic is mountctl.nonlinear.harmonic_balance.solve_periodic,\n"
        "      mountctl.registry.__name__, mountctl.studies.__name__)\n"
    )
    assert _python(code) == "True True mountctl.registry mountctl.studies"


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no_such_name"):
        mountctl.no_such_name  # noqa: B018
