"""Files in and out: parameter sets as TOML (:mod:`~mountctl.io.toml`) and measured tables as
CSV (:mod:`~mountctl.io.tables`), SI units inside, units named in every file."""

from .toml import MAX_TOML_BYTES, load_toml

__all__ = ["MAX_TOML_BYTES", "load_toml"]
