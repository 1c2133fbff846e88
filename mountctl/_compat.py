"""Old module paths of the package, kept for one release.

Before the package was laid out along its data flow (``mount/``, ``nonlinear/``), the single
mount and the solvers were flat modules (``mountctl.blocks``, ``mountctl.harmonic_balance``,
...). :func:`install` registers each old path as a module object that forwards to the new
homes: the public ones (named in ``mountctl.__all__``) silently, the others with a
``DeprecationWarning`` that names the new place. The new homes are named, not imported: each is
imported when a name is first read through the old path, so that ``import mountctl`` stays
light.
"""

from __future__ import annotations

import functools
import importlib
import sys
import types
import warnings

__all__ = ["deprecated", "install"]


class _MovedModule(types.ModuleType):
    """A module whose names are read from the modules they moved to (imported on first use)."""

    def __init__(self, name: str, sources, names, *, warn: bool):
        super().__init__(name, f"Old path of {', '.join(sources)}.")
        self._names = None if names is None else list(names)
        self._sources = tuple(sources)
        self._warn = warn

    @property
    def __all__(self):
        """The old module's public names (``None`` given: those of its first new home)."""
        if self._names is None:
            self._names = list(importlib.import_module(self._sources[0]).__all__)
        return self._names

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        for src_name in self._sources:
            src = importlib.import_module(src_name)
            if hasattr(src, attr):
                if self._warn:
                    warnings.warn(
                        f"{self.__name__}.{attr} moved to {src_name}.{attr}; the old path "
                        "goes in the next release",
                        DeprecationWarning,
                        stacklevel=2,
                    )
                return getattr(src, attr)
        raise AttributeError(f"module {self.__name__!r} has no attribute {attr!r}")

    def __dir__(self):
        return sorted(set(self.__all__))


def install(package: str, table: dict) -> dict:
    """Register the old module paths ``package.<old>`` of ``table``.

    Parameters
    ----------
    package : str
        The package name, ``"mountctl"``.
    table : dict
        ``old name -> (sources, names, warn)``: the names of the modules the names now live
        in (imported on first use), the old module's ``__all__`` (``None``: every public name
        of the first source), and whether reading a name warns.

    Returns
    -------
    dict
        ``old name -> module object`` (the package binds the public ones as attributes).
    """
    out = {}
    for old, (sources, names, warn) in table.items():
        mod = _MovedModule(f"{package}.{old}", sources, names, warn=warn)
        sys.modules[mod.__name__] = mod
        out[old] = mod
    return out


def deprecated(func, old: str, new: str):
    """Wrap ``func`` so that calling it under its old spelling ``old`` warns.

    Parameters
    ----------
    func : callable
        The implementation (the new spelling).
    old, new : str
        The old and the new spelling, for the message.

    Returns
    -------
    callable
        Calls ``func`` after a ``DeprecationWarning``.
    """

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        warnings.warn(
            f"{old} is deprecated; use {new} (the old spelling goes in the next release)",
            DeprecationWarning,
            stacklevel=2,
        )
        return func(*args, **kwargs)

    return wrapper
