"""``python -m coevo.bench [SPLIT ...]``: the reference critters' table (Markdown) on each
split (default both of the current version), with the committed bilat champions."""

import sys

from coevo.analysis.stats import to_markdown
from coevo.analysis.suite import reference_critters
from coevo.bench.critters import reference_table
from coevo.bench.splits import CURRENT

champions = {k: v for k, v in reference_critters().items() if k.startswith("bilat")}
for split in sys.argv[1:] or [f"{CURRENT}/test", f"{CURRENT}/validation"]:
    print(f"### {split}\n")
    print(to_markdown(reference_table(split, champions)))
