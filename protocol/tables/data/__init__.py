"""Control-table data files (one TOML per model family), read with ``importlib.resources``."""
