"""Registry of the analyses that ``mountctl reproduce`` runs.

An analysis is a function ``run(ctx) -> None`` registered with :func:`register`; it lives in a
module of :mod:`mountctl.studies`, which :func:`discover` imports by name (every module there is
found automatically: a new study is a new file, the CLI is not touched). Each study computes a
frozen result, draws its figures from it and writes its report from it; ``run`` hands the three
to :meth:`Context.publish`, which saves the figures, adds the headline numbers to
``summary.json`` (dotted keys become nested objects) and appends the sections of ``report.md``.

>>> [a.name for a in analyses()]
['rubber_fe', 'linear_mount', 'nonlinear_mount', 'powertrain', 'vehicle']
"""

from __future__ import annotations

import importlib
import json
import pkgutil
import sys
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import studies

__all__ = [
    "Analysis",
    "Context",
    "analyses",
    "discover",
    "figure_markdown",
    "register",
    "run_all",
    "save_figures",
]


@dataclass(frozen=True)
class Analysis:
    """A registered analysis.

    Attributes
    ----------
    name : str
        Short name, used by ``mountctl reproduce --only``.
    title : str
        Section title in ``report.md``.
    run : callable
        ``run(ctx)`` with a :class:`Context`.
    order : int
        Sort key of the run order (smaller first).
    """

    name: str
    title: str
    run: Callable
    order: int = 100


_REGISTRY: dict[str, Analysis] = {}


def register(name: str, title: str, order: int = 100):
    """Decorator: register ``run(ctx)`` under ``name``; duplicate names raise.

    Parameters
    ----------
    name : str
        Short name of the analysis.
    title : str
        Section title in ``report.md``.
    order : int
        Sort key of the run order (smaller first).

    Returns
    -------
    callable
        The decorator; it returns the function unchanged.
    """

    def deco(func):
        if name in _REGISTRY and _REGISTRY[name].run is not func:
            raise ValueError(f"analysis {name!r} is registered twice")
        _REGISTRY[name] = Analysis(name=name, title=title, run=func, order=order)
        return func

    return deco


def discover() -> None:
    """Import every module of :mod:`mountctl.studies` so that they register."""
    for mod in pkgutil.iter_modules(studies.__path__):
        importlib.import_module(f"{studies.__name__}.{mod.name}")


def analyses() -> list[Analysis]:
    """All registered analyses, in run order.

    Returns
    -------
    list of Analysis
    """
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


def figure_markdown(filename: str, caption: str) -> str:
    """The Markdown that shows a saved figure with its caption in ``report.md``.

    Parameters
    ----------
    filename : str
        File name of the figure in the output folder.
    caption : str
        Caption text.

    Returns
    -------
    str

    Examples
    --------
    >>> figure_markdown("a.png", "A figure")
    '![A figure](a.png)\\n\\n*A figure*\\n'
    """
    return f"![{caption}]({filename})\n\n*{caption}*\n"


def save_figures(figures: Mapping, out, *, dpi: int = 120) -> list[Path]:
    """Save figures as PNG files in a folder and close them.

    Parameters
    ----------
    figures : mapping of str to matplotlib.figure.Figure
        File name to figure, as a study's ``plot`` returns them.
    out : path-like
        Output folder, created if missing.
    dpi : int
        Resolution, dots per inch.

    Returns
    -------
    list of Path
        The files written.
    """
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for filename, fig in figures.items():
        fig.savefig(out / filename, dpi=dpi)
        plt.close(fig)
        paths.append(out / filename)
    return paths


@dataclass
class Context:
    """What an analysis gets: output folder, the quick flag, and sinks for results.

    Attributes
    ----------
    out : Path
        Output folder (exists).
    quick : bool
        Coarse grids, for a fast check.
    progress : bool
        Print progress messages to stderr.
    summary : dict
        The nested headline numbers written to ``summary.json``.
    sections : list of str
        The Markdown sections of ``report.md``.
    """

    out: Path
    quick: bool = False
    progress: bool = False
    summary: dict = field(default_factory=dict)
    sections: list[str] = field(default_factory=list)

    def savefig(self, fig, filename: str, caption: str) -> str:
        """Save a figure as PNG in the output folder and close it.

        Parameters
        ----------
        fig : matplotlib.figure.Figure
            The figure.
        filename : str
            File name in the output folder.
        caption : str
            Caption of the figure.

        Returns
        -------
        str
            The Markdown that shows it (:func:`figure_markdown`).
        """
        save_figures({filename: fig}, self.out)
        return figure_markdown(filename, caption)

    def record(self, key: str, value) -> None:
        """Add a headline number: ``record("mount.fluid_resonance_hz", 11.1)``.

        Parameters
        ----------
        key : str
            Dotted key; each dot opens a nested object of ``summary.json``.
        value : float, array_like, dict or None
            The value (SI units, as the key says); NumPy values become JSON numbers.
        """
        node = self.summary
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ValueError(f"summary key {key!r} collides with a value at {p!r}")
        node[parts[-1]] = _jsonable(value)

    def report(self, markdown: str) -> None:
        """Append a Markdown section to ``report.md``.

        Parameters
        ----------
        markdown : str
            The section.
        """
        self.sections.append(markdown.strip() + "\n")

    def publish(self, summary: Mapping, figures: Mapping, sections: Iterable[str]) -> None:
        """Record a study's headline numbers, save its figures and append its report.

        Parameters
        ----------
        summary : mapping of str to value
            Dotted keys and values, see :meth:`record`.
        figures : mapping of str to Figure
            File name in the output folder to figure; each is saved and closed.
        sections : iterable of str
            Markdown sections, see :meth:`report`; they show the figures by file name.
        """
        for key, value in summary.items():
            self.record(key, value)
        save_figures(figures, self.out)
        for section in sections:
            self.report(section)

    def log(self, message: str) -> None:
        """Progress message, on a terminal only.

        Parameters
        ----------
        message : str
            One line.
        """
        if self.progress:
            print(message, file=sys.stderr, flush=True)


def run_all(out: Path, *, quick: bool = False, only=None, progress=None) -> Context:
    """Run the registered analyses (or those named in ``only``) and write the outputs.

    Parameters
    ----------
    out : path-like
        Output folder, created if missing: PNG figures, ``summary.json``, ``report.md``.
    quick : bool
        Coarse grids, for a fast check.
    only : sequence of str, optional
        Names of the analyses to run (default: all); an unknown name raises.
    progress : bool, optional
        Progress messages on stderr (default: when stderr is a terminal).

    Returns
    -------
    Context
        With the summary and the report sections.
    """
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
