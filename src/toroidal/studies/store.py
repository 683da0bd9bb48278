"""Persistence of a study: one file per finished case, keyed by the case hash, and the tables.

Every write goes to a temporary file in the same directory and is then moved over the
target with :func:`os.replace`, which is atomic on POSIX and Windows: a killed process
leaves either the old file or the new one, never half a record. Writing a record twice
(a task rerun after a worker was lost) replaces it by an identical one, so the store never
holds duplicates.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

__all__ = ["CaseRecord", "CaseStore", "StudyOutput", "atomic_write_bytes", "atomic_write_text", "read_study_output"]

CASES_DIR = "cases"


@dataclass(frozen=True)
class CaseRecord:
    """The outcome of one case.

    Attributes
    ----------
    key : str
        Case hash (:attr:`~toroidal.studies.cases.ResolvedCase.key`).
    status : {"ok", "failed", "invalid", "lost"}
        ``failed``: the computation raised; ``invalid``: a component rejected the inputs;
        ``lost``: the task could not be run (for example its workers kept dying) -- not
        persisted, so ``--resume`` tries again.
    values : dict
        Metric column -> value (SI). Empty unless ``status == "ok"``.
    error : str
        ``"ExceptionType: message"`` for a failure, else empty.
    warnings : str
        Distinct warnings raised while computing, ``"; "``-separated.
    seconds : float
        Wall time of the computation. [s]
    """

    key: str
    status: str
    values: dict = field(default_factory=dict)
    error: str = ""
    warnings: str = ""
    seconds: float = 0.0

    def to_json(self) -> str:
        d = asdict(self)
        d["values"] = {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in self.values.items()}
        d["nonfinite"] = {k: repr(v) for k, v in self.values.items() if isinstance(v, float) and not math.isfinite(v)}
        return json.dumps(d, sort_keys=True, indent=1)

    @classmethod
    def from_json(cls, text: str) -> CaseRecord:
        d = json.loads(text)
        nonfinite = d.pop("nonfinite", {})
        d["values"] = {k: (float(nonfinite[k]) if k in nonfinite else v) for k, v in d["values"].items()}
        return cls(**d)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and :func:`os.replace`."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


class CaseStore:
    """Finished cases of a study directory (``DIR/cases/<key>.json``); in memory if ``directory`` is None."""

    def __init__(self, directory: str | os.PathLike | None):
        self.directory = None if directory is None else Path(directory)
        self._memory: dict[str, CaseRecord] = {}
        if self.directory is not None:
            (self.directory / CASES_DIR).mkdir(parents=True, exist_ok=True)

    def _path(self, key: str) -> Path:
        return self.directory / CASES_DIR / f"{key}.json"

    def keys(self) -> set[str]:
        """Keys of the stored records."""
        if self.directory is None:
            return set(self._memory)
        return {p.stem for p in (self.directory / CASES_DIR).glob("*.json")}

    def get(self, key: str) -> CaseRecord | None:
        if self.directory is None:
            return self._memory.get(key)
        try:
            return CaseRecord.from_json(self._path(key).read_text())
        except FileNotFoundError:
            return None

    def put(self, record: CaseRecord) -> None:
        """Store ``record`` (atomically; replaces a record of the same key)."""
        if record.status == "lost":
            return
        if self.directory is None:
            self._memory[record.key] = record
        else:
            atomic_write_text(self._path(record.key), record.to_json())


@dataclass(frozen=True, eq=False)
class StudyOutput:
    """What ``toroidal sweep`` or ``toroidal optimise`` left in a results directory.

    Attributes
    ----------
    table : pandas.DataFrame
        ``results.parquet``, one row per case.
    meta : dict
        ``study.json`` (study name, description, parameters, the study document); ``{}`` if absent.
    history : pandas.DataFrame or None
        ``history.csv`` of an optimisation.
    optimum : dict or None
        ``optimum.json`` of an optimisation.
    """

    table: object
    meta: dict
    history: object = None
    optimum: dict | None = None


def read_study_output(directory) -> StudyOutput:
    """Read a study results directory (see :class:`StudyOutput`)."""
    import pandas as pd

    from toroidal.errors import InputError

    d = Path(directory)
    if not (d / "results.parquet").exists():
        raise InputError("dir", str(d), "a directory written by toroidal sweep or optimise (with results.parquet)")
    meta = json.loads((d / "study.json").read_text()) if (d / "study.json").exists() else {}
    history = pd.read_csv(d / "history.csv") if (d / "history.csv").exists() else None
    optimum = json.loads((d / "optimum.json").read_text()) if history is not None else None
    return StudyOutput(pd.read_parquet(d / "results.parquet"), meta, history, optimum)
