"""Generated parts of the docs match the code they come from."""

from pathlib import Path

from comparisons.tolerances import TOLERANCES, markdown

ROOT = Path(__file__).resolve().parents[1]


def test_the_tolerance_table_of_the_docs_is_the_codes():
    text = (ROOT / "docs" / "validate.md").read_text()
    table = text.split("<!-- tolerances -->\n", 1)[1].split("\n<!-- /tolerances -->", 1)[0]
    assert table == markdown(), "regenerate with: python -m comparisons.tolerances"
    assert len(table.splitlines()) == len(TOLERANCES) + 2


# what a reader of the repository cannot follow: files outside it and tracker numbers
OUTSIDE = [r"notes\.md", r"anchors\.md", r"shared/reference", r"\b[Ii]ssue \d+", r"\bissue #\d+"]


def _outside_references(root):
    import re

    bad = []
    for path in sorted(root.rglob("*")):
        rel = path.relative_to(root)
        if (path.suffix not in (".py", ".md", ".toml") or not path.is_file()
                or rel.parts[0].startswith(".") or "egg-info" in rel.parts[0]
                or rel == Path("tests/test_docs.py")):
            continue
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            for pat in OUTSIDE:
                if re.search(pat, line):
                    bad.append(f"{rel}:{n}: {line.strip()[:80]}")
    return bad


def test_nothing_refers_outside_the_repository():
    """Errata and Exudyn facts the code cites live in docs/; no tracker numbers."""
    assert _outside_references(ROOT) == []


def test_the_outside_reference_check_can_fail(tmp_path):
    (tmp_path / "m.py").write_text("# see notes.md item 3\nx = 1  # issue 14\n")
    assert len(_outside_references(tmp_path)) == 2
