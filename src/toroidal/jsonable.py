"""Results -> JSON: the one conversion used by every JSON writer of the package.

:func:`to_jsonable` turns nested results into plain Python (dataclasses to dicts of their
fields, numpy arrays and scalars to lists and numbers, tuples and sets to lists, paths to
strings, enums to their values) with every NaN and infinity as ``None`` -- so the output is
valid JSON (RFC 8259 has no NaN) and reads back into pandas as missing values. :func:`dumps`
writes it with ``allow_nan=False``, so that a non-finite number cannot slip through.

Case hashes of studies (:func:`toroidal.studies.cases.canonical`) are not JSON output and
keep their own exact form (floats as :meth:`float.hex`).
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
import sys
from pathlib import PurePath
from typing import Any

__all__ = ["dumps", "to_jsonable"]


def _number(x: float, nonfinite: str):
    if math.isfinite(x):
        return x
    if nonfinite == "text" and not math.isnan(x):
        return "inf" if x > 0 else "-inf"
    return None


def to_jsonable(obj: Any, *, nonfinite: str = "null") -> Any:
    """``obj`` as plain JSON-ready Python, recursively.

    Parameters
    ----------
    obj : object
        Dataclass instances (their fields, as :func:`dataclasses.asdict`), dicts (keys as
        strings), lists, tuples, sets, numpy arrays and scalars, floats, ints, bools,
        strings, None, :class:`pathlib.PurePath` (as ``str``) and :class:`enum.Enum` (its
        value). Anything else becomes its ``str``.
    nonfinite : {"null", "text"}
        NaN and infinities become ``None`` (``"null"``, the default), or with ``"text"``
        infinities become ``"inf"``/``"-inf"`` (NaN still ``None``) -- for provenance
        records, where an infinite capacity is a setting, not a missing value.

    Returns
    -------
    object
        Made of dict, list, str, int, float (finite), bool and None only.
    """
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, float):
        return _number(float(obj), nonfinite)
    np = sys.modules.get("numpy")  # not imported here: the command line imports this module before numpy
    if np is not None and isinstance(obj, (np.generic, np.ndarray)):
        return to_jsonable(obj.tolist(), nonfinite=nonfinite)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_jsonable(getattr(obj, f.name), nonfinite=nonfinite) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v, nonfinite=nonfinite) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v, nonfinite=nonfinite) for v in obj]
    if isinstance(obj, (set, frozenset)):
        return [to_jsonable(v, nonfinite=nonfinite) for v in sorted(obj, key=repr)]
    if isinstance(obj, enum.Enum):
        return to_jsonable(obj.value, nonfinite=nonfinite)
    if isinstance(obj, PurePath):
        return str(obj)
    return str(obj)


def dumps(obj: Any, *, indent: int | None = None, sort_keys: bool = False, nonfinite: str = "null",
          ensure_ascii: bool = True, separators: tuple[str, str] | None = None) -> str:
    """``json.dumps(to_jsonable(obj))``, refusing NaN (see :func:`to_jsonable`)."""
    return json.dumps(to_jsonable(obj, nonfinite=nonfinite), indent=indent, sort_keys=sort_keys, allow_nan=False,
                      ensure_ascii=ensure_ascii, separators=separators)
