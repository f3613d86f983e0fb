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


def test_readme_benchmark_command_times_the_benchmarks(tmp_path):
    # the README's benchmark command, run on one small benchmark file: pytest-benchmark
    # must really time the calls (it switches itself off under any xdist distribution
    # mode, e.g. the --dist loadgroup of pyproject.toml's addopts)
    import json
    import os
    import shlex
    import subprocess
    import sys

    cmd = re.search(r"`(python -m pytest tests/benchmarks [^`]*--benchmark-enable[^`]*)`",
                    README.read_text())
    assert cmd, "README: no benchmark command found"
    args = shlex.split(cmd.group(1))
    args[args.index("tests/benchmarks")] = "tests/benchmarks/test_bench_kinematics.py"
    out = tmp_path / "bench.json"
    # as a user runs it: not inside this run's xdist worker (its PYTEST_XDIST_* variables
    # would switch pytest-benchmark off in the child too)
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST_")}
    subprocess.run([sys.executable] + args[1:] + [f"--benchmark-json={out}", "-p",
                    "no:cacheprovider"], cwd=README.parent, check=True,
                   capture_output=True, timeout=600, env=env)
    stats = [b["stats"] for b in json.loads(out.read_text())["benchmarks"]]
    assert stats and all(s["rounds"] >= 1 and s["mean"] > 0 for s in stats)
