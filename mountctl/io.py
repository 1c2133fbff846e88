"""Reading parameter sets from TOML files."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

from .mount.params import Decoupler, Engine, HydraulicMount, RubberMount

__all__ = ["load_toml"]

_KINDS = {
    "hydraulic_mount": HydraulicMount,
    "rubber_mount": RubberMount,
    "engine": Engine,
    "decoupler": Decoupler,
}


def _build(cls, table: dict, where: str):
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
    if cls is HydraulicMount and isinstance(values.get("decoupler"), dict):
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
    kind : {"hydraulic_mount", "rubber_mount", "engine", "decoupler"}, optional
        Which table to read; by default the file's only table.

    Raises
    ------
    ValueError
        Unknown or missing keys (named), unknown kind, or a value that fails validation.
    """
    try:
        data = tomllib.loads(Path(path).read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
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
