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

from .engine.presets import (
    yim2002_crank_train,
    yim2002_engine,
)
from .fe.material import yim2002_rubber_material
from .mount.presets import (
    assumed_decoupler,
    yim2002_mount,
    yim2002_rubber_mount,
)
from .powertrain.presets import yim2002_powertrain

__all__ = [
    "assumed_decoupler",
    "yim2002_crank_train",
    "yim2002_engine",
    "yim2002_mount",
    "yim2002_powertrain",
    "yim2002_rubber_material",
    "yim2002_rubber_mount",
]
