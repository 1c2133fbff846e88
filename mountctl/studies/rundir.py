"""The output folder of ``mountctl reproduce``, replaced atomically.

A run is built in a sibling folder ``<out>.<run-id>`` and made current in one step: by
``renameat2(RENAME_EXCHANGE)`` when the folder exists (Linux), by ``rename`` when it does not.
After a kill at any moment ``<out>`` holds either the previous complete run or the new one;
an abandoned build folder is removed by the next run. Each study is built in a staging folder
of its own inside the build and moved in only when it finished, so a study that fails leaves
its previous figures and numbers whole (carried over), never a mix with its new ones. Runs on
one ``<out>`` are serialised by an ``fcntl.flock`` on ``.<out>.lock`` beside it, and a
symbolic link given as ``<out>`` is resolved (the run replaces the folder it points to).
Each run carries a manifest, :data:`MANIFEST`, with every study's summary entries, figures
and report sections, so that a run of some studies carries the others over from the previous
run.

The portable standard-library alternative is a pointer: versioned run folders
``<out>.<run-id>`` and ``<out>`` a symbolic link to the current one, switched by
``os.replace`` of a new link (atomic on POSIX). It is not used because it is functionally
worse here: ``<out>`` would stop being a folder (tools that copy, archive or sync it follow or
drop the link, a user's ``rm -r <out>`` leaves the runs behind), the first run onto an existing
folder of results cannot become a link without a moment where ``<out>`` is missing, and on
Windows a symbolic link needs a privilege. ``renameat2(RENAME_EXCHANGE)`` keeps ``<out>`` a plain
folder and swaps it in one system call, so a run never leaves a mix of old and new results;
where it is missing (not Linux, or a file system without it: NFS, vfat, FUSE) the three-rename
fallback of :func:`exchange` is used, the only path with a window: between two renames
``<out>`` is absent (never mixed). A kill in that window leaves the complete new build and the
previous run beside it, and the next run (or :func:`recover`) renames the newest complete
one back to ``<out>`` before anything else; a complete build is never removed while ``<out>``
is missing.
"""

from __future__ import annotations

import contextlib
import ctypes
import datetime
import errno
import fcntl
import importlib.metadata
import json
import os
import re
import shutil
import time
from pathlib import Path

from .._atomic import os_error, process_alive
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
    """Swap two existing paths atomically (or, without ``renameat2``, in three renames).

    The fallback moves ``b`` aside to ``<a>.old``, ``a`` to ``b``, then ``<a>.old`` to ``a``;
    after a kill between the first two renames :func:`recover` puts the newest complete run
    back at ``b``.
    """
    if _EXCHANGE is not None:
        if _EXCHANGE(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
            return
        err = ctypes.get_errno()
        if err not in (errno.EINVAL, errno.ENOSYS):  # not an unsupported file system
            raise os_error(err, f"cannot switch {b} to the new run: {os.strerror(err)}")
    _rename_three(a, b)


def _rename_three(a: Path, b: Path) -> None:
    """The exchange of two folders without an atomic exchange (see :func:`exchange`)."""
    old = a.with_name(a.name + OLD)
    os.rename(b, old)  # b is missing from here ...
    os.rename(a, b)  # ... to here: recover() restores it after a kill in between
    os.rename(old, a)


OLD = ".old"
"""Suffix of the previous run while the fallback of :func:`exchange` moves it aside."""


def recover(out: Path) -> str | None:
    """Put a run back at ``out`` when a kill in the fallback's window left it missing.

    The newest complete build folder ``<out>.<run-id>`` (one with a manifest, so finished)
    becomes ``out``; failing that, the previous run moved aside (``<out>.<run-id>.old``).
    Nothing is done when ``out`` exists.

    Parameters
    ----------
    out : Path
        The output folder.

    Returns
    -------
    str or None
        The folder renamed to ``out``, or None.
    """
    if os.path.lexists(out):
        return None
    builds, aside = [], []
    for p, m, moved in _run_folders(out):
        if moved:
            aside.append((m.group(1), p))
        elif read_manifest(p) is not None:
            builds.append((m.group(1), p))
    for _, p in sorted(builds, reverse=True) + sorted(aside, reverse=True):
        os.rename(p, out)
        return p.name
    return None


@contextlib.contextmanager
def lock(out: Path):
    """Hold the lock of ``out`` (an exclusive ``fcntl.flock`` on ``.<out>.lock`` beside it).

    A second run on the same folder waits until the first has committed. The lock file is
    removed on release; a waiter that then holds a removed file's lock opens the new one.
    Errors name ``out``.
    """
    path = out.with_name(f".{out.name}.lock")
    while True:
        fd = _open_lock(path, out)
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            same = os.path.samestat(os.fstat(fd), os.stat(path, follow_symlinks=False))
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # the holder removed it as this run waited: lock the new one
    try:
        yield path
    finally:
        with contextlib.suppress(OSError):
            os.unlink(path)
        os.close(fd)  # releases the lock


def _open_lock(path: Path, out: Path) -> int:
    with _beside(out, path):
        return os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)


@contextlib.contextmanager
def _beside(out: Path, path: Path):
    """Errors of creating ``path`` next to ``out`` name the output folder (and ``path``)."""
    try:
        yield
    except FileNotFoundError:
        raise os_error(
            errno.ENOENT, f"cannot create the output folder {out}: its parent does not exist"
        ) from None
    except OSError as exc:
        raise os_error(
            exc.errno, f"cannot write the output folder {out}: {exc.strerror} ({path})"
        ) from None


def stage(build: Path, name: str) -> Path:
    """A fresh staging folder for one study inside ``build``."""
    folder = build / f".stage-{name}"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    return folder


def promote(folder: Path, build: Path) -> None:
    """Move a finished study's files from its staging folder into ``build``."""
    for p in sorted(folder.iterdir()):
        os.replace(p, build / p.name)
    folder.rmdir()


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


def remove_abandoned(out: Path) -> None:
    """Remove the build folders ``<out>.<run-id>`` (and ``<out>.<run-id>.old``) of runs whose
    process is gone; nothing while ``out`` is missing (:func:`recover` comes first)."""
    if not os.path.lexists(out):
        return
    for p, m, _ in _run_folders(out):
        if not process_alive(int(m[2])):
            shutil.rmtree(p, ignore_errors=True)


def _run_folders(out: Path):
    """The folders ``<out>.<run-id>`` (builds) and ``<out>.<run-id>.old`` (a previous run moved
    aside) beside ``out``: ``(path, run-id match, moved aside)`` for each."""
    for p in out.parent.glob(f"{glob_escape(out.name)}.*"):
        rest = p.name[len(out.name) :]
        m = _RUN_ID.search(rest.removesuffix(OLD))
        if m and rest.removesuffix(OLD) == m.group(0) and p.is_dir():
            yield p, m, rest.endswith(OLD)


def glob_escape(name: str) -> str:
    """``name`` with the glob characters escaped."""
    return re.sub(r"([*?\[])", r"[\1]", name)


def new_build(out: Path) -> Path:
    """Create the build folder of a new run next to ``out``; errors say where."""
    stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime())
    build = out.with_name(f"{out.name}.{stamp}-{os.getpid()}-{time.monotonic_ns() % 10**6}")
    with _beside(out, build):
        build.mkdir(parents=False)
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
    """The output folder as an absolute path, symbolic links resolved; an empty name raises."""
    if out is None or (isinstance(out, str | bytes) and not out.strip()):
        raise ValueError(f"out (--out) must name an output folder, got {out!r}")
    try:
        path = Path(os.fsdecode(out))
    except TypeError:
        raise ValueError(f"out (--out) must be a path, got {out!r}") from None
    if "\x00" in str(path):
        raise ValueError(f"out (--out) holds a NUL character: {out!r}")
    return Path(os.path.realpath(path.absolute()))  # a symbolic link: the folder it names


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
