"""Runs out to other tools: :mod:`coevo.export.mlflow` (an MLflow tracking store).

Each exporter is an optional extra, imported only when asked for."""
