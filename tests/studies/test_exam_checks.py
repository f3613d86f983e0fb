r"""The printed-value checks of exam.md."""

from studies.exam.checks import agree, close_to_printed, rows
from studies.exam.data import PRINTED


def test_agree_to_printed_digits():
    p = PRINTED["exercise3"]["tau_star"]
    assert close_to_printed(p + 0.4e-4, p, 4) and not close_to_printed(p + 0.6e-4, p, 4)
    assert agree(p, p, 4) == "yes" and agree(p + 1, p, 4).startswith("**no**")
    assert agree([p], p, 4) == "-" and agree("q3", "q3", 4) == "-"


def test_rows_take_the_printed_values():
    e = {"tau_star": PRINTED["exercise3"]["tau_star"], "not_printed": 1.0}
    (r1, r2) = rows("exercise3", e, {"tau_star": 4, "not_printed": 2})
    assert r1[0] == "`tau_star`" and r1[3] == "yes"
    assert r2[2] == "-" and r2[3] == "-"
