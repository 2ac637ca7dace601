"""The README's Python blocks run as written (in order, one namespace, in a scratch folder)."""

import os
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

README = Path(__file__).parents[1] / "README.md"


def test_readme_python_blocks_run(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 2
    monkeypatch.chdir(tmp_path)
    env = {"__name__": "readme"}
    for code in blocks:
        exec(compile(code, str(README), "exec"), env)  # noqa: S102 (our own README)
    assert os.path.exists("run.npz")
