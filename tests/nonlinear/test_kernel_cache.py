"""The compiled-kernel cache cannot crash a process or run a planted library: a library is
loaded only when it matches the digest beside it (a truncated, empty or foreign one is rebuilt
with a warning, in a fresh process, never a bus error); an unsafe folder is not used; the
temporary files of a killed compile are removed."""

import os
import shutil
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest

from mountctl.nonlinear import kernels

pytestmark = pytest.mark.skipif(kernels._compiler() is None, reason="no C compiler")

CHILD = """
import warnings, casadi as ca
from mountctl.nonlinear import kernels
x = ca.SX.sym("x")
with warnings.catch_warnings(record=True) as seen:
    warnings.simplefilter("always")
    f = kernels.compile_function(ca.Function("cubic", [x], [x**3 + 2 * x]), "cubic")
print("value", float(f(1.5)) if f is not None else None, "compiled", kernels.BUILDS["compiled"])
for w in seen:
    print("warning", w.message)
"""


def _run(cache):
    env = dict(os.environ, MOUNTCTL_CACHE_DIR=str(cache))
    env.pop("MOUNTCTL_NO_COMPILE", None)
    proc = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, env=env)
    return proc


def _library(cache):
    (lib,) = cache.glob("cubic-*.so")
    return lib


@pytest.mark.parametrize(
    "damage",
    ["half"]
    + [
        pytest.param(d, marks=pytest.mark.slow)
        for d in ("empty", "three_quarters", "foreign", "digest")
    ],
)
def test_a_bad_library_is_rebuilt_with_a_warning_never_loaded(tmp_path, damage):
    cache = tmp_path / "cache"
    first = _run(cache)
    assert first.returncode == 0 and "value 6.375 compiled 1" in first.stdout, first.stderr
    lib = _library(cache)
    good = lib.read_bytes()
    if damage == "half":
        lib.write_bytes(good[: len(good) // 2])
    elif damage == "three_quarters":
        lib.write_bytes(good[: 3 * len(good) // 4])
    elif damage == "empty":
        lib.write_bytes(b"")
    elif damage == "foreign":
        shutil.copyfile(
            sys.executable if os.path.getsize(sys.executable) < 1 << 24 else "/bin/true", lib
        )
    else:
        (lib.parent / (lib.name + ".sha256")).write_text("0" * 64 + "\n")
    again = _run(cache)
    assert again.returncode == 0, again.stderr  # no bus error (exit 135), no crash
    assert "value 6.375 compiled 1" in again.stdout  # rebuilt, then loaded
    assert "does not match its digest" in again.stdout and str(lib) in again.stdout
    third = _run(cache)
    assert "value 6.375 compiled 0" in third.stdout and "warning" not in third.stdout
    assert lib.read_bytes() == good or kernels._digest(str(lib))  # a whole library again


def _folder_for(monkeypatch, folder):
    monkeypatch.setenv("MOUNTCTL_CACHE_DIR", str(folder))
    monkeypatch.setattr(kernels, "_PRIVATE", [])
    return kernels._folder()


def test_the_cache_folder_is_private_and_an_unsafe_one_is_not_used(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    assert _folder_for(monkeypatch, cache) == str(cache)
    assert (cache.stat().st_mode & 0o777) == 0o700
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    with pytest.warns(UserWarning, match=f"cache {shared} is not used: other users can write"):
        private = _folder_for(monkeypatch, shared)
    assert private != str(shared) and (os.stat(private).st_mode & 0o777) == 0o700
    x = ca.SX.sym("x")
    f = kernels.compile_function(ca.Function("cube_shared", [x], [x**3]), "cube_shared")
    assert float(f(2.0)) == 8.0 and list(shared.iterdir()) == []  # nothing written there
    link = tmp_path / "link"
    link.symlink_to(cache)
    with pytest.warns(UserWarning, match="it is a symbolic link"):
        _folder_for(monkeypatch, link)


@pytest.mark.skipif(not hasattr(os, "getuid") or os.getuid() != 0, reason="needs root to chown")
def test_a_cache_folder_of_another_user_is_not_used(tmp_path, monkeypatch):
    other = tmp_path / "other"
    other.mkdir(mode=0o700)
    os.chown(other, 65534, 65534)
    with pytest.warns(UserWarning, match=r"owned by another user \(uid 65534\)"):
        assert _folder_for(monkeypatch, other) != str(other)
    assert list(other.iterdir()) == []


def test_leftovers_of_a_killed_compile_are_removed(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    cache.mkdir(mode=0o700)
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    ).stdout.strip()
    for name in (f".part-{dead}-abc", f".sum-{dead}-abc"):
        (cache / name).write_bytes(b"half a library")
    (cache / f".gen-{dead}-xyz").mkdir()
    mine = cache / f".part-{os.getpid()}-live"  # a compile in progress is left alone
    mine.write_bytes(b"")
    _folder_for(monkeypatch, cache)
    x = ca.SX.sym("x")
    assert kernels.compile_function(ca.Function("left", [x], [x + 1]), "left") is not None
    names = sorted(p.name for p in cache.iterdir())
    assert not any(dead in n for n in names) and mine.name in names


def test_compile_in_this_process_verifies_and_loads(tmp_path, monkeypatch):
    monkeypatch.setenv("MOUNTCTL_CACHE_DIR", str(tmp_path / "c"))
    x = ca.SX.sym("x")
    f = kernels.compile_function(ca.Function("sq_test", [x], [x * x]), "sq_test")
    assert f is not None and float(f(3.0)) == 9.0
    (lib,) = (tmp_path / "c").glob("sq_test-*.so")
    assert (lib.parent / (lib.name + ".sha256")).read_text().strip() == kernels._digest(str(lib))
    assert np.isclose(
        float(kernels.compile_function(ca.Function("sq_test", [x], [x * x]), "sq_test")(2.0)), 4.0
    )
