"""Solvers built by several threads (and processes) at once: no crash, the serial numbers.

Each case runs in a fresh interpreter, so that the solver caches are empty (the first calls
build the CasADi functions concurrently) and a crash (SIGSEGV) fails the test rather than the
suite. Four tasks whose first calls need different solver structures (H = 5 and H = 7, with
and without the decoupler, the engine response) run in four threads, in a process pool and
serially; the numbers must agree bit for bit. The same interpreter then runs the per-point
CasADi rootfinder at a point where it fails (NaN inside Newton): the one error names the
point and the process's stderr (where CasADi's C++ layer would print) stays empty.
"""

import json
import subprocess
import sys
import textwrap

import pytest

SCRIPT = textwrap.dedent(
    """
    import concurrent.futures, dataclasses, functools, json, multiprocessing, sys, threading
    import warnings
    import numpy as np
    import mountctl
    from mountctl import presets
    from mountctl.mount.channels import mount_plant
    from mountctl.nonlinear import aft, harmonic_balance as hb

    warnings.simplefilter("error")  # as the test suite: any warning would fail
    warnings.simplefilter("ignore", mountctl.warnings.ModelValidityWarning)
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
        ctx = multiprocessing.get_context("fork")
        with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as ex:
            return list(ex.map(task, range(4)))


    def quiet_failure():
        # the per-point CasADi rootfinder at a decoupler point that cannot converge (the
        # laws overflow to NaN inside Newton): one error naming the point, nothing printed
        plant = mount_plant(D)
        amps = np.array([1e-3, 1e100])
        forcing = np.zeros((2, 1, 4), complex)
        forcing[..., 1] = -1j * amps[:, None]
        hb._solve_aft = functools.partial(aft._solve_aft, method="rootfinder")
        try:
            hb.solve_periodic(plant, [10.0], forcing, 3, hb.HBOptions(samples=256), labels=amps)
        except Exception as exc:  # any: the test reads which one
            return f"{type(exc).__name__}: {exc}"
        return "no error"


    if __name__ == "__main__":
        # one interpreter, in an order that keeps every first build cold: the pool's forked
        # children start from empty caches, then the threads build in the parent, then the
        # serial reference and the failing point
        result = {"pool": pool(), "threads": threads()}
        result["serial"] = [task(i) for i in range(4)]
        result["quiet_failure"] = quiet_failure()
        print(json.dumps(result))
    """
)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    path = tmp_path_factory.mktemp("threads") / "solver_threads.py"
    path.write_text(SCRIPT)
    r = subprocess.run([sys.executable, str(path)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"exit {r.returncode}\n{r.stderr[-3000:]}"
    return json.loads(r.stdout.strip().splitlines()[-1]), r.stderr


def test_four_threads_building_solvers_at_once_give_the_serial_numbers(run):
    out, _ = run
    assert out["threads"] == out["serial"]


def test_a_process_pool_gives_the_serial_numbers(run):
    out, _ = run
    assert out["pool"] == out["serial"]


def test_a_failing_casadi_rootfinder_is_one_error_naming_the_point_and_prints_nothing(run):
    out, stderr = run
    assert out["quiet_failure"].startswith(
        "ConvergenceError: harmonic balance did not converge at 10 Hz"
    )
    assert "amplitude 1e+100 m" in out["quiet_failure"]
    assert stderr == ""  # no CasADi warning on the process's stderr (nor any other)
