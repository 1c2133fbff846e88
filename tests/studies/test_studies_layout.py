"""Every registered study has the same shape: settings, compute, plot, summary, report.

``compute`` returns a frozen dataclass, ``plot`` figures keyed by the file names of
``FIGURES``, ``report`` Markdown sections; each analysis is ``run_study`` of its module, which
only hands the three to the context.
"""

import dataclasses
import importlib
import inspect
import pkgutil

import pytest

from mountctl.studies import registry

STUDIES = [a.run.args[0].__name__ for a in registry.analyses()]


def test_every_analysis_runs_its_study_module():
    for a in registry.analyses():
        assert a.run.func is registry.run_study
        assert a.run.args[0].__name__ == f"mountctl.studies.{a.name}"


@pytest.mark.parametrize("name", STUDIES)
def test_study_has_the_four_steps(name):
    mod = importlib.import_module(name)
    for attr in ("settings", "compute", "plot", "summary", "report", "FIGURES"):
        assert attr in mod.__all__, f"{name} does not export {attr}"
    params = inspect.signature(mod.compute).parameters
    for quick in (True, False):
        assert set(mod.settings(quick)) <= set(params) - {"log"}
    assert params["log"].kind is inspect.Parameter.KEYWORD_ONLY


def _modules(mod):
    """The study's module and, for a package, each of its modules."""
    yield mod
    for info in pkgutil.iter_modules(getattr(mod, "__path__", [])):
        yield importlib.import_module(f"{mod.__name__}.{info.name}")


@pytest.mark.parametrize("name", STUDIES)
def test_study_results_are_frozen(name):
    mod = importlib.import_module(name)
    classes = [
        getattr(m, n) for m in _modules(mod) for n in m.__all__ if inspect.isclass(getattr(m, n))
    ]
    results = [c for c in classes if dataclasses.is_dataclass(c)]
    assert results
    for cls in results:
        assert cls.__dataclass_params__.frozen, f"{cls.__name__} is not frozen"
    ret = inspect.signature(mod.compute).return_annotation
    assert ret in {c.__name__ for c in results}


def test_figure_names_are_unique_across_studies():
    names = [f for s in STUDIES for f in importlib.import_module(s).FIGURES]
    assert len(names) == len(set(names)) and all(n.endswith(".png") for n in names)


def test_publish_records_saves_and_reports(tmp_path):
    import matplotlib.pyplot as plt

    ctx = registry.Context(out=tmp_path)
    fig = plt.figure()
    ctx.publish({"a.b": 1.0, "a.c": [1, 2]}, {"f.png": fig}, ["text", "more"])
    assert ctx.summary == {"a": {"b": 1.0, "c": [1, 2]}}
    assert (tmp_path / "f.png").exists() and not plt.fignum_exists(fig.number)
    assert ctx.sections == ["text\n", "more\n"]
    with pytest.raises(ValueError, match="collides"):
        ctx.record("a.b.c", 2.0)


def test_run_study_computes_at_the_runs_grids_and_publishes_the_three(tmp_path):
    import types

    import matplotlib.pyplot as plt

    calls = {}

    def compute(n, *, log):
        log("  computing")
        calls["n"] = n
        return types.SimpleNamespace(n=n)

    study = types.SimpleNamespace(
        settings=lambda quick: {"n": 2 if quick else 20},
        compute=compute,
        plot=lambda r: {"s.png": plt.figure(figsize=(1, 1))},
        summary=lambda r: {"s.n": r.n},
        report=lambda r: [f"n = {r.n}"],
    )
    lines = []
    ctx = registry.Context(out=tmp_path, quick=True)
    ctx.log = lines.append  # the progress sink the study receives
    registry.run_study(study, ctx)
    assert calls == {"n": 2} and lines == ["  computing"]
    assert ctx.summary == {"s": {"n": 2}} and ctx.sections == ["n = 2\n"]
    assert ctx.figures == ["s.png"] and (tmp_path / "s.png").exists()
