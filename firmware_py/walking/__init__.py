"""Whole-body walking on fixed footholds (paper section III)."""
