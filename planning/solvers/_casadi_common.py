r"""Shared helpers of the casadi adapters: lazy import, IPOPT defaults and statistics."""

from __future__ import annotations

from ..errors import SolverFailedError

IPOPT_DEFAULTS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                  "ipopt.tol": 1e-10, "ipopt.max_iter": 3000}


def casadi_module():
    try:
        import casadi
    except ImportError as exc:  # pragma: no cover - casadi is a dependency
        raise SolverFailedError("casadi is not installed: pip install casadi") from exc
    return casadi


def solver_stats(solver):
    st = solver.stats()
    return (bool(st.get("success", False)), str(st.get("return_status", "unknown")),
            int(st.get("iter_count", -1)))




_casadi, _stats = casadi_module, solver_stats
