"""Replicated studies: a study file (base experiments x a grid of overrides x seeds) run as
ordinary run folders on dask.distributed, with a manifest, and read back as one table."""

from coevo.studies.manifest import read_manifest
from coevo.studies.read import read_study
from coevo.studies.study import Condition, RunSpec, Study, load_study, toml_value
from coevo.studies.sweep import run_sweep

__all__ = ["Condition", "RunSpec", "Study", "load_study", "read_manifest", "read_study",
           "run_sweep", "toml_value"]
