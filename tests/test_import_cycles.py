r"""No import cycle in kinematics, planning or studies.

Static analysis with ``ast``: every ``import`` and ``from ... import`` of every
module, top level and inside functions, relative imports resolved; an edge goes
to the deepest module of the three packages that the import names (``from a.b
import c`` goes to ``a.b.c`` when that is a module, else to ``a.b``).
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("kinematics", "planning", "studies")


def _modules() -> dict[str, Path]:
    mods = {}
    for pkg in PACKAGES:
        for f in (ROOT / pkg).rglob("*.py"):
            parts = list(f.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            mods[".".join(parts)] = f
    return mods


def _resolve(mod: str, is_pkg: bool, level: int, name: str | None) -> str:
    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
    base = base[: len(base) - (level - 1)] if level > 1 else base
    return ".".join(base + ([name] if name else []))


def _edges(mods: dict[str, Path]) -> dict[str, set[str]]:
    def known(name):
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    graph = {m: set() for m in mods}
    for mod, f in mods.items():
        is_pkg = f.name == "__init__.py"
        for node in ast.walk(ast.parse(f.read_text(), str(f))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(mod, is_pkg, node.level, node.module) if node.level \
                    else node.module
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                           for a in node.names]
            for t in targets:
                k = known(t)
                if k and k != mod:
                    graph[mod].add(k)
    return graph


def _cycles(graph):
    index, low, stack, on, out = {}, {}, [], set(), []

    def strong(v):                       # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strong(v)
    return out


GRAPH = _edges(_modules())


def test_the_walker_sees_function_level_and_relative_imports():
    assert "studies.exam.data" in GRAPH["studies.exam.exercise3"]
    assert any(m.startswith("planning.") for m in GRAPH["planning"])   # relative, lazy


@pytest.mark.parametrize("pkg", PACKAGES)
def test_no_import_cycle(pkg):
    cycles = [c for c in _cycles(GRAPH) if any(m.split(".")[0] == pkg for m in c)]
    assert not cycles, f"import cycles: {cycles}"
