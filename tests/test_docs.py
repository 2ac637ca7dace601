"""Generated parts of the docs match the code they come from."""

from pathlib import Path

from comparisons.tolerances import TOLERANCES, markdown

ROOT = Path(__file__).resolve().parents[1]


def test_the_tolerance_table_of_the_docs_is_the_codes():
    text = (ROOT / "docs" / "validate.md").read_text()
    table = text.split("<!-- tolerances -->\n", 1)[1].split("\n<!-- /tolerances -->", 1)[0]
    assert table == markdown(), "regenerate with: python -m comparisons.tolerances"
    assert len(table.splitlines()) == len(TOLERANCES) + 2
