"""Beyond the paper's physics: cavitation as a chamber law, unsteady track flow, engine torques.

Each effect has its own module (compute a frozen result, plot it, summarize it, report it);
this package gathers them into one study for ``mountctl reproduce``.
"""
