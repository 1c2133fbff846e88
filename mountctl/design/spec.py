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

import dataclasses
import difflib
import functools
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .._fields import hints_silenced, range_hints, specs, warn_hints
from .._validate import MAX_HARMONICS, amplitude_grid, harmonics_count
from ..engine.params import Engine
from ..io.limits import read_limited
from ..io.toml import MAX_TOML_BYTES, load_toml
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
        if not s:
            raise ValueError(f"{self.source}: no [sweep] table (give method = one of {_METHODS})")
        method = s.get("method")
        if method not in _METHODS:
            raise ValueError(f"{self.source}: [sweep] method {method!r}; use one of {_METHODS}")
        n = _whole(s.get("n", 10), f"{self.source}: [sweep] n")
        if method == "grid" and n ** max(len(self.design), 1) > MAX_DESIGNS:
            raise ValueError(
                f"{self.source}: [sweep] n = {n} gives a grid of {n}**{len(self.design)} "
                f"designs, over the limit of {MAX_DESIGNS}"
            )
        if n > MAX_DESIGNS:
            raise ValueError(
                f"{self.source}: [sweep] n = {n} designs is over the limit of {MAX_DESIGNS}"
            )
        if method == "monte_carlo":
            if not s.get("tolerances"):
                raise ValueError(f"{self.source}: [sweep] monte_carlo needs tolerances")
            return monte_carlo(base, s["tolerances"], n, seed=s.get("seed", 0))
        if not self.design:
            raise ValueError(f"{self.source}: [sweep] {method} needs a [design] table")
        with hints_silenced():  # the ranges were hinted when the spec was read
            if method == "grid":
                return grid(base, self.design, n)
            return latin_hypercube(base, self.design, n, seed=s.get("seed", 0))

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
            points=s.get("points", 113),
            harmonics=s.get("harmonics", self.harmonics),
        )


MAX_DESIGNS = 10_000_000
"""Most designs a spec's ``[sweep]`` may ask for."""

MAX_POINTS = 100_000
"""Most frequencies of the band a sweep searches for its loss peak."""


def _whole(value, where: str, low: int = 1, high: int | None = None) -> int:
    """A TOML integer >= ``low`` (a float such as 2.7, a bool or a string is an error)."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{where} must be a whole number >= {low}, got {value!r}")
    if value < low or (high is not None and value > high):
        limit = f"from {low} to {high}" if high is not None else f">= {low}"
        shown = value if abs(value) < 10**20 else f"an integer of {len(str(abs(value)))} digits"
        raise ValueError(f"{where} must be {limit}, got {shown}")
    return value


def _real(value, where: str, *, positive: bool = False, nonnegative: bool = False) -> float:
    """A finite TOML number (an integer too large for a float is an error naming it)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{where} must be a number, got {value!r}")
    try:
        v = float(value)
    except OverflowError:
        raise ValueError(
            f"{where} = an integer of {len(str(abs(value)))} digits is too large for a number"
        ) from None
    if not math.isfinite(v):
        raise ValueError(f"{where} must be finite, got {value!r}")
    if positive and v <= 0:
        raise ValueError(f"{where} must be > 0, got {value!r}")
    if nonnegative and v < 0:
        raise ValueError(f"{where} must be >= 0, got {value!r}")
    return v


def _check_sweep(sweep: dict, initial, where: str) -> dict:
    """The ``[sweep]`` table with every value checked; errors name the file and the key."""
    out = dict(sweep)
    at = f"{where}: [sweep]"
    if "method" in out and out["method"] not in _METHODS:
        raise ValueError(f"{at} method {out['method']!r}; use one of {_METHODS}")
    if "n" in out:
        _whole(out["n"], f"{at} n", 1, MAX_DESIGNS)
    if "seed" in out:
        _whole(out["seed"], f"{at} seed", 0)
    if "points" in out:
        _whole(out["points"], f"{at} points", 3, MAX_POINTS)
    if "harmonics" in out:
        _harmonics(out["harmonics"], f"{at} harmonics")
    if out.get("amplitude") is not None:
        a = _real(out["amplitude"], f"{at} amplitude", positive=True)
        amplitude_grid(a, f"{at} amplitude")  # warns when it looks like mm
        out["amplitude"] = a
    if "freq" in out:
        f = out["freq"]
        if not (isinstance(f, list) and len(f) == 2):
            raise ValueError(f"{at} freq must be [low, high] in Hz, got {f!r}")
        lo, hi = (_real(v, f"{at} freq[{i}]", positive=True) for i, v in enumerate(f))
        if not lo < hi:
            raise ValueError(f"{at} freq must have low < high, got {f!r}")
        out["freq"] = (lo, hi)
    if "tolerances" in out:
        tol = out["tolerances"]
        if not isinstance(tol, dict):
            raise ValueError(f"{at} tolerances must be a table of field = relative tolerance")
        for name, value in tol.items():
            if not hasattr(initial, name):
                raise ValueError(f"{at} tolerances: {name!r} is not a HydraulicMount field")
            v = _real(value, f"{at} tolerances.{name}", nonnegative=True)
            if v >= 1:
                raise ValueError(
                    f"{at} tolerances.{name} = {value!r} is relative (0.05 for +-5 %), must be < 1"
                )
    return out


def _design_end(value, name: str, i: int, where: str) -> float:
    """One end of a ``[design]`` range: a number valid for the field (its spec's check)."""
    at = f"{where}: [design] {name}[{i}]"
    v = _real(value, at)
    field = specs(HydraulicMount)[name]
    if field.check is not None:
        try:
            field.check(name, v)
        except ValueError as exc:
            raise ValueError(
                f"{at} = {value!r} is not a valid {name} ({field.domain} {field.unit}): {exc}"
            ) from None
    return v


def _harmonics(value, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(
            f"{where} must be a whole number from 1 to {MAX_HARMONICS}, got {value!r}"
        )
    return harmonics_count(value, where)


def _mount(value, folder: Path, where: str) -> HydraulicMount:
    if isinstance(value, str):
        mount = load_toml(folder / value)
    elif isinstance(value, dict):
        try:
            mount = HydraulicMount(**value)
        except (TypeError, ValueError, OverflowError) as exc:
            raise ValueError(f"{where}: initial: {exc}") from None
    else:
        raise ValueError(f"{where}: initial must be a mount file name or a table")
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"{where}: initial is a {type(mount).__name__}, not a hydraulic mount")
    return mount


def _engine(value, folder: Path) -> Engine:
    if isinstance(value, str):
        return load_toml(folder / value, kind="engine")
    if not isinstance(value, dict):
        raise ValueError(f"engine must be an engine file name or a table, got {value!r}")
    try:
        return Engine(**value)
    except (TypeError, OverflowError) as exc:
        raise ValueError(f"engine: {exc}") from None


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
        data = tomllib.loads(read_limited(path, MAX_TOML_BYTES, "design-study spec"))
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{where}: not valid TOML: {exc}") from None
    except RecursionError:
        raise ValueError(f"{where}: nested too deeply to be a spec") from None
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
        low, high = (_design_end(v, name, i, where) for i, v in enumerate(pair))
        if not low <= high:
            raise ValueError(f"{where}: [design] {name} must have low <= high, got {pair!r}")
        design[name] = (low, high)
    # the ranges' ends hinted once, naming the file; the designs inside them are not
    warn_hints(range_hints(HydraulicMount, design, f"{where}: [design]"), stacklevel=2)
    targets = []
    for i, table in enumerate(data.get("target", [])):
        try:
            targets.append(target_from_dict(table, lambda v: _engine(v, folder)))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{where}: [[target]] {i + 1}: {exc}") from None
    if not isinstance(data.get("sweep", {}), dict):
        raise ValueError(f"{where}: [sweep] must be a table")
    sweep = dict(data.get("sweep", {}))
    bad = sorted(set(sweep) - _SWEEP)
    if bad:
        raise ValueError(f"{where}: [sweep] unknown key {bad[0]!r}; known: {sorted(_SWEEP)}")
    return DesignSpec(
        initial=initial,
        design=design,
        targets=tuple(targets),
        sweep=_check_sweep(sweep, initial, where),
        harmonics=_harmonics(data.get("harmonics", 1), f"{where}: harmonics"),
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
    valid = [f.name for f in dataclasses.fields(cls)]
    for key in table:
        if key not in valid:
            near = difflib.get_close_matches(key, valid, n=1)
            guess = f"; did you mean {near[0]!r}?" if near else ""
            raise ValueError(
                f"target {kind!r} ({cls.__name__}) has no key {key!r}{guess} "
                f"(valid keys: kind, {', '.join(valid)})"
            )
    try:
        return cls(**table)
    except (TypeError, OverflowError) as exc:
        raise ValueError(f"target {kind!r}: {exc}") from None
