"""mountctl: dynamic analysis of rubber and hydraulic engine mounts.

The package follows the data flow of Yim, Choi, Lee, *A Computer Simulation Method for Dynamic
Analysis of Hydraulic Engine Mount System*:

1. parameter sets, frozen and in SI units (:mod:`mountctl.mount.params`), and the paper's
   tables (:mod:`mountctl.presets`);
2. the mount's laws and its python-control blocks (:mod:`mountctl.mount`);
3. the exact linear response, then the amplitude-dependent one by harmonic balance on the
   generic Lur'e machinery (:mod:`mountctl.nonlinear`);
4. the engine on the mount (eq. 9), the powertrain (:mod:`mountctl.powertrain`) and the
   vehicle over a road (:mod:`mountctl.vehicle`, :mod:`mountctl.road`,
   :mod:`mountctl.comfort`);
5. the main rubber by finite elements (:mod:`mountctl.fe`), and the paper's studies
   (:mod:`mountctl.studies`, run by ``mountctl reproduce``).

``import mountctl`` is light: the names below and the subpackages are imported when first read
(PEP 562), so python-control, CasADi, scikit-fem and matplotlib load only when a model,
solver or plot needs them.

>>> import mountctl
>>> mount = mountctl.presets.yim2002_mount()          # Tables 2-3, SI units
>>> round(mount.fluid_resonance_hz, 2)                # Hz
11.11
>>> res = mountctl.dynamic_stiffness(mount, [0.0, 1e4])
>>> [round(k / 1e3) for k in res.stiffness[0].real]  # N/mm: K_m at 0 Hz, K_m + K_b at high f
[393, 503]
>>> block = mountctl.hydraulic_mount(mount)           # python-control two-port
>>> block.input_labels
['x_top', 'v_top', 'x_base', 'v_base']
>>> hb = mountctl.dynamic_stiffness(mount, [10.0], amplitude=1e-3, harmonics=5)
>>> hb.method, hb.harmonics
('harmonic balance', 5)
>>> engine = mountctl.presets.yim2002_engine()        # Table 3
>>> run = mountctl.engine_response(mount, engine, [1500.0])
>>> bool(run.transmitted_force[0] > 0)                # N
True
"""

from . import _compat as _compat
from . import _lazy
from ._version import __version__ as __version__

# public name -> the module it lives in (imported when the name is first read)
_LAZY = {
    **dict.fromkeys(
        [
            "Decoupler",
            "DynamicStiffnessResult",
            "Engine",
            "HydraulicMount",
            "RubberMount",
            "TransmissibilityResult",
            "dynamic_stiffness",
            "dynamic_stiffness_plot",
            "engine_response",
            "engine_response_plot",
            "equivalent_damping",
            "hydraulic_mount",
            "linear_dynamic_stiffness",
            "linear_two_port",
            "mount_block",
            "rubber_mount",
            "track_damping",
            "track_velocity_for_damping",
            "transmissibility",
            "transmissibility_plot",
        ],
        "mountctl.mount",
    ),
    "load_toml": "mountctl.io",
    "save_toml": "mountctl.io",
    "stiffness_tf": "mountctl.mount.transfer",
    "transmissibility_tf": "mountctl.mount.transfer",
    "sweep": "mountctl.identify",
    "CavitationWarning": "mountctl.warnings",
    "ConvergenceError": "mountctl.errors",
}
# public modules: the subpackages, and two laws that kept their flat-layout name
_MODULES = {
    "comfort": "mountctl.comfort",
    "fe": "mountctl.fe",
    "identify": "mountctl.identify",
    "friction": "mountctl.mount.friction",
    "mount": "mountctl.mount",
    "nonlinear": "mountctl.nonlinear",
    "powertrain": "mountctl.powertrain",
    "presets": "mountctl.presets",
    "road": "mountctl.road",
    "rubber": "mountctl.mount.rubber",
    "vehicle": "mountctl.vehicle",
}

_OLD = _compat.install(
    __name__,
    {
        # public modules of the flat layout: their names stay, without a warning
        "channels": (
            ("mountctl.mount.channels", "mountctl.mount.laws", "mountctl.nonlinear.describing"),
            ["Channel", "cage_force", "cage_small_signal_stiffness", "first_harmonic_gain",
             "nonlinear_channels"],
            False,
        ),
        "harmonic_balance": (
            ("mountctl.nonlinear.harmonic_balance", "mountctl.nonlinear.describing",
             "mountctl.mount.channels", "mountctl.mount.stiffness"),
            ["HBOptions", "PeriodicSolution", "describing_function", "mount_plant",
             "nonlinear_dynamic_stiffness", "solve_periodic"],
            False,
        ),
        "track": (
            ("mountctl.mount.laws",),
            ["PAPER_TRACK_DAMPING", "TRACK_DAMPING_METHODS", "equivalent_damping", "loss_force",
             "track_damping", "track_velocity_for_damping"],
            False,
        ),
        "friction": (("mountctl.mount.friction",), None, False),
        "rubber": (("mountctl.mount.rubber",), None, False),
        # internal modules of the flat layout: a DeprecationWarning names the new place
        "blocks": (("mountctl.mount.blocks",), None, True),
        "engine": (("mountctl.mount.engine", "mountctl.mount.results"), None, True),
        "frequency": (
            ("mountctl.mount.linear", "mountctl.mount.results"),
            ["DynamicStiffnessResult", "TransmissibilityResult", "linear_dynamic_stiffness",
             "linear_two_port", "transmissibility"],
            True,
        ),
        "lure": (("mountctl.nonlinear.lure",), ["LurePlant"], True),
        "params": (("mountctl.mount.params",), None, True),
        "plots": (("mountctl.mount.plots",), None, True),
        "stiffness": (("mountctl.mount.stiffness",), ["dynamic_stiffness"], True),
    },
)  # fmt: skip
channels = _OLD["channels"]
harmonic_balance = _OLD["harmonic_balance"]
track = _OLD["track"]

__all__ = sorted([*_LAZY, *_MODULES, "__version__", "channels", "harmonic_balance", "track"])


def __getattr__(name):
    """Import a public name, a public module or a subpackage on first use (PEP 562)."""
    value = _lazy.attribute(__name__, name, _LAZY, _MODULES)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
