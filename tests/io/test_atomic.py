"""Atomic writes: unique O_EXCL temporary names, the usual mode, old content on a failure, and
the temporary files of a killed writer removed."""

import os
import subprocess
import sys

import pytest

from mountctl._atomic import write_atomic


def test_a_write_replaces_the_file_with_the_usual_mode(tmp_path):
    path = tmp_path / "a.txt"
    seen = []

    def write(tmp):
        seen.append(tmp)
        assert tmp.exists() and tmp.parent == tmp_path and tmp.stat().st_mode & 0o077 == 0
        tmp.write_text("new")

    write_atomic(path, write)
    write_atomic(path, write)
    assert path.read_text() == "new" and seen[0] != seen[1]
    umask = os.umask(0o022)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask
    path.chmod(0o600)
    write_atomic(path, write)
    assert path.stat().st_mode & 0o777 == 0o600  # the old file's mode is kept
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_a_failed_write_keeps_the_old_content_and_names_the_file(tmp_path):
    path = tmp_path / "a.txt"
    path.write_text("old")

    def fail(tmp):
        tmp.write_text("half")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match=rf"cannot write {path}: No space left"):
        write_atomic(path, fail)
    assert path.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_a_planted_link_at_an_old_style_name_is_not_written_through(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("keep")
    path = tmp_path / "a.txt"
    for name in (f".{path.name}.{os.getpid()}.tmp", f".{path.name}.{os.getpid()}.0.tmp"):
        (tmp_path / name).symlink_to(victim)
    write_atomic(path, lambda tmp: tmp.write_text("new"))
    assert victim.read_text() == "keep" and path.read_text() == "new"


def test_leftovers_of_a_killed_writer_are_removed(tmp_path):
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    ).stdout.strip()
    left = tmp_path / f".a.txt.{dead}.k3j2h1.tmp"
    left.write_text("half")
    other = tmp_path / f".b.txt.{dead}.k3j2h1.tmp"  # another file's: not this write's business
    other.write_text("half")
    write_atomic(tmp_path / "a.txt", lambda tmp: tmp.write_text("new"))
    assert not left.exists() and other.exists()
