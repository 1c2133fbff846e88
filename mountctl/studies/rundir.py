"""The output folder of ``mountctl reproduce``, replaced atomically.

A run is built in a sibling folder ``<out>.<run-id>`` and made current in one step: by
``renameat2(RENAME_EXCHANGE)`` when the folder exists (Linux), by ``rename`` when it does not.
After a kill at any moment ``<out>`` holds either the previous complete run or the new one;
an abandoned build folder is removed by the next run. Each run carries a manifest,
:data:`MANIFEST`, with every study's summary entries, figures and report sections, so that a
run of some studies carries the others over from the previous run.

The portable standard-library alternative is a pointer: versioned run folders
``<out>.<run-id>`` and ``<out>`` a symbolic link to the current one, switched by
``os.replace`` of a new link (atomic on POSIX). It is not used because it is functionally
worse here: ``<out>`` would stop being a folder (tools that copy, archive or sync it follow or
drop the link, a user's ``rm -r <out>`` leaves the runs behind), the first run onto an existing
folder of results cannot become a link without a moment where ``<out>`` is missing, and on
Windows a symbolic link needs a privilege. ``renameat2(RENAME_EXCHANGE)`` keeps ``<out>`` a plain
folder and swaps it in one system call, so a run never leaves a mix of old and new results;
where it is missing (not Linux, or a file system without it) the two-rename fallback below is
used, the only path with a window (``<out>`` briefly absent, never mixed).
"""

from __future__ import annotations

import ctypes
import datetime
import errno
import importlib.metadata
import json
import os
import re
import shutil
import time
from pathlib import Path

from .._atomic import os_error
from .._atomic import write_atomic as replace_atomic

__all__: list[str] = []

MANIFEST = ".mountctl-run.json"
"""File name of the manifest of a run, inside the output folder."""

FORMAT = 1
_RUN_ID = re.compile(r"\.(\d{8}T\d{6})-(\d+)-(\d+)$")
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _renameat2():
    try:
        func = ctypes.CDLL(None, use_errno=True).renameat2
    except (AttributeError, OSError):  # pragma: no cover - not glibc >= 2.28
        return None
    func.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    return func


_EXCHANGE = _renameat2()


def exchange(a: Path, b: Path) -> None:
    """Swap two existing paths atomically (or, without ``renameat2``, in two renames)."""
    if _EXCHANGE is not None:
        if _EXCHANGE(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
            return
        err = ctypes.get_errno()
        if err not in (errno.EINVAL, errno.ENOSYS):  # not an unsupported file system
            raise os_error(err, f"cannot switch {b} to the new run: {os.strerror(err)}")
    tmp = a.with_name(a.name + ".old")  # pragma: no cover - non-atomic fallback
    os.rename(b, tmp)  # pragma: no cover
    os.rename(a, b)  # pragma: no cover
    os.rename(tmp, a)  # pragma: no cover


def write_atomic(path: Path, text: str) -> None:
    """Write a text file atomically, flushed to disk; errors name the file."""

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())

    replace_atomic(path, write)


def read_manifest(folder: Path) -> dict | None:
    """The manifest of a run folder, or None when it has none (or an unreadable one)."""
    try:
        data = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        return None
    return data


def kind(out: Path) -> str:
    """What ``out`` is: ``"missing"``, ``"empty"``, ``"run"``, ``"legacy"`` or ``"foreign"``."""
    if not out.exists():
        return "missing"
    if not out.is_dir():
        raise ValueError(f"out {str(out)!r} exists and is not a folder")
    names = {p.name for p in out.iterdir()}
    if not names:
        return "empty"
    if MANIFEST in names and read_manifest(out) is not None:
        return "run"
    if {"summary.json", "report.md"} <= names and all(
        n in ("summary.json", "report.md") or n.endswith(".png") for n in names
    ):
        return "legacy"
    return "foreign"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - another user's process
        return True
    return True


def remove_abandoned(out: Path) -> None:
    """Remove the build folders ``<out>.<run-id>`` of runs whose process is gone."""
    for p in out.parent.glob(f"{glob_escape(out.name)}.*"):
        m = _RUN_ID.search(p.name)
        if m and p.name == f"{out.name}{m.group(0)}" and p.is_dir() and not _alive(int(m[2])):
            shutil.rmtree(p, ignore_errors=True)


def glob_escape(name: str) -> str:
    """``name`` with the glob characters escaped."""
    return re.sub(r"([*?\[])", r"[\1]", name)


def new_build(out: Path) -> Path:
    """Create the build folder of a new run next to ``out``; errors say where."""
    stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime())
    build = out.with_name(f"{out.name}.{stamp}-{os.getpid()}-{time.monotonic_ns() % 10**6}")
    try:
        build.mkdir(parents=False)
    except FileNotFoundError:
        raise os_error(
            errno.ENOENT, f"cannot create the output folder {out}: its parent does not exist"
        ) from None
    except OSError as exc:
        raise os_error(
            exc.errno, f"cannot write the output folder {out}: {exc.strerror} ({build})"
        ) from None
    return build


def link_or_copy(src: Path, dst: Path) -> None:
    """Hard-link ``src`` to ``dst`` (a file is never changed in place), else copy it."""
    try:
        os.link(src, dst)
    except OSError:
        shutil.copy2(src, dst)


def commit(build: Path, out: Path) -> None:
    """Make the finished build folder the current ``out``, atomically; drop the old run."""
    try:
        fd = os.open(build, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        if out.exists() and any(out.iterdir()):
            exchange(build, out)
            shutil.rmtree(build, ignore_errors=True)  # now the previous run
        else:
            os.replace(build, out)  # onto a missing or empty folder: atomic
    except OSError as exc:
        raise os_error(exc.errno, f"cannot switch {out} to the new run: {exc.strerror}") from None


DEPENDENCIES = ("control", "numpy", "scipy", "casadi", "matplotlib", "scikit-fem", "pandas")
"""The distributions whose versions ``summary.json`` records under ``meta.versions``."""


def versions() -> dict:
    """Installed versions of :data:`DEPENDENCIES` (None for one that is missing)."""
    out = {}
    for dist in DEPENDENCIES:
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[dist] = None
    return out


def out_path(out) -> Path:
    """The output folder as an absolute path; an empty or missing name raises."""
    if out is None or (isinstance(out, str | bytes) and not out.strip()):
        raise ValueError(f"out (--out) must name an output folder, got {out!r}")
    try:
        path = Path(os.fsdecode(out))
    except TypeError:
        raise ValueError(f"out (--out) must be a path, got {out!r}") from None
    return path.absolute()


def carry_figures(entry: dict, old: Path, build: Path) -> list[str]:
    """Link a carried-over study's figures from the previous run; the ones present."""
    kept = []
    for name in entry.get("figures", []):
        if (old / name).is_file() and not (build / name).exists():
            link_or_copy(old / name, build / name)
            kept.append(name)
    return kept


def write_run(build: Path, summary: dict, report: str, studies: dict) -> None:
    """Write ``summary.json`` (strict JSON), ``report.md`` and the manifest into ``build``."""
    write_atomic(
        build / "summary.json",
        json.dumps(summary, indent=2, sort_keys=True, allow_nan=False) + "\n",
    )
    write_atomic(build / "report.md", report)
    manifest = {"format": FORMAT, "studies": studies}
    write_atomic(build / MANIFEST, json.dumps(manifest, indent=1, allow_nan=False) + "\n")


def now() -> str:
    """The current UTC time, ISO 8601 to the second."""
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
