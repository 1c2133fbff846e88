"""Names of a package that load with their modules on first use (PEP 562)."""

import importlib

__all__ = ["attribute"]


def attribute(package: str, name: str, names: dict, modules: dict | None = None):
    """The value of ``package.name``, importing the module that holds it.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    name : str
        The attribute read.
    names : dict of str to str
        Public name -> the absolute name of the module it lives in.
    modules : dict of str to str, optional
        Public name -> the absolute name of a module that is the value itself.

    Returns
    -------
    object
        The value; a public name neither map holds is tried as a submodule.

    Raises
    ------
    AttributeError
        For a private name or a missing submodule (an import error inside an existing
        submodule propagates).
    """
    if name in names:
        return getattr(importlib.import_module(names[name]), name)
    if modules and name in modules:
        return importlib.import_module(modules[name])
    if not name.startswith("_"):
        try:
            return importlib.import_module(f"{package}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{package}.{name}":
                raise
    raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
