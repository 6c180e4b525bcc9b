"""Regenerate every committed figure from the run folders under ``results/``.

    python analysis/regenerate.py            # every folder in results/reference/
    python analysis/regenerate.py RUN_DIR... # chosen run folders

Each run folder's figures are drawn by ``coevo.analysis.plot_run`` (what ``coevo plot``
does), so the committed figures are exactly what a user gets from the same folder.
"""

from __future__ import annotations

import sys
from pathlib import Path

from coevo.analysis import plot_run

ROOT = Path(__file__).resolve().parents[1]


def main(folders: list[str]) -> int:
    runs = [Path(f) for f in folders] or sorted((ROOT / "results" / "reference").iterdir())
    for run in runs:
        if (run / "config.toml").is_file():
            for path in plot_run(run):
                print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
