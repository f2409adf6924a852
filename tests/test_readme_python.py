"""README's Python snippet runs as written (issue 23), from a folder of the user's."""

from __future__ import annotations

import os
import re
import warnings
from pathlib import Path

REPO = Path(__file__).parents[1]


def test_the_readmes_python_blocks_run_as_written(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), re.S)
    assert blocks, "README has no Python block"
    for name in ("scenes", "tests"):  # the paths the snippet names, from the checkout
        os.symlink(REPO / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the XML import's notes on what it maps
        for code in blocks:
            exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "out.exr").stat().st_size > 0
