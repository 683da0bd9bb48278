"""Command-line interface (boundary layer: argument parsing, tables, JSON)."""
