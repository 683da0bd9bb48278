"""Design studies: sweeps and optimisations of the variator + KERS over dotted-path parameters.

``load_study`` reads and validates a study file (:mod:`toroidal.studies.spec`); ``run_study``
runs its cases in-process or on Dask (:mod:`toroidal.studies.engine`), persisting each
finished case; ``optimise_study`` maximises a metric with differential evolution
(:mod:`toroidal.studies.optimise`).
"""

from toroidal.studies.cases import CaseSpec, ResolvedCase, generate_cases, resolve_case
from toroidal.studies.engine import Progress, StudyRun, run_study, study_client
from toroidal.studies.metrics import METRICS
from toroidal.studies.paths import get_path, with_key, with_path
from toroidal.studies.spec import Study, load_study, study_from_dict
from toroidal.studies.store import CaseRecord, CaseStore

__all__ = [
    "METRICS",
    "CaseRecord",
    "CaseSpec",
    "CaseStore",
    "Progress",
    "ResolvedCase",
    "Study",
    "StudyRun",
    "generate_cases",
    "get_path",
    "load_study",
    "resolve_case",
    "run_study",
    "study_client",
    "study_from_dict",
    "with_key",
    "with_path",
]
