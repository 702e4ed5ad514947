"""Thin command-line front ends over the library code (``strider`` and ``dxl``)."""

__version__ = "0.1.0"
