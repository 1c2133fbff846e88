"""One declarative spec per field of a parameter set: unit, valid domain, plausible range, doc.

A parameter set is a frozen dataclass whose fields are declared with :func:`field_spec`; the
spec sits in the field's metadata and drives

* validation on construction (:func:`checked`): each field's checker (finite, sign, range,
  choice), with errors naming the field and the value;
* unit hints: a value outside the plausible SI range of its field is accepted with a
  ``UserWarning`` naming the field and the value, and the unit it is plausible in where one
  of the field's paper units (mm, mm^2, N/mm, ...) explains it (:func:`unit_hints`); in the
  constructor, and with the file's name when read from a parameter file (:func:`hints_named`);
* the parameter files of :mod:`mountctl.io.toml` (unit comments);
* the Parameters section of each set's docstring (:func:`parameter_set`, rendered by
  :func:`parameters_section`).

Cross-field rules (a core inside its can, a track narrower than the chamber) stay explicit
code in each set's ``__post_init__``, inside ``with checked(self):``.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Spring:
...     k: float = field_spec("N/m", "Stiffness", plausible=(1e3, 1e8), paper_unit="N/mm")
...     def __post_init__(self):
...         with checked(self):
...             pass
>>> print(unit_hints(Spring, {"k": 393.0}, "spring.toml")[0])
spring.toml: k = 393.0 N/m is outside the plausible range 1000-1e+08 N/m (SI units); it
looks like N/mm (393.0 N/mm = 393000 N/m)
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import functools
import math
import numbers
import re
import textwrap
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from ._validate import finite, loss_factor, nonnegative, one_of, positive

__all__: list[str] = []  # private: the spec machinery of the parameter sets

_KEY = "mountctl.spec"

UNIT_FACTORS = {
    "mm": 1e-3,
    "mm^2": 1e-6,
    "cm^3": 1e-6,
    "litres": 1e-3,
    "N/mm": 1e3,
    "kPa": 1e3,
    "MPa": 1e6,
    "bar": 1e5,
    "degrees": math.pi / 180.0,
    "g": 1e-3,
    "g/cm^3": 1e3,
    "kg mm^2": 1e-6,
    "g cm^2": 1e-7,
    "g mm^2": 1e-9,
    "cSt": 1e-6,
}
"""SI value of one of each unit a parameter is commonly given in instead of SI."""


_CHECKS = {
    "positive": (positive, "> 0"),
    "nonnegative": (nonnegative, ">= 0"),
    "loss_factor": (loss_factor, "[0, 1)"),
    "finite": (finite, "finite"),
}


@dataclass(frozen=True)
class FieldSpec:
    """What a parameter-set field holds.

    Attributes
    ----------
    unit : str
        SI unit (``"1"``: dimensionless, ``"-"``: not a quantity, e.g. a model choice).
    doc : str
        One line of physics: what the field is.
    check : callable or None
        ``check(name, value) -> value`` (the normalized value); ``None``: checked by the set's
        own code (a structured value).
    domain : str
        The valid values, in words (``"> 0"``, ``"[0, 1)"``, ...).
    plausible : (float, float) or None
        Plausible range of ``abs(value)`` in SI units; outside it a value warns (0 never does).
    paper_units : tuple of str
        Units (keys of :data:`UNIT_FACTORS`) the value is likely given in when implausible.
    optional : bool
        ``None`` is accepted (and not checked).
    components : str or tuple of str
        Labels of the components of a vector field, each hinted on its own (``"xyz"``, or
        ``("xx", "yy", "zz")`` for the moments of a tensor, which its set hints itself).
    kind : str
        The type as the docs name it (``"sequence of 3 float"``); by default the annotation.
    """

    unit: str
    doc: str
    check: Callable | None
    domain: str
    plausible: tuple[float, float] | None = None
    paper_units: tuple[str, ...] = ()
    optional: bool = False
    components: str | tuple[str, ...] = ""
    kind: str = ""


def spec(
    unit: str,
    doc: str,
    check="positive",
    *,
    plausible: tuple[float, float] | None = None,
    paper_unit: str | tuple[str, ...] = (),
    optional: bool = False,
    domain: str | None = None,
    components: str | tuple[str, ...] = "",
    kind: str = "",
) -> dict:
    """The metadata ``field(metadata=spec(...))`` of a field carrying its :class:`FieldSpec`.

    Parameters
    ----------
    unit, doc, plausible, optional, components, kind
        As the attributes of :class:`FieldSpec`.
    check : {"positive", "nonnegative", "loss_factor", "finite"}, tuple of str, callable or None
        The validation: a named rule, a tuple of allowed strings, a checker
        ``f(name, value) -> value`` (then give ``domain``), or ``None`` (checked by the set).
    paper_unit : str or tuple of str
        The unit(s) an implausible value is likely in (keys of :data:`UNIT_FACTORS`).
    domain : str, optional
        The valid values in words; by default those of the named rule or the tuple.

    Returns
    -------
    dict
        ``{key: FieldSpec}``, for ``dataclasses.field(metadata=...)``.
    """
    if isinstance(check, str):
        check, named = _CHECKS[check]
    elif isinstance(check, tuple):
        named = "one of " + ", ".join(map(repr, check))
        check = one_of(check)
    else:
        named = "checked with the other fields" if check is None else None
    if domain is None and named is None:
        raise ValueError("a callable check needs a domain (the valid values in words)")
    units = (paper_unit,) if isinstance(paper_unit, str) else tuple(paper_unit)
    unknown = [u for u in units if u not in UNIT_FACTORS]
    if unknown:
        raise ValueError(f"unknown paper unit {unknown[0]!r}; known: {sorted(UNIT_FACTORS)}")
    return {
        _KEY: FieldSpec(
            unit, doc, check, domain or named, plausible, units, optional, components, kind
        )
    }


def field_spec(unit: str, doc: str, check="positive", *, default=dataclasses.MISSING, **more):
    """A dataclass field carrying its :class:`FieldSpec`: ``field(metadata=spec(...))``.

    Parameters
    ----------
    unit, doc, check
        As for :func:`spec`.
    default : object, optional
        The field's default.
    **more
        The keywords of :func:`spec`.

    Returns
    -------
    dataclasses.Field
    """
    return dataclasses.field(default=default, metadata=spec(unit, doc, check, **more))


def specs(cls) -> dict[str, FieldSpec]:
    """``{field name: FieldSpec}`` of a parameter set (class or instance), in field order.

    A field without a spec raises ``ValueError`` naming it.
    """
    return _class_specs(cls if isinstance(cls, type) else type(cls))


@functools.cache
def _class_specs(cls) -> dict[str, FieldSpec]:
    out = {f.name: f.metadata.get(_KEY) for f in dataclasses.fields(cls)}
    missing = [name for name, spec in out.items() if spec is None]
    if missing:
        raise ValueError(f"{cls.__name__}.{missing[0]} has no field spec")
    return out


def check_fields(obj) -> None:
    """Validate and normalize every field of a frozen dataclass in place, by its spec."""
    for name, spec in specs(obj).items():
        value = getattr(obj, name)
        if spec.check is None or (value is None and spec.optional):
            continue
        if value is None:
            raise ValueError(f"{name} is required ({spec.unit}), got None")
        object.__setattr__(obj, name, spec.check(name, value))


_HINT_SOURCE: contextvars.ContextVar = contextvars.ContextVar("hint_source", default=None)


@contextlib.contextmanager
def hints_named(where: str, note: str = "SI units", *, warn: bool = True):
    """Context in which the parameter sets built name ``where`` (a file) in their unit hints.

    Parameters
    ----------
    where : str
        What holds the values (a file and its table), first in each message.
    note : str
        The units the values are meant in.
    warn : bool
        ``False``: hints are still appended to errors, but not warned (a file being written).
    """
    token = _HINT_SOURCE.set((where, note, warn))
    try:
        yield
    finally:
        _HINT_SOURCE.reset(token)


_HINTS_SILENT: contextvars.ContextVar = contextvars.ContextVar("hints_silent", default=False)


@contextlib.contextmanager
def hints_silenced():
    """Context in which the parameter sets built do not warn their unit hints.

    For the sets a computation builds from values it chose rather than values a user typed:
    an optimizer's trial points, the designs of a sweep or a fit (each built by
    :func:`dataclasses.replace`). The user's own values are hinted once, where they enter
    (the constructor, a parameter file, a spec's ranges). Validation is unchanged, and a set
    that fails it still carries the hints in its error. A context variable: each thread and
    each asyncio task sees its own setting.

    >>> with hints_silenced():
    ...     hints_are_silenced()
    True
    >>> hints_are_silenced()
    False
    """
    token = _HINTS_SILENT.set(True)
    try:
        yield
    finally:
        _HINTS_SILENT.reset(token)


def hints_are_silenced() -> bool:
    """Whether unit hints are silenced here (inside :func:`hints_silenced`)."""
    return _HINTS_SILENT.get()


_SUFFIX_WORDS = {"/": "_per_", " ": "_", "^": "", "*": "_"}


def unit_suffix(unit: str) -> str:
    """The column-name suffix of an SI unit: ``"N/m"`` -> ``"n_per_m"``, ``"m^2"`` -> ``"m2"``.

    Dimensionless (``"1"``) and non-quantities (``"-"``) have none (``""``).

    >>> unit_suffix("N/m"), unit_suffix("m^2/s"), unit_suffix("kg m^2"), unit_suffix("1")
    ('n_per_m', 'm2_per_s', 'kg_m2', '')
    """
    if unit in ("1", "-", ""):
        return ""
    out = unit
    for sign, word in _SUFFIX_WORDS.items():
        out = out.replace(sign, word)
    return out.lower()


def _plain_real(value) -> bool:
    """A finite real number, not a bool (other values fail their checks, not their hints)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)


def _hint(where, name, value, spec, note) -> str | None:
    low, high = spec.plausible
    if value == 0 or low <= abs(value) <= high:
        return None
    if value < 0 and spec.domain in ("> 0", ">= 0"):
        return None  # a sign error, which the check names; no unit makes it plausible
    likely = next(
        (u for u in spec.paper_units if low <= abs(value) * UNIT_FACTORS[u] <= high), None
    )
    more = ""
    if likely:
        si = value * UNIT_FACTORS[likely]
        more = f"; it looks like {likely} ({value!r} {likely} = {si:g} {spec.unit})"
    return (
        f"{where}: {name} = {value!r} {spec.unit} is outside the plausible range "
        f"{low:g}-{high:g} {spec.unit} ({note}){more}"
    )


def unit_hints(cls, values: Mapping, where: str, note: str = "SI units") -> list[str]:
    """One message per value outside the plausible SI range of its field.

    Parameters
    ----------
    cls : type or mapping
        The parameter set whose field specs give the ranges, or its specs by field name.
    values : mapping
        Field name -> value; fields without a plausible range, and values that are not real
        numbers (or are bools), are skipped; a vector field's components are hinted one by
        one (``position x``).
    where : str
        What holds the values (a file, a class), first in each message.
    note : str
        The units the values are meant in, for the message.

    Returns
    -------
    list of str
    """
    out = []
    all_specs = cls if isinstance(cls, Mapping) else specs(cls)
    for name, value in values.items():
        spec = all_specs.get(name)
        if spec is None or spec.plausible is None:
            continue
        if spec.components and not isinstance(value, str | bytes):
            try:
                items = list(zip(spec.components, value, strict=True))
            except (TypeError, ValueError):
                continue
        else:
            items = [("", value)]
        for label, v in items:
            if _plain_real(v):
                full = f"{name} {label}" if label else name
                out.append(_hint(where, full, v, spec, note))
    return [h for h in out if h]


def range_hints(cls, ranges: Mapping, where: str, note: str = "SI units") -> list[str]:
    """The unit hints of ranges of fields, at most one per field (the first end that hints).

    For the bounds of a design study, hinted once where they are given rather than at each
    design built inside them (:func:`hints_silenced`).

    Parameters
    ----------
    cls : type or mapping
        The parameter set, or its specs by field name (as for :func:`unit_hints`).
    ranges : mapping
        Field name -> (low, high).
    where, note : str
        As for :func:`unit_hints`.

    Returns
    -------
    list of str
    """
    out = []
    for name, ends in ranges.items():
        hints = [h for end in ends for h in unit_hints(cls, {name: end}, where, note)]
        out += hints[:1]
    return out


def warn_hints(hints, stacklevel: int = 2) -> None:
    """Warn (``UserWarning``) each hint; ``stacklevel`` counts from this function's caller.

    Nothing is warned inside :func:`hints_silenced`.
    """
    if _HINTS_SILENT.get():
        return
    for h in hints:
        warnings.warn(h, UserWarning, stacklevel=stacklevel + 1)


class checked:
    """``with checked(self):`` in ``__post_init__``: the field specs, then the block's rules.

    On entry the unit hints of the raw values are taken and each field is validated by its
    spec; the block holds the cross-field rules. A ``ValueError`` (from a field or the block)
    carries the hints on extra lines (a value in mm often fails an ordering rule too); a valid
    set warns each hint.
    """

    def __init__(self, obj):
        self._obj = obj
        source = _HINT_SOURCE.get()
        where, note, warn = source or (type(obj).__name__, "SI units", True)
        values = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}
        self._hints = unit_hints(type(obj), values, where, note)
        self._warn = warn

    def __enter__(self):
        try:
            check_fields(self._obj)
        except ValueError as exc:
            self._raise(exc)
        return self

    def _raise(self, exc):
        if not self._hints:
            raise exc
        raise ValueError("".join([str(exc), *(f"\n  {h}" for h in self._hints)])) from None

    def __exit__(self, kind, exc, tb):
        if exc is not None:
            if isinstance(exc, ValueError):
                self._raise(exc)
            return False
        if self._warn:
            # from warn_hints' caller: 1 here, 2 __post_init__, 3 the generated __init__,
            # 4 who built the set
            warn_hints(self._hints, stacklevel=4)
        return False


def _valid(spec: FieldSpec) -> str:
    valid = spec.domain + (", or None" if spec.optional else "")
    if spec.plausible is not None:
        low, high = spec.plausible
        span = f"{low:g} to {high:g}" if low else f"up to {high:g}"
        valid += f" (plausibly {span} in magnitude)"
    return valid


def parameters_section(cls) -> str:
    """The numpydoc Parameters section of a parameter set, rendered from its field specs.

    Parameters
    ----------
    cls : type
        A parameter set (a dataclass whose fields all carry a spec).

    Returns
    -------
    str
        ``Parameters`` heading, then per field ``name : type`` and its doc, unit and valid
        values, indented.
    """
    lines = ["Parameters", "----------"]
    types = {f.name: f.type for f in dataclasses.fields(cls)}
    for name, spec in specs(cls).items():
        kind = spec.kind or (types[name] if isinstance(types[name], str) else types[name].__name__)
        unit = "" if spec.unit == "-" else f" Unit: {spec.unit}."
        text = f"{spec.doc}{unit} Valid: {_valid(spec)}."
        lines += [
            f"{name} : {kind}",
            *textwrap.wrap(
                text, 92, initial_indent=" " * 4, subsequent_indent=" " * 4, break_on_hyphens=False
            ),
        ]
    return "\n".join(lines) + "\n"


_HEADING = re.compile(r"^([ ]*)[A-Z][A-Za-z ]+\n\1-{3,}$", re.M)


def parameter_set(cls):
    """Class decorator of a parameter set: its docstring's Parameters section, from the specs.

    The section is rendered by :func:`parameters_section` and inserted before the docstring's
    first section (``Examples``, ``Raises``, ...), or at its end. Every field must carry a
    spec, and the docstring must not carry a Parameters section of its own.
    """
    doc = cls.__doc__ or ""
    if re.search(r"^\s*Parameters\n\s*-{3,}$", doc, re.M):
        raise TypeError(f"{cls.__name__}: its Parameters are rendered from the field specs")
    lines = [line for line in doc.splitlines()[1:] if line.strip()]
    indent = min((len(x) - len(x.lstrip()) for x in lines), default=4) * " "
    block = textwrap.indent(parameters_section(cls), indent) + "\n"
    m = _HEADING.search(doc)
    if m:
        cls.__doc__ = doc[: m.start()] + block + doc[m.start() :]
    else:
        cls.__doc__ = doc.rstrip() + "\n\n" + block + indent
    return cls
