"""Write the snapshots that tests/test_snapshots.py compares every run of the main commands with.

Run it only when an output is meant to change (a new file, column or sentence, a corrected
number), and say so in the commit that carries the new ``*.json``: the snapshots are the
record that a refactoring changed no output, and regenerating them for any other reason
hides exactly what they are there to show.  From the repository's root::

    python tests/snapshots/make.py            # every case
    python tests/snapshots/make.py comfort    # the cases named

Each case runs as the test runs it (``tests/test_snapshots.py``: its cases, masks and
digests), in a temporary folder; ``git diff tests/snapshots`` then shows what changed.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path


def main(names: list[str]) -> int:
    """Write the snapshot of each case named (all when none is), and print each case's run time.

    Parameters
    ----------
    names : list of str
        Case names (``tests/test_snapshots.py``'s ``CASES``); empty: every case.

    Returns
    -------
    int
        The exit status: 0, or 2 for a name that is no case.
    """
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    from test_snapshots import CASES, run_case, snapshot_path

    known = {c.name: c for c in CASES}
    unknown = [n for n in names if n not in known]
    if unknown:
        print(f"make.py: no case {', '.join(unknown)} (cases: {', '.join(known)})", file=sys.stderr)
        return 2
    for case in [known[n] for n in names] if names else CASES:
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            digest = run_case(case, Path(folder))
            seconds = time.perf_counter() - start
        path = snapshot_path(case)
        path.write_text(json.dumps(digest, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
        print(f"{path.name}: exit status {digest['returncode']}, {len(digest['files'])} files, {seconds:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
