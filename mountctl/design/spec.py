"""Design-study specifications in TOML, read by ``mountctl tune`` and ``mountctl sweep``.

A spec holds (SI units throughout)::

    initial = "yim2002_mount.toml"   # a mount file (relative to the spec) or an inline table
    harmonics = 3                    # harmonics balanced (optional, default 1)

    [design]                         # tuned or swept fields: name = [low, high]
    track_length = [0.08, 0.20]

    [[target]]                       # tune targets: kind plus its fields
    kind = "loss_peak_at"
    freq = 9.0
    amplitude = 1e-3

    [sweep]                          # method = "grid" | "lhs" | "monte_carlo"
    method = "monte_carlo"
    n = 100
    seed = 1
    tolerances = { k_rubber = 0.05 }   # monte_carlo: relative, +-
    amplitude = 1e-3                   # the loss peak swept is at this amplitude (m)
"""

from __future__ import annotations

import functools
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from ..engine.params import Engine
from ..io.toml import load_toml
from ..mount.params import HydraulicMount
from ..sweeps.designs import grid, latin_hypercube, loss_peak, monte_carlo
from .targets import LossPeakAt, MinPeakLossAngle, StiffnessBelow, TransmittedForceBelow

__all__ = ["DesignSpec", "load_spec", "target_from_dict"]

_TOP = {"initial", "harmonics", "design", "target", "sweep"}
_SWEEP = {"method", "n", "seed", "tolerances", "amplitude", "freq", "points", "harmonics"}
_METHODS = ("grid", "lhs", "monte_carlo")


@dataclass(frozen=True)
class DesignSpec:
    """A design study read from TOML.

    Parameters
    ----------
    initial : HydraulicMount
        The starting (nominal) mount.
    design : dict
        name -> (low, high), SI units.
    targets : tuple
        Tune targets.
    sweep : dict
        The ``[sweep]`` table.
    harmonics : int
        Harmonics balanced.
    source : str
        The file read.
    """

    initial: HydraulicMount
    design: dict = field(default_factory=dict)
    targets: tuple = ()
    sweep: dict = field(default_factory=dict)
    harmonics: int = 1
    source: str = ""

    def designs(self, base=None) -> list:
        """The designs of the ``[sweep]`` table.

        Parameters
        ----------
        base : HydraulicMount, optional
            The nominal design (default ``initial``).

        Returns
        -------
        list of HydraulicMount
        """
        base = self.initial if base is None else base
        s = self.sweep
        method = s.get("method")
        if method not in _METHODS:
            raise ValueError(f"{self.source}: [sweep] method {method!r}; use one of {_METHODS}")
        n = int(s.get("n", 10))
        if method == "monte_carlo":
            if not s.get("tolerances"):
                raise ValueError(f"{self.source}: [sweep] monte_carlo needs tolerances")
            return monte_carlo(base, s["tolerances"], n, seed=int(s.get("seed", 0)))
        if not self.design:
            raise ValueError(f"{self.source}: [sweep] {method} needs a [design] table")
        if method == "grid":
            return grid(base, self.design, n)
        return latin_hypercube(base, self.design, n, seed=int(s.get("seed", 0)))

    def function(self):
        """The picklable function swept: the loss peak at the ``[sweep]`` amplitude.

        Returns
        -------
        functools.partial of :func:`~mountctl.sweeps.designs.loss_peak`
        """
        s = self.sweep
        return functools.partial(
            loss_peak,
            amplitude=s.get("amplitude"),
            freq=tuple(s.get("freq", (2.0, 30.0))),
            points=int(s.get("points", 113)),
            harmonics=int(s.get("harmonics", self.harmonics)),
        )


def _mount(value, folder: Path, where: str) -> HydraulicMount:
    if isinstance(value, str):
        mount = load_toml(folder / value)
    elif isinstance(value, dict):
        try:
            mount = HydraulicMount(**value)
        except TypeError as exc:
            raise ValueError(f"{where}: initial: {exc}") from None
    else:
        raise ValueError(f"{where}: initial must be a mount file name or a table")
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"{where}: initial is a {type(mount).__name__}, not a hydraulic mount")
    return mount


def _engine(value, folder: Path) -> Engine:
    if isinstance(value, str):
        return load_toml(folder / value, kind="engine")
    return Engine(**dict(value))


def load_spec(path) -> DesignSpec:
    """Read a design-study spec (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The TOML file; relative file names inside it are relative to its folder.

    Returns
    -------
    DesignSpec

    Examples
    --------
    >>> import mountctl, pathlib
    >>> data = pathlib.Path(mountctl.__file__).parents[1] / "analyses" / "data"
    >>> spec = load_spec(data / "tune_spec.toml")
    >>> sorted(spec.design), spec.targets[0].freq
    (['track_area', 'track_length'], 9.0)
    """
    path = Path(path)
    where = str(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{where}: not valid TOML: {exc}") from None
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise ValueError(f"{where}: unknown key {unknown[0]!r}; known: {sorted(_TOP)}")
    if "initial" not in data:
        raise ValueError(f"{where}: no initial mount")
    folder = path.parent
    initial = _mount(data["initial"], folder, where)
    design = {}
    for name, pair in dict(data.get("design", {})).items():
        if not hasattr(initial, name):
            raise ValueError(f"{where}: [design] {name!r} is not a HydraulicMount field")
        if not (isinstance(pair, list) and len(pair) == 2):
            raise ValueError(f"{where}: [design] {name} must be [low, high], got {pair!r}")
        design[name] = (float(pair[0]), float(pair[1]))
    targets = []
    for i, table in enumerate(data.get("target", [])):
        try:
            targets.append(target_from_dict(table, lambda v: _engine(v, folder)))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{where}: [[target]] {i + 1}: {exc}") from None
    sweep = dict(data.get("sweep", {}))
    bad = sorted(set(sweep) - _SWEEP)
    if bad:
        raise ValueError(f"{where}: [sweep] unknown key {bad[0]!r}; known: {sorted(_SWEEP)}")
    return DesignSpec(
        initial=initial,
        design=design,
        targets=tuple(targets),
        sweep=sweep,
        harmonics=int(data.get("harmonics", 1)),
        source=where,
    )


_KINDS = {
    "loss_peak_at": LossPeakAt,
    "min_peak_loss_angle": MinPeakLossAngle,
    "stiffness_below": StiffnessBelow,
    "transmitted_force_below": TransmittedForceBelow,
}


def target_from_dict(table: dict, engine_loader=None):
    """A target from a TOML ``[[target]]`` table: ``kind`` plus the target's fields (SI).

    Parameters
    ----------
    table : dict
        ``kind`` (``loss_peak_at``, ``min_peak_loss_angle``, ``stiffness_below``,
        ``transmitted_force_below``) and the fields, e.g. ``freq`` (Hz), ``amplitude`` (m),
        ``bound`` (N/m or N), ``rpm_band`` (rev/min), ``engine``.
    engine_loader : callable, optional
        ``engine_loader(value) -> Engine`` for the ``engine`` field (a path or a table).

    Returns
    -------
    LossPeakAt, MinPeakLossAngle, StiffnessBelow or TransmittedForceBelow

    Examples
    --------
    >>> target_from_dict({"kind": "loss_peak_at", "freq": 9.0, "amplitude": 1e-3})
    LossPeakAt(freq=9.0, amplitude=0.001, tol=0.1)
    """
    table = dict(table)
    kind = table.pop("kind", None)
    if kind not in _KINDS:
        raise ValueError(f"target kind {kind!r} unknown; known: {sorted(_KINDS)}")
    cls = _KINDS[kind]
    if "engine" in table and engine_loader is not None:
        table["engine"] = engine_loader(table["engine"])
    for name in ("band", "rpm_band"):
        if name in table:
            table[name] = tuple(table[name])
    try:
        return cls(**table)
    except TypeError as exc:
        raise ValueError(f"target {kind!r}: {exc}") from None
