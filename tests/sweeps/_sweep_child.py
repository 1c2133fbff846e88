"""A sweep run in a child process, to be killed: ``python _sweep_child.py JOURNAL EXECUTOR N``.

Each design sleeps :data:`DESIGN_SECONDS`; a line ``done <count> <elapsed>`` is printed (and
flushed) after each journaled chunk, so the test knows how far the sweep got before it kills it.
A Ctrl-C ends the child with status 130 after a line ``interrupted <seconds after the signal>``.
"""

import math
import signal
import sys
import time

DESIGN_SECONDS = 0.02
SIGNALLED = []


def slow(design):
    """:func:`values` after :data:`DESIGN_SECONDS`."""
    time.sleep(DESIGN_SECONDS)
    return values(design)


def values(design):
    """2 x, and NaN for every fifth design (the journal must hold it as strict JSON)."""
    x = design["x"]
    return {"y": 2.0 * x, "z": math.nan if int(x) % 5 == 0 else x, "w": math.inf}


def designs(n):
    """The swept designs."""
    return [{"x": float(i)} for i in range(n)]


def _on_sigint(signum, frame):
    SIGNALLED.append(time.perf_counter())
    raise KeyboardInterrupt


def main(journal, kind, n):
    """Run the sweep on ``kind`` (serial, pool, dask)."""
    from mountctl.sweeps import sweep

    signal.signal(signal.SIGINT, _on_sigint)

    def progress(done, total, elapsed):
        print(f"done {done} {elapsed:.3f}", flush=True)

    close = None
    executor = None
    if kind == "pool":
        import concurrent.futures as cf
        import os

        from mountctl.sweeps.run import exit_with_parent

        executor = cf.ProcessPoolExecutor(
            2, initializer=exit_with_parent, initargs=(os.getpid(), 0.1)
        )
        close = executor.shutdown
    elif kind == "dask":
        import distributed

        cluster = distributed.LocalCluster(
            n_workers=2, processes=False, threads_per_worker=1, dashboard_address=None
        )
        client = distributed.Client(cluster)
        executor = client.get_executor()

        def close():
            client.close()
            cluster.close()

    print("ready", flush=True)
    try:
        sweep(slow, designs(n), executor, path=journal, chunk_size=4, progress=progress)
    except KeyboardInterrupt:
        from mountctl.sweeps.run import abandon

        abandon(executor)
        print(f"interrupted {time.perf_counter() - SIGNALLED[0]:.3f}", flush=True)
        sys.stdout.flush()
        import os

        os._exit(130)
    if close is not None:
        close()
    print("finished", flush=True)


if __name__ == "__main__":
    import _sweep_child  # the swept function by its module's name, as the test resumes it

    _sweep_child.main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
