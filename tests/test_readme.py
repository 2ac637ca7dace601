"""The Python blocks of the README and of docs/ run as written, each block on its own (a
fresh namespace, in a scratch folder): a reader can copy any one of them."""

import os
import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).parents[1]
FILES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCKS = [(f, i, code) for f in FILES
          for i, code in enumerate(re.findall(r"```python\n(.*?)```", f.read_text(), flags=re.S))]


def test_the_readme_has_an_example():
    assert any(f.name == "README.md" for f, _, _ in BLOCKS)


@pytest.mark.parametrize("path, index, code", BLOCKS,
                         ids=[f"{f.relative_to(ROOT)}#{i}" for f, i, _ in BLOCKS])
def test_python_block_runs_on_its_own(tmp_path, monkeypatch, path, index, code):
    monkeypatch.chdir(tmp_path)
    env = {"__name__": "readme"}
    exec(compile(code, f"{path}#{index}", "exec"), env)  # noqa: S102 (our own docs)
    for name in re.findall(r'\.save\("([^"]+)"\)', code):
        assert os.path.exists(name), name
