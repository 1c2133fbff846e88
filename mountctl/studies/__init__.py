"""The paper's studies run by ``mountctl reproduce``: one module or package per study.

Each defines ``run(ctx)`` with a :class:`mountctl.studies.context.Context`; the table
:data:`mountctl.studies.registry.ANALYSES` names them, and no library module imports them.
"""
