"""Generated parts of the docs match the code they come from."""

from pathlib import Path

import pytest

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


# ---- every number of the README is pinned, or is not a result -------------------------------
# (pattern, why): numbers of the README that no model computes
NOT_RESULTS = [
    (r"Vib\. 222\(1\), 19-47 \(1999\)", "the paper's citation"),
    (r"\beqs? \d+(-\d+)?('s)?( and \d+)?", "the paper's equation numbers"),
    (r"\bFig \d+|\bsection \d+", "the paper's figures and sections"),
    (r"exits 0", "an exit status"),
    (r"Omega0\^2", "a formula"),
    (r"about \d+(-\d+)? minutes( on 2 cores)?", "the test suite's wall time, measured by hand"),
    (r"AUTO-07p", "a tool's name"),
]
NUMBER = r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def unpinned_numbers(text: str, pinned: list, spans_are_input: bool = False) -> list:
    """The numbers of a README ``text`` that are neither in a ``pinned`` printed text nor
    matched by :data:`NOT_RESULTS`. Code is input (its numbers are arguments), except the
    comments that state what a line prints; with ``spans_are_input`` also every inline code
    span (a page of :data:`PINNED_PAGES` writes its inputs, formulas and tolerances so)."""
    import re

    if spans_are_input:  # the spans of every line but a fence (a fence is three backticks)
        text = "\n".join(line if line.startswith("```") else re.sub(r"`[^`\n]*`", " ", line)
                         for line in text.splitlines())
    prose, code = [], False
    for line in text.splitlines():
        if line.startswith("```"):
            code = not code
        elif not code:
            prose.append(line)
        elif "#" in line:
            prose.append("#" + line.split("#", 1)[1])
    rest = "\n".join(prose)
    for p in sorted(pinned, key=len, reverse=True):
        rest = rest.replace(p, " ")
    for pattern, _ in NOT_RESULTS:
        rest = re.sub(pattern, " ", rest)
    return re.findall(NUMBER, rest)


def _pins(page="README.md"):
    import json

    golden = json.loads((ROOT / "tests" / "golden" / "headline.json").read_text())
    return [g["printed"] for g in golden.values() if g["file"] == page]


def test_every_number_of_the_readme_is_pinned():
    """A number in the README is a result pinned in the golden file (recomputed by
    tests/test_golden.py, which also checks the README still prints it), or one of
    NOT_RESULTS; a new or edited number fails here."""
    assert unpinned_numbers((ROOT / "README.md").read_text(), _pins()) == []


# pages of docs/ whose every number is pinned: the results in the golden file, the inputs,
# formulas and tolerances in inline code
PINNED_PAGES = ["docs/drivelines.md"]


@pytest.mark.parametrize("page", PINNED_PAGES)
def test_every_number_of_a_pinned_page_is_pinned(page):
    text = (ROOT / page).read_text()
    assert unpinned_numbers(text, _pins(page), spans_are_input=True) == []
    edited = text.replace("9.526e-04", "9.527e-04") if "9.526e-04" in text else text + " 3.2 %"
    assert unpinned_numbers(edited, _pins(page), spans_are_input=True)


def test_the_readme_number_check_can_fail():
    text = (ROOT / "README.md").read_text()
    pins = _pins()
    assert unpinned_numbers(text + "\nThe zone is 3.2 % wider.\n", pins) == ["3.2"]
    import re

    pin = next(p for p in pins if re.search(r"\d\.\d", p))
    i = max(m.start() for m in re.finditer(r"\d", pin))  # its last digit, one up
    edited = text.replace(pin, pin[:i] + str((int(pin[i]) + 1) % 10) + pin[i + 1:])
    assert unpinned_numbers(edited, pins), "an edited pinned number must show"


# ---- generated pages: what the command writes today ------------------------------------------
def same_but_last_digits(old: str, new: str) -> list:
    """Where two generated texts differ beyond round-off: the words must be equal and every
    number must agree within one unit of its last printed digit (a last-digit flip of a
    rounded value is round-off across machines, not a change)."""
    import re

    split = re.compile(NUMBER)
    words_old, words_new = split.split(old), split.split(new)
    if words_old != words_new:
        diff = [(a, b) for a, b in zip(words_old, words_new) if a != b]
        return [f"text: {a!r} -> {b!r}" for a, b in diff[:5]] or ["text: lengths differ"]
    bad = []
    for a, b in zip(split.findall(old), split.findall(new)):
        mant = a.lower().split("e")[0]
        exp = int(a.lower().split("e")[1]) if "e" in a.lower() else 0
        unit = 10.0 ** (exp - (len(mant.split(".")[1]) if "." in mant else 0))
        if abs(float(a) - float(b)) > 1.01 * unit:
            bad.append(f"{a} -> {b}")
    return bad


def test_the_generated_page_check_can_fail():
    page = "| zone I | 0.0639 | +12.5 % | 1.2e-05 |\n"
    assert same_but_last_digits(page, page.replace("0.0639", "0.0640")) == []  # round-off
    assert same_but_last_digits(page, page.replace("0.0639", "0.0642")) == ["0.0639 -> 0.0642"]
    assert same_but_last_digits(page, page.replace("+12.5", "+13.5")) == ["+12.5 -> +13.5"]
    assert same_but_last_digits(page, page.replace("zone I", "zone II"))


@pytest.mark.slow  # about a minute each: the whole design of the case
@pytest.mark.parametrize("name", ["lab", "automotive"])
def test_the_design_pages_are_what_ujoint_design_writes(name, tmp_path):
    """docs/design/<case>/design.md is ``ujoint design --case <case>``'s report, regenerated
    here; a result that moves fails (regenerate with the command in docs/design.md)."""
    from comparisons.design_report import run
    from ujoint.cases import load_case

    run(load_case(name), tmp_path)
    page = ROOT / "docs" / "design" / name / "design.md"
    assert same_but_last_digits(page.read_text(), (tmp_path / "design.md").read_text()) == []
