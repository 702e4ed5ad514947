"""Matplotlib figures (Agg backend, PNG) behind the strider commands."""
