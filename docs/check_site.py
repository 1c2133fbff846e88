"""Check the built documentation as a reader would, in headless Chromium.

Usage::

    python docs/check_site.py [docs/_build/html] [--screenshots DIR]

For the index page, one API page, one gallery page and the theory page, Chromium loads the
page from disk (no network: MathJax is bundled), waits for MathJax to typeset, and the script
checks through the DevTools protocol that

* the equations rendered: MathJax output elements (``mjx-container``) are present where the
  page has math, and no raw LaTeX delimiters (``\\(``, ``\\[``, ``$$``) are left in the text;
* every image loaded (``complete`` with a natural width);
* every link of the page's navigation (and every other relative link) resolves to a file,
  and each ``#fragment`` to an element of that file.

A screenshot of each page is written to ``--screenshots`` (default ``docs/_build/check``).
Then every HTML file of the build is scanned for relative links that do not resolve: the
internal link check. Exit status 0 when all checks pass, 1 otherwise.
"""

from __future__ import annotations

import argparse
import asyncio
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

HERE = Path(__file__).resolve().parent
PAGES = {
    "index": "index.html",
    "api": "generated/mountctl.mount.laws.equivalent_damping.html",
    "gallery": "auto_examples/nonlinear_mount.html",
    "theory": "theory.html",
}
# pages that must contain typeset equations
MATH_PAGES = {"theory", "api"}

CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--window-size=1280,1600",
]

PROBE = r"""
(() => {
  const text = document.body.innerText;
  const raw = [];
  for (const el of document.querySelectorAll('.math, span.math, div.math')) {
    if (el.querySelector('mjx-container') === null && /\\\(|\\\[|\$\$/.test(el.textContent))
      raw.push(el.textContent.slice(0, 80));
  }
  const visible = text.replace(/\s+/g, ' ');
  const leftover = [];
  for (const d of ['\\(', '\\[', '$$']) {
    let i = visible.indexOf(d);
    if (i >= 0) leftover.push(visible.slice(Math.max(0, i - 30), i + 50));
  }
  const images = Array.from(document.images).map(
    im => ({src: im.getAttribute('src'), ok: im.complete && im.naturalWidth > 0}));
  const nav = Array.from(document.querySelectorAll(
    'nav a[href], .bd-sidebar a[href], .bd-header a[href], .prev-next-area a[href]'))
    .map(a => a.getAttribute('href'));
  const links = Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'));
  const ids = Array.from(document.querySelectorAll('[id]')).map(e => e.id);
  return JSON.stringify({
    title: document.title,
    mathjax: typeof MathJax !== 'undefined' && MathJax.startup !== undefined,
    mjx: document.querySelectorAll('mjx-container').length,
    math_sources: document.querySelectorAll('.math').length,
    raw, leftover, images, nav, links, ids,
    errors: document.querySelectorAll('mjx-merror').length,
  });
})()
"""


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    raise SystemExit("check_site: no chromium on PATH (apt-get install -y chromium)")


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links: list[str] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "a" and a.get("href"):
            self.links.append(a["href"])
        if tag in ("img", "script") and a.get("src"):
            self.links.append(a["src"])
        if tag == "link" and a.get("href"):
            self.links.append(a["href"])


def _parse(path: Path) -> _Links:
    p = _Links()
    p.feed(path.read_text(encoding="utf-8", errors="replace"))
    return p


def _relative(href: str) -> bool:
    parts = urlsplit(href)
    return not parts.scheme and not parts.netloc and not href.startswith("//")


def resolve(page: Path, href: str, root: Path, ids_cache: dict) -> str | None:
    """None if ``href`` (relative, from ``page``) resolves, else the reason."""
    parts = urlsplit(href)
    target = page if not parts.path else (page.parent / unquote(parts.path)).resolve()
    if target.is_dir():
        target = target / "index.html"
    if not target.is_file():
        return f"{href}: no file {target}"
    if root.resolve() not in target.resolve().parents and target.resolve() != root.resolve():
        return f"{href}: outside the site"
    if parts.fragment and target.suffix == ".html":
        if target not in ids_cache:
            ids_cache[target] = _parse(target).ids
        if unquote(parts.fragment) not in ids_cache[target]:
            return f"{href}: no #{parts.fragment} in {target.name}"
    return None


async def _cdp_session(ws_url: str, root: Path, shots: Path) -> dict:
    import websockets

    results = {}
    async with websockets.connect(ws_url, max_size=64 * 2**20) as ws:
        counter = 0

        async def call(method, params=None, session=None):
            nonlocal counter
            counter += 1
            msg = {"id": counter, "method": method, "params": params or {}}
            if session:
                msg["sessionId"] = session
            await ws.send(json.dumps(msg))
            while True:
                reply = json.loads(await ws.recv())
                if reply.get("id") == counter:
                    if "error" in reply:
                        raise RuntimeError(f"{method}: {reply['error']}")
                    return reply["result"]

        for key, rel in PAGES.items():
            url = (root / rel).resolve().as_uri()
            target = await call("Target.createTarget", {"url": "about:blank"})
            attached = await call(
                "Target.attachToTarget", {"targetId": target["targetId"], "flatten": True}
            )
            sid = attached["sessionId"]
            await call("Page.enable", session=sid)
            await call(
                "Emulation.setDeviceMetricsOverride",
                {"width": 1280, "height": 1600, "deviceScaleFactor": 1, "mobile": False},
                session=sid,
            )
            await call("Page.navigate", {"url": url}, session=sid)
            probe = None
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                await asyncio.sleep(0.5)
                out = await call(
                    "Runtime.evaluate",
                    {"expression": "document.readyState", "returnByValue": True},
                    session=sid,
                )
                if out["result"].get("value") != "complete":
                    continue
                # MathJax 3: wait for the startup promise (typesetting finished)
                await call(
                    "Runtime.evaluate",
                    {
                        "expression": "(window.MathJax && MathJax.startup && "
                        "MathJax.startup.promise) ? MathJax.startup.promise.then(() => 1) : 0",
                        "awaitPromise": True,
                        "returnByValue": True,
                    },
                    session=sid,
                )
                out = await call(
                    "Runtime.evaluate", {"expression": PROBE, "returnByValue": True}, session=sid
                )
                probe = json.loads(out["result"]["value"])
                if all(im["ok"] for im in probe["images"]) or time.monotonic() > deadline - 50:
                    break
            shot = await call("Page.captureScreenshot", {"format": "png"}, session=sid)
            (shots / f"{key}.png").write_bytes(base64.b64decode(shot["data"]))
            results[key] = probe
            await call("Target.closeTarget", {"targetId": target["targetId"]})
    return results


def render(root: Path, shots: Path) -> dict:
    """Load the pages in headless Chromium; the probe's findings per page."""
    shots.mkdir(parents=True, exist_ok=True)
    # chromium's helpers may still write the profile as the browser exits: a leftover is harmless
    with tempfile.TemporaryDirectory(
        prefix="mountctl-chromium-", ignore_cleanup_errors=True
    ) as profile:
        proc = subprocess.Popen(
            [
                chromium(),
                *CHROMIUM_FLAGS,
                f"--user-data-dir={profile}",
                "--remote-debugging-port=0",
                "about:blank",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            port_file = Path(profile) / "DevToolsActivePort"
            deadline = time.monotonic() + 60
            while not port_file.exists() or not port_file.read_text().strip():
                if proc.poll() is not None:
                    raise SystemExit(f"check_site: chromium exited: {proc.stderr.read()[-2000:]}")
                if time.monotonic() > deadline:
                    raise SystemExit("check_site: chromium did not start in 60 s")
                time.sleep(0.2)
            port, path = port_file.read_text().split()[:2]
            return asyncio.run(_cdp_session(f"ws://127.0.0.1:{port}{path}", root, shots))
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()


def check_pages(root: Path, results: dict) -> list[str]:
    problems = []
    ids_cache: dict = {}
    for key, probe in results.items():
        page = root / PAGES[key]
        if probe is None:
            problems.append(f"{key}: the page did not load")
            continue
        if probe["math_sources"] and not probe["mathjax"]:
            problems.append(f"{key}: MathJax did not load")
        if key in MATH_PAGES and probe["mjx"] == 0:
            problems.append(f"{key}: no typeset equations (mjx-container)")
        if probe["math_sources"] and probe["mjx"] < probe["math_sources"]:
            problems.append(f"{key}: {probe['math_sources'] - probe['mjx']} equations not typeset")
        if probe["errors"]:
            problems.append(f"{key}: {probe['errors']} MathJax errors")
        problems += [f"{key}: raw LaTeX {t!r}" for t in probe["raw"] + probe["leftover"]]
        problems += [
            f"{key}: image not loaded: {im['src']}" for im in probe["images"] if not im["ok"]
        ]
        if not probe["nav"]:
            problems.append(f"{key}: no navigation links")
        for href in sorted(set(probe["nav"]) | set(probe["links"])):
            if _relative(href):
                why = resolve(page, href, root, ids_cache)
                if why:
                    problems.append(f"{key}: link {why}")
    return problems


def check_all_links(root: Path) -> tuple[int, int, list[str]]:
    """Every relative link, image and script of every HTML file of the build resolves."""
    problems, n_links = [], 0
    ids_cache: dict = {}
    # the theme's own template fragments under _static/ are not pages
    files = sorted(p for p in root.rglob("*.html") if "_static" not in p.relative_to(root).parts)
    for page in files:
        for href in set(_parse(page).links):
            if not _relative(href) or href.startswith(("mailto:", "javascript:")):
                continue
            n_links += 1
            why = resolve(page.resolve(), href, root, ids_cache)
            if why:
                problems.append(f"{page.relative_to(root)}: {why}")
    return len(files), n_links, problems


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("root", nargs="?", default=str(HERE / "_build" / "html"))
    parser.add_argument("--screenshots", default=str(HERE / "_build" / "check"))
    args = parser.parse_args(argv)
    root = Path(args.root).resolve()
    missing = [rel for rel in PAGES.values() if not (root / rel).is_file()]
    if missing:
        print(f"check_site: not built: {', '.join(missing)} in {root}", file=sys.stderr)
        return 1
    results = render(root, Path(args.screenshots))
    problems = check_pages(root, results)
    for key, probe in results.items():
        if probe:
            ok = sum(im["ok"] for im in probe["images"])
            print(
                f"{key:8s} {PAGES[key]}: {probe['mjx']} equations typeset, "
                f"{ok}/{len(probe['images'])} images loaded, {len(set(probe['nav']))} "
                f"navigation links, {len(set(probe['links']))} links"
            )
    n_files, n_links, link_problems = check_all_links(root)
    print(f"internal links: {n_links} in {n_files} HTML files, {len(link_problems)} unresolved")
    problems += link_problems
    for p in problems[:200]:
        print("FAIL", p)
    print(f"screenshots in {args.screenshots}")
    print("check_site: ok" if not problems else f"check_site: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    sys.exit(main())
