"""The paper's studies run by ``mountctl reproduce``: one module or package per study.

Each defines ``settings``, ``compute``, ``plot``, ``summary`` and ``report``, which
:func:`mountctl.studies.registry.run_study` wires; the table
:data:`mountctl.studies.registry.ANALYSES` names them, and no library module imports them.
"""
