"""Variator subcommands: ``point``, ``curve``, ``optimal-efficiency`` (filled in by the core issue)."""


def register(subparsers) -> None:  # pragma: no cover - replaced by the core implementation
    pass
