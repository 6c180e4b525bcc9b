"""Rerun the committed reference runs of shipped experiments and keep their small part.

    python analysis/reference.py hosts-parasites-mean hosts-parasites-min
    python analysis/reference.py bilat-pool-1 --work /tmp/ref    # keep the full run folders

Each experiment is run at its defaults (seed 1) with ``coevo run`` into a work folder, then
``coevo analyze`` and ``coevo plot`` are run on it, and ``results/reference/<name>/`` gets
what is small enough to commit: ``config.toml``, ``run.json``, the ``epochs`` and
``rejections`` tables consolidated into one Parquet file each (never ``births`` or
``encounters``), the champions, the figures, the analysis (without its cache of
champion-against-champion trials) and ``replay.txt`` (``coevo replay`` of the final champion).

Then (and with ``--heldout-only``, without rerunning anything) the final champions of every
folder in ``results/reference/`` are scored on the held-out suite side by side:
``heldout.{md,tex,csv}`` (mean score per course and over the suite) and
``heldout_suite.{md,tex,csv}`` (mean, min and share survived over the suite's trials).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from coevo.analysis import suite
from coevo.analysis.analyze import final_champion
from coevo.analysis.stats import write_tables
from coevo.runs.folder import RunFolder
from coevo.runs.io import write_text
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[1]
KEPT_TABLES = ("epochs", "rejections", "summary")


def coevo(*args: str) -> str:
    done = subprocess.run([sys.executable, "-m", "coevo", *args], cwd=ROOT, check=True,
                          capture_output=True, text=True)
    return done.stdout


def keep(run: Path, dest: Path) -> None:
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for name in ("config.toml", "run.json", "best.txt"):
        if (run / name).is_file():
            shutil.copy2(run / name, dest / name)
    for table in KEPT_TABLES:
        try:
            df = read_table(run, table)
        except FileNotFoundError:
            continue
        tmp = dest / f".{table}.parquet.tmp"
        df.to_parquet(tmp, index=False)
        tmp.replace(dest / f"{table}.parquet")
    for sub in ("champions", "figures", "analysis"):
        if (run / sub).is_dir():
            shutil.copytree(run / sub, dest / sub,
                            ignore=shutil.ignore_patterns("champion_encounters.parquet"))


def heldout_tables(reference: Path) -> list[Path]:
    """The reference runs' final champions on the held-out suite, side by side."""
    champions = {r.name: final_champion(RunFolder(r))[1] for r in sorted(reference.iterdir())
                 if (r / "config.toml").is_file()}
    ev = suite.evaluate(champions, suite.suite_courses("heldout"))
    s = ev.summary
    per_course = s.pivot(index="course", columns="program", values="mean")
    per_course = per_course.reindex(list(dict.fromkeys(s["course"])))[list(champions)]
    whole = s[s["course"] == "(suite)"][["program", "mean", "min", "survived"]]
    return [*write_tables(per_course.reset_index(), reference / "heldout"),
            *write_tables(whole.reset_index(drop=True), reference / "heldout_suite")]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("experiments", nargs="*")
    ap.add_argument("--heldout-only", action="store_true",
                    help="only redo the held-out tables of results/reference/")
    ap.add_argument("--work", type=Path, help="where the full run folders go (default: a "
                    "temporary folder, removed)")
    args = ap.parse_args(argv)
    work = args.work or Path(tempfile.mkdtemp(prefix="coevo-ref-"))
    for name in [] if args.heldout_only else args.experiments:
        run = work / name
        coevo("run", name, "--out", str(run), "--force")
        coevo("analyze", str(run))
        coevo("plot", str(run))
        dest = ROOT / "results" / "reference" / name
        keep(run, dest)
        replay = coevo("replay", str(run)).replace(str(run), str(dest.relative_to(ROOT)))
        write_text(dest / "replay.txt", replay)
        print(dest)
    if args.work is None:
        shutil.rmtree(work)
    for path in heldout_tables(ROOT / "results" / "reference"):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
