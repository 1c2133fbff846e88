"""sphinx-gallery support for the ``analyses/`` scripts.

The scripts are copied unchanged into ``docs/_gallery_src/`` except for the first line of the
module docstring, which becomes a reST title (sphinx-gallery needs one). Each script's
command line comes from :func:`reset_argv`: quick settings unless the environment variable
``MOUNTCTL_DOCS_FULL=1`` is set. The studies save their figures as PNG files and close them,
so :func:`png_scraper` collects the PNG files each script wrote into its output folder.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from pathlib import Path

from sphinx_gallery.scrapers import figure_rst

OUT_ROOT = Path(tempfile.gettempdir()) / f"mountctl-docs-gallery-{os.getpid()}"

#: Command-line arguments per script: (quick, full).
ARGS = {
    "design_study": (["--quick", "--workers", "2"], ["--workers", "2"]),
    "nonlinear_mount": (["--quick"], []),
    "linear_mount": (["--n-freq", "200"], []),
    "powertrain": (["--n-rpm", "120"], []),
    "rubber_fe": (["--n-freq", "120"], []),
    "vehicle": (["--duration", "10"], []),
}

#: Gallery order: the data flow of the package.
ORDER = ["linear_mount", "nonlinear_mount", "rubber_fe", "powertrain", "vehicle", "design_study"]

HEADER = """\
Gallery of analyses
===================

The scripts of ``analyses/``, run when these pages are built. Each is also a command line
(``python analyses/NAME.py --out DIR``) and is run by the test suite at coarse settings. The
documentation build runs them at quick settings (set ``MOUNTCTL_DOCS_FULL=1`` for the full
ones); the figures below are the PNG files each script writes.
"""


def full() -> bool:
    return os.environ.get("MOUNTCTL_DOCS_FULL", "") == "1"


def copy_sources(analyses: Path, dest: Path) -> None:
    """Copy the analyses scripts into ``dest``, their docstring's first line made a title."""
    dest.mkdir(parents=True, exist_ok=True)
    for old in dest.glob("*.py"):
        old.unlink()
    for src in sorted(analyses.glob("*.py")):
        text = src.read_text(encoding="utf-8")
        m = re.match(r'"""(Study: )?(.*?)\n', text)
        if not m:
            raise ValueError(f"{src}: no module docstring")
        title = m.group(2).strip()
        title = title[:1].upper() + title[1:]
        rest = text[m.end() :]
        end = rest.index('"""')
        # the docstring becomes reST: |K*| would be a substitution
        body = rest[:end].replace("|", "\\|")
        new = f'"""{title}\n{"=" * len(title)}\n\n' + body + rest[end:]
        out = dest / src.name
        if not out.exists() or out.read_text(encoding="utf-8") != new:
            out.write_text(new, encoding="utf-8")
    header = dest / "GALLERY_HEADER.rst"
    if not header.exists() or header.read_text(encoding="utf-8") != HEADER:
        header.write_text(HEADER, encoding="utf-8")


def out_dir(src_file) -> Path:
    return OUT_ROOT / Path(src_file).stem


def reset_argv(gallery_conf, script_vars):
    """The script's command line: its output folder and the quick (or full) settings."""
    name = Path(script_vars["src_file"]).stem
    out = out_dir(script_vars["src_file"])
    shutil.rmtree(out, ignore_errors=True)
    quick, complete = ARGS.get(name, ([], []))
    return ["--out", str(out), *(complete if full() else quick)]


def order(filename):
    """Sort key of the gallery: the data flow, unknown scripts last by name."""
    stem = Path(filename).stem
    return (ORDER.index(stem) if stem in ORDER else len(ORDER), stem)


class Order:
    """``within_subsection_order`` in sphinx-gallery's class form."""

    def __init__(self, src_dir):
        self.src_dir = src_dir

    def __call__(self, filename):
        return order(filename)

    def __repr__(self):
        return "<mountctl gallery order>"


_seen: dict[str, set] = {}


def png_scraper(block, block_vars, gallery_conf, **kwargs):
    """Collect the PNG files the script has written since the last code block."""
    src = block_vars["src_file"]
    folder = out_dir(src)
    seen = _seen.setdefault(src, set())
    new = sorted(p for p in folder.glob("*.png") if p.name not in seen) if folder.exists() else []
    paths = []
    for png, image_path in zip(new, block_vars["image_path_iterator"], strict=False):
        shutil.copyfile(png, image_path)
        seen.add(png.name)
        paths.append(image_path)
    return figure_rst(paths, gallery_conf["src_dir"])
