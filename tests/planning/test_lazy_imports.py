import subprocess
import sys


def test_planning_does_not_import_solvers_eagerly():
    code = ("import sys, planning, planning.solvers.toppra_adapter, "
            "planning.solvers.casadi_fixed_path, planning.solvers.casadi_free_path, "
            "planning.solvers.ruckig_adapter, planning.references.phase_plane, planning.verify; "
            "print(sorted(m for m in ('toppra', 'ruckig', 'casadi', 'matplotlib') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_lazy_solver_names_resolve():
    import planning

    assert callable(planning.toppra_min_time) and callable(planning.ruckig_path_timing)
