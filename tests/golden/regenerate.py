"""Rewrite headline.json from the code as it is now: ``python tests/golden/regenerate.py``.

Review the diff before committing it: a moved number is a change of results, and the page
that prints it must say the same (tests/test_golden.py checks both)."""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from headline import compute  # noqa: E402

if __name__ == "__main__":
    doc = {k: {"value": v, "printed": p, "file": f} for k, (v, p, f) in compute().items()}
    path = Path(__file__).with_name("headline.json")
    path.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {path}: {len(doc)} numbers")
