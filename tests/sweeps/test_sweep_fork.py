"""A process pool forked from a process that has already balanced a design: the workers start
without the parent's thread pools (which have no threads in a forked child) and finish."""

import subprocess
import sys
import textwrap

CHILD = textwrap.dedent(
    """
    import concurrent.futures as cf, multiprocessing as mp, functools
    import numpy as np
    import mountctl
    from mountctl.presets import yim2002_mount
    from mountctl.sweeps import grid, sweep
    from mountctl.sweeps.designs import loss_peak

    base = yim2002_mount()
    designs = grid(base, {"track_length": (0.10, 0.15)}, n=4)
    work = functools.partial(loss_peak, amplitude=1e-3, freq=(4.0, 20.0), points=241, harmonics=7)
    serial = sweep(work, designs, progress=False)  # the parent balances first (its pools start)
    with cf.ProcessPoolExecutor(2, mp_context=mp.get_context("fork")) as pool:
        forked = sweep(work, designs, pool, progress=False)
    assert np.allclose(forked["peak_freq_hz"], serial["peak_freq_hz"], rtol=1e-12)
    print("ok", len(forked))
    """
)


def test_forked_workers_of_a_parent_that_has_balanced_finish():
    done = subprocess.run(
        [sys.executable, "-c", CHILD], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0 and done.stdout.split() == ["ok", "4"], done.stderr
