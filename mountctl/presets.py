"""Every published parameter set of Yim, Choi, Lee, in SI units, in one place.

The sets live beside the models they feed: the mount and its engine (Tables 2-3) in
:mod:`mountctl.mount.presets`, the main rubber's material (Table 1) in :mod:`mountctl.fe`, the
powertrain and its crank train (Table 4) in :mod:`mountctl.powertrain`. The paper's mm, N/mm
and mm^2 are converted to m, N/m and m^2 where each set is built.

>>> from mountctl import presets
>>> round(presets.yim2002_mount().fluid_resonance_hz, 2)
11.11
>>> presets.yim2002_engine().reciprocating_mass
1.67
"""

import importlib as _importlib

from .mount.presets import (
    assumed_decoupler,
    yim2002_engine,
    yim2002_mount,
    yim2002_rubber_mount,
)

# sets whose wing is heavy (scikit-fem, the powertrain): imported when first read (PEP 562)
_LAZY = {
    "yim2002_rubber_material": "mountctl.fe.material",
    "yim2002_crank_train": "mountctl.powertrain.presets",
    "yim2002_powertrain": "mountctl.powertrain.presets",
}

__all__ = [
    "assumed_decoupler",
    "yim2002_engine",
    "yim2002_mount",
    "yim2002_rubber_mount",
    *_LAZY,
]


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(_importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
