"""Runs: configuration, run folders, Parquet tables, checkpoints and resume."""
