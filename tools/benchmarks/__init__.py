"""Benchmark libraries behind the strider bench commands."""
