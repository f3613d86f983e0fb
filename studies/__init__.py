r"""Studies: the exam report, method comparisons and parameter sweeps.

This is the only package that writes files, plots, prints or runs in parallel.
"""
