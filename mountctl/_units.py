"""Unit hints: a value far outside the plausible SI range of its quantity is read, but warned
about, naming the field, its value and the unit it was most likely given in (mm for m, N/mm
for N/m). The one mechanism behind the parameter files (:mod:`mountctl.io.toml`), the FE
geometry (:class:`mountctl.fe.MainRubber`) and the powertrain mounts
(:class:`mountctl.powertrain.Mount`).

>>> print(unit_hints({"track_length": 60.0}, {"track_length": LENGTH}, "mount.toml")[0])
mount.toml: track_length = 60.0 is outside the plausible range 0.001-1 m for a length (SI
units); it looks like mm
"""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Mapping

__all__: list[str] = []  # private: the rules and helpers are used across the package

# A rule: (quantity, SI unit, low, high, the unit a value above ``high`` likely is in, the unit
# a value below ``low`` likely is in); "" when no unit explains it. ``low = 0``: no lower limit.
AREA = ("an area", "m^2", 1e-7, 0.1, "mm^2", "")
LENGTH = ("a length", "m", 1e-3, 1.0, "mm", "")
STIFFNESS = ("a stiffness", "N/m", 1e3, 1e8, "", "N/mm")
BODY_LENGTH = ("a length of the body", "m", 0.0, 1.0, "mm", "")
"""A dimension of an engine mount's part: above 1 m it is almost surely in mm."""
POSITION = ("a coordinate of a mount", "m", 0.0, 10.0, "mm", "")
"""A mount's coordinate relative to the powertrain's centre of gravity: above 10 m, mm."""


def unit_hints(values: Mapping, rules: Mapping, where: str, note: str = "SI units") -> list[str]:
    """One message per value outside the plausible SI range of its quantity.

    Parameters
    ----------
    values : mapping
        Field name -> value; values that are not real numbers (or are bools) are skipped.
    rules : mapping
        Field name -> rule (:data:`AREA`, :data:`LENGTH`, ...); fields without a rule are
        skipped.
    where : str
        What holds the values (a file, a class), first in each message.
    note : str
        The units the values are meant in, for the message.

    Returns
    -------
    list of str
    """
    out = []
    for name, value in values.items():
        rule = rules.get(name)
        if rule is None or isinstance(value, bool) or not isinstance(value, numbers.Real):
            continue
        what, unit, low, high, big, small = rule
        if low <= abs(value) <= high:
            continue
        likely = big if abs(value) > high else small
        hint = f"; it looks like {likely}" if likely else ""
        out.append(
            f"{where}: {name} = {value!r} is outside the plausible range {low:g}-{high:g} "
            f"{unit} for {what} ({note}){hint}"
        )
    return out


def warn_unit_hints(hints, stacklevel: int = 2) -> None:
    """Warn (``UserWarning``) once per message of :func:`unit_hints`.

    ``stacklevel`` counts from the caller of this function (2: the caller's caller).
    """
    for h in hints:
        warnings.warn(h, UserWarning, stacklevel=stacklevel + 1)
