r"""The README's Python snippets run as written (in order, one namespace)."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 3
    ns: dict = {}
    for code in blocks:
        exec(compile(code, "README.md", "exec"), ns)      # noqa: S102
    assert abs(ns["T_acc"] - 1.6202802604) < 1e-8
    assert abs(ns["T_vel"] - 1.2952036998) < 1e-8
