"""A failed time integration raises one named error and prints nothing of SUNDIALS' own."""

import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent(
    """
    import dataclasses
    import numpy as np
    import mountctl
    from mountctl import road, vehicle

    mount = mountctl.presets.yim2002_mount()
    qc = vehicle.quarter_car(
        **dataclasses.asdict(vehicle.default_quarter_car()),
        engine=mountctl.presets.yim2002_engine(), mount=mount, track="open",
    )
    t = np.arange(0.0, 0.5, 1e-3)
    z = road.road_inputs(road.Bump(0.02, 0.3, position=1.0), t, road.PAPER_SPEED)
    # far too few steps for a 1 ms output step
    opts = vehicle.SimulationOptions(integrator="cvodes", max_num_steps=3)
    try:
        vehicle.simulate_nonlinear(qc, t, mounts={"mount": mount}, road=z, options=opts)
    except RuntimeError as exc:
        print(type(exc).__name__, exc)
    """
)


def test_cvodes_failure_is_one_error_and_no_stderr():
    run = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=300
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("RuntimeError the nonlinear simulation of")
    assert run.stderr == ""
