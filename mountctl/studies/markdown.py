"""The report scaffolding the studies share: Markdown tables, figure sections, changes in %.

>>> print(table("quantity | value", ["mass | 75 kg"]), end="")
| quantity | value |
|---|---|
| mass | 75 kg |
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from .context import figure_markdown

__all__ = ["change", "figure", "figures", "table"]


def table(header: str, rows: Iterable[str]) -> str:
    """A Markdown table from its header and rows, each written as cells joined by ``" | "``.

    Parameters
    ----------
    header : str
        The header cells, e.g. ``"quantity | value"``; their number sets the separator row.
    rows : iterable of str
        One string per row, its cells joined by ``" | "`` like the header.

    Returns
    -------
    str
        The table, one line per row, each line ending with a newline.
    """
    sep = "|" + "---|" * (header.count("|") + 1)
    return f"| {header} |\n{sep}\n" + "".join(f"| {row} |\n" for row in rows)


def figure(captions: Mapping[str, str], name: str) -> str:
    """The Markdown that shows one of a study's figures with its caption.

    Parameters
    ----------
    captions : mapping of str to str
        File name to caption, a study's ``FIGURES``.
    name : str
        The figure's file name.

    Returns
    -------
    str
    """
    return figure_markdown(name, captions[name])


def figures(captions: Mapping[str, str]) -> list[str]:
    """The Markdown of every figure of a study, in the order of its ``FIGURES``.

    Parameters
    ----------
    captions : mapping of str to str
        File name to caption.

    Returns
    -------
    list of str
    """
    return [figure_markdown(name, caption) for name, caption in captions.items()]


def change(new: float, old: float) -> float:
    """Relative change of ``new`` against ``old``, in per cent.

    Parameters
    ----------
    new, old : float
        The two values (one unit).

    Returns
    -------
    float
        100 (new - old) / old.
    """
    return 100.0 * (new - old) / old
