"""The package's layout: the public names of the flat layout still import from where they did,
old internal module paths forward with a DeprecationWarning, and the import graph has no loop
and no package import hidden inside a function."""

from __future__ import annotations

import ast
import importlib
import pathlib
import warnings

import pytest

import mountctl

PACKAGE = pathlib.Path(mountctl.__file__).parent

# mountctl.__all__ and the subpackages' __all__ of the flat layout (0.1.0)
OLD_ALL = {
    "mountctl": (
        "Decoupler DynamicStiffnessResult Engine HydraulicMount RubberMount "
        "TransmissibilityResult channels comfort dynamic_stiffness dynamic_stiffness_plot "
        "engine_response engine_response_plot equivalent_damping fe friction harmonic_balance "
        "hydraulic_mount linear_dynamic_stiffness load_toml mount_block "
        "powertrain presets road rubber rubber_mount track track_damping "
        "track_velocity_for_damping transmissibility transmissibility_plot vehicle"
    ),
    "mountctl.fe": (
        "CASES DEFAULT_GRADING AnnularBush Discretization FEResult MainRubber "
        "MainRubberStiffness RubberMaterial ShapeFit ThickTube complex_stiffness "
        "deformed_shape_plot discretize fe_hydraulic_mount fit_main_rubber "
        "hydraulic_mount_fields main_rubber_stiffness mapped_quad_mesh mesh_plot solve"
    ),
    "mountctl.powertrain": (
        "CG_INPUTS CG_OUTPUTS COORDINATES DEFAULT_LAYOUT CrankSeries CrankTrain "
        "EngineExcitation ForcedResponseResult ModesResult Mount Powertrain crank_train_series "
        "default_mounts elastic_centre energy_plot engine_excitation forced_response "
        "forced_response_plot modes mount_block_3d powertrain_block powertrain_channels "
        "rigid_body_block table4_inertia torque_roll_axis yim2002_crank_train yim2002_inertia "
        "yim2002_powertrain"
    ),
    "mountctl.vehicle": (
        "CORNERS Corner EngineDrive FullVehicleParams HalfCarParams PitchPlaneEngine "
        "QuarterCarParams RunUpResult SimulationOptions TimeResponse TransferResult "
        "default_full_vehicle default_half_car default_half_car_engine default_quarter_car "
        "engine_on_mount full_vehicle half_car linear_steady_state mount_names nonlinear_iosys "
        "plots point_mass quarter_car rigid_body road_psd_response road_transfer run_up "
        "run_up_drive simulate_linear simulate_nonlinear spring_damper transfer_function "
        "tyre_spring vehicle_transfers"
    ),
    # public modules of the flat layout, with their __all__
    "mountctl.channels": (
        "Channel cage_force cage_small_signal_stiffness first_harmonic_gain nonlinear_channels"
    ),
    "mountctl.harmonic_balance": (
        "HBOptions PeriodicSolution describing_function mount_plant "
        "nonlinear_dynamic_stiffness solve_periodic"
    ),
    "mountctl.track": (
        "PAPER_TRACK_DAMPING TRACK_DAMPING_METHODS equivalent_damping loss_force "
        "track_damping track_velocity_for_damping"
    ),
    "mountctl.friction": (
        "FRICTION_MODELS check_friction friction_factor friction_loss loss_pressure "
        "reynolds_number"
    ),
    "mountctl.presets": (
        "assumed_decoupler yim2002_engine yim2002_mount yim2002_powertrain "
        "yim2002_rubber_material yim2002_rubber_mount"
    ),
}


@pytest.mark.parametrize("module", sorted(OLD_ALL))
def test_public_names_of_the_flat_layout_still_import(module):
    mod = importlib.import_module(module)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # deliberate unifications warn
        missing = [n for n in OLD_ALL[module].split() if not hasattr(mod, n)]
    assert not missing, f"{module} lost {missing}"


def test_public_modules_of_the_flat_layout_forward_to_the_same_objects():
    from mountctl.harmonic_balance import mount_plant, solve_periodic
    from mountctl.track import track_damping

    assert solve_periodic is mountctl.nonlinear.harmonic_balance.solve_periodic
    assert mount_plant is mountctl.mount.channels.mount_plant
    assert track_damping is mountctl.mount.laws.track_damping
    assert mountctl.channels.Channel is mountctl.nonlinear.lure.Channel
    assert mountctl.friction is mountctl.mount.friction


# internal modules of the flat layout: name -> (a name it exported, its new module)
MOVED = {
    "blocks": ("hydraulic_mount", "mountctl.mount.blocks"),
    "engine": ("engine_response", "mountctl.mount.engine"),
    "frequency": ("linear_dynamic_stiffness", "mountctl.mount.linear"),
    "lure": ("LurePlant", "mountctl.nonlinear.lure"),
    "params": ("HydraulicMount", "mountctl.mount.params"),
    "plots": ("dynamic_stiffness_plot", "mountctl.mount.plots"),
    "stiffness": ("dynamic_stiffness", "mountctl.mount.stiffness"),
}


@pytest.mark.parametrize("old", sorted(MOVED))
def test_internal_module_paths_warn_and_forward(old):
    name, new = MOVED[old]
    mod = importlib.import_module(f"mountctl.{old}")
    with pytest.warns(DeprecationWarning, match=new):
        obj = getattr(mod, name)
    assert obj is getattr(importlib.import_module(new), name)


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


def test_no_module_over_400_lines():
    long = [
        f"{p.relative_to(PACKAGE.parent)}: {n}"
        for p in PACKAGE.rglob("*.py")
        if (n := len(p.read_text().splitlines())) > 400
    ]
    assert not long, "\n".join(long)
