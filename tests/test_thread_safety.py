"""Solvers built by several threads (and processes) at once: no crash, the serial numbers.

Each case runs in a fresh interpreter, so that the solver caches are empty (the first calls
build the CasADi functions concurrently) and a crash (SIGSEGV) fails the test rather than the
suite. Four tasks whose first calls need different solver structures (H = 5 and H = 7, with
and without the decoupler, the engine response) run in four threads, in a process pool and
serially; the numbers must agree bit for bit.
"""

import json
import subprocess
import sys
import textwrap

import pytest

SCRIPT = textwrap.dedent(
    """
    import concurrent.futures, dataclasses, json, sys, threading
    import numpy as np
    import mountctl
    from mountctl import presets

    M = presets.yim2002_mount()
    D = dataclasses.replace(M, decoupler=presets.assumed_decoupler())
    ENGINE = presets.yim2002_engine()
    SOFT = dataclasses.replace(M, k_bulge=1.2e5)


    def task(i):
        if i == 0:
            r = mountctl.dynamic_stiffness(M, [10.0], 1e-3, 7).complex
        elif i == 1:
            r = mountctl.dynamic_stiffness(SOFT, [8.0], 5e-4, 5).complex
        elif i == 2:
            r = mountctl.dynamic_stiffness(D, [10.0, 20.0], 1e-3, 5).complex
        else:
            r = mountctl.engine_response(M, ENGINE, [1000.0, 2000.0], 5).transmitted_force
        r = np.asarray(r)
        return [float(x).hex() for x in np.concatenate([np.ravel(r.real), np.ravel(r.imag)])]


    def threads():
        out, errors = [None] * 4, []
        barrier = threading.Barrier(4)

        def work(i):
            barrier.wait()
            try:
                out[i] = task(i)
            except BaseException as exc:
                errors.append(f"{i}: {type(exc).__name__}: {exc}")

        ts = [threading.Thread(target=work, args=(i,)) for i in range(4)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        assert not errors, errors
        return out


    def pool():
        ctx = __import__("multiprocessing").get_context("fork")
        with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as ex:
            return list(ex.map(task, range(4)))


    if __name__ == "__main__":
        mode = sys.argv[1]
        result = {"serial": lambda: [task(i) for i in range(4)], "threads": threads, "pool": pool}
        print(json.dumps(result[mode]()))
    """
)


@pytest.fixture(scope="module")
def script(tmp_path_factory):
    path = tmp_path_factory.mktemp("threads") / "solver_threads.py"
    path.write_text(SCRIPT)
    return path


def _run(script, mode):
    r = subprocess.run(
        [sys.executable, str(script), mode], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, f"{mode}: exit {r.returncode}\n{r.stderr[-3000:]}"
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def serial(script):
    return _run(script, "serial")


def test_four_threads_building_solvers_at_once_give_the_serial_numbers(script, serial):
    assert _run(script, "threads") == serial


def test_a_process_pool_gives_the_serial_numbers(script, serial):
    assert _run(script, "pool") == serial
