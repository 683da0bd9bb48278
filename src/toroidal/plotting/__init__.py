"""Plots of results (matplotlib; display units here only)."""
