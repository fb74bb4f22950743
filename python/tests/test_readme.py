"""The README's Python examples print the output the README shows (so it cannot rot)."""

import os
import re
import subprocess
import sys

import pytest

import hrimpact
from conftest import SOURCE


def examples():
    with open(os.path.join(SOURCE, "README.md"), encoding="utf-8") as f:
        text = f.read()
    section = text.split("## From Python", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```\s*```text\n(.*?)```", section, re.S)


def test_readme_has_python_examples():
    assert len(examples()) >= 2


@pytest.mark.parametrize("index", range(2))
def test_readme_example_output(index, tmp_path):
    code, expected = examples()[index]
    # Run elsewhere, importing the package under test wherever it is installed.
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(hrimpact.__file__)))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=tmp_path, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.rstrip("\n") == expected.rstrip("\n")
