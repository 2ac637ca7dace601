"""Docs that cannot drift: the headline numbers of the README and docs/ against a reviewed
golden file.

``tests/golden/headline.json`` holds each number, the text printed for it and the page that
prints it (written by ``tests/golden/regenerate.py``). This test recomputes every number: it
fails when one moves beyond its printed precision (half a unit of its last printed digit, or
1e-9 relative, whichever is larger) and when its page no longer prints the file's text.
"""

import json
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "golden"))

# every number is computed once, by one worker (the fixture takes half a minute)
pytestmark = pytest.mark.xdist_group("golden")

GOLDEN = json.loads((ROOT / "tests" / "golden" / "headline.json").read_text())


def _half_unit(printed: str) -> float:
    """Half a unit of the last digit of the first number in ``printed``."""
    m = re.search(r"-?\d+\.(\d+)(e[-+]\d+)?", printed)
    if not m:
        return 0.5
    exp = int(m.group(2)[1:]) if m.group(2) else 0
    return 0.5 * 10.0 ** (exp - len(m.group(1)))


@pytest.fixture(scope="module")
def fresh():
    from headline import compute

    return compute()


def test_the_golden_file_covers_what_compute_gives(fresh):
    assert set(fresh) == set(GOLDEN)


@pytest.mark.parametrize("key", sorted(GOLDEN))
def test_headline_number_has_not_moved(key, fresh):
    value, printed, _ = fresh[key]
    want = GOLDEN[key]
    tol = max(_half_unit(want["printed"]), 1e-9 * abs(want["value"]))
    assert value == pytest.approx(want["value"], abs=tol), (key, value, want)
    assert printed == want["printed"], (key, printed, want["printed"])


@pytest.mark.parametrize("key", sorted(GOLDEN))
def test_its_page_prints_the_golden_number(key):
    page = GOLDEN[key]["file"]
    assert GOLDEN[key]["printed"] in (ROOT / page).read_text(), (key, page, GOLDEN[key]["printed"])
