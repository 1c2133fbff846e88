"""Parameter sets as TOML files (SI units)."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

from ..mount.params import Decoupler, Engine, HydraulicMount, RubberMount

__all__ = ["MAX_TOML_BYTES", "load_toml"]

MAX_TOML_BYTES = 1 << 20
"""Largest parameter file read, bytes (1 MiB; a parameter set is a few hundred bytes)."""

_KINDS = {
    "hydraulic_mount": HydraulicMount,
    "rubber_mount": RubberMount,
    "engine": Engine,
    "decoupler": Decoupler,
}


def _build(cls, table, where: str):
    if not isinstance(table, dict):
        what = "an array of tables" if isinstance(table, list) else f"{type(table).__name__}"
        raise ValueError(f"{where}: must be a table of {cls.__name__} fields, got {what}")
    names = {f.name: f for f in dataclasses.fields(cls)}
    unknown = [k for k in table if k not in names]
    if unknown:
        raise ValueError(f"{where}: unknown key {unknown[0]!r} for {cls.__name__}")
    required = [
        n
        for n, f in names.items()
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    ]
    missing = [k for k in required if k not in table]
    if missing:
        raise ValueError(f"{where}: missing key {missing[0]!r} for {cls.__name__}")
    values = dict(table)
    if cls is HydraulicMount and "decoupler" in values:
        values["decoupler"] = _build(Decoupler, values["decoupler"], f"{where}.decoupler")
    try:
        return cls(**values)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


def load_toml(path, kind: str | None = None):
    """Load a parameter set (SI units) from a TOML file.

    The file holds one table named after the kind, e.g.::

        [hydraulic_mount]
        k_rubber = 393e3   # N/m
        ...

    Parameters
    ----------
    path : str or Path
        The file (UTF-8, at most :data:`MAX_TOML_BYTES`).
    kind : {"hydraulic_mount", "rubber_mount", "engine", "decoupler"}, optional
        Which table to read; by default the file's only table.

    Returns
    -------
    HydraulicMount, RubberMount, Engine or Decoupler

    Raises
    ------
    ValueError
        Naming the file (and the table and key where there is one): unknown or missing keys,
        an unknown kind, a value that fails validation, a table that is not a table, a file
        that is too large, not UTF-8 or not valid TOML.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "engine.toml"
    >>> lines = ["[engine]", "mass = 75.0", "reciprocating_mass = 1.67",
    ...          "crank_radius = 0.0445", "rod_length = 0.155"]
    >>> _ = p.write_text(chr(10).join(lines))
    >>> load_toml(p).mass
    75.0
    """
    data = _read(Path(path))
    tables = [k for k in data if k in _KINDS]
    extra = [k for k in data if k not in _KINDS]
    if extra:
        raise ValueError(f"{path}: unknown table {extra[0]!r}; known: {sorted(_KINDS)}")
    if kind is None:
        if len(tables) != 1:
            raise ValueError(f"{path}: give kind=..., the file has tables {tables}")
        kind = tables[0]
    if kind not in _KINDS:
        raise ValueError(f"unknown kind {kind!r}; known: {sorted(_KINDS)}")
    if kind not in data:
        raise ValueError(f"{path}: no [{kind}] table")
    return _build(_KINDS[kind], data[kind], f"{path} [{kind}]")


def _read(path: Path) -> dict:
    """The parsed TOML of ``path``; every failure a ValueError naming the file."""
    try:
        with path.open("rb") as fh:
            raw = fh.read(MAX_TOML_BYTES + 1)
    except OSError as exc:
        raise ValueError(f"{path}: cannot be read: {exc.strerror or exc}") from None
    if len(raw) > MAX_TOML_BYTES:
        raise ValueError(f"{path}: larger than {MAX_TOML_BYTES} bytes; not a parameter file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
    except RecursionError:
        raise ValueError(f"{path}: nested too deeply to be a parameter file") from None
