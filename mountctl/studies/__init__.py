"""Analyses registered with ``mountctl reproduce``: one module per study, found automatically.

Each module registers a ``run(ctx)`` function with :func:`mountctl.registry.register`; see
:mod:`mountctl.registry` for the context it receives.
"""
