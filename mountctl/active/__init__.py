"""Active and semi-active mounts: actuators, paths, controllers and the closed loop.

The data flow of the wing: the actuators' parameter sets (:mod:`~mountctl.active.params`,
assumed sets in :mod:`~mountctl.active.presets`), the actuators as python-control blocks
(:mod:`~mountctl.active.actuators`), the primary and secondary paths
(:mod:`~mountctl.active.paths`), the controllers (adaptive feedforward in
:mod:`~mountctl.active.fxlms`, feedback in :mod:`~mountctl.active.feedback`), then the
closed-loop analysis (:mod:`~mountctl.active.closed_loop`) and the semi-active mount
(:mod:`~mountctl.active.semi_active`) and the engine on the active mount in a quarter car
(:mod:`~mountctl.active.quarter_car`).

>>> from mountctl.mount.presets import yim2002_mount
>>> from mountctl.active import active_hydraulic_mount, assumed_voice_coil
>>> block = active_hydraulic_mount(yim2002_mount(), assumed_voice_coil())
>>> block.input_labels
['x_top', 'v_top', 'x_base', 'v_base', 'u_act']
"""

from .actuators import active_hydraulic_mount, electrical_power, inertial_actuator, with_power
from .closed_loop import (
    ClosedLoopStiffness,
    FeedforwardResponse,
    active_mount_loop,
    closed_loop_stiffness,
    feedforward_response,
    zero_controller,
)
from .feedback import (
    LoopAnalysis,
    LQGDesign,
    check_stable,
    closed_loop,
    loop_analysis,
    lqg_controller,
    lqr_design,
    mixsyn_design,
)
from .fxlms import (
    FxLMSAnalysis,
    FxLMSOptions,
    FxLMSRun,
    fxlms_analysis,
    fxlms_loop_radius,
    optimal_filter,
    order_frequencies,
    simulate_fxlms,
)
from .params import InertialActuator, VoiceCoil
from .paths import ControlPaths, control_paths, displacement_paths, engine_on_active_mount
from .presets import (
    assumed_current_driven_voice_coil,
    assumed_inertial_actuator,
    assumed_switchable_mount,
    assumed_voice_coil,
)
from .quarter_car import BodyOrderResponse, active_quarter_car, body_order_response
from .results import (
    ActuatorLimitWarning,
    DesignSpecWarning,
    FilterDivergenceWarning,
    LimitEvents,
    UnstableLoopError,
    UnstableLoopWarning,
    limit_events,
)
from .run_up import RunUpOptions, RunUpResult, order_amplitude, run_up
from .semi_active import (
    OrificeSchedule,
    SwitchableMount,
    SwitchableResponse,
    orifice_schedule,
    switchable_response,
)
from .switching import SwitchedRun, SwitchEvent, switched_run
from .vehicle import (
    OrderResponse,
    RoadResponse,
    VehicleComparison,
    active_vehicle,
    order_response,
    paper_road_class_value,
    road_response,
    vehicle_comparison,
    vehicle_comparison_plot,
)

__all__ = [
    "ActuatorLimitWarning",
    "BodyOrderResponse",
    "ClosedLoopStiffness",
    "ControlPaths",
    "DesignSpecWarning",
    "FeedforwardResponse",
    "FilterDivergenceWarning",
    "FxLMSAnalysis",
    "FxLMSOptions",
    "FxLMSRun",
    "InertialActuator",
    "LQGDesign",
    "LimitEvents",
    "LoopAnalysis",
    "OrderResponse",
    "OrificeSchedule",
    "RoadResponse",
    "RunUpOptions",
    "RunUpResult",
    "SwitchEvent",
    "SwitchableMount",
    "SwitchableResponse",
    "SwitchedRun",
    "UnstableLoopError",
    "UnstableLoopWarning",
    "VehicleComparison",
    "VoiceCoil",
    "active_hydraulic_mount",
    "active_mount_loop",
    "active_quarter_car",
    "active_vehicle",
    "assumed_current_driven_voice_coil",
    "assumed_inertial_actuator",
    "assumed_switchable_mount",
    "assumed_voice_coil",
    "body_order_response",
    "check_stable",
    "closed_loop",
    "closed_loop_stiffness",
    "control_paths",
    "displacement_paths",
    "electrical_power",
    "engine_on_active_mount",
    "feedforward_response",
    "fxlms_analysis",
    "fxlms_loop_radius",
    "inertial_actuator",
    "limit_events",
    "loop_analysis",
    "lqg_controller",
    "lqr_design",
    "mixsyn_design",
    "optimal_filter",
    "order_amplitude",
    "order_frequencies",
    "order_response",
    "orifice_schedule",
    "paper_road_class_value",
    "road_response",
    "run_up",
    "simulate_fxlms",
    "switchable_response",
    "switched_run",
    "vehicle_comparison",
    "vehicle_comparison_plot",
    "with_power",
    "zero_controller",
]
