"""Registry of the analyses that ``mountctl reproduce`` runs.

An analysis is a function ``run(ctx) -> None`` registered with :func:`register`; it lives in a
module of :mod:`mountctl.studies`, which :func:`discover` imports (every module there is found
automatically: a new study is a new file, the CLI is not touched). Through the
:class:`Context` it saves figures, adds headline numbers to ``summary.json`` (dotted keys become
nested objects) and writes a section of ``report.md``.
"""

from __future__ import annotations

import importlib
import json
import pkgutil
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Analysis", "Context", "analyses", "discover", "register", "run_all"]


@dataclass(frozen=True)
class Analysis:
    """A registered analysis: a name, a title, an order key and its run function."""

    name: str
    title: str
    run: Callable
    order: int = 100


_REGISTRY: dict[str, Analysis] = {}


def register(name: str, title: str, order: int = 100):
    """Decorator: register ``run(ctx)`` under ``name``; duplicate names raise."""

    def deco(func):
        if name in _REGISTRY and _REGISTRY[name].run is not func:
            raise ValueError(f"analysis {name!r} is registered twice")
        _REGISTRY[name] = Analysis(name=name, title=title, run=func, order=order)
        return func

    return deco


def discover() -> None:
    """Import every module of :mod:`mountctl.studies` so that they register."""
    from . import studies

    for mod in pkgutil.iter_modules(studies.__path__):
        importlib.import_module(f"{studies.__name__}.{mod.name}")


def analyses() -> list[Analysis]:
    """All registered analyses, in run order."""
    discover()
    return sorted(_REGISTRY.values(), key=lambda a: (a.order, a.name))


def _jsonable(value):
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


@dataclass
class Context:
    """What an analysis gets: output folder, the quick flag, and sinks for results."""

    out: Path
    quick: bool = False
    progress: bool = False
    summary: dict = field(default_factory=dict)
    sections: list[str] = field(default_factory=list)

    def savefig(self, fig, filename: str, caption: str) -> str:
        """Save a figure as PNG in the output folder; return the markdown that shows it."""
        path = self.out / filename
        fig.savefig(path, dpi=120)
        import matplotlib.pyplot as plt

        plt.close(fig)
        return f"![{caption}]({filename})\n\n*{caption}*\n"

    def record(self, key: str, value) -> None:
        """Add a headline number: ``record("mount.fluid_resonance_hz", 11.1)``."""
        node = self.summary
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ValueError(f"summary key {key!r} collides with a value at {p!r}")
        node[parts[-1]] = _jsonable(value)

    def report(self, markdown: str) -> None:
        """Append a markdown section to ``report.md``."""
        self.sections.append(markdown.strip() + "\n")

    def log(self, message: str) -> None:
        """Progress message, on a terminal only."""
        if self.progress:
            print(message, file=sys.stderr, flush=True)


def run_all(out: Path, *, quick: bool = False, only=None, progress=None) -> Context:
    """Run the registered analyses (or those named in ``only``) and write the outputs."""
    import matplotlib

    matplotlib.use("Agg")
    out = Path(out)
    todo = analyses()
    if only:
        names = {a.name for a in todo}
        unknown = [n for n in only if n not in names]
        if unknown:
            raise ValueError(f"unknown analysis {unknown[0]!r}; known: {sorted(names)}")
        todo = [a for a in todo if a.name in only]
    out.mkdir(parents=True, exist_ok=True)
    if progress is None:
        progress = sys.stderr.isatty()
    ctx = Context(out=out, quick=quick, progress=progress)
    ctx.report(
        "# mountctl: reproduction of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic "
        "Analysis of Hydraulic Engine Mount System*\n\n"
        + ("Quick run (coarse grids).\n" if quick else "")
    )
    for i, a in enumerate(todo, 1):
        ctx.log(f"[{i}/{len(todo)}] {a.title} ...")
        ctx.report(f"## {a.title}")
        a.run(ctx)
        _write(ctx)  # after each analysis: a late failure keeps the earlier results
    ctx.log(f"wrote {out / 'report.md'} and {out / 'summary.json'}")
    return ctx


def _write(ctx: Context) -> None:
    (ctx.out / "summary.json").write_text(json.dumps(ctx.summary, indent=2, sort_keys=True) + "\n")
    (ctx.out / "report.md").write_text("\n".join(ctx.sections))
