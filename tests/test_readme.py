"""Every ``python`` code block of README.md runs: the blocks in order, in one fresh interpreter
(nothing imported by the test session helps them), in an empty folder, with matplotlib's Agg
backend. A block that raises fails its own test, with the traceback."""

from __future__ import annotations

import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

README = pathlib.Path(__file__).parents[1] / "README.md"
BLOCKS = re.findall(r"^```python\n(.*?)^```", README.read_text(encoding="utf-8"), re.M | re.S)

# runs each block in the namespace of the ones before it; records ok or the traceback
RUNNER = """
import json, sys, traceback
blocks = json.loads(open(sys.argv[1], encoding="utf-8").read())
namespace, status = {"__name__": "__main__"}, []
for i, code in enumerate(blocks, 1):
    try:
        exec(compile(code, f"README.md python block {i}", "exec"), namespace)
        status.append("ok")
    except BaseException:
        status.append(traceback.format_exc())
open(sys.argv[2], "w", encoding="utf-8").write(json.dumps(status))
"""


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory):
    work = tmp_path_factory.mktemp("readme")
    (work / "blocks.json").write_text(json.dumps(BLOCKS), encoding="utf-8")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    run = subprocess.run(
        [sys.executable, "-c", RUNNER, "blocks.json", "status.json"],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    return json.loads((work / "status.json").read_text(encoding="utf-8"))


def test_the_readme_has_code_blocks():
    assert len(BLOCKS) >= 5


@pytest.mark.parametrize("index", range(len(BLOCKS)), ids=lambda i: f"block{i + 1}")
def test_readme_block_runs(outcomes, index):
    assert outcomes[index] == "ok", f"README.md python block {index + 1}:\n{outcomes[index]}"
