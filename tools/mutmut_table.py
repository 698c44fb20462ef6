"""The state of a mutmut run as a markdown table, per module and package, from ``mutants/*.meta``.

    .venv/bin/python tools/mutmut_table.py soccerlog/stats.py soccerlog/evolve soccerlog/learn

Counts each module's mutants by verdict: killed by a test (a failure or a timeout), caught by mypy, killed
by the whole files of its tests (``tools/mutmut_recheck.py``'s ``mutants/recheck.json``), survived, no tests,
and not checked yet; "killed of checked" is the first three over every checked one. Reads only.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from mutmut.stats import status_by_exit_code

COLUMNS = ("killed", "caught by type check", "killed on recheck", "survived", "no tests", "not checked")
KILLED = ("killed", "caught by type check", "killed on recheck")


def module_counts(meta: Path, rechecked: dict[str, str]) -> Counter[str]:
    counts: Counter[str] = Counter()
    for name, code in json.loads(meta.read_text())["exit_code_by_key"].items():
        status = status_by_exit_code[code]
        status = "killed" if status == "timeout" else status
        if status == "survived" and rechecked.get(name, "").startswith("killed"):
            status = "killed on recheck"
        counts[status] += 1
    return counts


def row(name: str, c: Counter[str]) -> str:
    checked = sum(c.values()) - c["not checked"]
    killed = sum(c[k] for k in KILLED)
    share = f"{killed}/{checked} = {100 * killed / checked:.1f}%" if checked else "-"
    return f"| {name} | {sum(c.values())} | " + " | ".join(str(c[k]) for k in COLUMNS) + f" | {share} |"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", help="source files or folders, as mutmut names them under mutants/")
    args = ap.parse_args()
    root = Path("mutants")
    recheck = root / "recheck.json"
    rechecked = json.loads(recheck.read_text()) if recheck.exists() else {}
    print(
        "| module | mutants | killed by a test | caught by mypy | killed on recheck | survived | no tests "
        "| not checked | killed of checked |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    total: Counter[str] = Counter()
    for path in args.paths:
        metas = sorted((root / path).glob("*.py.meta")) if (root / path).is_dir() else [root / f"{path}.meta"]
        package: Counter[str] = Counter()
        for meta in metas:
            c = module_counts(meta, rechecked)
            if sum(c.values()):
                print(row(str(meta.relative_to(root))[: -len(".py.meta")].replace("/", "."), c))
            package.update(c)
        if len(metas) > 1:
            print(row(f"**{path.replace('/', '.')}**", package))
        total.update(package)
    print(row("**all**", total))
    return 0


if __name__ == "__main__":
    sys.exit(main())
