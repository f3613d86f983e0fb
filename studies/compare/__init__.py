r"""Method comparison on a fixed problem: method table, run, figures."""
