"""mountctl.design."""
