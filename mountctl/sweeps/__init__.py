"""mountctl.sweeps."""
