"""The package's layout: the import graph has no loop, no package import hidden inside a
function, the wings follow the data flow (each imports only the wings before it), and the
reproduction app (the studies, their registry, run folder and context) sits on top: no library
module imports it."""

from __future__ import annotations

import ast
import pathlib

import mountctl

PACKAGE = pathlib.Path(mountctl.__file__).parent


def _imports(path: pathlib.Path):
    """(module imported, inside a function?) for each import of the package in a file."""
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    here = parts if path.name == "__init__.py" else parts[:-1]
    tree = ast.parse(path.read_text())
    out = []

    def visit(node, in_func):
        for child in ast.iter_child_nodes(node):
            inner = in_func or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef)
            if isinstance(child, ast.ImportFrom):
                if child.level:
                    base = here[: len(here) - child.level + 1]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                if target.split(".")[0] == "mountctl":
                    for alias in child.names:
                        sub = f"{target}.{alias.name}"
                        full = (
                            sub
                            if (PACKAGE.parent / sub.replace(".", "/")).exists()
                            or (PACKAGE.parent / (sub.replace(".", "/") + ".py")).exists()
                            else target
                        )
                        out.append((full, inner))
            elif isinstance(child, ast.Import):
                out.extend((a.name, inner) for a in child.names if a.name.startswith("mountctl"))
            visit(child, inner)

    visit(tree, False)
    return ".".join(parts), out


def _graph():
    graph, inside = {}, []
    for path in sorted(PACKAGE.rglob("*.py")):
        name, imps = _imports(path)
        graph[name] = {m for m, _ in imps if m != name}
        inside += [f"{name} imports {m}" for m, f in imps if f]
    return graph, inside


def test_no_package_module_is_imported_inside_a_function():
    _, inside = _graph()
    assert not inside, "\n".join(inside)


def test_no_import_loop():
    graph, _ = _graph()
    # a package's __init__ re-exporting its own modules is not a loop: drop the edges from a
    # module to the packages that contain it
    for mod, deps in graph.items():
        graph[mod] = {d for d in deps if not mod.startswith(d + ".")}
    state, stack, loops = {}, [], []

    def dfs(node):
        state[node] = 1
        stack.append(node)
        for dep in graph.get(node, ()):
            if state.get(dep) == 1:
                loops.append([*stack[stack.index(dep) :], dep])
            elif dep in graph and not state.get(dep):
                dfs(dep)
        stack.pop()
        state[node] = 2

    for node in graph:
        if not state.get(node):
            dfs(node)
    assert not loops, "\n".join(" -> ".join(loop) for loop in loops)


# the wings in the order of the data flow: a wing imports only wings before it (the private
# helpers ``mountctl._*``, ``errors``, ``warnings`` and ``bodies`` serve them all)
WINGS = (
    "nonlinear",
    "mount",
    "fe",
    "engine",
    "io",
    "identify",
    "sweeps",
    "design",
    "powertrain",
    "road",
    "vehicle",
    "active",
    "presets",
    "studies",
    "cli",
)


def _wing(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def test_each_wing_imports_only_the_wings_before_it():
    graph, _ = _graph()
    order = {w: i for i, w in enumerate(WINGS)}
    arrows = sorted(
        f"{mod} imports {dep}"
        for mod, deps in graph.items()
        if _wing(mod) in order
        for dep in deps
        if _wing(dep) in order and order[_wing(dep)] > order[_wing(mod)]
    )
    assert not arrows, "\n".join(arrows)


def test_every_wing_is_placed():
    wings = {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    modules = {p.stem for p in PACKAGE.glob("[!_]*.py")} - {"bodies", "errors", "warnings"}
    assert wings | modules == set(WINGS), sorted((wings | modules) ^ set(WINGS))


# the reproduction app: the studies, their table, run folder and context, and the command line
APP = (
    "mountctl.studies",
    "mountctl.studies.registry",
    "mountctl.studies.context",
    "mountctl.studies.rundir",
)


def _in_app(module: str) -> bool:
    return any(module == a or module.startswith(a + ".") for a in APP)


def test_no_library_module_imports_the_reproduction_app():
    graph, _ = _graph()
    arrows = [
        f"{mod} imports {dep}"
        for mod, deps in graph.items()
        if not _in_app(mod) and not mod.startswith("mountctl.cli")
        for dep in deps
        if _in_app(dep)
    ]
    assert not arrows, "\n".join(arrows)


def test_the_studies_import_neither_the_registry_nor_the_command_line():
    graph, _ = _graph()
    arrows = [
        f"{mod} imports {dep}"
        for mod, deps in graph.items()
        if mod.startswith("mountctl.studies")
        for dep in deps
        if dep == "mountctl.studies.registry" or dep.startswith("mountctl.cli")
    ]
    assert not arrows, "\n".join(arrows)
