"""Resolve cross-references to re-exported names at the object's defining module.

The API reference documents each object once, in the module that defines it
(``mountctl.mount.stiffness.dynamic_stiffness``); the docstrings also name it by its public
re-exports (``mountctl.dynamic_stiffness``, ``mountctl.mount.dynamic_stiffness``) or relative
to the current module (``StaticLaw``). A reference that Sphinx cannot find is imported here,
its canonical ``__module__.__qualname__`` looked up, and resolved there when that is
documented; anything else stays unresolved (and ``nitpicky`` reports it).
"""

from __future__ import annotations

import importlib
import inspect


def _lookup(path: str):
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except Exception:
            continue
        try:
            for attr in parts[i:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


def _canonical(obj, name: str) -> str | None:
    if inspect.ismodule(obj):
        return obj.__name__
    module = getattr(obj, "__module__", None)
    qualname = getattr(obj, "__qualname__", None)
    if module and qualname:
        return f"{module}.{qualname}"
    return None


def _candidates(target: str, module: str | None, klass: str | None):
    target = target.lstrip("~.")
    yield target
    if module:
        parts = module.split(".")
        if klass:
            yield f"{module}.{klass}.{target}"
        for i in range(len(parts), 0, -1):
            yield ".".join(parts[:i]) + "." + target


def missing_reference(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    if not target or target.startswith(("numpy", "scipy", "control")):
        return None
    domain = env.get_domain("py")
    for name in _candidates(target, node.get("py:module"), node.get("py:class")):
        if not name.startswith(("mountctl", "mountctl_cli")):
            continue
        obj = _lookup(name)
        if obj is None:
            continue
        canonical = _canonical(obj, name)
        if canonical is None or canonical not in domain.objects:
            # data has no __module__: the documented name holding the same object
            tail = "." + name.rsplit(".", 1)[-1]
            same = [k for k in domain.objects if k.endswith(tail) and _lookup(k) is obj]
            canonical = same[0] if same else None
        if not canonical or canonical not in domain.objects:
            continue
        new = node.deepcopy()
        new["reftarget"] = canonical
        new["refspecific"] = False
        typ = node.get("reftype", "obj")
        found = domain.resolve_xref(
            env, node.get("refdoc"), app.builder, typ, canonical, new, contnode
        )
        if found is None:
            found = domain.resolve_xref(
                env, node.get("refdoc"), app.builder, "obj", canonical, new, contnode
            )
        if found is not None:
            return found
    return None


def setup(app):
    app.connect("missing-reference", missing_reference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
