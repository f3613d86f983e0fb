import subprocess
import sys


def test_planning_does_not_import_solvers_eagerly():
    code = ("import sys, planning, planning.topp, planning.nlp, planning.ruckig_profiles, "
            "planning.fixed_path, planning.verify; "
            "print(sorted(m for m in ('toppra', 'ruckig', 'casadi', 'matplotlib') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"
