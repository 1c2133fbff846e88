"""mountctl.engine."""
