"""Run ``reproduce --only linear_mount`` into copies of a complete run and kill it.

Called by ``tests/studies/test_reproduce_output.py`` in a fresh interpreter:
``python _kill_scenarios.py BASE``. The interpreter imports the package once, writes a
complete run into ``BASE/template``, then forks one child per scenario, each into its own copy
of the template (two children at a time); a child is SIGKILLed at a moment (a delay, or a
hook at a step of the writer) or runs under RLIMIT_FSIZE (below the size of a figure), or
the command line gets a real SIGINT (Ctrl-C) in a figure save or just before the commit.
Figures are written as one prerendered PNG here: the writer is under test, not the renderer,
and a run takes a fraction of a second. The parent classifies each folder afterwards and
prints one JSON object: scenario -> {"state": "old" | "new" | "bad: ...", "status": ...,
"error": ...}.
"""

import hashlib
import io
import json
import math
import os
import resource
import shutil
import signal
import sys
import time
from pathlib import Path

import matplotlib.figure

from mountctl import cli
from mountctl.studies import registry
from mountctl.studies import rundir as _rundir

BASE = Path(sys.argv[1])
ONLY = ["linear_mount"]


def _files(folder: Path) -> dict:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def _complete(folder: Path) -> str:
    """'' when ``folder`` is a complete run, else what is wrong with it."""
    try:
        summary = json.loads((folder / "summary.json").read_text())
        manifest = json.loads((folder / _rundir.MANIFEST).read_text())
        report = (folder / "report.md").read_text()
    except (OSError, ValueError) as exc:
        return f"unreadable: {exc}"
    run_ids = {e["run_id"] for e in manifest["studies"].values() if not e["carried_over"]}
    if run_ids != {summary["meta"]["run_id"]}:
        return f"manifest of run {run_ids} beside summary of {summary['meta']['run_id']}"
    for entry in manifest["studies"].values():
        for name in entry["figures"]:
            data = (folder / name).read_bytes() if (folder / name).exists() else b""
            if not data.endswith(b"IEND\xaeB`\x82"):
                return f"figure {name} missing or truncated"
            if f"]({name})" not in report:
                return f"figure {name} not in the report"
    extra = {p.name for p in folder.iterdir()} - {
        "summary.json",
        "report.md",
        _rundir.MANIFEST,
        *(n for e in manifest["studies"].values() for n in e["figures"]),
    }
    return f"stray files {sorted(extra)}" if extra else ""


def _kill_self(*_args, **_kwargs):
    os.kill(os.getpid(), signal.SIGKILL)


def _after(func):
    def wrapper(*args, **kwargs):
        func(*args, **kwargs)
        _kill_self()

    return wrapper


def _half_savefig(original):
    def savefig(self, fname, *args, **kwargs):
        Path(fname).write_bytes(b"\x89PNG\r\n")  # a partial file, then death
        _kill_self()

    return savefig


def _interrupt_self(*_args, **_kwargs):
    os.kill(os.getpid(), signal.SIGINT)  # a real Ctrl-C: Python's handler raises it here
    time.sleep(5)  # (the KeyboardInterrupt arrives before this ends)


def _sigint_child(out: Path, scenario: str) -> None:
    """The command line, interrupted by SIGINT in a figure save or just before the commit."""
    if scenario == "sigint_savefig":
        matplotlib.figure.Figure.savefig = _interrupt_self
    else:
        _rundir.commit = _interrupt_self
    sys.stderr = open(out.parent / "error.txt", "w")  # flushed before the exit
    status = cli.main(["reproduce", "--out", str(out), "--quick", "--only", *ONLY, "--quiet"])
    sys.stderr.flush()
    os._exit(status)


def _child(out: Path, scenario: str) -> None:
    if scenario.startswith("sigint"):
        _sigint_child(out, scenario)
    if scenario == "fsize":
        resource.setrlimit(resource.RLIMIT_FSIZE, (1_000, 1_000))
    elif scenario == "in_savefig":
        matplotlib.figure.Figure.savefig = _half_savefig(matplotlib.figure.Figure.savefig)
    elif scenario.startswith("write"):  # after the k-th file of summary, report, manifest
        k, calls = int(scenario[-1]), []
        original = _rundir.write_atomic

        def write(path, text):
            original(path, text)
            calls.append(path)
            if len(calls) == k:
                _kill_self()

        _rundir.write_atomic = write
    elif scenario == "after_exchange":
        _rundir.exchange = _after(_rundir.exchange)
    elif scenario == "before_commit":
        _rundir.commit = _kill_self
    try:
        registry.run_all(out, quick=True, only=ONLY, progress=False)
    except Exception as exc:  # the error the CLI would print
        (out.parent / "error.txt").write_text(str(exc))
        os._exit(3)
    os._exit(0)


def _fast_savefig(png: bytes):
    def savefig(self, fname, *args, **kwargs):
        with open(fname, "wb") as fh:  # in pieces, as a renderer writes
            for i in range(0, len(png), 512):
                fh.write(png[i : i + 512])
                fh.flush()

    return savefig


def main() -> None:
    # the writer is under test, not matplotlib's renderer (about 1.5 s a figure on this
    # machine): every figure is written as the same prerendered 4 kB PNG
    buf = io.BytesIO()
    fig = matplotlib.figure.Figure(figsize=(2, 2))
    fig.add_subplot().plot([0, 1], [0, 1])
    fig.savefig(buf, format="png", dpi=40)
    matplotlib.figure.Figure.savefig = _fast_savefig(buf.getvalue())
    template = BASE / "template"
    registry.run_all(template, quick=True, only=ONLY, progress=False)
    old = _files(template)
    scenarios = ["fsize", "in_savefig", "write1", "write2", "write3", "before_commit"]
    scenarios += ["after_exchange", "completes", "sigint_savefig", "sigint_before_commit"]
    scenarios += [f"delay{d}" for d in (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5)]
    result, pending, running = {}, list(scenarios), {}
    while pending or running:  # two children at a time (one per core), each in its folder
        while pending and len(running) < 2:
            scenario = pending.pop(0)
            out = BASE / scenario / "out"
            shutil.copytree(template, out)
            pid = os.fork()
            if pid == 0:
                _child(out, "" if scenario.startswith("delay") else scenario)
            delay = float(scenario[5:]) if scenario.startswith("delay") else math.inf
            running[pid] = (scenario, out, time.monotonic() + delay)
        for pid, (_, _, deadline) in running.items():
            if time.monotonic() >= deadline:
                os.kill(pid, signal.SIGKILL)
        pid, status = os.waitpid(-1, os.WNOHANG)
        if pid == 0:
            time.sleep(0.002)
            continue
        scenario, out, _ = running.pop(pid)
        if _files(out) == old:
            state = "old"
        else:
            problem = _complete(out)
            state = f"bad: {problem}" if problem else "new"
        err = out.parent / "error.txt"
        result[scenario] = {
            "state": state,
            "status": os.waitstatus_to_exitcode(status),
            "error": err.read_text() if err.exists() else None,
            "leftovers": sorted(p.name for p in out.parent.iterdir() if p.name.startswith("out.")),
        }
    # the next run removes the build folders of the killed ones
    registry.run_all(BASE / "write2" / "out", quick=True, only=ONLY, progress=False)
    result["rerun_leftovers"] = sorted(
        p.name for p in (BASE / "write2").iterdir() if p.name.startswith("out.")
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
