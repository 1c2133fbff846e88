"""Parameter sets as TOML files (SI units): read with :func:`load_toml`, written with
:func:`save_toml`, each value with its unit and meaning as a comment, both from the set's field
specs (:mod:`mountctl._fields`). Values far outside the plausible SI range of their field (an
area in mm^2, a stiffness in N/mm) are read but draw a :class:`UserWarning` naming the file,
the field and the likely unit: the parameter set's own hint, named after the file."""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import os
import re
import tomllib
from pathlib import Path

from .._atomic import write_atomic
from .._fields import hints_named, specs
from ..engine.params import Engine
from ..mount.params import Decoupler, HydraulicMount, RubberMount
from .limits import read_limited

__all__ = ["MAX_TOML_BYTES", "load_toml", "save_toml"]

MAX_TOML_BYTES = 1 << 20
"""Largest parameter file read, bytes (1 MiB; a parameter set is a few hundred bytes)."""

_KINDS = {
    "hydraulic_mount": HydraulicMount,
    "rubber_mount": RubberMount,
    "engine": Engine,
    "decoupler": Decoupler,
}


_NESTED = {(HydraulicMount, "decoupler"): Decoupler}
"""Fields that hold a parameter set of their own: a sub-table in the file."""

_NOTE = "the file is in SI units"
_TABLES = ", ".join(f"[{k}]" for k in sorted(_KINDS))


def _unknown(what: str, name, valid, owner: str = "") -> str:
    """``unknown <what> 'x'; did you mean 'y'? (valid <what>s: a, b, c)``, the closest
    valid names (:func:`difflib.get_close_matches`) first."""
    valid = sorted(valid)
    close = difflib.get_close_matches(str(name), valid, n=3, cutoff=0.6)
    guess = f"; did you mean {' or '.join(map(repr, close))}?" if close else ""
    return f"unknown {what} {name!r}{guess} (valid {what}s{owner}: {', '.join(valid)})"


_FIRST_SENTENCE = re.compile(r".*?[.!?](?=\s|$)|.*")  # of a field's doc: its comment


def _build(cls, table, where: str, *, warn: bool = True):
    if not isinstance(table, dict):
        what = "an array of tables" if isinstance(table, list) else f"{type(table).__name__}"
        raise ValueError(f"{where}: must be a table of {cls.__name__} fields, got {what}")
    names = {f.name: f for f in dataclasses.fields(cls)}
    unknown = [k for k in table if k not in names]
    if unknown:
        text = _unknown("key", unknown[0], names, f" of {cls.__name__}")
        raise ValueError(f"{where}: {text}")
    field_specs = specs(cls)
    required = [  # no default, or a default of None that the field refuses
        n
        for n, f in names.items()
        if (f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING)
        or (f.default is None and not field_specs[n].optional)
    ]
    missing = [k for k in required if k not in table]
    if missing:
        keys = "key" if len(missing) == 1 else "keys"
        raise ValueError(
            f"{where}: missing {keys} {', '.join(map(repr, missing))} for {cls.__name__}"
        )
    values = dict(table)
    for name in values:
        inner = _NESTED.get((cls, name))
        if inner is not None:
            values[name] = _build(inner, values[name], f"{where}.{name}", warn=warn)
    for name, value in values.items():
        if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 1e308:
            raise ValueError(
                f"{where}: {name} = an integer of {len(str(abs(value)))} digits is too large "
                "for a number (the largest is about 1.8e308)"
            )
    with hints_named(where, _NOTE, warn=warn):  # the set's unit hints name the file
        try:
            return cls(**values)
        except (ValueError, OverflowError) as exc:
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

    Warns
    -----
    UserWarning
        For a value outside the plausible range of its field spec (an area outside
        1e-7-0.1 m^2, a length outside 1e-3-1 m, a stiffness outside 1e3-1e8 N/m, ...),
        naming the file, the field, its value and the likely unit (mm^2, mm, N/mm, ...).

    Raises
    ------
    TypeError
        For a ``path`` that is not a str or path-like, or a ``kind`` that is not a str.
    ValueError
        Naming the file (and the table and key where there is one): unknown keys and tables
        (with the closest valid names), missing keys, an unknown kind, an empty file, a value
        that fails validation, a table that is not a table, a file that is too large, not
        UTF-8 or not valid TOML.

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
    if isinstance(path, bytes) or not isinstance(path, str | os.PathLike):
        raise TypeError(
            f"load_toml: path must be a str or a path-like (the TOML file), got "
            f"{type(path).__name__} {path!r}"
        )
    if kind is not None and not isinstance(kind, str):
        raise TypeError(f"load_toml: kind must be a str or None, got {type(kind).__name__}")
    if kind is not None and kind not in _KINDS:
        raise ValueError(f"load_toml: {_unknown('kind', kind, _KINDS)}")
    data = _read(Path(path))
    if not data:
        raise ValueError(f"{path}: holds no parameter table; give one of {_TABLES}")
    bare = [k for k, v in data.items() if k not in _KINDS and not isinstance(v, dict)]
    if bare:
        raise ValueError(
            f"{path}: {bare[0]!r} is a key outside any table (before the file's first "
            f"[table] header); put it inside one of the tables {_TABLES}"
        )
    extra = [k for k in data if k not in _KINDS]
    if extra:
        raise ValueError(f"{path}: {_unknown('table', extra[0], _KINDS)}")
    tables = list(data)
    if kind is None:
        if len(tables) != 1:
            raise ValueError(f"{path}: give kind=..., the file has tables {tables}")
        kind = tables[0]
    if kind not in data:
        raise ValueError(f"{path}: no [{kind}] table")
    return _build(_KINDS[kind], data[kind], f"{path} [{kind}]")


def _read(path: Path) -> dict:
    """The parsed TOML of ``path``; every failure a ValueError naming the file."""
    text = read_limited(path, MAX_TOML_BYTES, "parameter file")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
    except RecursionError:
        raise ValueError(f"{path}: nested too deeply to be a parameter file") from None


def _toml_value(value, where: str) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return repr(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{where}: {value!r} cannot be written to a parameter file")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    if isinstance(value, tuple | list):
        return "[" + ", ".join(_toml_value(v, where) for v in value) + "]"
    raise ValueError(f"{where}: cannot write a {type(value).__name__} to TOML")


def _lines(obj, header: str) -> list[str]:
    lines = [f"[{header}]"]
    nested = []
    for name, spec in specs(obj).items():
        value = getattr(obj, name)
        if value is None:
            continue
        if (type(obj), name) in _NESTED:
            nested.append((name, value))
            continue
        unit = "" if spec.unit in ("1", "-") else f"{spec.unit}: "
        comment = unit + _FIRST_SENTENCE.match(spec.doc).group()
        lines.append(f"{name} = {_toml_value(value, f'{header}.{name}')}  # {comment}")
    for name, value in nested:
        lines += ["", *_lines(value, f"{header}.{name}")]
    return lines


def save_toml(obj, path, *, comment: str | None = None) -> Path:
    """Write a parameter set (SI units) as a TOML file that :func:`load_toml` reads back equal.

    Parameters
    ----------
    obj : HydraulicMount, RubberMount, Engine or Decoupler
        The parameter set; ``None`` fields are left out (they read back as their default).
    path : str or Path
        The file written (UTF-8); its folder must exist.
    comment : str, optional
        A comment written at the top of the file (one ``#`` line per line).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        For an object that is not a parameter set, a value TOML cannot hold, or a set that
        :func:`load_toml` would refuse or read back different (nothing is written then).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from mountctl.mount.presets import yim2002_mount
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "mount.toml"
    >>> m = yim2002_mount(friction=0.03)
    >>> load_toml(save_toml(m, p, comment="Table 3 mount")) == m
    True
    """
    kinds = {cls: kind for kind, cls in _KINDS.items()}
    kind = kinds.get(type(obj))
    if kind is None:
        raise ValueError(f"save_toml writes {sorted(_KINDS)}, got {type(obj).__name__}")
    if comment is not None and not isinstance(comment, str):
        raise ValueError(f"save_toml: comment must be a str, got {type(comment).__name__}")
    bad = [c for c in (comment or "") if (ord(c) < 32 and c not in "\t\n\r") or ord(c) == 127]
    if bad:
        raise ValueError(
            f"save_toml: comment holds the control character {bad[0]!r}, which a TOML file "
            "cannot hold (load_toml would refuse the file); nothing written"
        )
    head = [f"# {line}" for line in (comment or "").splitlines()]
    head.append("# SI units: m, m^2, N/m, kg, Pa, s")
    text = "\n".join([*head, *_lines(obj, kind)]) + "\n"
    path = Path(path)
    where = f"{path} [{kind}]"
    try:  # read back as load_toml would: what it refuses is not written
        back = _build(_KINDS[kind], tomllib.loads(text)[kind], where, warn=False)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{where}: cannot be written as TOML: {exc}") from None
    if back != obj:
        raise ValueError(f"{where}: {obj!r} would read back as {back!r}; not written")
    write_atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    return path
