"""Every public function and method of ``kinematics`` has a numpydoc docstring with
Parameters (when it takes any), Returns and Raises (when it takes any) sections."""

import importlib
import inspect
import pkgutil
import re

import pytest

import kinematics


def _public_callables():
    for info in pkgutil.iter_modules(kinematics.__path__):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"kinematics.{info.name}")
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{mod.__name__}.{name}", obj, False
            elif inspect.isclass(obj) and not issubclass(obj, Exception):
                yield f"{mod.__name__}.{name}", obj, True
                for mname, m in vars(obj).items():
                    if not mname.startswith("_") and inspect.isfunction(m):
                        yield f"{mod.__name__}.{name}.{mname}", m, False
                    elif isinstance(m, classmethod) and not mname.startswith("_"):
                        yield f"{mod.__name__}.{name}.{mname}", m.__func__, False


def _section(doc: str, title: str) -> bool:
    return re.search(rf"^\s*{title}\n\s*-{{{len(title)}}}\s*$", doc, re.M) is not None


def _params(obj) -> list[str]:
    sig = inspect.signature(obj)
    return [p for p in sig.parameters if p not in ("self", "cls")]


CALLABLES = sorted(_public_callables(), key=lambda t: t[0])


def test_there_is_a_public_api():
    assert len(CALLABLES) > 60


@pytest.mark.parametrize("qualname,obj,is_class", CALLABLES, ids=[c[0] for c in CALLABLES])
def test_numpydoc_sections(qualname, obj, is_class):
    doc = inspect.getdoc(obj) or ""
    assert doc, f"{qualname}: no docstring"
    params = _params(obj)
    if params:
        assert _section(doc, "Parameters"), f"{qualname}: no Parameters section"
        for p in params:
            assert re.search(rf"\b{p}\b", doc), f"{qualname}: parameter {p} not documented"
    if is_class:
        return
    assert _section(doc, "Returns"), f"{qualname}: no Returns section"
    if params:
        assert _section(doc, "Raises"), f"{qualname}: no Raises section"
