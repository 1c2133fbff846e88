"""The paper's studies run by ``mountctl reproduce``: one module or package per study.

Each defines ``run(ctx)`` with a :class:`mountctl._context.Context`; the table
:data:`mountctl.registry.ANALYSES` names them, and no library module imports them.
"""
