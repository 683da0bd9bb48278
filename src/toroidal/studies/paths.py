"""Dotted parameter paths, on frozen dataclasses and on nested file tables.

Two spaces share one notation:

* objects (SI): ``with_path(case, "variator.cone_angle", 0.8)`` returns a copy made with
  :func:`dataclasses.replace` at every level -- sweeps never mutate;
* study files (units in the key names): ``with_key(document, "variator.cone_angle_deg", 45.0)``
  returns a copy of a nested ``dict`` with one key set.
"""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

from toroidal.errors import InputError

__all__ = ["get_path", "split_path", "with_key", "with_path"]


def split_path(path: str) -> list[str]:
    """``"a.b.c"`` -> ``["a", "b", "c"]``; raise :class:`InputError` for an empty part."""
    if not isinstance(path, str) or not path:
        raise InputError("path", path, "a dotted path such as 'variator.cone_angle_deg'")
    parts = path.split(".")
    if any(not p for p in parts):
        raise InputError("path", path, "a dotted path without empty parts")
    return parts


def get_path(obj: Any, path: str) -> Any:
    """Attribute at a dotted ``path`` of nested dataclasses."""
    for part in split_path(path):
        if not dataclasses.is_dataclass(obj) or part not in {f.name for f in dataclasses.fields(obj)}:
            raise InputError("path", path, f"a field path; {part!r} is not a field of {type(obj).__name__}")
        obj = getattr(obj, part)
    return obj


def with_path(obj: Any, path: str, value: Any) -> Any:
    """Copy of nested frozen dataclasses with the field at ``path`` set to ``value``.

    Each level is rebuilt with :func:`dataclasses.replace`, so ``__post_init__`` validation
    runs again on every object on the path.
    """
    head, *rest = split_path(path)
    if not dataclasses.is_dataclass(obj) or head not in {f.name for f in dataclasses.fields(obj)}:
        raise InputError("path", path, f"a field path; {head!r} is not a field of {type(obj).__name__}")
    new = with_path(getattr(obj, head), ".".join(rest), value) if rest else value
    return dataclasses.replace(obj, **{head: new})


def with_key(document: dict, path: str, value: Any) -> dict:
    """Deep copy of nested dicts with ``path`` set to ``value`` (missing tables are created)."""
    parts = split_path(path)
    out = copy.deepcopy(document)
    node = out
    for part in parts[:-1]:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise InputError("path", path, f"a path through tables; {part!r} is a value")
    node[parts[-1]] = value
    return out
