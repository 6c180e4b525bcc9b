"""Ship a member of the Bilateral family as the project's ``bilateral`` course.

    python benchmarks/bilateral_ship.py --params '{"band": 2.2, ...}'

Writes ``coevo/world/courses/bilateral.json`` (its parameters in ``meta.params``), sets the
starts of the Bilateral experiments (``coevo/experiments/bilat-*.toml``: the single start for
one case, the three repeat starts for three) and plans, checks in both engines and stores a
witness per start (``tests/world/data/bilateral_witnesses.json``). ``docs/bilateral.md``
tells why the course is the one it is.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bilateral_checks import plan_witness  # noqa: E402
from bilateral_family import BilateralParams, make_course  # noqa: E402

from coevo.engine.batch import replay_turns  # noqa: E402
from coevo.engine.reference import replay_reference  # noqa: E402

COURSE = ROOT / "coevo" / "world" / "courses" / "bilateral.json"
EXP = ROOT / "coevo" / "experiments"
WITNESSES = ROOT / "tests" / "world" / "data" / "bilateral_witnesses.json"
DESCRIPTION = (
    "Reynolds (1994) Bilateral course, calibrated by a search over a family of courses "
    "(docs/bilateral.md; meta.params are the member's parameters, "
    "benchmarks/bilateral_family.py builds it): the walled square 0..24, an edge band with "
    "posts, the start facing a sharp apex with a pocket on its left, mirrored interior "
    "obstacles. Starts: the single start of bilat-pool-1, then the three repeat starts of "
    "bilat-repeat-1 (within 1/3 body length of it); meta.start_sets names them by index.")


def set_starts(text: str, single: list, repeat: list[list]) -> str:
    """The experiment's text with its ``start = [...]`` lines set: one case gets the single
    start, three the repeat starts (in order)."""
    lines = re.findall(r"^start = \[.*\]$", text, flags=re.M)
    if len(lines) not in (1, 3):
        raise ValueError(f"expected 1 or 3 start lines, found {len(lines)}")
    new = [single] if len(lines) == 1 else repeat
    it = iter(new)
    return re.sub(r"^start = \[.*\]$", lambda _: "start = [" + ", ".join(
        repr(float(v)) for v in next(it)) + "]", text, flags=re.M)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", required=True)
    args = ap.parse_args(argv)
    p = BilateralParams(**json.loads(args.params))
    c = make_course(p)
    data = json.loads(c.to_json())
    data = {"name": "bilateral", "description": DESCRIPTION, **{k: v for k, v in data.items()
                                                              if k != "name"}}
    COURSE.write_text(json.dumps(data, indent=1) + "\n")
    starts = c.starts.tolist()
    for f in sorted(EXP.glob("bilat-*.toml")):
        f.write_text(set_starts(f.read_text(), starts[0], starts[1:]))
    turns = []
    for k, s in enumerate(starts):
        for seed in range(20):
            w = plan_witness(c, tuple(s), seed=seed)
            if w is not None and replay_turns(w, c, tuple(s)) == (300, "survived") and \
                    replay_reference(w, c.segments, tuple(s)) == (300, "survived"):
                turns.append([float(v) for v in w])
                break
        else:
            print(f"no witness from start {k} {s}", file=sys.stderr)
            return 1
    WITNESSES.parent.mkdir(parents=True, exist_ok=True)
    WITNESSES.write_text(json.dumps({"course": "bilateral", "segments": c.segments.tolist(),
                                     "starts": starts, "turns": turns}) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
