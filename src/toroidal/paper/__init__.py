"""Reproduction of Bottiglione et al. (2013) in one call: ``toroidal paper``.

:func:`compute_reproduction` computes Figs. 4-7, the optimal final multiplier table, the
validation against MODEL.md §3.1 and the assumptions of MODEL.md §5 (orchestration, no I/O);
:func:`~toroidal.paper.writer.write_reproduction` writes figures, CSV, JSON and the report
into a folder atomically (:mod:`toroidal.paper.writer`, the I/O boundary, imported lazily
because it needs matplotlib).
"""

from toroidal.paper.assumptions import Assumption, article_assumptions
from toroidal.paper.compute import KersCase, Reproduction, compute_reproduction
from toroidal.paper.provenance import Provenance, collect_provenance, git_commit
from toroidal.paper.settings import FULL, QUICK, PaperSettings
from toroidal.paper.validation import ValidationRow, validation_rows

__all__ = [
    "FULL",
    "QUICK",
    "Assumption",
    "KersCase",
    "PaperSettings",
    "Provenance",
    "Reproduction",
    "ValidationRow",
    "article_assumptions",
    "collect_provenance",
    "compute_reproduction",
    "git_commit",
    "validation_rows",
]
