"""Sweeps: a function evaluated over many designs, on any executor, resumable.

The steps in order: design sets (:mod:`~mountctl.sweeps.designs`: a full-factorial grid, a
Latin hypercube, a seeded tolerance Monte Carlo, and the loss peak as a per-design output),
the chunked run on a :class:`concurrent.futures.Executor` or dask, journalled so that a
killed sweep resumes and refuses another study's journal (:mod:`~mountctl.sweeps.run`), and
its table, one row per design (:mod:`~mountctl.sweeps.table`, a ``pandas.DataFrame``).
"""

from .designs import grid, latin_hypercube, loss_peak, monte_carlo
from .run import study_fingerprint, sweep

__all__ = ["grid", "latin_hypercube", "loss_peak", "monte_carlo", "study_fingerprint", "sweep"]
