"""Shared by the test suite and the package's doctests: a non-interactive matplotlib."""

import matplotlib

matplotlib.use("Agg")

collect_ignore = ["mountctl/__main__.py", "mountctl/cli/__main__.py", "tests/studies/_kill_scenarios.py"]
