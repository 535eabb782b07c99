"""docs/python.md's worked example, run as it is written: its python blocks
in order, in a temporary folder."""
import os
import re


def test_the_worked_example_runs(tmp_path, monkeypatch):
    source = os.environ["GYROCAL_SOURCE_DIR"]
    text = open(os.path.join(source, "docs", "python.md")).read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 5
    monkeypatch.chdir(tmp_path)
    scope = {}
    for block in blocks:
        exec(compile(block, "docs/python.md", "exec"), scope)
    assert (tmp_path / "allan.png").stat().st_size > 1000
    assert (tmp_path / "fog.yaml").exists()
