"""Files in and out: parameter sets as TOML (:mod:`~mountctl.io.toml`) and measured tables as
CSV (:mod:`~mountctl.io.tables`), SI units inside, units named in every file."""

from .tables import StiffnessTable, read_stiffness_csv, write_stiffness_csv
from .toml import MAX_TOML_BYTES, load_toml, save_toml

__all__ = [
    "MAX_TOML_BYTES",
    "StiffnessTable",
    "load_toml",
    "read_stiffness_csv",
    "save_toml",
    "write_stiffness_csv",
]
