"""The package's documentation: numpydoc Parameters for every public function, doctested
examples on the main entry points of each wing (the examples themselves run under pytest's
``--doctest-modules``), and no development history in names or docstrings."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pkgutil
import re

import pytest

import mountctl

_SECTION = re.compile(r"^(\s*)(Parameters|Attributes)\n\1-{3,}\n", re.M)
_NEXT = re.compile(r"^\s*[A-Z][A-Za-z ]+\n\s*-{3,}\n", re.M)


def _modules():
    yield mountctl
    for info in pkgutil.walk_packages(mountctl.__path__, "mountctl."):
        if info.name.endswith(".__main__"):
            continue
        yield importlib.import_module(info.name)


def _public():
    """(qualified name, object) of every function and class a module exports and defines."""
    seen = set()
    for mod in _modules():
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name, None)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            if getattr(obj, "__module__", None) != mod.__name__ or id(obj) in seen:
                continue
            seen.add(id(obj))
            yield f"{mod.__name__}.{name}", obj


def _documented(doc: str) -> set[str]:
    """Names documented in the docstring's Parameters and Attributes sections."""
    doc = inspect.cleandoc(doc)
    names = set()
    for m in _SECTION.finditer(doc):
        body = doc[m.end() :]
        nxt = _NEXT.search(body)
        body = body[: nxt.start()] if nxt else body
        for line in body.splitlines():
            if line and not line[0].isspace():
                head = line.split(" : ")[0].split(":")[0]
                names.update(n.strip().lstrip("*") for n in head.split(","))
    return names


def _parameters(obj) -> list[str]:
    if inspect.isclass(obj):
        if dataclasses.is_dataclass(obj):
            return [f.name for f in dataclasses.fields(obj) if f.init]
        obj = obj.__init__
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    return [
        p.name
        for p in sig.parameters.values()
        if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]


PUBLIC = sorted(_public())


@pytest.mark.parametrize(("name", "obj"), PUBLIC, ids=[n for n, _ in PUBLIC])
def test_every_parameter_is_documented(name, obj):
    params = _parameters(obj)
    doc = obj.__doc__ or ""
    assert doc.strip(), f"{name} has no docstring"
    if not params:
        return
    missing = [p for p in params if p not in _documented(doc)]
    assert not missing, f"{name}: parameters {missing} missing from its Parameters section"


# the main entry points of each wing carry a doctested example
ENTRY_POINTS = [
    "mountctl",
    "mountctl.mount",
    "mountctl.mount.params.HydraulicMount",
    "mountctl.mount.presets.yim2002_mount",
    "mountctl.mount.blocks.hydraulic_mount",
    "mountctl.mount.stiffness.dynamic_stiffness",
    "mountctl.engine.on_mount.engine_response",
    "mountctl.nonlinear.harmonic_balance.solve_periodic",
    "mountctl.fe",
    "mountctl.fe.mount.main_rubber_stiffness",
    "mountctl.powertrain",
    "mountctl.vehicle",
    "mountctl.road",
    "mountctl.vehicle.comfort",
]


def _resolve(path: str):
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(path)


@pytest.mark.parametrize("path", ENTRY_POINTS)
def test_entry_points_have_examples(path):
    doc = _resolve(path).__doc__ or ""
    assert ">>> " in doc, f"{path} has no doctested example"


_HISTORY = re.compile(r"\b(issue|issues|review|reviewer|ticket)\b\s*\d*", re.I)


def test_docstrings_speak_of_physics_not_history():
    offenders = []
    for mod in _modules():
        src = inspect.getsource(mod)
        for lineno, line in enumerate(src.splitlines(), 1):
            if _HISTORY.search(line):
                offenders.append(f"{mod.__name__}:{lineno}: {line.strip()}")
    assert not offenders, "\n".join(offenders)
