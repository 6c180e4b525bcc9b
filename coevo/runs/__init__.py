"""Runs: configuration, the registry of run kinds, run folders, declared tables, Parquet,
checkpoints and resume. Only this package (with ``studies`` and the CLI) touches files."""
