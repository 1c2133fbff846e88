"""Abandoning a process pool after an interrupt: the manager thread's InvalidStateError (a
cancelled future marked broken, CPython 3.11) is dropped, every other thread exception and
every other exception of that thread still reaches the previous hook."""

import concurrent.futures as cf
import threading
import time
import types

from mountctl.sweeps.run import abandon


def test_only_the_managers_invalid_state_error_is_dropped(monkeypatch):
    seen = []
    monkeypatch.setattr(threading, "excepthook", lambda args: seen.append(args))
    pool = cf.ProcessPoolExecutor(1)
    fut = pool.submit(time.sleep, 30)
    manager = pool._executor_manager_thread
    fut.cancel()
    abandon(pool)
    hook = threading.excepthook

    def args(thread, exc):
        return types.SimpleNamespace(exc_type=exc, exc_value=exc(), exc_traceback=None,
                                     thread=thread)  # fmt: skip

    hook(args(manager, cf.InvalidStateError))
    assert seen == []
    other = threading.Thread(target=lambda: None)
    hook(args(other, cf.InvalidStateError))
    hook(args(manager, RuntimeError))
    assert [(a.thread, a.exc_type) for a in seen] == [
        (other, cf.InvalidStateError),
        (manager, RuntimeError),
    ]
