"""The context a study runs in: output folder, flags, and the sinks of its results.

:class:`Context` collects a study's headline numbers (strict JSON, checked at record time),
figures and report sections; :func:`save_figures` writes figures without ever leaving a
truncated file. :mod:`mountctl.studies.registry` re-exports them.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._atomic import write_atomic

__all__ = ["Context", "StudyError", "figure_markdown", "quiet", "save_figures"]


def _jsonable(value, key: str, where: str = ""):
    """``value`` as JSON data; a non-finite number raises, naming the key and the item."""
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v, key, f"{where}[{k!r}]") for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        seq = value.tolist() if isinstance(value, np.ndarray) else value
        if isinstance(seq, list):
            return [_jsonable(v, key, f"{where}[{i}]") for i, v in enumerate(seq)]
        value = seq  # a 0-d array
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, complex):
        raise ValueError(f"summary key {key!r}{where} is complex ({value!r}): record its parts")
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(
            f"summary key {key!r}{where} is {value!r}, not a finite number "
            "(summary.json is strict JSON): record None for a missing value"
        )
    if value is None or isinstance(value, bool | int | float | str):
        return value
    raise ValueError(f"summary key {key!r}{where}: {type(value).__name__} is not JSON data")


def quiet(message: str) -> None:
    """The progress sink of a study computed outside ``mountctl reproduce``: drops the message.

    Parameters
    ----------
    message : str
        One line.
    """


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

    Each file is written under a temporary name and moved into place, so that a failure never
    leaves a truncated figure.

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
        path = out / filename
        fmt = path.suffix.lstrip(".") or "png"
        try:
            write_atomic(path, lambda tmp, fig=fig, fmt=fmt: fig.savefig(tmp, dpi=dpi, format=fmt))
        finally:
            plt.close(fig)
        paths.append(path)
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
    entries : dict
        The recorded values by dotted key, as :meth:`record` received them (JSON data).
    figures : list of str
        The file names of the figures saved in ``out``.
    """

    out: Path
    quick: bool = False
    progress: bool = False
    summary: dict = field(default_factory=dict)
    sections: list[str] = field(default_factory=list)
    entries: dict = field(default_factory=dict)
    figures: list[str] = field(default_factory=list)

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
        self.figures.append(filename)
        return figure_markdown(filename, caption)

    def record(self, key: str, value) -> None:
        """Add a headline number: ``record("mount.fluid_resonance_hz", 11.1)``.

        Parameters
        ----------
        key : str
            Dotted key; each dot opens a nested object of ``summary.json``.
        value : float, array_like, dict or None
            The value (SI units, as the key says); NumPy values become JSON numbers. NaN,
            infinity and complex values raise ``ValueError`` naming the key: ``summary.json``
            is strict JSON.
        """
        if not isinstance(key, str) or not key or "" in key.split("."):
            raise ValueError(f"summary key must be a non-empty dotted string, got {key!r}")
        data = _jsonable(value, key)
        node = self.summary
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ValueError(f"summary key {key!r} collides with a value at {p!r}")
        if isinstance(node.get(parts[-1]), dict):
            raise ValueError(f"summary key {key!r} collides with the object at {key!r}")
        node[parts[-1]] = data
        self.entries[key] = data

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
        self.figures.extend(figures)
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
            print(f"\r\x1b[K{message}", file=sys.stderr, flush=True)


class StudyError(RuntimeError):
    """A study raised: the message names it; the original exception is the cause.

    Parameters
    ----------
    study : str
        The study's name.
    exc : BaseException
        What it raised.
    """

    def __init__(self, study: str, exc: BaseException):
        super().__init__(f"study {study!r} failed: {type(exc).__name__}: {exc}")
        self.study = study
